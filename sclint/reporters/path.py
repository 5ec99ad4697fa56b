"""``sclint path``'s answer as text or JSON (schema ``sclint-path/1``).

Each step is one event sent to the machine, or a wait for a running timer's expiry
("wait" and the timer's duration, "wait for timeout" when the code gives no constant
one), which delivers the timer's event: the reaction that took it (with where it is written), the
events that reaction made Boost process next (posted ones, deferred ones released),
Boost's list of active innermost states after it (each as its path from the machine,
``Shooting/Focusing``), and, when the model cannot decide what the code does there,
what the step assumed ("may").
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

from sclint.model import Location, Machine, Model, Reaction, State
from sclint.reporters.names import Namer

if TYPE_CHECKING:
    from sclint.simulator import Configuration, Dispatch, Edge, Route

FORMATS = ("text", "json")
SCHEMA = "sclint-path/1"
#: How far the hover and the report search for the way to a state (configurations): they
#: answer at once, and both say the same.
QUICK_CONFIGURATIONS = 10_000

#: What became of an event, as a step says it after the reaction (a transit says nothing more).
RESULTS = {
    "transit": "",
    "discard": "taken, nothing exits",
    "defer": "deferred",
    "terminate": "terminated",
    "unconsumed": "no state reacts: discarded",
}


def render(
    model: Model,
    machine: Machine,
    target: State,
    start: State | None,
    found: Route,
    reason: str | None,
    fmt: str,
) -> str:
    answer = Answer(model, machine, target, start, found, reason)
    return json.dumps(answer.to_json(), indent=2) + "\n" if fmt == "json" else answer.text()


class Answer:
    def __init__(self, model, machine, target, start, found, reason):
        self.model, self.machine, self.target, self.start = model, machine, target, start
        self.found, self.reason = found, reason
        self.namer = Namer(model, machine)

    # -- parts -------------------------------------------------------------------------

    def lead_events(self, name=None) -> list[str]:
        return [(name or self.model.name)(edge.event) for edge in self.found.lead[1:]]

    def said(self, edge: Edge) -> str:
        """A step as the text says it: its event, or the wait for its timer."""
        return edge.timer.wait if edge.timer is not None else self.namer.name(edge.event or "")

    def wait_json(self, edge: Edge) -> dict | None:
        timer = edge.timer
        if timer is None:
            return None
        return {
            "shown": timer.wait,
            "timer": timer.name,
            "state": None if timer.state is None else self.model.name(timer.state),
            "duration_ns": timer.duration_ns,
            "armed_at": {"file": timer.location.file, "line": timer.location.line},
        }

    def steps(self) -> list[Edge]:
        return (self.found.edges or [])[1:]

    def starting(self) -> Configuration | None:
        edges = self.found.edges
        return edges[0].outcome.configuration if edges else None

    def leaves(self, configuration: Configuration) -> list[str]:
        return [self.namer.path(usr) for usr in configuration.leaves]

    def reaction(self, reaction: Reaction | None) -> str:
        return "" if reaction is None else spelled(self.namer, reaction)

    def where(self, location: Location) -> str:
        return f"{location.file}:{location.line}"

    # -- JSON --------------------------------------------------------------------------

    def to_json(self) -> dict:
        start = self.starting()
        return {
            "schema": SCHEMA,
            "machine": self.machine.name,
            "from": None if self.start is None else self.start.name,
            "to": self.target.name,
            "found": self.found.edges is not None,
            # every configuration the search could reach was searched
            "complete": self.found.complete,
            # the events from initiate() to the first configuration holding "from"
            "lead": self.lead_events(),
            "events": None if self.found.edges is None else [self.model.name(e.event) for e in self.steps()],
            "start": None if start is None else self.leaves(start),
            "steps": [self.step_json(edge) for edge in self.steps()],
            "reason": self.reason,
        }

    def step_json(self, edge: Edge) -> dict:
        from sclint.simulator import assumed

        return {
            "event": self.model.name(edge.event),
            "wait": self.wait_json(edge),
            "dispatches": [self.dispatch_json(d) for d in edge.outcome.dispatches],
            "configuration": self.leaves(edge.outcome.configuration),
            "may": assumed(self.model, edge.outcome.choices),
        }

    def dispatch_json(self, dispatch: Dispatch) -> dict:
        reaction = dispatch.reaction
        return {
            "event": self.model.name(dispatch.event),
            "origin": dispatch.origin,
            "result": dispatch.result,
            "state": None if dispatch.state is None else self.model.name(dispatch.state),
            "reaction": None
            if reaction is None
            else {
                "kind": reaction.kind,
                "spelled": self.reaction(reaction),
                "file": reaction.location.file,
                "line": reaction.location.line,
            },
            "posted_at": None
            if dispatch.post is None
            else {"file": dispatch.post.location.file, "line": dispatch.post.location.line},
        }

    # -- text --------------------------------------------------------------------------

    def text(self) -> str:
        from sclint.simulator import assumed

        name = self.namer.path(self.target.usr)
        if self.found.edges is None:
            return f"{self.machine.name}: no path to '{name}': {self.reason}\n"
        events = [self.said(edge) for edge in self.steps()]
        origin = "initiate()"
        if self.start is not None:
            lead = [self.said(edge) for edge in self.found.lead[1:]]
            origin = f"'{self.namer.path(self.start.usr)}' (first active after initiate()"
            origin += f", then {', '.join(lead)})" if lead else ")"
        waits = any(edge.timer is not None for edge in self.steps())
        count = f"{len(events)} {'step' if waits else 'event'}" + ("" if len(events) == 1 else "s")
        lines = [
            f"{self.machine.name}: {count} from {origin} to '{name}'" + (f": {', '.join(events)}" if events else "")
        ]
        start = self.starting()
        assert start is not None  # a sequence was found: it starts somewhere
        lines.append(f"  start: {', '.join(self.leaves(start))}")
        for number, edge in enumerate(self.steps(), 1):
            first, *then = edge.outcome.dispatches
            lines.append(f"  {number}. {self.step_text(edge)}: {self.dispatch_text(first)}")
            lines += [
                f"     then {self.namer.name(d.event or '')} ({self.origin_text(d)}): {self.dispatch_text(d)}"
                for d in then
            ]
            lines += [f"     may: {said}" for said in assumed(self.model, edge.outcome.choices)]
            lines.append(f"     now: {', '.join(self.leaves(edge.outcome.configuration)) or 'terminated'}")
        return "\n".join(lines) + "\n"

    def step_text(self, edge: Edge) -> str:
        """``EvGo``, or the wait: ``wait`` and the duration, then ``(the timer 'T' armed in
        'S' delivers EvTimeout)``."""
        timer = edge.timer
        if timer is None:
            return self.namer.name(edge.event or "")
        armed = f" armed in '{self.namer.path(timer.state)}'" if timer.state else ""
        return f"{timer.wait} (the timer '{timer.name}'{armed} delivers {self.namer.name(edge.event or '')})"

    def dispatch_text(self, dispatch: Dispatch) -> str:
        said = RESULTS.get(dispatch.result, dispatch.result)
        if dispatch.reaction is None:
            return said or dispatch.result
        state = self.namer.path(dispatch.state) if dispatch.state else ""
        taken = f"{self.reaction(dispatch.reaction)} of '{state}' ({self.where(dispatch.reaction.location)})"
        return f"{taken}, {said}" if said else taken

    def origin_text(self, dispatch: Dispatch) -> str:
        if dispatch.origin == "posted" and dispatch.post is not None:
            return f"posted at {self.where(dispatch.post.location)}"
        if dispatch.origin == "timer":
            return "delivered by the same timer"
        return "deferred before, released" if dispatch.origin == "released" else dispatch.origin


def spelled(namer: Namer, reaction: Reaction) -> str:
    """``sc::transition< EvGo, Moving >``, as the reactions list spells it."""
    event = namer.name(reaction.event)
    if reaction.kind == "transition":
        targets = ", ".join(namer.name(t) for t in reaction.targets)
        history = f"sc::{reaction.history}_history< {targets} >" if reaction.history else targets
        return f"sc::transition< {event}, {history} >"
    kind = {"custom": "custom_reaction", "in_state": "in_state_reaction"}.get(reaction.kind, reaction.kind)
    return f"sc::{kind}< {event} >"


def how_to_get_here(model: Model, machine: Machine, found: Route) -> str:
    """``initiate(), then EvA, EvB`` (and what that assumed), or why no sequence was
    found: one line, for a hover or a report."""
    from sclint.simulator import assumed

    if found.edges is None:
        searched = f"{found.searched:,} configuration" + ("" if found.searched == 1 else "s")
        if found.complete:
            return f"no sequence of events makes it active ({searched}, all there are)"
        return f"no sequence found within the search ({searched}; {'; '.join(found.bounds) or 'stopped short'})"
    namer = Namer(model, machine)
    events = [edge.timer.wait if edge.timer else namer.name(edge.event or "") for edge in found.edges[1:]]
    said = [text for edge in found.edges for text in assumed(model, edge.outcome.choices)]
    way = "initiate()" + (f", then {', '.join(events)}" if events else "")
    return way + (f", if {' and '.join(said)}" if said else "")


def ways_to_states(model: Model, machine: Machine, max_configurations: int) -> dict[str, str]:
    """``how_to_get_here`` for every state of ``machine``, from one search (breadth
    first, so each way is the shortest, the one ``sclint path`` finds), by USR.  The
    search ends when every state has been active."""
    from sclint.simulator import Route, Simulator, explore

    simulator = Simulator(model, machine)
    first: dict[str, Configuration] = {}  # each state's first configuration, in the search's order

    def every_state_seen(configuration: Configuration) -> bool:
        for usr in simulator.active(configuration):
            first.setdefault(usr, configuration)
        return len(first) == len(machine.states)

    found = explore(simulator, until=every_state_seen, max_configurations=max_configurations)
    searched = len(found.first)
    ways = {}
    for usr in machine.states:
        edges = found.path(first[usr]) if usr in first else None
        ways[usr] = how_to_get_here(model, machine, Route([], edges, found.bounds, found.stopped, searched))
    return ways
