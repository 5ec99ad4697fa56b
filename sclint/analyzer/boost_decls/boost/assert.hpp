// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_ASSERT_HPP
#define SCLINT_BOOST_ASSERT_HPP

#include <cassert>

// As Boost.Assert's default: the standard assert().
#define BOOST_ASSERT(expr) assert(expr)
#define BOOST_ASSERT_MSG(expr, msg) assert((expr) && (msg))

#endif
