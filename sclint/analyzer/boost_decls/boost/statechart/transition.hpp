// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_TRANSITION_HPP
#define SCLINT_BOOST_STATECHART_TRANSITION_HPP

#include <boost/statechart/result.hpp>
#include <boost/statechart/detail/no_context.hpp>

namespace boost
{
namespace statechart
{
template< class Event, class Destination,
          class TransitionContext = detail::no_context< Event >,
          void ( TransitionContext::*pTransitionAction )( const Event & ) =
            &detail::no_context< Event >::no_function >
class transition;
}
}

#endif
