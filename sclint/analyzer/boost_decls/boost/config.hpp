// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_CONFIG_HPP
#define SCLINT_BOOST_CONFIG_HPP

// What Boost.Config says about this platform where example code tests it.
#if defined(__unix__) || defined(__APPLE__) || defined(_WIN32)
#  define BOOST_HAS_THREADS
#endif
#define BOOST_STATIC_CONSTANT(type, assignment) static const type assignment
#if defined(__clang__)
#  define BOOST_COMPILER "Clang version " __clang_version__
#elif defined(__GNUC__)
#  define BOOST_COMPILER "GNU C++ version " __VERSION__
#endif

#endif
