"""The transition table and the statistics of each machine (``sclint table``).

One row per reaction: machine, source state, event, the timeout that takes it (``after``
a duration, when a timer the state arms delivers the event), kind, target(s), action,
location; the text and markdown tables show the timeout column only when a row has one.
Names follow ``sclint.reporters.names`` (relative to the machine's namespace, states
as paths from the machine: ``Shooting/Focusing``), so that rows stay short and
same-named states in different composites stay apart.  Machines and states are sorted
by name; a state's reactions keep their list order, which is the order Boost tries them
in, and a reaction Boost never uses (a later one to the same event, or one after a
catch-all: SC201) is marked shadowed.
"""

from __future__ import annotations

import csv
import io
import json
from collections import Counter
from dataclasses import dataclass, field

from sclint.findings import SEVERITIES, Finding
from sclint.model import EVENT_BASE_USR, Location, Machine, Model, Reaction, natural_key
from sclint.reporters.names import Namer

FORMATS = ("text", "markdown", "csv", "json")
COLUMNS = ("machine", "state", "event", "timer", "kind", "targets", "action", "location")
HEADINGS = ("Machine", "State", "Event", "Timer", "Kind", "Target", "Action", "Location")
TIMER_COLUMN = COLUMNS.index("timer")

#: Added to the kind of a reaction Boost never uses, so no reader takes it for live.
SHADOWED = "shadowed, SC201"

#: What a custom reaction's react() may do besides transit<>, shown among its targets.
OUTCOMES_BESIDES_TRANSIT = ("defer", "discard", "forward", "terminate")


@dataclass(frozen=True)
class Row:
    """One line of the transition table: a state's reaction to an event."""

    machine: str
    state: str  # path from the machine, e.g. "Shooting/Focusing"
    event: str
    timer: str  # Machine.after: the timeout that takes it; "" when no timer of the state gives it
    kind: str  # one of model.REACTION_KINDS
    targets: tuple[str, ...]  # state paths; "(discard)" etc. for a custom reaction's other outcomes
    action: str
    location: Location
    #: The model's reaction the row shows (for the HTML report, which finds a state's rows by it).
    reaction: Reaction = field(compare=False, repr=False)
    shadowed: bool = False  # Boost never uses the reaction (SC201)

    def cells(self) -> tuple[str, ...]:
        return (
            self.machine,
            self.state,
            self.event,
            self.timer,
            f"{self.kind} ({SHADOWED})" if self.shadowed else self.kind,
            ", ".join(self.targets),
            self.action,
            f"{self.location.file}:{self.location.line}",
        )

    def to_json(self) -> dict:
        """The row without its machine, which the JSON nests it under."""
        return {
            "state": self.state,
            "event": self.event,
            "timer": self.timer or None,
            "kind": self.kind,
            "shadowed": self.shadowed,
            "targets": list(self.targets),
            "action": self.action,
            "location": f"{self.location.file}:{self.location.line}",
        }


def targets(namer: Namer, reaction: Reaction) -> tuple[str, ...]:
    shown = sorted((namer.path(usr) for usr in reaction.targets), key=natural_key)
    if reaction.history:
        shown = [f"{path} ({reaction.history} history)" for path in shown]
    if reaction.kind == "custom":
        shown += [f"({outcome})" for outcome in OUTCOMES_BESIDES_TRANSIT if outcome in reaction.results]
    return tuple(shown)


def machine_rows(model: Model, machine: Machine) -> list[Row]:
    """The machine's reactions: states by path, each state's reactions in list order."""
    namer = Namer(model, machine)
    found = []
    for state in sorted(machine.states.values(), key=lambda s: natural_key(namer.path(s.usr))):
        effective = {id(reaction) for reaction in state.effective_reactions()}
        found += [
            Row(
                machine=machine.name,
                state=namer.path(reaction.state),
                event=namer.name(reaction.event),
                timer=machine.after(reaction.state, reaction.event) or "",
                kind=reaction.kind,
                targets=targets(namer, reaction),
                action=namer.name(reaction.action) if reaction.action else "",
                location=reaction.location,
                reaction=reaction,
                shadowed=id(reaction) not in effective,
            )
            for reaction in sorted(state.reactions, key=lambda r: r.index)
        ]
    return found


def rows(model: Model) -> list[Row]:
    """Every reaction of every machine: machines by name, then as ``machine_rows``."""
    machines = sorted(model.machines.values(), key=lambda m: natural_key(m.name))
    return [row for machine in machines for row in machine_rows(model, machine)]


def depth(machine: Machine, state_usr: str) -> int:
    """1 for an outermost state."""
    return 1 + len(machine.ancestors(state_usr))


def history_pseudo_states(reactions: list[Reaction], machine: Machine) -> set[tuple[str, str]]:
    """(composite, mode) pairs that some reaction, or the composite's own entry (a
    history as inner initial state), enters through its history.

    ``shallow_history< D >`` and ``deep_history< D >`` name the history of D's outer state.
    """
    entries = {(state.usr, mode) for state in machine.states.values() for mode in state.initial_history if mode}
    return entries | {
        (machine.states[target].parent, reaction.history)
        for reaction in reactions
        if reaction.history
        for target in reaction.targets
        if target in machine.states
    }


def severity_counts(findings: list[Finding]) -> dict[str, int]:
    counts = Counter(f.severity for f in findings)
    return {severity: counts[severity] for severity in reversed(SEVERITIES)}


def used_events(reactions: list[Reaction]) -> set[str]:
    """Event types reacted to; the catch-all ``event_base`` is no event type of its own."""
    return {r.event for r in reactions if r.event != EVENT_BASE_USR}


def count_statistics(machines: list[Machine], findings: list[Finding]) -> dict:
    """The counts of one machine, or of several added up (max_depth: the deepest)."""
    states = [s for m in machines for s in m.states.values()]
    reactions = [r for m in machines for r in m.reactions()]
    kinds = Counter(r.kind for r in reactions)
    custom_targets = sum(len(r.targets) for r in reactions if r.kind == "custom")
    composites = [s for s in states if s.is_composite]
    return {
        "states": len(states),
        "leaf_states": len(states) - len(composites),
        "composite_states": len(composites),
        # every region a state can be in: the machine's own and each composite's
        "regions": sum(len(m.initial) for m in machines) + sum(len(s.initial) for s in composites),
        "max_depth": max((depth(m, usr) for m in machines for usr in m.states), default=0),
        "events": len(used_events(reactions)),
        "transitions": kinds["transition"] + custom_targets,
        "transitions_by_kind": {"transition": kinds["transition"], "custom": custom_targets},
        "custom_reactions": kinds["custom"],
        "terminations": kinds["termination"],
        "deferrals": kinds["deferral"],
        "in_state_reactions": kinds["in_state"],
        "history_pseudo_states": sum(len(history_pseudo_states(m.reactions(), m)) for m in machines),
        "findings": severity_counts(findings),
    }


def findings_about(machine: Machine, findings: list[Finding]) -> list[Finding]:
    """Findings whose subject is the machine or one of its states."""
    subjects = {machine.usr, *machine.states}
    return [f for f in findings if f.subject.kind in ("machine", "state") and f.subject.usr in subjects]


def statistics(model: Model, findings: list[Finding]) -> dict:
    """``{"machines": [{"name", "statistics", "rows"}], "total": {...}}``, the JSON shape.

    Events belong to no machine in Boost.Statechart (any machine may react to any event),
    so "events" of a machine counts the event types it reacts to, and only the total says
    how many are defined in the project and how many of those no machine reacts to.
    The total counts every finding, also those about events or about no machine.
    """
    machines = sorted(model.machines.values(), key=lambda m: natural_key(m.name))
    total = count_statistics(machines, findings)
    used = used_events(model.reactions())
    total["events_defined"] = len(model.events)
    total["events_unused"] = len(set(model.events) - used)
    return {
        "machines": [
            {
                "name": machine.name,
                "statistics": count_statistics([machine], findings_about(machine, findings)),
                "rows": [row.to_json() for row in machine_rows(model, machine)],
            }
            for machine in machines
        ],
        "total": total,
    }


#: The statistics as the text and markdown formats list them: (label, key path).
STATISTIC_LINES = (
    ("states", ("states",)),
    ("  leaf", ("leaf_states",)),
    ("  composite", ("composite_states",)),
    ("regions", ("regions",)),
    ("maximum depth", ("max_depth",)),
    ("events reacted to", ("events",)),
    ("  defined", ("events_defined",)),
    ("  unused", ("events_unused",)),
    ("transitions", ("transitions",)),
    ("  transition<>", ("transitions_by_kind", "transition")),
    ("  custom reaction targets", ("transitions_by_kind", "custom")),
    ("custom reactions", ("custom_reactions",)),
    ("terminations", ("terminations",)),
    ("deferrals", ("deferrals",)),
    ("in-state reactions", ("in_state_reactions",)),
    ("history pseudo-states", ("history_pseudo_states",)),
    *((f"{severity}s", ("findings", severity)) for severity in reversed(SEVERITIES)),
)


def statistic_rows(report: dict) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
    """The statistics as a table: one line per statistic, one column per machine and the total.
    A count that does not apply to a single machine is "-"."""
    columns = [m["statistics"] for m in report["machines"]] + [report["total"]]

    def cell(counts: dict, keys: tuple[str, ...]) -> str:
        for key in keys:
            if key not in counts:
                return "-"
            counts = counts[key]
        return str(counts)

    heading = ("Statistic", *(m["name"] for m in report["machines"]), "total")
    return heading, [(label, *(cell(c, keys) for c in columns)) for label, keys in STATISTIC_LINES]


def aligned(heading: tuple[str, ...], lines: list[tuple[str, ...]], numeric_from: int | None = None) -> str:
    """Columns padded to their widest cell; columns from ``numeric_from`` on are right-aligned."""
    widths = [max(len(line[i]) for line in [heading, *lines]) for i in range(len(heading))]

    def join(line, ruler=False):
        cells = []
        for i, (cell, width) in enumerate(zip(line, widths, strict=False)):
            right = numeric_from is not None and i >= numeric_from and not ruler
            cells.append(cell.rjust(width) if right else cell.ljust(width))
        return "  ".join(cells).rstrip()

    ruler = tuple("-" * width for width in widths)
    return "\n".join([join(heading), join(ruler, ruler=True), *(join(line) for line in lines)]) + "\n"


MARKDOWN_SPECIAL = {c: "\\" + c for c in "\\`*_|[]"} | {"<": "&lt;", ">": "&gt;", "&": "&amp;"}


def markdown_table(heading: tuple[str, ...], lines: list[tuple[str, ...]], numeric_from: int | None = None) -> str:
    def escape(cell: str) -> str:
        text = cell.lstrip(" ")
        indent = "&nbsp;" * (len(cell) - len(text))  # markdown would drop the spaces
        return indent + "".join(MARKDOWN_SPECIAL.get(c, c) for c in text)

    def join(line):
        return "| " + " | ".join(escape(cell) for cell in line) + " |"

    rulers = ["---:" if numeric_from is not None and i >= numeric_from else "---" for i in range(len(heading))]
    return "\n".join([join(heading), "| " + " | ".join(rulers) + " |", *(join(line) for line in lines)]) + "\n"


def render(model: Model, findings: list[Finding], format: str = "text") -> str:
    """The table in one of FORMATS.  CSV holds the rows only (one table a file is what
    spreadsheets read); the other formats also hold the statistics."""
    if format == "json":
        return json.dumps(statistics(model, findings), indent=2) + "\n"
    table = [row.cells() for row in rows(model)]
    if format == "csv":
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(COLUMNS)
        writer.writerows(table)
        return out.getvalue()
    layout = {"text": aligned, "markdown": markdown_table}.get(format)
    if layout is None:
        raise ValueError(f"unknown table format {format!r} (one of {', '.join(FORMATS)})")
    heading: tuple[str, ...] = HEADINGS
    if not any(line[TIMER_COLUMN] for line in table):  # a column of blanks says nothing
        heading, table = without(TIMER_COLUMN, heading), [without(TIMER_COLUMN, line) for line in table]
    stats_heading, stats_lines = statistic_rows(statistics(model, findings))
    return layout(heading, table) + "\n" + layout(stats_heading, stats_lines, numeric_from=1)


def without(column: int, line: tuple[str, ...]) -> tuple[str, ...]:
    return line[:column] + line[column + 1 :]
