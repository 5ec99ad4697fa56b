// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_DEFERRAL_HPP
#define SCLINT_BOOST_STATECHART_DEFERRAL_HPP

#include <boost/statechart/result.hpp>

namespace boost
{
namespace statechart
{
class event_base;

template< class Event >
class deferral;

// Boost specializes it for event_base (any event).
template<>
class deferral< event_base >;
}
}

#endif
