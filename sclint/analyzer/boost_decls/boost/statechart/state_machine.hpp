// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_STATE_MACHINE_HPP
#define SCLINT_BOOST_STATECHART_STATE_MACHINE_HPP

#include <boost/statechart/event_base.hpp>
#include <boost/statechart/null_exception_translator.hpp>
#include <boost/statechart/result.hpp>
#include <boost/statechart/detail/state_base.hpp>

#include <memory>

namespace boost
{
namespace statechart
{
template< class MostDerived,
          class InitialState,
          class Allocator = std::allocator< none >,
          class ExceptionTranslator = null_exception_translator >
class state_machine
{
  public:
    typedef Allocator allocator_type;
    typedef event_base event_base_type;
    typedef intrusive_ptr< const event_base_type > event_base_ptr_type;

    void initiate();
    void terminate();
    bool terminated() const;
    void process_event( const event_base_type & evt );

    template< class Target > Target state_cast() const;
    template< class Target > Target state_downcast() const;

    typedef detail::state_base state_base_type;

    class state_iterator
    {
      public:
        typedef const state_base_type value_type;
        explicit state_iterator( const void * baseIterator );
        const state_base_type & operator*() const;
        const state_base_type * operator->() const;
        state_iterator & operator++();
        state_iterator operator++( int );
        bool operator==( const state_iterator & right ) const;
        bool operator!=( const state_iterator & right ) const;
    };

    state_iterator state_begin() const;
    state_iterator state_end() const;

    void unconsumed_event( const event_base & );

    // What the states of this machine find in their context.
    typedef MostDerived inner_context_type;
    typedef MostDerived outermost_context_type;
    typedef state_machine outermost_context_base_type;

  protected:
    state_machine();
    ~state_machine();

    void post_event( const event_base_ptr_type & pEvent );
    void post_event( const event_base & evt );

  private:
    state_machine( const state_machine & );
    state_machine & operator=( const state_machine & );
};
}
}

#endif
