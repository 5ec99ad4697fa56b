// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_HISTORY_HPP
#define SCLINT_BOOST_STATECHART_HISTORY_HPP

#include <boost/statechart/shallow_history.hpp>
#include <boost/statechart/deep_history.hpp>

#endif
