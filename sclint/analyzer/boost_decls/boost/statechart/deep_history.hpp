// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_DEEP_HISTORY_HPP
#define SCLINT_BOOST_STATECHART_DEEP_HISTORY_HPP

namespace boost
{
namespace statechart
{
template< class DefaultState >
class deep_history;
}
}

#endif
