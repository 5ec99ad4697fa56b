"""What replaying recordings found (``sclint trace``): the summary of a check, the
coverage of each machine as a table or JSON, and the diagram with what a run took, for
``sclint report --trace``."""

from __future__ import annotations

import json
from dataclasses import replace

from sclint.findings import Finding
from sclint.model import Machine, Model
from sclint.replay import Coverage, Replay, described, reaction_key, usable_reactions
from sclint.reporters.diagram import Edge, MachineDiagram

COVERAGE_SCHEMA = "sclint-trace-coverage/1"


def plural(count: int, word: str) -> str:
    return f"{count} {word}" if count == 1 else f"{count:,} {word}s"


def check_summary(replay: Replay, findings: list[Finding]) -> str:
    """One line for stderr: "1 unexplained step in 58 records of 3 recordings"."""
    errors = f", {plural(len(replay.errors), 'recording error')}" if replay.errors else ""
    unfollowed = f", {len(replay.notes)} not followed" if replay.notes else ""
    said = plural(len(findings), "unexplained step") if findings else "no unexplained step"
    read = f"{plural(replay.records, 'record')} of {plural(replay.recordings, 'recording')}"
    return f"{said} in {read}{unfollowed}{errors}"


def figure(covered: int, total: int) -> str:
    """``5/7 71.4%``; a machine with none of them: ``0/0 -``."""
    return f"{covered}/{total} {percent(covered, total):.1f}%" if total else "0/0 -"


def percent(covered: int, total: int) -> float:
    return 100.0 * covered / total if total else 100.0


class MachineFigures:
    """One machine's coverage, as every format shows it."""

    def __init__(self, model: Model, machine: Machine, coverage: Coverage | None):
        self.machine = machine
        self.coverage = coverage or Coverage(machine)
        entered = self.coverage.states_covered()
        self.states = sorted(machine.states.values(), key=lambda s: s.location)
        self.states_entered = [s for s in self.states if s.usr in entered]
        self.reactions = sorted(usable_reactions(machine), key=lambda r: r.location)
        self.reactions_taken = [r for r in self.reactions if self.coverage.taken[reaction_key(r)]]
        self.model = model

    def to_json(self) -> dict:
        name = self.model.name
        taken = self.coverage.taken
        return {
            "machine": self.machine.name,
            "recordings": sorted(self.coverage.recordings),
            "records": self.coverage.records,
            "states": {
                "covered": len(self.states_entered),
                "total": len(self.states),
                "percent": round(percent(len(self.states_entered), len(self.states)), 1),
                "each": [
                    {
                        "state": state.name,
                        "entered": self.coverage.entered[state.usr],
                        "visited": state.usr in self.coverage.states_covered(),
                        "location": state.location.to_json(),
                    }
                    for state in self.states
                ],
            },
            "reactions": {
                "covered": len(self.reactions_taken),
                "total": len(self.reactions),
                "percent": round(percent(len(self.reactions_taken), len(self.reactions)), 1),
                "each": [
                    {
                        "state": name(reaction.state),
                        "kind": reaction.kind,
                        "event": name(reaction.event),
                        "targets": [name(t) for t in reaction.targets],
                        "taken": taken[reaction_key(reaction)],
                        "location": reaction.location.to_json(),
                    }
                    for reaction in self.reactions
                ],
            },
        }


def figures(model: Model, machines: list[Machine], replay: Replay) -> list[MachineFigures]:
    return [MachineFigures(model, machine, replay.coverage.get(machine.usr)) for machine in machines]


def render_coverage(model: Model, machines: list[Machine], replay: Replay, output_format: str) -> str:
    """The coverage of ``machines`` as a table with what was never entered or taken
    ("text"), or as one JSON document ("json")."""
    shown = figures(model, machines, replay)
    if output_format == "json":
        document = {"schema": COVERAGE_SCHEMA, "machines": [f.to_json() for f in shown]}
        return json.dumps(document, indent=2) + "\n"
    rows = [("machine", "states entered", "reactions taken", "records")]
    rows += [
        (
            f.machine.name,
            figure(len(f.states_entered), len(f.states)),
            figure(len(f.reactions_taken), len(f.reactions)),
            f"{f.coverage.records:,}",
        )
        for f in shown
    ]
    widths = [max(len(row[column]) for row in rows) for column in range(4)]
    lines = ["  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True)).rstrip() for row in rows]
    for f in shown:
        _, never_entered, never_taken = never_lines(model, f.machine, f.coverage)
        if never_entered or never_taken:
            lines += ["", f"{f.machine.name}:"]
        lines += [f"  never entered: {said}" for said in never_entered]
        lines += [f"  never taken: {said}" for said in never_taken]
    return "".join(line + "\n" for line in lines)


def under(model: Model, machines: list[Machine], replay: Replay, threshold: float) -> list[str]:
    """A line for each figure of ``machines`` under ``threshold`` percent."""
    lines = []
    for f in figures(model, machines, replay):
        for what, covered, total in (
            ("states entered", len(f.states_entered), len(f.states)),
            ("reactions taken", len(f.reactions_taken), len(f.reactions)),
        ):
            if total and covered * 100 < threshold * total:
                lines.append(f"{f.machine.name}: {what} {figure(covered, total)}, under --fail-under {threshold:g}%")
    return lines


# -- the report's diagram, coloured by a run -----------------------------------------


def edge_taken(coverage: Coverage, edge: Edge) -> int:
    """How often the run took a drawn reaction towards the edge's end: a transition's or
    termination's every time it was taken, a custom reaction's only to this target."""
    key = reaction_key(edge.reaction)
    if edge.kind != "custom":
        return coverage.taken[key]
    if edge.target_kind == "final":
        return coverage.ends[(key, "terminate")]
    return coverage.ends[(key, edge.default or edge.target)]


def times(count: int) -> str:
    return f"{count}×"


def with_counts(drawing: MachineDiagram, coverage: Coverage) -> MachineDiagram:
    """The diagram with how often the run took each drawn reaction after its label
    (``EvGo ×3``) and entered each state under its name, for ``sclint report --trace``."""
    covered = coverage.states_covered()
    states = {}
    for usr, node in drawing.states.items():
        entered = coverage.entered[usr]
        said = f"entered {times(entered)}" if entered else "active" if usr in covered else "never entered"
        states[usr] = replace(node, listed=(*node.listed, said))
    edges = [replace(edge, label=f"{edge.label} {times(edge_taken(coverage, edge))}") for edge in drawing.edges]
    return replace(drawing, states=states, edges=edges)


def never_lines(model: Model, machine: Machine, coverage: Coverage | None) -> tuple[str, list[str], list[str]]:
    """(the machine's figures in words, the states never entered, the reactions never
    taken), each line as the report lists it."""
    f = MachineFigures(model, machine, coverage)
    said = (
        f"states entered {figure(len(f.states_entered), len(f.states))}, reactions taken"
        f" {figure(len(f.reactions_taken), len(f.reactions))}, in {plural(f.coverage.records, 'record')} of"
        f" {plural(len(f.coverage.recordings), 'recording')}"
    )
    never_entered = [f"'{s.name}' ({s.location.file}:{s.location.line})" for s in f.states if s not in f.states_entered]
    never_taken = [
        f"{described(model, r)} ({r.location.file}:{r.location.line})"
        for r in f.reactions
        if r not in f.reactions_taken
    ]
    return said, never_entered, never_taken
