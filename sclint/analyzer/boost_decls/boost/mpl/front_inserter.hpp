// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_FRONT_INSERTER_HPP
#define SCLINT_BOOST_MPL_FRONT_INSERTER_HPP

namespace boost
{
namespace mpl
{
template< typename Sequence > struct front_inserter;
}
}

#endif
