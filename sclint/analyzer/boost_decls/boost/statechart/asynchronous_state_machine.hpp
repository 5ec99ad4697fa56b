// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_ASYNCHRONOUS_STATE_MACHINE_HPP
#define SCLINT_BOOST_STATECHART_ASYNCHRONOUS_STATE_MACHINE_HPP

#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/fifo_scheduler.hpp>
#include <boost/statechart/null_exception_translator.hpp>
#include <boost/statechart/event_processor.hpp>

#include <memory>

namespace boost
{
namespace statechart
{
class event_base;

template< class MostDerived,
          class InitialState,
          class Scheduler = fifo_scheduler<>,
          class Allocator = std::allocator< none >,
          class ExceptionTranslator = null_exception_translator >
class asynchronous_state_machine : public state_machine<
  MostDerived, InitialState, Allocator, ExceptionTranslator >,
  public event_processor< Scheduler >
{
  typedef event_processor< Scheduler > processor_base;

  protected:
    typedef asynchronous_state_machine my_base;

    asynchronous_state_machine( typename processor_base::my_context ctx );
    virtual ~asynchronous_state_machine();

  public:
    void terminate();

  private:
    virtual void initiate_impl();
    virtual void process_event_impl( const event_base & evt );
    virtual void terminate_impl();
};
}
}

#endif
