// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_AUX__LAMBDA_SUPPORT_HPP
#define SCLINT_BOOST_MPL_AUX__LAMBDA_SUPPORT_HPP

// Empty, as Boost.MPL's with full lambda support (every current compiler).
#define BOOST_MPL_AUX_LAMBDA_SUPPORT(i, name, params)
#define BOOST_MPL_AUX_LAMBDA_SUPPORT_SPEC(i, name, params)

#endif
