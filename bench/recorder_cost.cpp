// The recorder's cost per event (bench/recorder.py builds and runs this; figures in
// bench/RESULTS.md).  Two machines: Watch toggles between two inner states of one outer
// state (a record of one path of two states), Deep toggles one of three orthogonal regions
// four states deep (three paths of four or five).  `recorder_cost MACHINE VARIANT EVENTS
// FILE` processes EVENTS events one way (bench/recorder.py says which) and prints the
// nanoseconds an event took.
#include <sclint/trace.hpp>

#include <boost/mpl/list.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <streambuf>
#include <string>

namespace sc = boost::statechart;
namespace mpl = boost::mpl;

namespace bench
{

struct EvToggle : sc::event< EvToggle > {};

// Each machine twice, in a namespace of its own: with Boost's translator and with sclint's.
#define BENCH_WATCH( space, Translator )                                                          \
  namespace space                                                                                 \
  {                                                                                               \
  struct Active;                                                                                  \
  struct Stopped;                                                                                 \
  struct Running;                                                                                 \
  struct Machine : sc::state_machine< Machine, Active, std::allocator< sc::none >, Translator > {}; \
  struct Active : sc::simple_state< Active, Machine, Stopped > {};                                \
  struct Stopped : sc::simple_state< Stopped, Active >                                            \
  {                                                                                               \
    typedef sc::transition< EvToggle, Running > reactions;                                        \
  };                                                                                              \
  struct Running : sc::simple_state< Running, Active >                                            \
  {                                                                                               \
    typedef sc::transition< EvToggle, Stopped > reactions;                                        \
  };                                                                                              \
  }

#define BENCH_DEEP( space, Translator )                                                           \
  namespace space                                                                                 \
  {                                                                                               \
  struct Top;                                                                                     \
  struct A;                                                                                       \
  struct A1;                                                                                      \
  struct A2;                                                                                      \
  struct On;                                                                                      \
  struct Off;                                                                                     \
  struct B;                                                                                       \
  struct B1;                                                                                      \
  struct B2;                                                                                      \
  struct C;                                                                                       \
  struct C1;                                                                                      \
  struct C2;                                                                                      \
  struct Machine : sc::state_machine< Machine, Top, std::allocator< sc::none >, Translator > {};  \
  struct Top : sc::simple_state< Top, Machine, mpl::list< A, B, C > > {};                         \
  struct A : sc::simple_state< A, Top::orthogonal< 0 >, A1 > {};                                  \
  struct A1 : sc::simple_state< A1, A, A2 > {};                                                   \
  struct A2 : sc::simple_state< A2, A1, On > {};                                                  \
  struct On : sc::simple_state< On, A2 >                                                          \
  {                                                                                               \
    typedef sc::transition< EvToggle, Off > reactions;                                            \
  };                                                                                              \
  struct Off : sc::simple_state< Off, A2 >                                                        \
  {                                                                                               \
    typedef sc::transition< EvToggle, On > reactions;                                             \
  };                                                                                              \
  struct B : sc::simple_state< B, Top::orthogonal< 1 >, B1 > {};                                  \
  struct B1 : sc::simple_state< B1, B, B2 > {};                                                   \
  struct B2 : sc::simple_state< B2, B1 > {};                                                      \
  struct C : sc::simple_state< C, Top::orthogonal< 2 >, C1 > {};                                  \
  struct C1 : sc::simple_state< C1, C, C2 > {};                                                   \
  struct C2 : sc::simple_state< C2, C1 > {};                                                      \
  }

BENCH_WATCH( watch, sc::null_exception_translator )
BENCH_WATCH( watch_translated, sclint::trace::translator<> )
BENCH_DEEP( deep, sc::null_exception_translator )
BENCH_DEEP( deep_translated, sclint::trace::translator<> )

//! Formats and takes every record, writes nothing: the recorder's own cost.
class null_buffer : public std::streambuf
{
  protected:
    int overflow( int c ) override { return c; }
    std::streamsize xsputn( const char *, std::streamsize count ) override { return count; }
};

template< class Step >
double nanoseconds_per_event( long events, Step step )
{
  const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  for ( long i = 0; i < events; ++i )
  {
    step();
  }
  const std::chrono::duration< double, std::nano > took = std::chrono::steady_clock::now() - start;
  return took.count() / static_cast< double >( events );
}

template< class Machine >
double bare( long events )
{
  Machine machine;
  machine.initiate();
  const EvToggle toggle;
  return nanoseconds_per_event( events, [ & ]() { machine.process_event( toggle ); } );
}

template< class Machine >
double recorded( long events, std::ostream & out )
{
  Machine machine;
  sclint::trace::recorder< Machine > recorder( machine, out );
  recorder.initiate();
  const EvToggle toggle;
  return nanoseconds_per_event( events, [ & ]() { recorder.process_event( toggle ); } );
}

template< class Plain, class Translated >
double variant( const std::string & name, long events, const std::string & file )
{
  null_buffer nothing;
  std::ostream null_stream( &nothing );
  std::ofstream out( file, std::ios::trunc );
  if ( name == "bare" )
  {
    return bare< Plain >( events );
  }
  if ( name == "recorder-null" )
  {
    return recorded< Plain >( events, null_stream );
  }
  if ( name == "recorder-file" )
  {
    return recorded< Plain >( events, out );
  }
  if ( name == "translator-bare" )
  {
    return bare< Translated >( events );
  }
  if ( name == "translator-null" )
  {
    return recorded< Translated >( events, null_stream );
  }
  if ( name == "unitbuf-file" )
  {
    out << std::unitbuf;
    return recorded< Plain >( events, out );
  }
  return -1;
}

} // namespace bench

int main( int argc, char ** argv )
{
  if ( argc != 5 )
  {
    std::cerr << "usage: recorder_cost Watch|Deep VARIANT EVENTS FILE\n";
    return 2;
  }
  const std::string machine = argv[ 1 ];
  const long events = std::atol( argv[ 3 ] );
  const double took = machine == "Watch"
    ? bench::variant< bench::watch::Machine, bench::watch_translated::Machine >( argv[ 2 ], events, argv[ 4 ] )
    : bench::variant< bench::deep::Machine, bench::deep_translated::Machine >( argv[ 2 ], events, argv[ 4 ] );
  if ( took < 0 )
  {
    std::cerr << "no such variant: " << argv[ 2 ] << "\n";
    return 2;
  }
  std::cout << took << "\n";
  return 0;
}
