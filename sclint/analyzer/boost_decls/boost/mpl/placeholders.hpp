// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_PLACEHOLDERS_HPP
#define SCLINT_BOOST_MPL_PLACEHOLDERS_HPP

// As Boost.MPL: declared in the ADL barrier namespace, _ is arg< -1 >.
namespace mpl_
{
template< int N > struct arg;
namespace placeholders
{
typedef arg< -1 > _;
}
}

namespace boost
{
namespace mpl
{
using namespace mpl_;
}
}

#endif
