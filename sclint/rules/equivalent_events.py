from __future__ import annotations

from sclint.findings import Related
from sclint.model import EVENT_BASE_USR
from sclint.rules import rule
from sclint.rules._semantics import reachability_is_known, reachable_states


@rule("SC303", "equivalent-events", "note")
def check(model):
    """Two or more events that every state handles the same way.

    ## What it does
    Compares, over every reachable state of every machine, the reaction each event
    takes there (kind, targets, history, action) and reports each group of events whose
    handling is the same in all of them, once. Unreachable states are left out, since
    their reactions never fire. A custom reaction runs a `react()` of its own for each
    event, so events handled by one are never called equivalent. A machine whose
    initial state is unknown or whose reachable states have unresolved facts is left
    out, and so are the events its reactions name.

    ## Why is this bad?
    The machine cannot tell the events apart, so one of them is redundant: keeping both
    doubles the transitions to maintain, and a later edit to one of them silently makes
    them differ. In the original of the bundled robot motion control machine
    (`fixtures/document/motion_old.cpp`), `EV_MOTION_DONE` and `EV_MOTION_DONE_AND_CLOSE`
    were such a pair. Sometimes the distinction is wanted
    for the future or for logging, hence a note.

    ## Example
    ```cpp
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef mpl::list<
        sc::transition< EvDone, Idle >,
        sc::transition< EvDoneAndClose, Idle >  // same as EvDone
      > reactions;
    };
    ```

    ## Use instead
    Send one event where both were sent, and keep one reaction:
    ```cpp
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef sc::transition< EvDone, Idle > reactions;
    };
    ```
    """
    handling: dict[str, set[tuple]] = {}
    unknown: set[str] = set()  # events named in machines sclint cannot see into
    for machine in model.machines.values():
        reachable = reachable_states(machine)
        if not reachability_is_known(machine, reachable):
            # a state sclint cannot see into may tell this machine's events apart
            unknown.update(r.event for r in machine.reactions())
            continue
        for usr in reachable:
            for reaction in machine.states[usr].effective_reactions():
                if reaction.event == EVENT_BASE_USR:
                    continue  # a catch-all handles every event alike
                own = reaction.event if reaction.kind == "custom" else None  # a react() of its own
                how = (usr, reaction.kind, reaction.targets, reaction.history, reaction.action, own)
                handling.setdefault(reaction.event, set()).add(how)
    groups: dict[frozenset, list] = {}
    for event in model.events.values():
        if event.usr in handling and event.usr not in unknown:
            groups.setdefault(frozenset(handling[event.usr]), []).append(event)
    for events in groups.values():
        if len(events) < 2:
            continue
        first, *others = sorted(events, key=lambda e: e.location)
        names = [f"'{e.name}'" for e in (first, *others)]
        yield check.RULE.about(
            first,
            f"events {', '.join(names[:-1])} and {names[-1]} are handled identically in every state",
            related=tuple(Related(e.location, f"'{e.name}' is handled like '{first.name}'") for e in others),
        )
