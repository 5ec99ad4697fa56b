// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_FIFO_WORKER_HPP
#define SCLINT_BOOST_STATECHART_FIFO_WORKER_HPP

#include <boost/config.hpp>
#include <boost/function.hpp>
#include <boost/statechart/detail/state_base.hpp>

#include <memory>

namespace boost
{
namespace statechart
{
template< class Allocator = std::allocator< none > >
class fifo_worker
{
  public:
    #ifdef BOOST_HAS_THREADS
    fifo_worker( bool waitOnEmptyQueue = false );
    #else
    fifo_worker();
    #endif

    typedef function0< void > work_item;

    void queue_work_item( work_item & item );
    void queue_work_item( const work_item & item );
    void terminate();
    bool terminated() const;
    unsigned long operator()( unsigned long maxItemCount = 0 );

  private:
    fifo_worker( const fifo_worker & );
    fifo_worker & operator=( const fifo_worker & );
};
}
}

#endif
