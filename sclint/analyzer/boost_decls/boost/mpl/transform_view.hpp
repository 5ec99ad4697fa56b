// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_TRANSFORM_VIEW_HPP
#define SCLINT_BOOST_MPL_TRANSFORM_VIEW_HPP

#include <boost/mpl/aux_/na.hpp>

namespace boost
{
namespace mpl
{
template< typename Sequence = na, typename F = na > struct transform_view;
}
}

#endif
