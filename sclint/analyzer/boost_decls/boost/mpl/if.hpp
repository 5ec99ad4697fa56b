// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_IF_HPP
#define SCLINT_BOOST_MPL_IF_HPP

#include <boost/mpl/aux_/na.hpp>

namespace boost
{
namespace mpl
{
template< typename C = na, typename T1 = na, typename T2 = na > struct if_;
}
}

#endif
