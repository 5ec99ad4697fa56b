// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_DETAIL_NO_CONTEXT_HPP
#define SCLINT_BOOST_STATECHART_DETAIL_NO_CONTEXT_HPP

namespace boost
{
namespace statechart
{
namespace detail
{
// The default action of transition<> and in_state_reaction<>: none.
template< class Event >
struct no_context
{
  void no_function( const Event & );
};
}
}
}

#endif
