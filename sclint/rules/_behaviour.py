"""What the behaviour rules share: each machine run by sclint's simulator, explored once.

The rules built on it report what Boost.Statechart does in some configuration that a
sequence of events reaches from initiate(), and say how to get there.  A machine with
a fact sclint read from tokens (a partial build) or could not resolve, or when some
translation unit gave no facts, is not judged: the rules rest no finding on a best
reading, and a missing unit may hold the reaction that changes the behaviour.
"""

from __future__ import annotations

from collections.abc import Iterator

from sclint import simulator
from sclint.model import Machine, Model
from sclint.simulator import Configuration, Edge, Exploration, Simulator, explore

#: How far a rule explores a machine (configurations): a check stays quick, and what it
#: finds within the bound is true whatever lies beyond it.
CONFIGURATIONS = 10_000

_explored: dict[int, tuple[Machine, Exploration]] = {}  # by id(machine), with the machine kept alive


def explored_machines(model: Model) -> Iterator[Exploration]:
    """The exploration of each machine the behaviour rules judge."""
    if model.failures:
        return
    for machine in model.machines.values():
        if machine.recovered or any(s.recovered or s.unresolved for s in machine.states.values()):
            continue
        if any(r.recovered for r in machine.reactions()):
            continue
        if any(p.recovered for e in model.events.values() for p in e.posts if p.state in machine.states):
            continue
        known = _explored.get(id(machine))
        if known is None or known[0] is not machine:
            if len(_explored) > 64:  # a language server's models come and go
                _explored.clear()
            known = _explored[id(machine)] = (
                machine,
                explore(Simulator(model, machine), max_configurations=CONFIGURATIONS),
            )
        yield known[1]


def how_to_get_there(model: Model, exploration: Exploration, configuration: Configuration) -> str:
    """``initiate(), then EvA, EvB``: the shortest event sequence to a configuration."""
    events = [said(model, edge) for edge in exploration.path(configuration)[1:] if edge.event is not None]
    return "initiate()" + (f", then {', '.join(events)}" if events else "")


def said(model: Model, edge: Edge) -> str:
    """An edge's event, or the wait for the timer whose expiry delivers it."""
    event = model.name(edge.event or "")
    return f"{edge.timer.wait} ({event})" if edge.timer is not None else event


def states_of(model: Model, leaves: tuple[str, ...]) -> str:
    """Boost's list of innermost states, as a note shows it."""
    return ", ".join(f"'{model.name(usr)}'" for usr in leaves) or "none (the machine has terminated)"


def how_edge_gets_there(model: Model, exploration: Exploration, edge: Edge) -> str:
    """The shortest event sequence to the source of an edge, then the edge's event."""
    if edge.source is None or edge.event is None:
        return "initiate()"
    path = how_to_get_there(model, exploration, edge.source)
    return f"{path}{', ' if ', then ' in path else ', then '}{said(model, edge)}"


def assumed(model: Model, edge: Edge) -> str:
    """What an outcome assumed where the model cannot decide, for a note ("" if nothing)."""
    said = simulator.assumed(model, edge.outcome.choices)
    return f", if {' and '.join(said)}" if said else ""
