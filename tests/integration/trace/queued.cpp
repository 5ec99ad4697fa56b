// A machine that posts events to itself, defers one and has two orthogonal regions,
// recorded with sclint::trace::translator<> so that each event taken from its queue
// is a record of its own (tests/integration/test_trace.py replays it).  Writes
// run.sctrace in the current folder.
#define BOOST_BIND_GLOBAL_PLACEHOLDERS // Boost 1.74's bind.hpp says so otherwise

#include <sclint/trace.hpp>

#include <boost/mpl/list.hpp>
#include <boost/statechart/deferral.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>

#include <fstream>

namespace sc = boost::statechart;
namespace mpl = boost::mpl;

namespace relay
{

struct EvArm : sc::event< EvArm > {};
struct EvLater : sc::event< EvLater > {};
struct EvTrip : sc::event< EvTrip > {};
struct EvSettle : sc::event< EvSettle > {};
struct EvReset : sc::event< EvReset > {};

struct Idle;
struct Armed;
struct Coil;
struct Tripped;
struct Lamp;
struct Relay : sc::state_machine< Relay, Idle, std::allocator< sc::none >, sclint::trace::translator<> > {};

// EvLater waits in Idle until Armed is entered
struct Idle : sc::simple_state< Idle, Relay >
{
  typedef mpl::list< sc::transition< EvArm, Armed >, sc::deferral< EvLater > > reactions;
};

struct Armed : sc::simple_state< Armed, Relay, mpl::list< Coil, Lamp > >
{
  typedef sc::transition< EvReset, Idle > reactions;
};

struct Coil : sc::simple_state< Coil, Armed::orthogonal< 0 > >
{
  typedef sc::transition< EvTrip, Tripped > reactions;
};

// entered, it posts EvSettle, which takes the coil back
struct Tripped : sc::state< Tripped, Armed::orthogonal< 0 > >
{
  typedef sc::transition< EvSettle, Coil > reactions;

  Tripped( my_context ctx ) : my_base( ctx )
  {
    post_event( EvSettle() );
  }
};

struct Lamp : sc::simple_state< Lamp, Armed::orthogonal< 1 > >
{
};

} // namespace relay

int main()
{
  std::ofstream out( "run.sctrace" );
  relay::Relay relay;
  sclint::trace::recorder< relay::Relay > rec( relay, out );
  rec.initiate();
  rec.process_event( relay::EvLater() );
  rec.process_event( relay::EvArm() );
  rec.process_event( relay::EvTrip() );
  rec.process_event( relay::EvReset() );
  rec.process_event( relay::EvArm() );
  rec.process_event( relay::EvTrip() );
  return 0;
}
