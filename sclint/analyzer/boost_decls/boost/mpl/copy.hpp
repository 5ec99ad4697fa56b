// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_COPY_HPP
#define SCLINT_BOOST_MPL_COPY_HPP

#include <boost/mpl/aux_/na.hpp>

namespace boost
{
namespace mpl
{
template< typename P1 = na, typename P2 = na > struct copy;
}
}

#endif
