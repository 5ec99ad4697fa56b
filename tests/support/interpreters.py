"""The real interpreters the SCXML and XState exports are run in (tools/run-statecharts.mjs):
SCION for SCXML, XState v5 for its machine config, and @xstate/graph's shortest paths.

``Exported`` is one machine in both formats, with what tells their states apart: each
interpreter names the active states by the format's ids, and ``leaves`` maps them back
to what they are in the model (a state's USR, or a final node of a region), so that
configurations compare across formats and with sclint's own.
"""

from __future__ import annotations

import json
import random
import subprocess
from dataclasses import dataclass

import pytest

from renderers import TOOLS
from sclint.model import Model
from sclint.reporters.scxml import Chart, ChartTransition, ScxmlWriter, chart_of, result_value
from sclint.reporters.xstate import XstateWriter


def require_interpreters() -> None:
    if not all((TOOLS / "node_modules" / name).is_dir() for name in ("@scion-scxml", "xstate", "@xstate")):
        pytest.fail("the SCXML and XState interpreters are not installed: run `make test` (npm ci in tools/)")


Leaf = tuple[str, str, int | None]  # ("state", USR, None) or ("final", owner USR, region)


@dataclass
class Exported:
    """One machine as SCXML and as an XState config, and how their ids read."""

    name: str
    chart: Chart
    scxml: str
    xstate: dict
    scxml_ids: dict[str, Leaf]
    xstate_ids: dict[str, Leaf]
    scxml_events: dict[str, str]  # event USR -> SCXML event name
    xstate_events: dict[str, str]  # event USR -> XState event type
    #: each format's cond (guard) values of the results custom reactions return
    results: dict[str, dict[Chosen, str]]

    def leaves(self, ids: list[str], fmt: str) -> frozenset[Leaf]:
        names = self.scxml_ids if fmt == "scxml" else self.xstate_ids
        return frozenset(names.get(i, ("unknown", i, None)) for i in ids)


def exported(model: Model, usr: str, name: str) -> Exported:
    chart = chart_of(model, model.machines[usr])
    scxml, xstate = ScxmlWriter(model, chart, None), XstateWriter(model, chart, None)

    def leaf(node) -> Leaf:
        return ("state", node.usr, None) if node.kind in ("state", "parallel") else (node.kind, node.usr, node.region)

    nodes = [n for n in chart.nodes() if n.kind != "history" and n is not chart.root]
    transitions = [t for n in chart.nodes() for t in n.transitions if t.result]
    return Exported(
        name,
        chart,
        scxml.write(),
        xstate.config(),
        {scxml.node_id(n): leaf(n) for n in nodes},
        {xstate.node_id(n): leaf(n) for n in nodes},
        dict(scxml.events),
        dict(xstate.events),
        {
            fmt: {chosen_of(t): result_value(writer, t) for t in transitions}
            for fmt, writer in (("scxml", scxml), ("xstate", xstate))
        },
    )


#: What a custom reaction's react() returns, as its transitions' conds tell the results
#: apart: (result, target USR, history) for a transit<>, else (result, None, None);
#: ("forward", None, None) matches no cond.
Chosen = tuple[str, str | None, str | None]
FORWARD: Chosen = ("forward", None, None)

#: A step of a run: an event (USR) and, for a custom reaction that may return several
#: results, the one it returns.
Step = tuple[str, Chosen | None]


def chosen_of(transition: ChartTransition) -> Chosen:
    """The result a transition of a custom reaction stands for."""
    assert transition.result is not None
    target = transition.named or transition.target
    if transition.result != "transit" or target is None:
        return (transition.result, None, None)
    if target.kind == "history" and target.default is not None:
        return ("transit", target.default.usr, target.history)
    return ("transit", target.usr, None)


def random_runs(machine: Exported, rng: random.Random, runs: int, length: int) -> list[list[Step]]:
    """Random event sequences, each event with a result its custom reactions may return."""
    events = machine.chart.events
    results: dict[str, list[Chosen]] = {}
    for node in machine.chart.nodes():
        for transition in node.transitions:
            if transition.result:
                for event in transition.events:
                    results.setdefault(event, []).append(chosen_of(transition))
    for event in results:
        results[event].append(FORWARD)
    if not events:
        return [[] for _ in range(runs)]
    return [
        [(event, rng.choice(results[event]) if event in results else None) for event in rng.choices(events, k=length)]
        for _ in range(runs)
    ]


def result_text(machine: Exported, chosen: Chosen | None, fmt: str) -> str | None:
    """A chosen result as the format's cond or guard compares it."""
    if chosen is None:
        return None
    return machine.results[fmt].get(chosen, chosen[0])  # a result no cond names: any value will do


@dataclass
class Runs:
    """What one interpreter made of one machine."""

    error: str | None
    #: each run's configurations: after the start, then after each event (leaves)
    configurations: list[list[frozenset[Leaf]]]
    #: @xstate/graph: a shortest path to each configuration of leaves it reaches
    paths: dict[frozenset[Leaf], list[Step]]


@dataclass
class PathSearch:
    """What @xstate/graph may send, as the model tells which results a react() returns."""

    #: the events (with a result each) in a configuration of these leaves
    events: dict[frozenset[Leaf], list[Step]]
    otherwise: list[Step]  # in any other configuration


def search_job(machine: Exported, search: PathSearch) -> tuple[dict, dict[tuple[str, str | None], Step]]:
    """The "paths" of an XState job, and each event it offers by (type, result)."""
    ids = {leaf: i for i, leaf in machine.xstate_ids.items()}
    as_sent: dict[tuple[str, str | None], Step] = {}

    def offered(steps: list[Step]) -> list[dict]:
        found = []
        for event, chosen in steps:
            sent = {"type": machine.xstate_events[event], "result": result_text(machine, chosen, "xstate")}
            as_sent[(sent["type"], sent["result"])] = (event, chosen)
            found.append(sent)
        return found

    events = {  # keyed as JSON.stringify writes the leaves
        json.dumps(sorted(ids[leaf] for leaf in leaves), separators=(",", ":")): offered(steps)
        for leaves, steps in search.events.items()
    }
    return {"events": events, "otherwise": offered(search.otherwise)}, as_sent


def run_interpreters(
    machines: list[Exported], runs: list[list[list[Step]]], paths: list[PathSearch] | None = None
) -> tuple[list[Runs], list[Runs]]:
    """(SCION's runs, XState's runs) of each machine, all in one node process; with
    ``paths`` (one for each machine), @xstate/graph's shortest paths too."""
    require_interpreters()
    jobs: dict[str, list] = {"scxml": [], "xstate": []}
    sent: list[dict[tuple[str, str | None], Step]] = []  # each machine's path events, as XState has them
    for number, (machine, machine_runs) in enumerate(zip(machines, runs, strict=True)):
        search = None
        if paths is not None:
            search, as_sent = search_job(machine, paths[number])
            sent.append(as_sent)
        for fmt, document, names in (
            ("scxml", machine.scxml, machine.scxml_events),
            ("xstate", machine.xstate, machine.xstate_events),
        ):
            jobs[fmt].append(
                {
                    "name": machine.name,
                    "document": document,
                    "runs": [
                        [{"event": names[e], "data": result_text(machine, chosen, fmt)} for e, chosen in run]
                        for run in machine_runs
                    ],
                    "paths": search if fmt == "xstate" else None,
                }
            )
    done = subprocess.run(
        ["node", str(TOOLS / "run-statecharts.mjs")], input=json.dumps(jobs), capture_output=True, text=True
    )
    assert done.returncode == 0, f"run-statecharts.mjs failed:\n{done.stderr}"
    results = json.loads(done.stdout)

    def read(fmt: str) -> list[Runs]:
        return [
            Runs(
                found["error"],
                [[machine.leaves(ids, fmt) for ids in run] for run in found["runs"]],
                {
                    machine.leaves(json.loads(key), fmt): [sent[number][(e["type"], e["result"])] for e in steps]
                    for key, steps in (found.get("paths") or {}).items()
                },
            )
            for number, (machine, found) in enumerate(zip(machines, results[fmt], strict=True))
        ]

    return read("scxml"), read("xstate")
