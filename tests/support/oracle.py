"""What the reachability rules assume Boost can do, on top of sclint's simulator.

The rules (sclint/rules/_semantics.py) reason about a graph and document two
assumptions that over-approximate Boost: every reaction of an active state can fire,
as if no inner state took the event first, and a history target may enter its default,
as if nothing were stored.  ``explore(model, machine, assumed=True)`` explores the
machine under them, each reaction fired through ``Simulator.fire``; with
``assumed=False`` it is ``sclint.simulator.explore``, Boost's own order.  Either way
it gives what test_reachability_oracle.py compares with the rules: the states
reached, exited, and active while a step leaves some state.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from sclint.model import EVENT_BASE_USR, Machine, Model
from sclint.simulator import ANY_OTHER_EVENT, Configuration, Outcome, Simulator, without_history
from sclint.simulator import explore as explore_in_order

MAX_CONFIGURATIONS = 200_000
#: A configuration with more deferred events is not explored further: a deferred event
#: is processed once the state that deferred it is left, as if sent just after, which
#: sending events can do anyway; so what is reached does not depend on the bound.
MAX_DEFERRED = 2


@dataclass
class Exploration:
    reached: set[str] = field(default_factory=set)  # states active in some configuration, or entered
    exited: set[str] = field(default_factory=set)  # states some step exits
    #: states active at some moment of a step that exits a state from there on
    moving: set[str] = field(default_factory=set)


def explore(model: Model, machine: Machine, assumed: bool = False) -> Exploration:
    simulator = Simulator(model, machine)
    found = Exploration()
    if not assumed:
        run = explore_in_order(simulator, max_configurations=MAX_CONFIGURATIONS, max_deferred=MAX_DEFERRED)
        beyond = [bound for bound in run.bounds if "deferred events" not in bound]
        assert not beyond and not run.stopped, (beyond, [e.outcome.limit for e in run.stopped])
        for edge in run.edges:
            _record(simulator, found, edge.source, edge.outcome)
        return found
    seen: set[Configuration] = set()
    queue: deque[Configuration] = deque()

    def add(source: Configuration | None, outcome: Outcome) -> None:
        assert outcome.limit is None, outcome.limit
        _record(simulator, found, source, outcome)
        if outcome.configuration not in seen:
            seen.add(outcome.configuration)
            if len(outcome.configuration.deferred) <= MAX_DEFERRED:
                queue.append(outcome.configuration)
            assert len(seen) <= MAX_CONFIGURATIONS, machine.name

    for outcome in simulator.initiate():
        add(None, outcome)
    while queue:
        configuration = queue.popleft()
        for outcome in assumed_steps(simulator, configuration):
            add(configuration, outcome)
    return found


def assumed_steps(simulator: Simulator, configuration: Configuration) -> list[Outcome]:
    """Each reaction of each active state fired with its event, and a history target
    also as if nothing were stored."""
    outcomes = []
    for usr in sorted(simulator.active(configuration)):
        for reaction in simulator.states[usr].effective_reactions():
            event = ANY_OTHER_EVENT if reaction.event == EVENT_BASE_USR else reaction.event
            outcomes += simulator.fire(configuration, usr, reaction, event)
            if reaction.history or any(t.history for t in reaction.transits):
                outcomes += simulator.fire(without_history(configuration), usr, reaction, event)
    return outcomes


def _record(simulator: Simulator, found: Exploration, source: Configuration | None, outcome: Outcome) -> None:
    active = set(simulator.active(source)) if source is not None else set()
    for dispatch in outcome.dispatches:
        if dispatch.exited:
            found.moving |= active
        found.exited.update(dispatch.exited)
        active = (active - set(dispatch.exited)) | set(dispatch.entered)
        found.reached.update(dispatch.entered)
    found.reached |= simulator.active(outcome.configuration)
