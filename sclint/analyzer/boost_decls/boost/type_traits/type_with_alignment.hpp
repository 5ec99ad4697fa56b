// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_TYPE_TRAITS_TYPE_WITH_ALIGNMENT_HPP
#define SCLINT_BOOST_TYPE_TRAITS_TYPE_WITH_ALIGNMENT_HPP

#include <cstddef>

namespace boost
{
template< std::size_t Align > struct type_with_alignment
{
  struct alignas( Align ) type {};
};
}

#endif
