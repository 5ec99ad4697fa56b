// The recorder's own tests (tests/integration/test_recorder.py): machines driven through
// sclint/trace.hpp, one recording per scenario, written to DIR/<scenario>.sctrace for
// the test to read back.  Built at every C++ standard with g++ and clang++ under
// -Wall -Wextra -Werror and the sanitizers, and once with SCLINT_TRACE_OFF.
#define BOOST_BIND_GLOBAL_PLACEHOLDERS // Boost 1.74's bind.hpp says so otherwise; not ours to silence

#include <sclint/trace.hpp>

#include <boost/mpl/list.hpp>
#include <boost/statechart/asynchronous_state_machine.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/statechart/deferral.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/exception_translator.hpp>
#include <boost/statechart/fifo_scheduler.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/termination.hpp>
#include <boost/statechart/transition.hpp>

#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

namespace sc = boost::statechart;
namespace mpl = boost::mpl;

namespace rec
{

struct EvStart : sc::event< EvStart > {};
struct EvFlip : sc::event< EvFlip > {};
struct EvLater : sc::event< EvLater > {};
struct EvStop : sc::event< EvStop > {};
struct EvFail : sc::event< EvFail > {};

// One chart, instantiated with Boost's translator (the queue folded into each call's
// record) and with sclint's (each event taken from the queue recorded).  Active has
// two orthogonal regions; LeftDone's constructor posts EvLater, which leaves it again.
template< class Translator >
struct Chart
{
  struct Idle;
  struct Active;
  struct Left;
  struct LeftDone;
  struct Right;
  struct Machine : sc::state_machine< Machine, Idle, std::allocator< sc::none >, Translator > {};

  struct Idle : sc::simple_state< Idle, Machine >
  {
    typedef mpl::list< sc::transition< EvStart, Active >, sc::deferral< EvLater > > reactions;
  };

  struct Active : sc::simple_state< Active, Machine, mpl::list< Left, Right > >
  {
    typedef mpl::list< sc::transition< EvStop, Idle >, sc::custom_reaction< EvFail > > reactions;

    sc::result react( const EvFail & )
    {
      throw std::runtime_error( "a reaction failed" );
    }
  };

  struct Left : sc::simple_state< Left, typename Active::template orthogonal< 0 > >
  {
    typedef sc::transition< EvFlip, LeftDone > reactions;
  };

  struct LeftDone : sc::state< LeftDone, typename Active::template orthogonal< 0 > >
  {
    typedef sc::transition< EvLater, Left > reactions;

    LeftDone( typename LeftDone::my_context ctx ) : LeftDone::my_base( ctx )
    {
      this->post_event( EvLater() );
    }
  };

  struct Right : sc::simple_state< Right, typename Active::template orthogonal< 1 > > {};
};

typedef Chart< sc::null_exception_translator > Folded;
typedef Chart< sclint::trace::translator<> > Queued;

namespace
{

// An event posted from an entry action, an exception turned into an event, termination.
struct Ready;
struct Recovered;
struct Poster : sc::state_machine<
  Poster, Ready, std::allocator< sc::none >, sclint::trace::translator< sc::exception_translator<> > > {};

struct Boot;
struct Ready : sc::simple_state< Ready, Poster, Boot >
{
  typedef mpl::list< sc::transition< sc::exception_thrown, Recovered >, sc::termination< EvStop > > reactions;
};

struct Boot : sc::state< Boot, Ready >
{
  typedef sc::custom_reaction< EvFail > reactions;

  Boot( my_context ctx ) : my_base( ctx )
  {
    post_event( EvFlip() ); // nobody reacts to it
  }

  sc::result react( const EvFail & )
  {
    throw std::runtime_error( "a reaction failed" );
  }
};

struct Recovered : sc::simple_state< Recovered, Poster >
{
  typedef sc::custom_reaction< EvFail > reactions;

  sc::result react( const EvFail & )
  {
    throw std::runtime_error( "a reaction failed again" );
  }
};

} // namespace

// Two asynchronous players, each on its own scheduler and thread, return a ball until
// one of them has returned it as often as it may; both record into one stream.
struct EvBall : sc::event< EvBall > {};

struct Waiting;
struct Player : sc::asynchronous_state_machine<
  Player, Waiting, sc::fifo_scheduler<>, std::allocator< sc::none >, sclint::trace::translator<> >
{
  Player( my_context ctx, int returns ) : my_base( ctx ), returnsLeft( returns ) {}

  sc::fifo_scheduler<> * opponentScheduler = nullptr;
  processor_handle opponent;
  int returnsLeft;
};

struct Done;
struct Waiting : sc::simple_state< Waiting, Player >
{
  typedef mpl::list< sc::custom_reaction< EvBall >, sc::transition< EvStop, Done > > reactions;

  sc::result react( const EvBall & )
  {
    Player & player = outermost_context();
    if ( player.returnsLeft-- == 0 )
    {
      post_event( EvStop() );
      player.opponentScheduler->queue_event( player.opponent, new EvStop() );
      return discard_event();
    }
    player.opponentScheduler->queue_event( player.opponent, new EvBall() );
    return discard_event();
  }
};

struct Done : sc::state< Done, Player >
{
  Done( my_context ctx ) : my_base( ctx )
  {
    outermost_context().my_scheduler().terminate();
  }
};

} // namespace rec

// Fills a player's opponent: on the player's own thread, through a work item, as
// anything touching a processor must be.
void introduce(
  sc::fifo_scheduler<> & scheduler, const sc::fifo_scheduler<>::processor_handle & player,
  sc::fifo_scheduler<> & opponentScheduler, const sc::fifo_scheduler<>::processor_handle & opponent )
{
  scheduler.queue_work_item( [ player, &opponentScheduler, opponent ]() {
    rec::Player & self = dynamic_cast< rec::Player & >( **player.lock() );
    self.opponentScheduler = &opponentScheduler;
    self.opponent = opponent;
  } );
}

template< class Chart >
void drive_chart( std::ostream & out )
{
  typename Chart::Machine machine;
  sclint::trace::recorder< typename Chart::Machine > recorder( machine, out );
  recorder.process_event( rec::EvStart() ); // not initiated yet: no state to react
  recorder.initiate();
  recorder.process_event( rec::EvLater() ); // deferred by Idle
  recorder.process_event( rec::EvStart() ); // Idle exits: EvLater comes back from the queue
  recorder.process_event( rec::EvFlip() );  // to LeftDone, which posts EvLater: back to Left
  recorder.process_event( rec::EvStop() );
  recorder.terminate();
  recorder.process_event( rec::EvStop() ); // terminated: no state to react
  recorder.initiate();
  recorder.process_event( rec::EvStart() );
  try
  {
    recorder.process_event( rec::EvFail() );
  }
  catch ( const std::runtime_error & )
  {
  }
}

void drive_poster( std::ostream & out )
{
  rec::Poster machine;
  sclint::trace::recorder< rec::Poster > recorder( machine, out );
  recorder.initiate();
  recorder.process_event( rec::EvFail() ); // turned into exception_thrown: to Recovered
  try
  {
    recorder.process_event( rec::EvFail() ); // nobody handles exception_thrown there
  }
  catch ( const std::runtime_error & )
  {
  }
  recorder.initiate();
  recorder.process_event( rec::EvStop() );
}

void drive_players( std::ostream & out, int returns )
{
  sc::fifo_scheduler<> first( true );
  sc::fifo_scheduler<> second( true );
  const sc::fifo_scheduler<>::processor_handle one =
    first.create_processor< sclint::trace::recorded< rec::Player > >( boost::ref( out ), returns );
  const sc::fifo_scheduler<>::processor_handle two =
    second.create_processor< sclint::trace::recorded< rec::Player > >( boost::ref( out ), returns + 1 );
  introduce( first, one, second, two );
  introduce( second, two, first, one );
  first.initiate_processor( one );
  second.initiate_processor( two );
  first.queue_event( one, new rec::EvBall() );
  std::thread other( [ &second ]() { second(); } );
  first();
  other.join();
}

int main( int argc, char ** argv )
{
  if ( argc != 3 )
  {
    std::cerr << "usage: scenarios DIR RETURNS\n";
    return 2;
  }
  const std::string folder = argv[ 1 ];
  std::ofstream folded( folder + "/folded.sctrace" );
  drive_chart< rec::Folded >( folded );
  std::ofstream queued( folder + "/queued.sctrace" );
  drive_chart< rec::Queued >( queued );
  std::ofstream poster( folder + "/poster.sctrace" );
  drive_poster( poster );
  std::ofstream players( folder + "/players.sctrace" );
  drive_players( players, std::stoi( argv[ 2 ] ) );
  return 0;
}
