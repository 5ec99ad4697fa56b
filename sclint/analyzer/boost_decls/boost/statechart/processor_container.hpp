// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_PROCESSOR_CONTAINER_HPP
#define SCLINT_BOOST_STATECHART_PROCESSOR_CONTAINER_HPP

#include <boost/statechart/event_processor.hpp>
#include <boost/statechart/detail/state_base.hpp>

#include <memory>

namespace boost
{
// As boost/weak_ptr.hpp declares it, with what a processor handle is used for.
template< class T >
class weak_ptr
{
  public:
    weak_ptr() noexcept;
    weak_ptr( weak_ptr const & r ) noexcept;
    ~weak_ptr();
    weak_ptr & operator=( weak_ptr const & r ) noexcept;
    bool expired() const noexcept;
    void reset() noexcept;
};

namespace statechart
{
template<
  class Scheduler,
  class WorkItem,
  class Allocator = std::allocator< none > >
class processor_container
{
  typedef event_processor< Scheduler > processor_base_type;
  typedef std::unique_ptr< processor_base_type > processor_holder_type;

  public:
    typedef weak_ptr< processor_holder_type > processor_handle;

    class processor_context
    {
      public:
        processor_context( Scheduler & scheduler, const processor_handle & handle );
        Scheduler & my_scheduler() const;
        const processor_handle & my_handle() const;

      private:
        processor_context & operator=( const processor_context & );
    };
};
}
}

#endif
