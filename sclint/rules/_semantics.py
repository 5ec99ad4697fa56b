"""Boost.Statechart's rules for entering, reacting and leaving, as pure functions of a Machine.

The graph rules (unreachable, dead end, deferred events, equivalent events) ask the same
questions: which reactions can fire, which states a transition enters, which states it
exits.  Every answer here over-approximates what Boost can do, so that a rule built on
them never reports something Boost could do as impossible.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING

from sclint.model import EVENT_BASE_USR, Machine, Model, Reaction, State

if TYPE_CHECKING:
    import networkx as nx


def handler(state: State, event: str) -> Reaction | None:
    """The reaction of ``state`` itself that takes ``event`` (its own or a catch-all)."""
    for reaction in state.effective_reactions():
        if reaction.event in (event, EVENT_BASE_USR):
            return reaction
    return None


def initial_graph(machine: Machine) -> nx.DiGraph:
    """The "initial" edges of Machine.graph: from a state to each inner initial state."""
    import networkx as nx  # here, not above: see the module docstring

    return nx.DiGraph(
        (source, target) for source, target, kind in machine.graph.edges(data="kind", default="") if kind == "initial"
    )


def entered_by(machine: Machine, target: str, initials: nx.DiGraph, source: str | None = None) -> set[str]:
    """Every state that can become active when a transition of ``source`` (None: the
    machine's initiate()) enters ``target``.

    That is the target, the initial inner states of each of its regions (recursively),
    and each outer state of the target inside the common context with the initial
    states of its other regions.  The common context and its outer states are active
    already: Boost leaves their other regions as they are.
    """
    context = machine.usr if source is None else common_context(machine, source, target)
    entered = {target} | _initial_closure(initials, target)
    child = target
    for outer in machine.ancestors(target):
        if outer == context:
            break
        entered.add(outer)
        region = machine.states[child].region
        for index, initial in enumerate(machine.states[outer].initial):
            if index != region:
                entered |= {initial} | _initial_closure(initials, initial)
        child = outer
    return entered & machine.states.keys()


def _initial_closure(initials: nx.DiGraph, usr: str) -> set[str]:
    import networkx as nx  # here, not above: see the module docstring

    return nx.descendants(initials, usr) if usr in initials else set()


def entry_graph(machine: Machine) -> nx.DiGraph:
    """Edge A -> B when B can become active because A was: the machine enters its initial
    configuration, and a state's reactions enter their targets whenever the state is
    active, i.e. whenever any of its inner states is.  History targets enter their default,
    or what their history restores (``_add_restores``).  Each edge carries the
    ``reactions`` that cause it (none for the machine's initial entry)."""
    import networkx as nx  # here, not above: see the module docstring

    initials = initial_graph(machine)
    graph: nx.DiGraph[str] = nx.DiGraph()
    graph.add_node(machine.usr)
    graph.add_nodes_from(machine.states)
    for initial in machine.initial:
        if initial in machine.states:
            entered = entered_by(machine, initial, initials)
            graph.add_edges_from((machine.usr, usr, {"reactions": []}) for usr in entered)
    for state in machine.states.values():
        for reaction in state.effective_reactions():
            for target, histories in _histories_by_target(reaction).items():
                if target not in machine.states:
                    continue  # another machine's state or no state: transition-to-foreign-state
                entered = entered_by(machine, target, initials, state.usr)
                if all(_history_is_stored(machine, state.usr, target, history) for history in histories):
                    entered -= {target} | _initial_closure(initials, target)  # restored: _add_restores
                for usr in entered:
                    if not graph.has_edge(state.usr, usr):
                        graph.add_edge(state.usr, usr, reactions=[])
                    graph.edges[state.usr, usr]["reactions"].append(reaction)
    _add_restores(machine, graph, initials)
    return graph


def _histories_by_target(reaction: Reaction) -> dict[str, set[str | None]]:
    """Each target of the reaction with the histories it is entered through (None: the
    target itself): a custom reaction's react() may transit to one target both ways."""
    by_target: dict[str, set[str | None]] = {target: set() for target in reaction.targets}
    if reaction.kind != "custom":
        return {target: {reaction.history} for target in by_target}
    for transit in reaction.transits:
        by_target.setdefault(transit.target, set()).add(transit.history)
    return {target: histories or {None} for target, histories in by_target.items()}


def _history_is_stored(machine: Machine, source: str, default: str, history: str | None) -> bool:
    """Whether a transition of ``source`` to ``history`` of ``default`` always finds that
    history stored, so that Boost never enters the default: the default's outer state
    keeps that history and is active whenever ``source`` is, and the transition's exit
    leaves the default's region, which stores what it held (Boost stores a state's
    history as its inner states exit, before the entry restores it).  That is so when
    ``source`` is that outer state, lies in the default's region of it, or is an outer
    state of it with nothing else in the regions between."""
    outer = machine.states[default].parent
    if history is None or outer not in machine.states or machine.states[outer].history not in (history, "full"):
        return False
    if source == outer:
        return True
    chain = [source, *machine.ancestors(source)]
    if outer in chain:
        return machine.states[chain[chain.index(outer) - 1]].region == machine.states[default].region
    inner = outer
    for usr in machine.ancestors(outer):
        alone = [s for s in machine.states.values() if s.parent == usr and s.region == machine.states[inner].region]
        if len(alone) != 1:
            return False
        if usr == source:
            return True
        inner = usr
    return False


def _add_restores(machine: Machine, graph: nx.DiGraph, initials: nx.DiGraph) -> None:
    """Edges to what a shallow history's restore may enter that was never active: the
    stored inner state was, but Boost enters that state's own initial inner states anew
    (a state first entered as the outer state of a deeper target never had them active).
    A restore comes from a transition to ``shallow_history<>`` (the edge from its state,
    with the reaction) or from entering a state whose inner initial state is one (the
    edge from that state).  What may be stored is every reachable inner state of the
    history's region, and what is reachable grows with these edges: they are added until
    no restore enters anything new.  A deep history restores only what was active: Boost
    allows it only above states of one region each, so a restored path leaves no other
    region to enter."""
    import networkx as nx  # here, not above: see the module docstring

    restoring = [  # (the state the restore comes from, its reaction or None, the default)
        (state.usr, reaction, machine.states[target])
        for state in machine.states.values()
        for reaction in state.effective_reactions()
        for target, histories in _histories_by_target(reaction).items()
        if "shallow" in histories and target in machine.states
    ] + [
        (state.usr, None, machine.states[initial])
        for state in machine.states.values()
        for initial, history in zip(state.initial, state.initial_history, strict=False)
        if history == "shallow" and initial in machine.states
    ]
    restoring = [entry for entry in restoring if _stores_shallow_history(machine, entry[2].parent)]
    while restoring:
        reached = nx.descendants(graph, machine.usr)
        entered_anew = False
        for source, reaction, default in restoring:
            stored = [
                inner.usr
                for inner in machine.states.values()
                if inner.parent == default.parent and inner.region == default.region and inner.usr in reached
            ]
            for usr in set().union(*(_initial_closure(initials, inner) for inner in stored)):
                if not graph.has_edge(source, usr):
                    graph.add_edge(source, usr, reactions=[])
                    entered_anew = entered_anew or usr not in reached
                if reaction is not None and reaction not in graph.edges[source, usr]["reactions"]:
                    graph.edges[source, usr]["reactions"].append(reaction)
        if not entered_anew:
            return


def _stores_shallow_history(machine: Machine, usr: str) -> bool:
    """Whether the state stores its inner states for shallow_history<> (else a shallow
    history target enters its default: the machine's own, or history-not-enabled)."""
    return usr in machine.states and machine.states[usr].history in ("shallow", "full")


def reachable_states(machine: Machine, graph: nx.DiGraph | None = None) -> set[str]:
    """The states that can become active from the machine's initial configuration."""
    import networkx as nx  # here, not above: see the module docstring

    graph = entry_graph(machine) if graph is None else graph
    return nx.descendants(graph, machine.usr) - {machine.usr}


def reachable_from(machine: Machine, starts: Iterable[str], graph: nx.DiGraph) -> set[str]:
    """The states that can become active once the ``starts`` are (the starts included)."""
    import networkx as nx  # here, not above: see the module docstring

    found = set(starts)
    for usr in list(found):
        found |= nx.descendants(graph, usr)
    return found & machine.states.keys()


def reachability_is_known(machine: Machine, reachable: Iterable[str]) -> bool:
    """The machine starts in a state sclint knows, and no reachable state has unresolved
    facts, or facts read from tokens (``recovered``: a partial build's best reading).
    Otherwise the model may not show what the machine enters, how it reacts or how it
    leaves, so the graph rules say nothing about the machine rather than guess."""
    starts_known = any(usr in machine.states for usr in machine.initial)
    return starts_known and not any(_uncertain(machine.states[usr]) for usr in reachable)


def _uncertain(state) -> bool:
    return bool(state.unresolved) or state.recovered or any(r.recovered for r in state.reactions)


def known_machines(model: Model) -> Iterator[tuple[Machine, nx.DiGraph, set[str]]]:
    """(machine, entry graph, reachable states) of every machine whose reachability is
    known; the graph rules say nothing about the others."""
    for machine in model.machines.values():
        graph = entry_graph(machine)
        reachable = reachable_states(machine, graph)
        if reachability_is_known(machine, reachable):
            yield machine, graph, reachable


def may_be_active_together(machine: Machine, a: str, b: str) -> bool:
    """True unless ``a`` and ``b`` lie in different inner states of the same region,
    where Boost keeps at most one active."""
    chain_a = [a, *machine.ancestors(a), machine.usr]
    chain_b = [b, *machine.ancestors(b), machine.usr]
    if a in chain_b or b in chain_a:
        return True
    common = next(usr for usr in chain_a if usr in chain_b)
    below_a = chain_a[chain_a.index(common) - 1]
    below_b = chain_b[chain_b.index(common) - 1]
    return machine.states[below_a].region != machine.states[below_b].region


def common_context(machine: Machine, source: str, destination: str) -> str:
    """The innermost state that is an outer state of both (or the machine), as Boost's
    ``transit<>`` computes it: a state is not its own outer state, so a transition to
    itself, to an outer or to an inner state exits and re-enters the source."""
    outers = set(machine.ancestors(destination)) | {machine.usr}
    return next(usr for usr in [*machine.ancestors(source), machine.usr] if usr in outers)


def may_leave(reaction: Reaction) -> bool:
    """Can firing ``reaction`` exit the state that declares it?"""
    return bool(_leaving_results(reaction))


def may_exit(machine: Machine, reaction: Reaction, usr: str) -> bool:
    """Can firing ``reaction`` exit state ``usr`` while ``usr`` is active?

    A transition exits the inner state of the common context (of the state that declares
    it and its target) that holds the declaring state, with all its inner states; a
    termination exits the declaring state and its inner states.
    """
    results = _leaving_results(reaction)
    if not results or not may_be_active_together(machine, reaction.state, usr):
        return False
    if "terminate" in results and _terminates(machine, reaction.state, usr):
        return True
    return "transit" in results and (
        not reaction.targets or any(_transit_exits(machine, reaction, t, usr) for t in reaction.targets)
    )


def _leaving_results(reaction: Reaction) -> set[str]:
    """Which of "transit" and "terminate" firing the reaction may do.  A custom reaction
    does what its react() may return; when that is unknown, it may do either."""
    if reaction.kind == "transition":
        return {"transit"}
    if reaction.kind == "termination":
        return {"terminate"}
    if reaction.kind == "custom":
        return set(reaction.results & {"transit", "terminate"}) if reaction.results else {"transit", "terminate"}
    return set()


def _terminates(machine: Machine, source: str, usr: str) -> bool:
    return usr == source or source in machine.ancestors(usr)


def _transit_exits(machine: Machine, reaction: Reaction, target: str, usr: str) -> bool:
    if target not in machine.states:
        return True  # a foreign target is its own finding; do not build on it
    destination = target
    if reaction.history:
        # A history transition enters the default's outer state: measuring the common
        # context from there exits at least as much as Boost does.
        destination = machine.states[target].parent
        if destination not in machine.states:
            return True  # the machine's own history, which is history-not-enabled
    # Boost exits the inner state of the common context that holds the source, with
    # everything inside it; the context's other regions stay as they are.
    context = common_context(machine, reaction.state, destination)
    chain = [reaction.state, *machine.ancestors(reaction.state), machine.usr]
    exited = chain[chain.index(context) - 1]
    return usr == exited or exited in machine.ancestors(usr)
