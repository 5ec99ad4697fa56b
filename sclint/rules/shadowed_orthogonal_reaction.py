from __future__ import annotations

from sclint.findings import Related, Subject
from sclint.model import EVENT_BASE_USR, Reaction
from sclint.rules import rule
from sclint.rules._behaviour import explored_machines, how_to_get_there, states_of
from sclint.simulator import Configuration, Simulator


@rule("SC105", "shadowed-orthogonal-reaction", "warning")
def check(model):
    """An event two orthogonal regions react to: Boost gives it to one of them only.

    ## What it does
    Runs each machine as Boost.Statechart does (sclint's simulator, from `initiate()`
    through every sequence of the events its reactions name) and reports two reactions
    to one event (or catch-alls for `sc::event_base`) in states of two orthogonal regions
    of one state that are active together. Boost offers an event to the active innermost
    states one after the other, in the order of its list of them, and the first reaction
    that takes it ends the search: only one of the two regions reacts, the one whose
    state comes first. That order is the order the states were entered in, changed by
    every exit (an exited state's place goes to the last one), so which region reacts
    depends on what happened before. The notes say, for each of the two reactions, a
    configuration in which it is the one that reacts, with the shortest sequence of
    events that leads there, or that none was found.

    A reaction whose `react()` may forward the event is left out when it comes first:
    the other region may then react too. The search covers up to 10,000 configurations of
    a machine. A machine with facts read from tokens (a partial build) or not resolved is
    skipped, and so is every machine when a file gave no facts.

    ## Why is this bad?
    Orthogonal regions read as independent, each reacting to the events it lists, but
    Boost delivers an event to only one of them. The other region's reaction silently
    does not happen, and sometimes it does, depending on the order of earlier events.

    ## Example
    ```cpp
    struct Player : sc::simple_state< Player, Machine, mpl::list< Stopped, Muted > > {};
    struct Stopped : sc::simple_state< Stopped, Player::orthogonal< 0 > > {
      typedef sc::transition< EvPower, Off > reactions;
    };
    struct Muted : sc::simple_state< Muted, Player::orthogonal< 1 > > {
      typedef sc::transition< EvPower, Loud > reactions;  // never while Stopped comes first
    };
    ```

    ## Use instead
    React to the event in the outer state, or give each region an event of its own:
    ```cpp
    struct Player : sc::simple_state< Player, Machine, mpl::list< Stopped, Muted > > {
      typedef sc::transition< EvPower, Off > reactions;
    };
    ```
    """
    for exploration in explored_machines(model):
        simulator = exploration.simulator
        contested = _contested_events(simulator)
        if not contested:
            continue
        # (reaction taking it, reaction shadowed) -> the first configuration that shows it
        shown: dict[tuple[int, int], Configuration] = {}  # by the reactions' ids
        pairs: list[tuple[Reaction, Reaction]] = []  # as first shown
        for configuration in exploration.first:
            if len(configuration.leaves) < 2:
                continue
            for event in contested:
                for taking, shadowed in _shadowing(simulator, configuration, event):
                    key = (id(taking), id(shadowed))
                    if key not in shown:
                        shown[key] = configuration
                        if (id(shadowed), id(taking)) not in shown:
                            pairs.append((taking, shadowed))
        for taking, shadowed in pairs:
            yield _finding(model, exploration, shown, taking, shadowed)


def _finding(model, exploration, shown, taking: Reaction, shadowed: Reaction):
    machine = exploration.simulator.machine
    outer = _orthogonal_context(machine, taking.state, shadowed.state)
    event = "every event" if shadowed.event == EVENT_BASE_USR else f"event '{model.name(shadowed.event)}'"
    notes = []
    for reaction, other in ((taking, shadowed), (shadowed, taking)):
        configuration = shown.get((id(reaction), id(other)))
        name = model.name(reaction.state)
        if configuration is None:
            said = f"'{name}' takes it in no configuration found while '{model.name(other.state)}' is active"
        else:
            said = (
                f"'{name}' takes it when Boost's list of active states is {states_of(model, configuration.leaves)}, "
                f"after {how_to_get_there(model, exploration, configuration)}"
            )
        notes.append(Related(reaction.location, said))
    return check.RULE.finding(
        f"{event} goes to '{model.name(shadowed.state)}' or to '{model.name(taking.state)}', in two orthogonal "
        f"regions of '{model.name(outer)}', never to both: Boost gives it to the state that comes first in its "
        "list of active states",
        shadowed.location,
        subject=Subject.of(machine.states[shadowed.state]),
        related=tuple(notes),
    )


def _contested_events(simulator: Simulator) -> list[str]:
    """The events states of two regions of one state react to (catch-alls take them all)."""
    machine = simulator.machine
    reacting: dict[str, set[tuple[str, int]]] = {}  # event -> (orthogonal state, region) below which some state reacts
    for state in machine.states.values():
        regions = []
        inner = state.usr
        for outer in machine.ancestors(state.usr):
            if len(machine.states[outer].initial) > 1:
                regions.append((outer, machine.states[inner].region))
            inner = outer
        for reaction in state.effective_reactions():
            reacting.setdefault(reaction.event, set()).update(regions)
    everywhere = reacting.pop(EVENT_BASE_USR, set())
    contested = []
    for event in simulator.events():
        found = reacting.get(event, set()) | everywhere
        if len({outer for outer, _ in found}) < len(found):  # one state, two of its regions
            contested.append(event)
    return contested


def _taker(simulator: Simulator, leaf: str, event: str) -> Reaction | None:
    """The first reaction to ``event`` from ``leaf`` outward."""
    usr: str | None = leaf
    while usr is not None:
        for reaction in simulator.states[usr].effective_reactions():
            if reaction.event in (event, EVENT_BASE_USR):
                return reaction
        usr = simulator.outer(usr)
    return None


def _shadowing(simulator: Simulator, configuration: Configuration, event: str):
    """(the reaction Boost gives ``event`` to, a reaction of another region of the same
    state that would take it if its state came first)."""
    machine = simulator.machine
    found = [r for r in (_taker(simulator, leaf, event) for leaf in configuration.leaves) if r is not None]
    if not found:
        return
    first = found[0]
    if first.kind == "custom" and "forward" in first.results:
        return  # it may pass the event on: then the next one takes it too
    for reaction in found[1:]:
        if reaction is first:
            continue
        outer = _orthogonal_context(machine, first.state, reaction.state)
        if outer is not None and outer not in (first.state, reaction.state):
            yield first, reaction


def _orthogonal_context(machine, a: str, b: str) -> str | None:
    """The state in two of whose regions ``a`` and ``b`` lie (None: no such state)."""
    chain_a = [a, *machine.ancestors(a)]
    chain_b = [b, *machine.ancestors(b)]
    common = next((usr for usr in chain_a if usr in chain_b), None)
    if common is None or common in (a, b):
        return None
    below_a = chain_a[chain_a.index(common) - 1]
    below_b = chain_b[chain_b.index(common) - 1]
    return common if machine.states[below_a].region != machine.states[below_b].region else None
