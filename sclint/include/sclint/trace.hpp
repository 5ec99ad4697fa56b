// sclint/trace.hpp: records what a running Boost.Statechart machine did, one JSON
// line per step (schema sclint-trace/1, docs/trace-format.md), to be read by sclint.
//
//   std::ofstream out( "run.sctrace" );
//   sclint::trace::recorder< Machine > rec( machine, out );  // records the configuration now
//   rec.initiate();                                          // records the initial configuration
//   rec.process_event( EvStartStop() );                      // processes it, records event and result
//
// Nothing in the machine's states changes.  An asynchronous machine is created as
// `scheduler.create_processor< sclint::trace::recorded< Machine > >( boost::ref( out ), args... )`.
// Events the machine posts itself are processed inside process_event(), out of a
// recorder's sight: their effect is in the record of the call that processed them.
// Naming sclint::trace::translator<> as the machine's exception translator (the fourth
// template argument of state_machine) gives each of them a record of its own.
// Defining SCLINT_TRACE_OFF before the include makes all of it an inline pass-through.
//
// Header-only: C++11 or later, Boost.Statechart and the standard library, g++ or clang++
// (names are demangled through the Itanium C++ ABI's abi::__cxa_demangle).
#ifndef SCLINT_TRACE_HPP_INCLUDED
#define SCLINT_TRACE_HPP_INCLUDED

#include <boost/statechart/event_base.hpp>
#include <boost/statechart/null_exception_translator.hpp>
#include <boost/statechart/result.hpp>
#include <boost/statechart/state_machine.hpp>

#include <ostream>
#include <type_traits>
#include <utility>

#ifndef SCLINT_TRACE_OFF
#  if !defined( __GXX_RTTI ) && !defined( __cpp_rtti ) && !defined( _CPPRTTI )
#    error "sclint/trace.hpp names states through typeid: compile with RTTI, or define SCLINT_TRACE_OFF"
#  endif
#  include <algorithm>
#  include <atomic>
#  include <chrono>
#  include <cstdint>
#  include <cstdlib>
#  include <cstring>
#  include <cxxabi.h>
#  include <mutex>
#  include <string>
#  include <typeinfo>
#  include <vector>
#endif

namespace sclint
{
namespace trace
{

namespace detail
{

//! Whether Machine is an event processor (an asynchronous_state_machine), which a
//! scheduler creates and drives: recorded<>, not recorder<>, records one.
template< class Machine, class = void >
struct is_processor : std::false_type
{
};

template< class Machine >
struct is_processor< Machine, decltype( void( sizeof( typename Machine::processor_handle ) ) ) >
  : std::true_type
{
};

//! recorder<>'s base: refuses an asynchronous machine with a sentence saying what to do.
template< class Machine >
struct synchronous_only
{
  static_assert( !is_processor< Machine >::value,
    "sclint::trace::recorder records a state_machine; an asynchronous_state_machine is recorded by "
    "creating it as sclint::trace::recorded< Machine > (docs/trace-format.md)" );
};

} // namespace detail

#ifdef SCLINT_TRACE_OFF

//! Switched off: only the machine's own calls remain.
template< class Inner = boost::statechart::null_exception_translator >
class translator : public Inner
{
};

template< class Machine >
class recorder : detail::synchronous_only< Machine >
{
  public:
    recorder( Machine & machine, std::ostream & ) : machine_( machine ) {}

    void initiate() { machine_.initiate(); }
    void process_event( const boost::statechart::event_base & evt ) { machine_.process_event( evt ); }
    void terminate() { machine_.terminate(); }
    Machine & machine() const { return machine_; }

  private:
    Machine & machine_;
};

template< class Machine >
class recorded : public Machine
{
  public:
    template< class... Args >
    recorded( typename Machine::my_context ctx, std::ostream &, Args &&... args )
      : Machine( ctx, std::forward< Args >( args )... )
    {
    }
};

#else // SCLINT_TRACE_OFF

namespace detail
{

namespace sc = boost::statechart;

//! The state_machine<> base of a machine, whatever the machine's own class hides or
//! makes ambiguous (an asynchronous machine has two initiate()s and process_event()s).
template< class MostDerived, class InitialState, class Allocator, class Translator >
sc::state_machine< MostDerived, InitialState, Allocator, Translator > & machine_base(
  sc::state_machine< MostDerived, InitialState, Allocator, Translator > & machine )
{
  return machine;
}

//! What the translator tells the recorder whose call runs on its thread.
class hook
{
  public:
    //! Inside one of the machine's reactions: a translator called now belongs to
    //! another machine (a reaction never re-enters its own machine's process_event).
    bool busy = false;

    //! One state's reaction to an event returned (Boost's send_function).
    virtual void reacted( sc::detail::reaction_result result ) = 0;
    //! initiate()'s construction or terminate() returned.
    virtual void constructed() = 0;
    //! A reaction threw; the exception goes on.
    virtual void threw() = 0;

  protected:
    ~hook() {}
};

inline hook *& active_hook()
{
  static thread_local hook * current = nullptr;
  return current;
}

template< class Action >
struct is_reaction : std::false_type
{
};

template< class StateBase, class EventBase, class Id >
struct is_reaction< sc::detail::send_function< StateBase, EventBase, Id > > : std::true_type
{
};

} // namespace detail

//! An exception translator that shows the recorder each event the machine processes,
//! also those it took from its own queue; Inner (Boost's null_exception_translator
//! unless given) translates exceptions as before.  Name it as the machine's fourth
//! template argument: state_machine< M, Initial, std::allocator< boost::statechart::none >,
//! sclint::trace::translator<> >.
template< class Inner = boost::statechart::null_exception_translator >
class translator
{
  public:
    template< class Action, class ExceptionEventHandler >
    boost::statechart::result operator()( Action action, ExceptionEventHandler eventHandler )
    {
      namespace sc = boost::statechart;
      detail::hook * const hook = detail::active_hook();
      if ( hook == nullptr || hook->busy )
      {
        return inner_( action, eventHandler );
      }
      const bool reacting = detail::is_reaction< Action >::value;
      hook->busy = true;
      sc::detail::reaction_result result;
#ifndef BOOST_NO_EXCEPTIONS
      try
#endif
      {
        result = sc::detail::result_utility::get_result( inner_( action, eventHandler ) );
      }
#ifndef BOOST_NO_EXCEPTIONS
      catch ( ... )
      {
        hook->busy = false;
        if ( reacting )
        {
          hook->threw();
        }
        throw;
      }
#endif
      hook->busy = false;
      if ( reacting )
      {
        hook->reacted( result );
      }
      else
      {
        hook->constructed();
      }
      return sc::detail::result_utility::make_result( result );
    }

  private:
    Inner inner_;
};

namespace detail
{

template< class Translator >
struct is_sclint_translator : std::false_type
{
};

template< class Inner >
struct is_sclint_translator< translator< Inner > > : std::true_type
{
};

template< class MostDerived, class InitialState, class Allocator, class Translator >
is_sclint_translator< Translator > translator_of(
  const sc::state_machine< MostDerived, InitialState, Allocator, Translator > * );

inline std::mutex & output_mutex()
{
  static std::mutex mutex;
  return mutex;
}

inline unsigned long next_instance()
{
  static std::atomic< unsigned long > last( 0 );
  return ++last;
}

//! One record's bytes, appended without the checks std::string makes a character;
//! put() inlined, so that a literal's copy is a few moves.
class line_buffer
{
  public:
    void clear() { size_ = 0; }

    __attribute__( ( always_inline ) ) void put( const char * text, std::size_t length )
    {
      if ( size_ + length > bytes_.size() )
      {
        grow( size_ + length );
      }
      std::memcpy( bytes_.data() + size_, text, length );
      size_ += length;
    }

    template< std::size_t Size >
    void put_literal( const char ( &text )[ Size ] )
    {
      put( text, Size - 1 );
    }

    void put( const std::string & text ) { put( text.data(), text.size() ); }

    void put_text( const char * text ) { put( text, std::strlen( text ) ); }

    void put_number( unsigned long long value )
    {
      static const char pairs[] =
        "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
        "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
        "8081828384858687888990919293949596979899";
      char digits[ 20 ];
      char * const end = digits + sizeof digits;
      char * first = end;
      while ( value >= 100 )
      {
        const unsigned pair = static_cast< unsigned >( value % 100 ) * 2;
        value /= 100;
        *--first = pairs[ pair + 1 ];
        *--first = pairs[ pair ];
      }
      if ( value >= 10 )
      {
        *--first = pairs[ value * 2 + 1 ];
        *--first = pairs[ value * 2 ];
      }
      else
      {
        *--first = static_cast< char >( '0' + value );
      }
      put( first, static_cast< std::size_t >( end - first ) );
    }

    const char * data() const { return bytes_.data(); }
    std::size_t size() const { return size_; }

  private:
    void grow( std::size_t needed ) { bytes_.resize( std::max( 2 * bytes_.size(), needed ) ); }

    std::vector< char > bytes_ = std::vector< char >( 512 );
    std::size_t size_ = 0;
};

inline std::string json_string( const std::string & text )
{
  static const char hex[] = "0123456789abcdef";
  std::string out = "\"";
  for ( std::string::size_type i = 0; i < text.size(); ++i )
  {
    const unsigned char c = static_cast< unsigned char >( text[ i ] );
    if ( c == '"' || c == '\\' )
    {
      out += '\\';
      out += static_cast< char >( c );
    }
    else if ( c < 0x20 )
    {
      out += "\\u00";
      out += hex[ c >> 4 ];
      out += hex[ c & 0xf ];
    }
    else
    {
      out += static_cast< char >( c );
    }
  }
  return out + '"';
}

//! The name sclint's model gives a class, from the compiler's demangled name: the
//! qualified name without template arguments, anonymous namespaces or the parameters
//! of an enclosing function ("ns::Outer<int>::Inner" and "f(int)::Local" give
//! "ns::Outer::Inner" and "f::Local").
inline std::string model_name( const std::string & demangled )
{
  static const char anonymous[] = "(anonymous namespace)::";
  const std::string::size_type anonymous_size = sizeof anonymous - 1;
  std::string name;
  int angles = 0;
  int parens = 0;
  bool after_parameters = false; // a function's qualifiers (" const") until the next "::"
  for ( std::string::size_type i = 0; i < demangled.size(); ++i )
  {
    const char c = demangled[ i ];
    if ( angles == 0 && parens == 0 && demangled.compare( i, anonymous_size, anonymous ) == 0 )
    {
      i += anonymous_size - 1;
    }
    else if ( c == '<' && parens == 0 )
    {
      ++angles;
    }
    else if ( c == '>' && parens == 0 && angles > 0 )
    {
      --angles;
    }
    else if ( c == '(' && angles == 0 )
    {
      ++parens;
    }
    else if ( c == ')' && angles == 0 && parens > 0 )
    {
      after_parameters = --parens == 0;
    }
    else if ( angles == 0 && parens == 0 )
    {
      if ( c == ':' && demangled.compare( i, 2, "::" ) == 0 )
      {
        after_parameters = false;
        name += "::";
        ++i;
      }
      else if ( !after_parameters )
      {
        name += c;
      }
    }
  }
  return name;
}

inline std::string demangled( const std::type_info & type )
{
  int status = 0;
  char * const readable = abi::__cxa_demangle( type.name(), nullptr, nullptr, &status );
  std::string name = status == 0 && readable != nullptr ? readable : type.name();
  std::free( readable );
  return name;
}

//! Text kept for each class met, by its type_info: a table open-addressed by the
//! type_info's address, as a record looks up each active innermost state's.
class type_table
{
  public:
    //! The text kept for type, or null.
    const std::string * find( const std::type_info & type ) const
    {
      for ( std::size_t slot = first_slot( &type );; slot = next( slot ) )
      {
        if ( slots_[ slot ].type == &type )
        {
          return &slots_[ slot ].text;
        }
        if ( slots_[ slot ].type == nullptr )
        {
          return nullptr;
        }
      }
    }

    //! Keeps text for type, which find() did not find.
    const std::string & add( const std::type_info & type, std::string text )
    {
      if ( 2 * ( used_ + 1 ) > slots_.size() )
      {
        grow();
      }
      ++used_;
      return place( &type, text );
    }

  private:
    struct entry
    {
      const std::type_info * type = nullptr;
      std::string text;
    };

    std::size_t first_slot( const std::type_info * type ) const
    {
      // a type_info is at least 8-byte aligned: the low bits say nothing
      return ( reinterpret_cast< std::uintptr_t >( type ) >> 3 ) * 0x9E3779B97F4A7C15ull >> 32 & ( slots_.size() - 1 );
    }

    std::size_t next( std::size_t slot ) const { return ( slot + 1 ) & ( slots_.size() - 1 ); }

    const std::string & place( const std::type_info * type, std::string & text )
    {
      std::size_t slot = first_slot( type );
      while ( slots_[ slot ].type != nullptr )
      {
        slot = next( slot );
      }
      slots_[ slot ].type = type;
      slots_[ slot ].text.swap( text );
      return slots_[ slot ].text;
    }

    void grow()
    {
      std::vector< entry > old( 2 * slots_.size() );
      old.swap( slots_ );
      for ( std::size_t i = 0; i < old.size(); ++i )
      {
        if ( old[ i ].type != nullptr )
        {
          place( old[ i ].type, old[ i ].text );
        }
      }
    }

    std::vector< entry > slots_ = std::vector< entry >( 64 );
    std::size_t used_ = 0;
};

//! What a recorder's call is doing, for the translator's reports.
enum class calling
{
  nothing,
  initiate,
  event,
  terminate
};

//! The recording of one machine: writes the records, answers the translator.
template< class Machine >
class recording final : public hook
{
    typedef typename Machine::state_base_type state_base_type;

  public:
    //! Whether each event taken from the machine's own queue has a record.
    static const bool sees_queue = decltype( translator_of(
      static_cast< const Machine * >( nullptr ) ) )::value;

    recording( Machine & machine, std::ostream & out ) : machine_( machine ), out_( out )
    {
      // every record begins the same up to its number
      machine_json_ = "{\"schema\":\"sclint-trace/1\",\"machine\":" + name( typeid( Machine ) );
      machine_json_ += ",\"instance\":" + std::to_string( next_instance() ) + ",\"seq\":";
      write( "start", nullptr, nullptr, false );
    }

    recording( const recording & ) = delete;
    recording & operator=( const recording & ) = delete;

    template< class Call >
    void initiate( Call call )
    {
      run( calling::initiate, call, "initiate", nullptr );
    }

    template< class Call >
    void process_event( const sc::event_base & evt, Call call )
    {
      run( calling::event, call, "event", &typeid( evt ) );
    }

    template< class Call >
    void terminate( Call call )
    {
      run( calling::terminate, call, "terminate", nullptr );
    }

    Machine & machine() const { return machine_; }

  private:
    //! Makes the call; records it after, unless the translator recorded it during.
    template< class Call >
    void run( calling what, Call & call, const char * kind, const std::type_info * event )
    {
      if ( !sees_queue )
      {
#ifndef BOOST_NO_EXCEPTIONS
        try
#endif
        {
          call();
        }
#ifndef BOOST_NO_EXCEPTIONS
        catch ( ... )
        {
          write( kind, event, nullptr, true );
          throw;
        }
#endif
        write( kind, event, nullptr, false );
        return;
      }
      hook * const outer = active_hook();
      active_hook() = this;
      calling_ = what;
      pending_ = true;
      forwards_ = 0;
      failed_ = nullptr;
#ifndef BOOST_NO_EXCEPTIONS
      try
#endif
      {
        call();
      }
#ifndef BOOST_NO_EXCEPTIONS
      catch ( ... )
      {
        active_hook() = outer;
        calling_ = calling::nothing;
        if ( failed_ != nullptr )
        {
          write( pending_ ? kind : "queued", failed_, nullptr, true );
        }
        else
        {
          write( kind, event, nullptr, true );
        }
        throw;
      }
#endif
      active_hook() = outer;
      calling_ = calling::nothing;
      if ( pending_ )
      {
        // no state reacted: the machine was terminated, so the event went unconsumed
        write( kind, event, what == calling::event ? "unconsumed" : nullptr, false );
      }
    }

    void reacted( sc::detail::reaction_result result ) override
    {
      if ( result == sc::detail::do_forward_event && ++forwards_ < leaves() )
      {
        return; // Boost offers the event to the next innermost state
      }
      forwards_ = 0;
      const char * const outcome = result == sc::detail::do_forward_event ? "unconsumed"
        : result == sc::detail::do_defer_event                           ? "deferred"
                                                                         : "consumed";
      const std::type_info & event = typeid( *machine_.triggering_event() );
      write( pending_ && calling_ == calling::event ? "event" : "queued", &event, outcome, false );
      pending_ = pending_ && calling_ != calling::event;
    }

    void constructed() override
    {
      // initiate() first terminates the machine, then constructs its initial states
      if ( calling_ == calling::initiate && pending_ && !machine_.terminated() )
      {
        write( "initiate", nullptr, nullptr, false );
        pending_ = false;
      }
    }

    void threw() override
    {
      failed_ = &typeid( *machine_.triggering_event() );
    }

    std::ptrdiff_t leaves() const
    {
      std::ptrdiff_t count = 0;
      for ( typename Machine::state_iterator leaf = machine_.state_begin(); leaf != machine_.state_end(); ++leaf )
      {
        ++count;
      }
      return count;
    }

    //! A class's name as a JSON string.
    const std::string & name( const std::type_info & type )
    {
      const std::string * const known = names_.find( type );
      return known != nullptr ? *known : names_.add( type, json_string( model_name( demangled( type ) ) ) );
    }

    //! An innermost state's path from the outermost state, as a JSON array, read once
    //! for each class: a state's outer state is its Context, so its class fixes the path.
    const std::string & path_of( const state_base_type & leaf )
    {
      std::vector< const std::string * > outward;
      for ( const state_base_type * state = &leaf; state != nullptr; state = state->outer_state_ptr() )
      {
        outward.push_back( &name( typeid( *state ) ) );
      }
      std::string path = "[";
      for ( std::size_t i = outward.size(); i-- > 0; )
      {
        path += *outward[ i ];
        path += i == 0 ? "]" : ",";
      }
      return paths_.add( typeid( leaf ), path );
    }

    void write( const char * kind, const std::type_info * event, const char * result, bool exception )
    {
      const long long now = std::chrono::duration_cast< std::chrono::nanoseconds >(
        std::chrono::system_clock::now().time_since_epoch() ).count();
      line_buffer & line = line_;
      line.clear();
      line.put( machine_json_ );
      line.put_number( seq_++ );
      line.put_literal( ",\"time_ns\":" );
      line.put_number( static_cast< unsigned long long >( now ) );
      line.put_literal( ",\"kind\":\"" );
      line.put_text( kind );
      if ( event != nullptr )
      {
        line.put_literal( "\",\"event\":" );
        line.put( name( *event ) );
      }
      else
      {
        line.put_literal( "\"" );
      }
      if ( result != nullptr )
      {
        line.put_literal( ",\"result\":\"" );
        line.put_text( result );
        line.put_literal( "\"" );
      }
      if ( exception )
      {
        line.put_literal( ",\"exception\":true" );
      }
      if ( sees_queue )
      {
        line.put_literal( ",\"queue\":\"recorded\",\"states\":[" );
      }
      else
      {
        line.put_literal( ",\"queue\":\"folded\",\"states\":[" );
      }
      bool first_leaf = true;
      for ( typename Machine::state_iterator leaf = machine_.state_begin(); leaf != machine_.state_end(); ++leaf )
      {
        if ( !first_leaf )
        {
          line.put_literal( "," );
        }
        first_leaf = false;
        const std::string * const path = paths_.find( typeid( *leaf ) );
        line.put( path != nullptr ? *path : path_of( *leaf ) );
      }
      line.put_literal( "]}\n" );
      std::lock_guard< std::mutex > lock( output_mutex() );
      out_.write( line.data(), static_cast< std::streamsize >( line.size() ) );
    }

    Machine & machine_;
    std::ostream & out_;
    type_table names_;         // each class's name as a JSON string
    type_table paths_;         // each innermost state's path (path_of)
    std::string machine_json_; // the record's schema, machine and instance fields
    unsigned long long seq_ = 0;
    line_buffer line_;
    // the call running now, for the translator's reports
    calling calling_ = calling::nothing;
    bool pending_ = false;              // the call's own record is not written yet
    std::ptrdiff_t forwards_ = 0;       // innermost states that forwarded the event so far
    const std::type_info * failed_ = nullptr; // the event whose reaction threw
};

template< class Machine >
const bool recording< Machine >::sees_queue;

} // namespace detail

//! Records a synchronous machine's configuration now, and after each call made through it.
template< class Machine >
class recorder : detail::synchronous_only< Machine >
{
  public:
    recorder( Machine & machine, std::ostream & out ) : recording_( machine, out )
    {
    }

    void initiate()
    {
      Machine & machine = recording_.machine();
      recording_.initiate( [ &machine ]() { machine.initiate(); } );
    }

    void process_event( const boost::statechart::event_base & evt )
    {
      Machine & machine = recording_.machine();
      recording_.process_event( evt, [ &machine, &evt ]() { machine.process_event( evt ); } );
    }

    void terminate()
    {
      Machine & machine = recording_.machine();
      recording_.terminate( [ &machine ]() { machine.terminate(); } );
    }

    Machine & machine() const { return recording_.machine(); }

  private:
    detail::recording< Machine > recording_;
};

//! An asynchronous machine that records itself: every event its scheduler delivers
//! (queued by main(), by another machine or by itself), its initiation and termination.
//! Created by the scheduler as
//! `create_processor< sclint::trace::recorded< Machine > >( boost::ref( out ), args... )`,
//! args being what Machine's constructor takes after its context.
template< class Machine >
class recorded : public Machine
{
  public:
    template< class... Args >
    recorded( typename Machine::my_context ctx, std::ostream & out, Args &&... args )
      : Machine( ctx, std::forward< Args >( args )... ), recording_( *this, out )
    {
    }

  private:
    void initiate_impl() override
    {
      Machine & machine = *this;
      recording_.initiate( [ &machine ]() { detail::machine_base( machine ).initiate(); } );
    }

    void process_event_impl( const boost::statechart::event_base & evt ) override
    {
      Machine & machine = *this;
      recording_.process_event( evt, [ &machine, &evt ]() { detail::machine_base( machine ).process_event( evt ); } );
    }

    void terminate_impl() override
    {
      Machine & machine = *this;
      recording_.terminate( [ &machine ]() { detail::machine_base( machine ).terminate(); } );
    }

    detail::recording< Machine > recording_;
};

#endif // SCLINT_TRACE_OFF

} // namespace trace
} // namespace sclint

#endif
