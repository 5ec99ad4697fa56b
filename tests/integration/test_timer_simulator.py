"""The simulator's timers, on the timer fixtures read by the analyzer: a timer's expiry
is a step that can happen only while the timer runs, from the code that armed it until
it expires or its state is exited when that stops it.  What the compiled fixtures do
with the same timers is tests/integration/test_timer_runs.py's."""

from __future__ import annotations

from models import model_of
from paths import FIXTURES
from sclint.simulator import Configuration, Simulator, explore, route

STALE = FIXTURES / "rules/stale-timeout"
RESTARTED = FIXTURES / "rules/timer-restarted-without-stop"


def simulator_of(path, machine: str) -> Simulator:
    model = model_of(path)
    return Simulator(model, next(m for m in model.machines.values() if m.name == machine))


def named(simulator: Simulator, configuration: Configuration) -> tuple[list[str], list[str]]:
    """(Boost's list of innermost states, the timers running with the state that armed them)."""
    name = simulator.model.name
    running = [f"{t.name} of {name(t.state or '')}" for t in simulator.running(configuration)]
    return [name(usr) for usr in configuration.leaves], running


def configurations(simulator: Simulator) -> list[tuple[list[str], list[str]]]:
    return sorted(named(simulator, c) for c in explore(simulator).first)


def test_a_timeout_happens_only_while_the_state_that_armed_it_is_active():
    dial = simulator_of(STALE / "clean.cpp", "dial::Modem")
    name = dial.model.name
    # only the states' timers send EvTimeout: it is no event from outside
    assert [name(e) for e in dial.external_events()] == ["dial::EvConnected", "dial::EvDial"]
    assert "dial::EvTimeout" in [name(e) for e in dial.events()]
    assert configurations(dial) == [
        (["dial::Dialing"], ["dial::Modem::limit of dial::Dialing"]),
        (["dial::Idle"], []),  # the dial limit is cancelled with Dialing: no EvTimeout in Idle
        (["dial::Online"], ["dial::Modem::idle of dial::Online"]),
    ]


def test_the_expiry_is_a_step_that_delivers_the_timers_event():
    dial = simulator_of(STALE / "clean.cpp", "dial::Modem")
    found = route(dial, next(u for u, s in dial.states.items() if s.name == "dial::Idle"), via=_usr(dial, "Online"))
    assert found.edges is not None
    (expiry,) = found.edges[1:]
    assert expiry.timer is not None and expiry.timer.name == "dial::Modem::idle"
    (dispatch,) = expiry.outcome.dispatches
    assert (dispatch.origin, dispatch.timer, dispatch.result) == ("timer", expiry.timer, "transit")
    assert dial.model.name(dispatch.event) == "dial::EvTimeout"
    assert expiry.outcome.configuration.timers == ()  # it expired: it runs no more


def test_a_timer_not_stopped_on_exit_keeps_running_into_the_next_state():
    dial = simulator_of(STALE / "machine_timer.cpp", "dial::Modem")
    online = (["dial::Online"], ["dial::Modem::limit of dial::Dialing", "dial::Modem::idle of dial::Online"])
    assert online in configurations(dial)
    # the stale dial limit hangs the line up, and still runs in Idle after the idle limit
    assert (["dial::Idle"], ["dial::Modem::limit of dial::Dialing"]) in configurations(dial)


def test_a_react_that_arms_the_timer_again_restarts_it():
    toaster = simulator_of(RESTARTED / "clean.cpp", "toaster::Toaster")
    [started] = toaster.initiate()
    [toasting] = toaster.step(started.configuration, _event(toaster, "EvStart"))
    [timer] = toaster.running(toasting.configuration)
    assert (timer.context, timer.duration_ns) == ("entry", 120 * 10**9)
    [more] = toaster.step(toasting.configuration, _event(toaster, "EvMore"))
    [again] = toaster.running(more.configuration)  # one expiry pending, the react()'s
    assert (again.context, again.duration_ns) == ("react", 180 * 10**9)
    [done] = toaster.expire(more.configuration, again)
    assert named(toaster, done.configuration) == (["toaster::Idle"], [])


def test_an_event_sent_from_outside_too_stays_an_event_of_every_configuration():
    """The two machines' main() processes Ev1 and Ev2 itself: the timers are not all
    that sends them."""
    first = simulator_of(FIXTURES / "document/two_machines.cpp", "first::MyStateMachine")
    assert [first.model.name(e) for e in first.external_events()] == ["Ev1", "Ev2", "EvShutdown"]


def _usr(simulator: Simulator, short: str) -> str:
    return next(u for u, s in simulator.states.items() if s.name.endswith("::" + short))


def _event(simulator: Simulator, short: str) -> str:
    return next(u for u, e in simulator.model.events.items() if e.name.endswith("::" + short))


def test_the_thesis_motion_machine_waits_only_in_the_states_that_arm_a_timer():
    """evTimer comes from the motion states' runTimer alone (main() advances the timers
    rather than process it): each state that reacts to it runs its own timer, and
    wait_for_command, which arms none, waits for nothing."""
    motion = simulator_of(FIXTURES / "document/motion_new.cpp", "FSMMotion")
    assert "evTimer" not in [motion.model.name(e) for e in motion.external_events()]
    assert configurations(motion) == [
        (["lost"], ["TIMER_SEARCH of lost"]),
        (["movement"], ["TIMER_TRAJECTORY of movement"]),
        (["wait_and_try_again"], ["TIMER_RETRY of wait_and_try_again"]),
        (["wait_for_command"], []),
    ]


#: Warming arms its limit on entry; its react( EvReached ) cancels it and stays, its
#: handler checking for operation_aborted: once the heat is reached, no limit expires.
#: Its transition's action cancels the limit of the machine's other timer, the alarm.
STOPPED_IN_A_REACTION = """\
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/mpl/list.hpp>
#include <chrono>
namespace sc = boost::statechart;
namespace mpl = boost::mpl;
namespace warm {
struct EvReached : sc::event< EvReached > {};
struct EvLimit : sc::event< EvLimit > {};
struct Warming; struct Failed;
struct Oven : sc::state_machine< Oven, Warming > {
  explicit Oven( boost::asio::io_context & io ) : limit( io ) {}
  boost::asio::steady_timer limit;
};
struct Warming : sc::state< Warming, Oven > {
  typedef mpl::list< sc::custom_reaction< EvReached >, sc::transition< EvLimit, Failed > > reactions;
  Warming( my_context ctx ) : my_base( ctx ) {
    Oven & oven = outermost_context();
    oven.limit.expires_after( std::chrono::seconds( 90 ) );
    oven.limit.async_wait( [ &oven ]( const boost::system::error_code & ec ) {
      if ( !ec ) oven.process_event( EvLimit() );
    } );
  }
  ~Warming() { outermost_context().limit.cancel(); }
  sc::result react( const EvReached & ) {
    outermost_context().limit.cancel();
    return discard_event();
  }
};
struct Failed : sc::state< Failed, Oven > {
  Failed( my_context ctx ) : my_base( ctx ) {}
};
}
"""


def test_a_call_that_stops_the_timer_in_a_react_ends_its_wait(tmp_path):
    source = tmp_path / "warm.cpp"
    source.write_text(STOPPED_IN_A_REACTION)
    oven = simulator_of(source, "warm::Oven")
    [stop] = [s for t in oven.timers for s in t.stops if s.context == "react"]
    assert oven.model.name(stop.react_event or "") == "warm::EvReached"
    assert configurations(oven) == [
        (["warm::Failed"], []),
        (["warm::Warming"], []),  # EvReached cancelled the limit
        (["warm::Warming"], ["warm::Oven::limit of warm::Warming"]),
    ]
