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
from sclint.reporters.scxml import Chart, ScxmlWriter, chart_of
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

    def leaves(self, ids: list[str], fmt: str) -> frozenset[Leaf]:
        names = self.scxml_ids if fmt == "scxml" else self.xstate_ids
        return frozenset(names.get(i, ("unknown", i, None)) for i in ids)


def exported(model: Model, usr: str, name: str) -> Exported:
    chart = chart_of(model, model.machines[usr])
    scxml, xstate = ScxmlWriter(model, chart, None), XstateWriter(model, chart, None)

    def leaf(node) -> Leaf:
        return ("state", node.usr, None) if node.kind in ("state", "parallel") else (node.kind, node.usr, node.region)

    nodes = [n for n in chart.nodes() if n.kind != "history" and n is not chart.root]
    return Exported(
        name,
        chart,
        scxml.write(),
        xstate.config(),
        {scxml.node_id(n): leaf(n) for n in nodes},
        {xstate.node_id(n): leaf(n) for n in nodes},
        dict(scxml.events),
        dict(xstate.events),
    )


#: A step of a run: an event (USR) and, for a custom reaction that may return several
#: results, the one it returns (("transit", target USR), ("discard", None), ...).
Step = tuple[str, tuple[str, str | None] | None]


def random_runs(machine: Exported, rng: random.Random, runs: int, length: int) -> list[list[Step]]:
    """Random event sequences, each event with a result its custom reactions may return."""
    events = machine.chart.events
    results: dict[str, list] = {}
    for node in machine.chart.nodes():
        for transition in node.transitions:
            if transition.result:
                target = transition.target.usr if transition.result == "transit" and transition.target else None
                for event in transition.events:
                    results.setdefault(event, []).append((transition.result, target))
    for event in results:
        results[event].append(("forward", None))
    if not events:
        return [[] for _ in range(runs)]
    return [
        [(event, rng.choice(results[event]) if event in results else None) for event in rng.choices(events, k=length)]
        for _ in range(runs)
    ]


def result_text(machine: Exported, chosen: tuple[str, str | None] | None, fmt: str) -> str | None:
    """A chosen result as the format's cond or guard compares it."""
    if chosen is None:
        return None
    result, target = chosen
    if target is None:
        return result
    node = next(n for n in machine.chart.nodes() if n.kind in ("state", "parallel") and n.usr == target)
    ids = machine.scxml_ids if fmt == "scxml" else machine.xstate_ids
    return f"{result}:" + next(i for i, leaf in ids.items() if leaf == ("state", node.usr, None))


@dataclass
class Runs:
    """What one interpreter made of one machine."""

    error: str | None
    #: each run's configurations: after the start, then after each event (leaves)
    configurations: list[list[frozenset[Leaf]]]
    #: @xstate/graph: the fewest events that reach each configuration of leaves
    paths: dict[frozenset[Leaf], int]


def run_interpreters(
    machines: list[Exported], runs: list[list[list[Step]]], paths: bool = False
) -> tuple[list[Runs], list[Runs]]:
    """(SCION's runs, XState's runs) of each machine, all in one node process."""
    require_interpreters()
    jobs: dict[str, list] = {"scxml": [], "xstate": []}
    for machine, machine_runs in zip(machines, runs, strict=True):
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
                    "paths": [names[e] for e in machine.chart.events] if paths and fmt == "xstate" else None,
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
                {machine.leaves(json.loads(k), fmt): v for k, v in (found.get("paths") or {}).items()},
            )
            for machine, found in zip(machines, results[fmt], strict=True)
        ]

    return read("scxml"), read("xstate")
