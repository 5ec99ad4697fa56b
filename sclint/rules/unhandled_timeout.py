from __future__ import annotations

from sclint.findings import Subject
from sclint.rules import rule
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
    for machine, reachable, timer, state in timers_in_known_machines(model):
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
