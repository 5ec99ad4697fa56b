// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_EVENT_BASE_HPP
#define SCLINT_BOOST_STATECHART_EVENT_BASE_HPP

#include <boost/intrusive_ptr.hpp>
#include <boost/statechart/detail/state_base.hpp>

namespace boost
{
namespace statechart
{
class event_base
{
  public:
    intrusive_ptr< const event_base > intrusive_from_this() const;
    detail::id_type dynamic_type() const;
    template< class CustomId > const CustomId * custom_dynamic_type_ptr() const;

  protected:
    event_base();
    virtual ~event_base();

  private:
    virtual intrusive_ptr< const event_base > clone() const = 0;
};

void intrusive_ptr_add_ref( const ::boost::statechart::event_base * pBase );
void intrusive_ptr_release( const ::boost::statechart::event_base * pBase );
}
}

#endif
