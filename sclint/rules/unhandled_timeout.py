from __future__ import annotations

from collections.abc import Iterator

from sclint.findings import Subject
from sclint.model import Machine, Timer
from sclint.rules import rule
from sclint.rules._semantics import known_machines
from sclint.rules._timers import (
    active_with,
    own_deliveries,
    reacting,
    timers_in_known_machines,
)


@rule("SC501", "unhandled-timeout", "warning")
def check(model):
    """A timer's event to which no state active while the timer runs reacts.

    ## What it does
    For each timer armed in a reachable state and stopped when that state is exited
    (`stopTimer` or `cancel` in its destructor, the thesis' `runTimer`, whose
    TimedSimpleState and TimedState stop the state's timers when it is exited, or an
    asio timer that is the state's member and whose handler checks for
    `operation_aborted`), collects the states that may be active while the timer runs:
    the arming state, its outer and inner states, and the states of other regions beside
    it. It reports the timer when none of them reacts to the event its expiry delivers to
    the same machine. Timers that may outlive their state, timers whose facts sclint read
    from tokens or could not resolve, and machines whose reachability is unknown are left
    alone.

    A timer that delivers its event to another machine (the thesis' `runTimer( timer, ms,
    event, machine )`, a handler that posts to another machine) is checked against that
    machine's states: its expiry may come whichever of them is active, so it is reported
    when none of that machine's reachable states reacts to the event.

    ## Why is this bad?
    The timeout arrives only while its state is active, and Boost.Statechart discards an
    event that no active state reacts to: the timeout never does anything. Most often the
    reaction was listed in the wrong state (the one before, or a sibling).

    ## Example
    ```cpp
    struct Idle : sc::simple_state< Idle, Oven > {
      typedef mpl::list<
        sc::transition< EvStart, Preheating >,
        sc::transition< EvPreheated, Cooking > > reactions;  // never active then
    };
    struct Preheating : TimedState< Preheating, Oven > {
      typedef sc::transition< EvCancel, Idle > reactions;
      Preheating( my_context ctx ) : my_base( ctx ) {
        runTimer( TIMER_HEAT, 600000, EvPreheated() );
      }
    };
    ```

    ## Use instead
    React to the timeout in the state that arms it (or in one around it):
    ```cpp
    struct Preheating : TimedState< Preheating, Oven > {
      typedef mpl::list<
        sc::transition< EvCancel, Idle >,
        sc::transition< EvPreheated, Cooking > > reactions;
      Preheating( my_context ctx ) : my_base( ctx ) {
        runTimer( TIMER_HEAT, 600000, EvPreheated() );
      }
    };
    ```
    """
    receivers = {machine.usr: (machine, reachable) for machine, _, reachable in known_machines(model)}
    for machine, reachable, timer, state in timers_in_known_machines(model):
        for event, other in other_machines(machine, timer, receivers):
            yield check.RULE.finding(
                f"the timer '{timer.name}' armed in '{state.name}' delivers '{model.name(event)}' to "
                f"'{other.name}', none of whose states reacts to it: Boost discards it",
                timer.location,
                subject=Subject.of(state),
            )
        if not timer.ends_with_state:
            continue  # it may arrive in any state of its machine
        active = active_with(machine, state.usr, reachable)
        for event in dict.fromkeys(d.event for d in own_deliveries(machine, timer)):
            if reacting(active, event):
                continue
            yield check.RULE.finding(
                f"the timer '{timer.name}' armed in '{state.name}' delivers '{model.name(event)}', "
                "to which no state active while it runs reacts: Boost discards it",
                timer.location,
                subject=Subject.of(state),
            )


def other_machines(
    machine: Machine, timer: Timer, receivers: dict[str, tuple[Machine, set[str]]]
) -> Iterator[tuple[str, Machine]]:
    """(event, machine) for each event the timer delivers to another machine whose
    reachability is known and none of whose reachable states reacts to it: whenever it
    arrives there, which the arming state does not decide, Boost discards it."""
    for delivery in timer.deliveries:
        if delivery.machine in (machine.usr, None) or delivery.machine not in receivers:
            continue
        other, reachable = receivers[delivery.machine]
        if not reacting([other.states[usr] for usr in sorted(reachable)], delivery.event):
            yield delivery.event, other
