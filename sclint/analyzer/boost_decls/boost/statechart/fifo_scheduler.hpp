// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_FIFO_SCHEDULER_HPP
#define SCLINT_BOOST_STATECHART_FIFO_SCHEDULER_HPP

#include <boost/statechart/event_base.hpp>
#include <boost/statechart/fifo_worker.hpp>
#include <boost/statechart/processor_container.hpp>
#include <boost/intrusive_ptr.hpp>
#include <boost/config.hpp>

#include <memory>

namespace boost
{
namespace statechart
{
template<
  class FifoWorker = fifo_worker<>,
  class Allocator = std::allocator< none > >
class fifo_scheduler
{
  typedef processor_container<
    fifo_scheduler, typename FifoWorker::work_item, Allocator > container;

  public:
    #ifdef BOOST_HAS_THREADS
    fifo_scheduler( bool waitOnEmptyQueue = false );
    #else
    fifo_scheduler();
    #endif

    typedef typename container::processor_handle processor_handle;
    typedef typename container::processor_context processor_context;

    // Boost declares one overload for each of 0 to 6 arguments, taken by value.
    template< class Processor, typename... Args >
    processor_handle create_processor( Args... args );

    void destroy_processor( const processor_handle & processor );
    void initiate_processor( const processor_handle & processor );
    void terminate_processor( const processor_handle & processor );

    typedef intrusive_ptr< const event_base > event_ptr_type;

    void queue_event( const processor_handle & processor, const event_ptr_type & pEvent );

    typedef typename FifoWorker::work_item work_item;

    void queue_work_item( work_item & item );
    void queue_work_item( const work_item & item );
    void terminate();
    bool terminated() const;
    unsigned long operator()( unsigned long maxEventCount = 0 );

  private:
    fifo_scheduler( const fifo_scheduler & );
    fifo_scheduler & operator=( const fifo_scheduler & );
};
}
}

#endif
