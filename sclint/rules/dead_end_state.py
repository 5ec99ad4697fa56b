from __future__ import annotations

from sclint.findings import Related
from sclint.rules import rule
from sclint.rules._semantics import (
    known_machines,
    may_be_active_together,
    may_leave,
)


@rule("SC102", "dead-end-state", "warning")
def check(model):
    """A reachable state that the machine can never leave.

    ## What it does
    Reports a reachable innermost state in which the machine is stuck: neither the
    state, nor an outer state, nor a state active beside it in another region has a
    transition, a termination, or a custom reaction whose `react()` can return
    `transit<>()` or `terminate()`. Composite states are not reported: one whose inner
    states still change is not stuck (an outermost state that lives as long as the
    machine is normal), and one whose inner states are stuck is reported through them,
    innermost first, once. For the same reason a state alone in its region beside
    regions that change (a monitor that reacts in place) is not stuck. A machine whose
    initial state sclint does not know, or with a reachable state whose facts it could
    not resolve, is skipped.

    ## Why is this bad?
    Once the machine gets there, every later event is discarded, deferred or handled in
    place: the machine is stuck until it is destroyed. That is rarely intended; mostly a
    transition out was forgotten, or a custom reaction only ever discards.

    ## Example
    ```cpp
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef sc::transition< EvObstacle, Blocked > reactions;
    };
    struct Blocked : sc::simple_state< Blocked, Robot > {
      typedef sc::in_state_reaction< EvObstacle > reactions;  // never leaves
    };
    ```

    ## Use instead
    Give the state (or an outer state) a way out:
    ```cpp
    struct Blocked : sc::simple_state< Blocked, Robot > {
      typedef mpl::list<
        sc::in_state_reaction< EvObstacle >,
        sc::transition< EvPathClear, Moving >
      > reactions;
    };
    ```

    A state that is final by design (the end of a job, a fault that only destroying the
    machine clears) is no mistake: when an event ends the machine there, say so with
    `sc::termination< EvDone >` (a termination is a way out); otherwise mark the state
    with a suppression comment on the line of its declaration, which says why to the
    next reader too:
    ```cpp
    struct Failed : sc::simple_state< Failed, Robot > {  // NOSCLINT(SC102): cleared by a new Robot
      typedef sc::in_state_reaction< EvFault > reactions;
    };
    ```
    """
    for machine, _, reachable in known_machines(model):
        leavers = {usr for usr in reachable if any(may_leave(r) for r in machine.states[usr].effective_reactions())}
        for state in machine.states.values():
            if state.usr not in reachable or state.is_composite:
                continue
            # the state or an outer state can leave: the usual case, and a cheap test
            # (both are always active with it) before the scan over every other state
            if state.usr in leavers or leavers.intersection(machine.ancestors(state.usr)):
                continue
            if any(may_be_active_together(machine, usr, state.usr) for usr in leavers):
                continue
            kept = [
                reaction
                for usr in [state.usr, *machine.ancestors(state.usr)]
                for reaction in machine.states[usr].effective_reactions()
            ]
            yield check.RULE.about(
                state,
                f"state '{state.name}' can never be left: no transition, termination or custom reaction leaves it",
                related=tuple(
                    Related(
                        reaction.location,
                        f"'{model.name(reaction.event)}' is handled here without leaving '{state.name}'",
                    )
                    for reaction in kept
                ),
            )
