"""Hover: the machine, state or event whose name is under the cursor, and what the
editor shows of it."""

from __future__ import annotations

import os
import re

from lsprotocol import types

from sclint.lsp.analysis import Snapshot
from sclint.lsp.positions import word_at
from sclint.model import Event, Machine, State
from sclint.replay import Replay
from sclint.reporters import table
from sclint.reporters.names import Namer
from sclint.reporters.path import QUICK_CONFIGURATIONS, how_to_get_here


def short_name(name: str) -> str:
    """``ns::Outer<int>::Inner`` -> ``Inner``: the name a declaration spells."""
    return re.sub(r"<.*>", "", name).rsplit("::", 1)[-1]


def thing_at(snapshot: Snapshot, path: str, text: str, position: types.Position) -> Machine | State | Event | None:
    """The machine, state or event whose name is under the cursor (in ``text``, the
    document's): among those of that name in the model, the one defined right there, else
    one defined in this file, else the first."""
    found = word_at(text, position)
    if found is None:
        return None
    word, column = found
    model = snapshot.model
    things: list[Machine | State | Event] = [*model.machines.values(), *model.states(), *model.events.values()]
    named = [thing for thing in things if short_name(thing.name) == word]

    def rank(thing) -> int:
        at = thing.location
        here = os.path.abspath(at.file) == path
        return 0 if here and at.line == position.line + 1 and at.column == column else 1 if here else 2

    return min(named, key=rank, default=None)


def reactions_markdown(rows: list[table.Row], columns: tuple[str, ...]) -> str:
    """The table's ``columns`` (by ``table.COLUMNS``' names) of ``rows``, as a Markdown
    table headed by the table's own headings; "" for no rows."""
    at = [table.COLUMNS.index(name) for name in columns]
    heading = tuple(table.HEADINGS[i].lower() for i in at)
    cells = [tuple(row.cells()[i] for i in at) for row in rows]
    return table.markdown_table(heading, cells).rstrip() if rows else ""


def hover_markdown(snapshot: Snapshot, thing: Machine | State | Event) -> str:
    """A state: its path in its machine and its reactions; an event: the reactions to
    it; a machine: its kind and size.  Each with its findings.  The reactions are the
    rows ``sclint table`` shows, named as every output names them (reporters/names.py)."""
    model = snapshot.model
    if isinstance(thing, State):
        machine = model.machines[thing.machine]
        parts = [f"**state** `{Namer(model, machine).path(thing.usr)}` of `{machine.name}`"]
        rows = [row for row in table.machine_rows(model, machine) if row.reaction.state == thing.usr]
        parts.append(reactions_markdown(rows, ("event", "kind", "targets", "action")) or "No reactions.")
        parts.append(f"**How to get here:** {how_to_get_here(model, machine, way_to(model, machine, thing))}")
        if snapshot.replay is not None:
            parts.append(f"**In the recorded runs:** {entered_in_runs(snapshot.replay, machine, thing)}")
    elif isinstance(thing, Event):
        parts = [f"**event** `{thing.name}`"]
        rows = [row for row in table.rows(model) if row.reaction.event == thing.usr]
        columns = ("machine", "state", "kind", "targets", "action")
        parts.append(reactions_markdown(rows, columns) or "No state reacts to it.")
    else:
        parts = [f"**state machine** `{thing.name}` ({thing.kind}, {len(thing.states)} states)"]
    about = [f for f in snapshot.findings if f.subject.usr == thing.usr]
    if about:
        parts.append("**Findings**\n\n" + "\n".join(f"- {f.label}: {f.message}" for f in about))
    return "\n\n".join(parts)


def entered_in_runs(replay: Replay, machine: Machine, state: State) -> str:
    """How often the configured recordings entered the state, and what kept some of
    them from counting."""
    coverage = replay.coverage.get(machine.usr)
    recordings = len(coverage.recordings) if coverage else 0
    entered = coverage.entered[state.usr] if coverage else 0
    if entered:
        said = f"entered {'once' if entered == 1 else f'{entered} times'}"
    elif coverage and state.usr in coverage.states_covered():
        said = "active when a recording began, never entered"
    else:
        said = "never entered"
    said += f" in {recordings} recording{'' if recordings == 1 else 's'} of `{machine.name}`"
    if replay.unexplained:
        said += f"; {len(replay.unexplained)} of their steps the model cannot explain (`sclint trace check`)"
    if replay.errors:
        said += f"; {replay.errors[0]}" + (f" (and {len(replay.errors) - 1} more)" if len(replay.errors) > 1 else "")
    return said


def way_to(model, machine: Machine, state: State):
    """The shortest event sequence to ``state``, as ``sclint path`` finds it."""
    from sclint.simulator import Simulator, route

    return route(Simulator(model, machine), state.usr, max_configurations=QUICK_CONFIGURATIONS)


def hover(snapshot: Snapshot, path: str, text: str, position: types.Position) -> types.Hover | None:
    """What the editor shows over the name at ``position`` of ``text`` (the open file's)."""
    thing = thing_at(snapshot, path, text, position)
    if thing is None:
        return None
    return types.Hover(types.MarkupContent(types.MarkupKind.Markdown, hover_markdown(snapshot, thing)))
