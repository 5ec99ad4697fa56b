// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_EVENT_PROCESSOR_HPP
#define SCLINT_BOOST_STATECHART_EVENT_PROCESSOR_HPP

namespace boost
{
namespace statechart
{
class event_base;

template< class Scheduler >
class event_processor
{
  public:
    virtual ~event_processor();

    Scheduler & my_scheduler() const;

    typedef typename Scheduler::processor_handle processor_handle;

    processor_handle my_handle() const;

    void initiate();
    void process_event( const event_base & evt );
    void terminate();

  protected:
    typedef const typename Scheduler::processor_context & my_context;

    event_processor( my_context ctx );

  private:
    virtual void initiate_impl() = 0;
    virtual void process_event_impl( const event_base & evt ) = 0;
    virtual void terminate_impl() = 0;
};
}
}

#endif
