// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_RANGE_C_HPP
#define SCLINT_BOOST_MPL_RANGE_C_HPP

#include <boost/mpl/integral_c.hpp>

namespace boost
{
namespace mpl
{
template< typename T, T Start, T Finish > struct range_c;
}
}

#endif
