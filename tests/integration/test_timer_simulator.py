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
