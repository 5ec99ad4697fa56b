// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_TYPE_TRAITS_ALIGNMENT_OF_HPP
#define SCLINT_BOOST_TYPE_TRAITS_ALIGNMENT_OF_HPP

#include <cstddef>

namespace boost
{
template< typename T > struct alignment_of
{
  static const std::size_t value = alignof( T );
};
}

#endif
