// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_AUX_NA_HPP
#define SCLINT_BOOST_MPL_AUX_NA_HPP

// Boost.MPL declares its types in namespace mpl_ (an ADL barrier) and makes them
// boost::mpl's with a using-directive: the padding is named mpl_::na.
namespace mpl_
{
struct na
{
  typedef na type;
  enum { value = 0 };
};
}

namespace boost
{
namespace mpl
{
using namespace mpl_;
}
}

#endif
