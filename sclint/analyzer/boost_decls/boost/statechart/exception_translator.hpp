// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_EXCEPTION_TRANSLATOR_HPP
#define SCLINT_BOOST_STATECHART_EXCEPTION_TRANSLATOR_HPP

#include <boost/statechart/event.hpp>
#include <boost/statechart/result.hpp>

namespace boost
{
namespace statechart
{
class exception_thrown : public event< exception_thrown > {};

template< class ExceptionEvent = exception_thrown >
class exception_translator
{
  public:
    template< class Action, class ExceptionEventHandler >
    result operator()( Action action, ExceptionEventHandler eventHandler );
};
}
}

#endif
