// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_SIMPLE_STATE_HPP
#define SCLINT_BOOST_STATECHART_SIMPLE_STATE_HPP

#include <boost/statechart/event_base.hpp>
#include <boost/statechart/result.hpp>
#include <boost/statechart/detail/state_base.hpp>
#include <boost/mpl/list.hpp>

#include <cstddef>

namespace boost
{
namespace statechart
{
enum history_mode
{
  has_no_history,
  has_shallow_history,
  has_deep_history,
  has_full_history // shallow & deep
};

// Boost's parameters and defaults; the context typedefs are Boost's too, so that a
// context must be complete where Boost requires it.
template< class MostDerived,
          class Context,
          class InnerInitial = mpl::list<>,
          history_mode historyMode = has_no_history >
class simple_state : public detail::state_base
{
  public:
    typedef mpl::list<> reactions;

    typedef typename Context::inner_context_type context_type;

    template< detail::orthogonal_position_type innerOrthogonalPosition >
    struct orthogonal
    {
      static const detail::orthogonal_position_type
        inner_orthogonal_position = innerOrthogonalPosition;
      typedef MostDerived inner_context_type;
    };

    typedef typename context_type::outermost_context_type outermost_context_type;
    typedef MostDerived inner_context_type;
    typedef detail::state_base state_base_type;
    typedef intrusive_ptr< const event_base > event_base_ptr_type;

    outermost_context_type & outermost_context();
    const outermost_context_type & outermost_context() const;

    template< class OtherContext > OtherContext & context();
    template< class OtherContext > const OtherContext & context() const;

    template< class Target > Target state_cast() const;
    template< class Target > Target state_downcast() const;

    void post_event( const event_base_ptr_type & pEvent );
    void post_event( const event_base & evt );

    result discard_event();
    result forward_event();
    result defer_event();
    template< class DestinationState > result transit();
    template< class DestinationState, class TransitionContext, class Event >
    result transit( void ( TransitionContext::*pTransitionAction )( const Event & ), const Event & evt );
    result terminate();

    template< class HistoryContext, detail::orthogonal_position_type orthogonalPosition >
    void clear_shallow_history();
    template< class HistoryContext, detail::orthogonal_position_type orthogonalPosition >
    void clear_deep_history();

    const event_base * triggering_event() const;

    static detail::id_type static_type();
    template< class CustomId > static const CustomId * custom_static_type_ptr();
    template< class CustomId > static void custom_static_type_ptr( const CustomId * );

    void * operator new( std::size_t size );
    void operator delete( void * pState );

    virtual const state_base * outer_state_ptr() const;

  protected:
    simple_state();
    ~simple_state();
};
}
}

#endif
