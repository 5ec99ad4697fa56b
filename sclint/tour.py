"""A transition tour: event sequences that together take every reaction a machine can take.

``tour(simulator)`` explores the configurations the machine reaches (``simulator.explore``)
and walks them greedily: from the last configuration of the sequence under way, the
shortest way to a step that takes a reaction no earlier step took; when none is left
from there, a new sequence from ``initiate()``.  What no step can take is listed with
why (shadowed in its list, its state never active, the event always taken first by
another state, the model unable to follow it, or a bound of the search).

A step whose outcomes the model cannot tell apart from outside (two outcomes with the
same active states but different stored history or deferred events: a test that reads
the active states cannot know which one the machine took) ends its sequence, so that no
later step rests on a guess.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from sclint.model import EVENT_BASE_USR, Location, Machine, Reaction
from sclint.simulator import MAX_CONFIGURATIONS, Configuration, Edge, Exploration, Outcome, Simulator, explore

#: Why a reaction that some sequence takes is not in the tour.
AFTER_UNTOLD = (
    "taken only after a step whose outcomes have the same active states but differ in what "
    "they store (history, deferred events): a test cannot tell which one the machine took"
)

#: A reaction of the machine, by its state, its place in the list and where it is.
ReactionKey = tuple[str, int, Location]


def key_of(reaction: Reaction) -> ReactionKey:
    return (reaction.state, reaction.index, reaction.location)


@dataclass(frozen=True)
class Step:
    """One event sent (``edge.event``; None: ``initiate()``), the outcome the tour assumes."""

    edge: Edge
    #: Every outcome the event may have from there, the assumed one among them; more
    #: than one: a "may" step.
    outcomes: tuple[Outcome, ...]
    #: The reactions this step takes that no earlier step of the tour took.
    first_taken: tuple[Reaction, ...]
    #: Some outcome of it stops where the model lacks a fact (``Outcome.limit``): the
    #: machine may go where the model cannot say.
    open: bool = False


@dataclass(frozen=True)
class Untaken:
    reaction: Reaction
    why: str


@dataclass
class Tour:
    """A machine's transition tour."""

    machine: Machine
    sequences: list[list[Step]]  # each from initiate(): its first step's event is None
    untaken: list[Untaken]
    reactions: int  # the reactions of the machine
    taken: int  # of those, the ones a step takes
    #: The search's bounds that were reached: reactions beyond them are not taken.
    bounds: list[str] = field(default_factory=list)


def tour(simulator: Simulator, max_configurations: int = MAX_CONFIGURATIONS) -> Tour:
    """The transition tour of the simulator's machine (see the module's doc)."""
    found = explore(simulator, max_configurations=max_configurations)
    groups: dict[tuple[Configuration | None, str | None], list[Outcome]] = {}
    for edge in found.edges:
        groups.setdefault((edge.source, edge.event), []).append(edge.outcome)
    moves: dict[Configuration | None, list[Move]] = {}  # what the search may follow, by source
    for edge in found.edges:
        if edge.outcome.limit is None:
            outcomes = groups[(edge.source, edge.event)]
            move = Move(edge, len(outcomes) > 1, telling(outcomes, edge.outcome), frozenset(taken_by(edge.outcome)))
            moves.setdefault(edge.source, []).append(move)
    uncovered = {key for listed in moves.values() for move in listed for key in move.takes}
    reachable = set(uncovered)
    sequences: list[list[Step]] = []
    current: list[Step] = []
    at: Configuration | None = None
    while uncovered:
        way = nearest(moves, uncovered, at, through_may=False) or nearest(moves, uncovered, at, through_may=True)
        if way is None:
            if not current:  # from initiate() itself: nothing more can be taken
                break
            sequences.append(current)
            current, at = [], None
            continue
        for edge in way:
            possible = groups[(edge.source, edge.event)]
            first = [r for r in reactions_of(edge.outcome) if key_of(r) in uncovered]
            uncovered -= {key_of(r) for r in first}
            open_ = any(o.limit is not None for o in possible)
            current.append(Step(edge, tuple(o for o in possible if o.limit is None), tuple(first), open_))
        at = way[-1].outcome.configuration
        if not telling(groups[(way[-1].source, way[-1].event)], way[-1].outcome):
            sequences.append(current)
            current, at = [], None
    if current:
        sequences.append(current)
    reactions = simulator.machine.reactions()
    untaken = [Untaken(r, why_untaken(simulator, found, r)) for r in reactions if key_of(r) not in reachable]
    untaken += [Untaken(r, AFTER_UNTOLD) for r in reactions if key_of(r) in uncovered]
    untaken.sort(key=lambda u: u.reaction.location)
    taken = len(reachable - uncovered)
    return Tour(simulator.machine, sequences, untaken, len(reactions), taken, list(found.bounds))


def reactions_of(outcome: Outcome) -> list[Reaction]:
    """The reactions an outcome's dispatches took, in order, each once."""
    seen: dict[ReactionKey, Reaction] = {}
    for dispatch in outcome.dispatches:
        if dispatch.reaction is not None:
            seen.setdefault(key_of(dispatch.reaction), dispatch.reaction)
    return list(seen.values())


def taken_by(outcome: Outcome) -> set[ReactionKey]:
    return {key_of(r) for r in reactions_of(outcome)}


def telling(outcomes: list[Outcome], assumed: Outcome) -> bool:
    """Whether the active states after a step tell the assumed outcome from the others
    well enough to go on: no other outcome has the same leaves and another configuration."""
    mine = assumed.configuration
    return all(
        o.configuration == mine or set(o.configuration.leaves) != set(mine.leaves) for o in outcomes if o.limit is None
    )


@dataclass(frozen=True)
class Move:
    """An edge the tour may follow, with what it needs to know of it."""

    edge: Edge
    may: bool  # the event has more than one outcome from there
    tells: bool  # see telling(): a way may go on after it
    takes: frozenset[ReactionKey]


def nearest(
    moves: dict[Configuration | None, list[Move]],
    uncovered: set[ReactionKey],
    start: Configuration | None,
    through_may: bool,
) -> list[Edge] | None:
    """The shortest way from ``start`` (None: before initiate()) whose last edge takes
    an uncovered reaction, with no "may" step (more than one outcome) unless
    ``through_may``; a step that does not tell its outcomes apart only as the last.
    Certain ways first: a check after a may step holds only if the machine took the
    outcome the tour assumed."""
    came: dict[Configuration | None, Edge | None] = {start: None}
    queue: deque[Configuration | None] = deque([start])
    while queue:
        node = queue.popleft()
        for move in moves.get(node, ()):
            if move.may and not through_may:
                continue
            if move.takes & uncovered:
                way = [move.edge]
                back = came[node]
                while back is not None:
                    way.append(back)
                    back = came[back.source]
                return way[::-1]
            target = move.edge.outcome.configuration
            if move.tells and target not in came:
                came[target] = move.edge
                queue.append(target)
    return None


def why_untaken(simulator: Simulator, found: Exploration, reaction: Reaction) -> str:
    """Why no sequence of events takes ``reaction``, in one sentence."""
    model, machine = simulator.model, simulator.machine
    state = machine.states[reaction.state]
    beyond = f" within the search ({'; '.join(found.bounds)})" if found.bounds else ""
    effective = {r.index for r in state.effective_reactions()}
    if reaction.index not in effective:
        first = next(
            r
            for r in sorted(state.reactions, key=lambda r: r.index)
            if r.index in effective and r.event in (reaction.event, EVENT_BASE_USR)
        )
        return (
            f"shadowed: the reaction at line {first.location.line} comes first in the list of "
            f"'{state.name}' and takes {model.name(reaction.event)}; Boost uses only the first"
        )
    if state.usr not in found.reached():
        return f"'{state.name}' is never active{beyond}"
    if not any(state.usr in simulator.active(c) for c in found.first):
        return f"'{state.name}' is active only while an event is processed: it is left before the next one{beyond}"
    events = [reaction.event] if reaction.event in simulator.events() else simulator.events()
    for edge in found.edges:
        if edge.source is None or edge.event not in events or state.usr not in simulator.active(edge.source):
            continue
        if edge.outcome.limit is not None:
            event = model.name(edge.event)
            return f"the model cannot follow {event} while '{state.name}' is active: {edge.outcome.limit}"
        dispatch = edge.outcome.dispatches[0]
        if dispatch.reaction is not None and dispatch.state is not None:
            taker = machine.states[dispatch.state].name
            return (
                f"whenever '{state.name}' is active, {model.name(edge.event)} is taken first by the reaction "
                f"of '{taker}' at line {dispatch.reaction.location.line}{beyond}"
            )
    return f"no configuration reached where '{state.name}' is active takes it{beyond}"
