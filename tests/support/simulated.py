"""sclint's simulator driven as the exported machines are in their interpreters
(tests/support/interpreters.py), so that their configurations compare with its own.

An interpreter learns what a custom reaction's ``react()`` returns from the event's
data, which each of the reaction's transitions compares in its cond (its guard in
XState): a reaction whose results the data names takes that result, and one whose
results it does not name lets the event go outward, as ``forward_event()`` does.
``Simulated.step`` follows the simulator's outcomes that agree with the data so, and
``Simulated.leaves`` says which states and final nodes an interpreter holds active
where the simulator holds a configuration.
"""

from __future__ import annotations

import random
from dataclasses import replace

from interpreters import FORWARD, Chosen, Exported, Leaf, PathSearch, Step
from sclint.model import EVENT_BASE_USR, Location, Model, Reaction
from sclint.simulator import ANY_OTHER_EVENT, Choice, Configuration, Edge, Outcome, Simulator, explore


def relocated(model: Model) -> Model:
    """The model with each reaction at a line of its own: a simulator's choice names its
    reaction by location (generated models have every location at line 0)."""
    for number, reaction in enumerate(model.reactions(), start=1):
        reaction.location = Location(reaction.location.file, number, 0)
    return model


def chosen_by(choice: Choice) -> Chosen:
    if choice.transit is not None:
        return ("transit", choice.transit.target, choice.transit.history)
    return (choice.result, None, None)


class Simulated:
    """One exported machine, run by sclint's simulator."""

    def __init__(self, model: Model, machine: Exported):
        self.machine = machine
        self.simulator = Simulator(model, machine.chart.machine)
        self.states = machine.chart.machine.states
        self.reactions = {r.location: r for r in machine.chart.machine.reactions()}
        #: the event an interpreter is sent for ANY_OTHER_EVENT: one no reaction names,
        #: which a catch-all's transitions list as every event the model knows
        named = {r.event for r in self.reactions.values()}
        self.other = next((e for e in machine.chart.events if e not in named), None)
        self.finals = [n for n in machine.chart.nodes() if n.kind == "final"]

    def results(self, reaction: Reaction) -> set[Chosen]:
        """What the conds of a custom reaction's transitions name (none: it has no conds)."""
        found = {("transit", t.target, t.history) for t in reaction.transits}
        found |= {(r, None, None) for r in reaction.results if r not in ("transit", "forward")}
        return found if len(found) + ("forward" in reaction.results) > 1 else set()

    def agrees(self, data: Chosen | None, choices: tuple[Choice, ...]) -> bool:
        """Whether the last choice is what the interpreters do with the event's data."""
        choice = choices[-1]
        named = self.results(self.reactions[choice.location])
        if not named:
            return True
        if choice.result == "forward":
            return data not in named
        return chosen_by(choice) == data

    def step(self, configuration: Configuration, event: str, data: Chosen | None) -> set[Configuration]:
        """Where ``event`` with ``data`` may take the machine from ``configuration``."""
        outcomes = self.simulator.step(configuration, event, keep=lambda choices: self.agrees(data, choices))
        assert all(o.limit is None for o in outcomes), [o.limit for o in outcomes]
        return {o.configuration for o in outcomes}

    def start(self) -> Configuration:
        (outcome,) = self.simulator.initiate()
        return outcome.configuration

    def data_for(self, event: str) -> list[Chosen | None]:
        """The data an event may carry: each result a reaction to it names, and none."""
        named: set[Chosen] = set()
        for state in self.states.values():
            for reaction in state.effective_reactions():  # those Boost and the exports use
                if reaction.kind == "custom" and reaction.event in (event, EVENT_BASE_USR):
                    named |= self.results(reaction)
        return [None] if not named else sorted(named, key=str) + [FORWARD]

    def offered(
        self, configuration: Configuration, events: list[str] | None = None
    ) -> list[tuple[Step, Configuration]]:
        """Each event (of ``events``, default all) with data that takes ``configuration``
        to one configuration, and that one.

        Data that leads nowhere (a reaction whose react() cannot forward, and the data
        names none of its results) is what Boost cannot do: none is sent."""
        found = []
        for event in self.machine.chart.events if events is None else events:
            for data in self.data_for(event):
                reached = self.step(configuration, event, data)
                if len(reached) == 1:
                    found.append(((event, data), reached.pop()))
        return found

    def active(self, leaves: frozenset[Leaf]) -> set[str]:
        """The states active where an interpreter holds these leaves."""
        found = set()
        for _, usr, _ in leaves:
            if usr in self.states:  # a state, or a final node of a state's region
                found |= {usr, *self.machine.chart.machine.ancestors(usr)}
        return found

    def leaves(self, configuration: Configuration) -> frozenset[Leaf]:
        """The active states and final nodes an interpreter holds for a configuration."""
        active = self.simulator.active(configuration)
        found = {("state", usr, None) for usr in configuration.leaves}
        for final in self.finals:
            if final.region is None:  # the machine's end
                ended = configuration.terminated
            else:
                around = final.usr == self.machine.chart.machine.usr or final.usr in active
                inside = any(s.parent == final.usr and s.region == final.region for s in map(self.states.get, active))
                ended = around and not inside and not configuration.terminated
            if ended:
                found.add(("final", final.usr, final.region))
        return frozenset(found)

    def random_runs(self, rng: random.Random, runs: int, length: int) -> list[tuple[list[Step], list[Configuration]]]:
        """Random event sequences and the configurations after the start and each event."""
        done = []
        events = self.machine.chart.events
        for _ in range(runs):
            configuration = self.start()
            steps, seen = [], [configuration]
            for event in rng.choices(events, k=length) if events else ():
                options = self.offered(configuration, [event])
                if options:
                    step, configuration = rng.choice(options)
                    steps.append(step)
                    seen.append(configuration)
            done.append((steps, seen))
        return done

    def search(self) -> PathSearch:
        """What @xstate/graph may send where: in each configuration the simulator reaches,
        the events with the data Boost can take."""
        reached = explore(self.simulator, events=self.machine.chart.events)
        assert not reached.bounds and not reached.stopped
        events = {self.leaves(c): [step for step, _ in self.offered(c)] for c in reached.first}
        return PathSearch(events, [(e, d) for e in self.machine.chart.events for d in self.data_for(e)])

    def as_steps(self, edges: list[Edge]) -> list[Step] | None:
        """A simulator's path (after initiate()'s edge) as the events and data an
        interpreter is sent; None when one event's data cannot say what it assumed."""
        steps: list[Step] = []
        for edge in edges[1:]:
            assert edge.event is not None
            event = self.other if edge.event == ANY_OTHER_EVENT else edge.event
            data = self.data_of(edge.outcome)
            assert event is not None
            if edge.source is None or self.step(edge.source, event, data) != {edge.outcome.configuration}:
                return None
            steps.append((event, data))
        return steps

    def data_of(self, outcome: Outcome) -> Chosen | None:
        """The data that makes the interpreters return what the outcome's choices assumed."""
        named = {chosen_by(c) for c in outcome.choices if c.result != "forward"}
        if len(named) == 1:
            return named.pop()
        return FORWARD if outcome.choices else None

    def replay(self, steps: list[Step]) -> list[Configuration] | None:
        """The configurations a sequence of events with data takes the machine through;
        None when one of them does not lead to exactly one."""
        configuration = self.start()
        seen = [configuration]
        for event, data in steps:
            reached = self.step(configuration, event, data)
            if len(reached) != 1:
                return None
            configuration = reached.pop()
            seen.append(configuration)
        return seen


def with_other_event(chart):
    """The chart with an event that no reaction names, so that the interpreters can be
    sent what the simulator calls ANY_OTHER_EVENT (a catch-all takes it)."""
    return replace(chart, events=[*chart.events, "EvOther"])
