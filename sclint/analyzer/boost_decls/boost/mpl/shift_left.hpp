// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_SHIFT_LEFT_HPP
#define SCLINT_BOOST_MPL_SHIFT_LEFT_HPP

#include <boost/mpl/aux_/na.hpp>

namespace boost
{
namespace mpl
{
template< typename N1 = na, typename N2 = na > struct shift_left;
}
}

#endif
