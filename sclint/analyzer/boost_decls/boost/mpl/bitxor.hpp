// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_BITXOR_HPP
#define SCLINT_BOOST_MPL_BITXOR_HPP

#include <boost/mpl/aux_/na.hpp>

namespace boost
{
namespace mpl
{
template< typename N1 = na, typename N2 = na, typename N3 = na, typename N4 = na, typename N5 = na >
struct bitxor_;
}
}

#endif
