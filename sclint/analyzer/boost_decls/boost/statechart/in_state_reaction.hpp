// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_IN_STATE_REACTION_HPP
#define SCLINT_BOOST_STATECHART_IN_STATE_REACTION_HPP

#include <boost/statechart/result.hpp>
#include <boost/statechart/detail/no_context.hpp>

namespace boost
{
namespace statechart
{
class event_base;

template< class Event,
          class ReactionContext = detail::no_context< Event >,
          void ( ReactionContext::*pAction )( const Event & ) =
            &detail::no_context< Event >::no_function >
class in_state_reaction;
}
}

#endif
