// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_INTEGRAL_C_HPP
#define SCLINT_BOOST_MPL_INTEGRAL_C_HPP

// The one Boost.MPL type with a value that user code reads (StateNo::value).
namespace boost
{
namespace mpl
{
template< typename T, T N >
struct integral_c
{
  static const T value = N;
  typedef integral_c type;
  typedef T value_type;
  operator T() const { return N; }
};
}
}

#endif
