from __future__ import annotations

from sclint.findings import Related
from sclint.rules import rule
from sclint.rules._semantics import known_machines


@rule("SC101", "unreachable-state", "warning")
def check(model):
    """A state that the machine can never enter.

    ## What it does
    Follows every way Boost.Statechart enters states, starting from the machine's
    initial configuration, and reports a state it never reaches, saying whether no
    transition enters it at all or only states that are unreachable themselves do.
    Entering a state enters its outer states and the initial inner state of each of
    its regions; a reaction of a state can fire from any of its inner states; a history
    target, or a history as inner initial state, enters its default or restores an inner
    state its region held before, whose own initial inner states shallow history enters
    anew (a history target never enters its default when the transition's own exit
    stores that history first: from the history's state, or from inside it); only the
    first reaction a state lists for an event counts. Inner states of an
    unreachable state are covered by its finding.

    The search assumes every reaction can fire, so a state reported here is one Boost
    cannot enter. A machine whose initial state sclint does not know, or with a
    reachable state whose facts it could not resolve, is skipped.

    ## Why is this bad?
    The state's code is dead: its entry and exit actions never run and its reactions
    never fire. Usually a transition to it was forgotten or removed by mistake; in the
    old robot motion control machine of the bundled examples
    (`fixtures/document/motion_old.cpp`), `close_to_target` kept its outgoing
    transitions after the only way in was dropped.

    ## Example
    ```cpp
    struct Idle : sc::simple_state< Idle, Robot > {
      typedef sc::transition< EvGo, Moving > reactions;
    };
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef sc::transition< EvStop, Idle > reactions;
    };
    struct Docking : sc::simple_state< Docking, Robot > {  // nothing enters it
      typedef sc::transition< EvDocked, Idle > reactions;
    };
    ```

    ## Use instead
    Add the transition that should enter the state, or delete the state:
    ```cpp
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef mpl::list<
        sc::transition< EvStop, Idle >,
        sc::transition< EvDock, Docking >
      > reactions;
    };
    ```
    """
    for machine, graph, reachable in known_machines(model):
        for state in machine.states.values():
            if state.usr in reachable or state.unresolved or state.recovered:
                continue
            if state.parent in machine.states and state.parent not in reachable:
                continue  # reported with its outer state
            entries = _entering_reactions(graph, state.usr)
            if not entries:
                yield check.RULE.about(state, f"state '{state.name}' cannot be entered: no transition enters it")
                continue
            yield check.RULE.about(
                state,
                f"state '{state.name}' cannot be entered: entered only from unreachable states",
                related=tuple(
                    Related(reaction.location, f"entered from '{model.name(reaction.state)}', which cannot be entered")
                    for reaction in entries
                ),
            )


def _entering_reactions(graph, usr: str) -> list:
    """The reactions that would enter the state, each once, in source order (all of
    them in unreachable states, or the state would be reachable)."""
    reactions = {r.location: r for _, _, listed in graph.in_edges(usr, data="reactions") for r in listed}
    return [reactions[location] for location in sorted(reactions)]
