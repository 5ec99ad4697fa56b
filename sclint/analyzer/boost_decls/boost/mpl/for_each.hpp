// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_FOR_EACH_HPP
#define SCLINT_BOOST_MPL_FOR_EACH_HPP

namespace boost
{
namespace mpl
{
template< typename Sequence, typename TransformOp, typename F >
void for_each( F f, Sequence * = 0, TransformOp * = 0 );
template< typename Sequence, typename F >
void for_each( F f, Sequence * = 0 );
}
}

#endif
