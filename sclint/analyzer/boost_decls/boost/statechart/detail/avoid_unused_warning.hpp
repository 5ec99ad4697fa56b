// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_DETAIL_AVOID_UNUSED_WARNING_HPP
#define SCLINT_BOOST_STATECHART_DETAIL_AVOID_UNUSED_WARNING_HPP

namespace boost
{
namespace statechart
{
namespace detail
{
template< typename T > inline void avoid_unused_warning( const T & ) {}
}
}
}

#endif
