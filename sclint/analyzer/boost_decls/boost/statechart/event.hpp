// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_EVENT_HPP
#define SCLINT_BOOST_STATECHART_EVENT_HPP

#include <boost/statechart/event_base.hpp>

#include <cstddef>
#include <memory>

namespace boost
{
namespace statechart
{
template< class MostDerived, class Allocator = std::allocator< none > >
class event : public event_base
{
  public:
    void * operator new( std::size_t size );
    void * operator new( std::size_t, void * p );
    void operator delete( void * pEvent );
    void operator delete( void * pEvent, void * p );

    static detail::id_type static_type();
    template< class CustomId > static const CustomId * custom_static_type_ptr();
    template< class CustomId > static void custom_static_type_ptr( const CustomId * );

  protected:
    event();
    virtual ~event();

  private:
    virtual intrusive_ptr< const event_base > clone() const;
};
}
}

#endif
