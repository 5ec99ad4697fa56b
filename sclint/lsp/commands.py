"""The server's command, ``sclint.diagram``: a machine's diagram as Mermaid text and
SVG, asked for by name or by a position in a document; and the code lens on each
machine that runs it."""

from __future__ import annotations

import os

from lsprotocol import types

from sclint.graphviz import DotError, GraphvizMissing, run_dot
from sclint.lsp.analysis import Snapshot
from sclint.lsp.hover import short_name, thing_at
from sclint.lsp.positions import path_of, range_of
from sclint.model import Machine, State
from sclint.reporters.dot import to_dot
from sclint.reporters.mermaid import to_mermaid

DIAGRAM_COMMAND = "sclint.diagram"


def code_lenses(snapshot: Snapshot, uri: str, path: str) -> list[types.CodeLens]:
    """A "Show diagram" lens on each machine defined in the open file."""
    lenses = []
    for machine in snapshot.model.machines.values():
        if os.path.abspath(machine.location.file) == path:
            argument = {"uri": uri, "machine": machine.name}
            lenses.append(
                types.CodeLens(
                    range=range_of(machine.location, snapshot.text_of(path)),
                    command=types.Command(title="Show diagram", command=DIAGRAM_COMMAND, arguments=[argument]),
                )
            )
    return lenses


def machine_at(snapshot: Snapshot, path: str, position: types.Position) -> Machine | None:
    """The machine of the name under the cursor, else the last one defined above it in this
    file, else the file's first."""
    thing = thing_at(snapshot, path, snapshot.text_of(path), position)
    machines = snapshot.model.machines
    if isinstance(thing, Machine):
        return thing
    if isinstance(thing, State):
        return machines.get(thing.machine)
    here = sorted((m for m in machines.values() if os.path.abspath(m.location.file) == path), key=lambda m: m.location)
    above = [m for m in here if m.location.line <= position.line + 1]
    return above[-1] if above else here[0] if here else None


def diagram_of(snapshot: Snapshot, machine: Machine) -> dict:
    """The machine's diagram as Mermaid text and as SVG (drawn by Graphviz's dot)."""
    model, findings = snapshot.model, snapshot.findings
    drawn = {"machine": machine.name, "mermaid": to_mermaid(model, findings, machines=[machine.usr]), "svg": ""}
    try:
        drawn["svg"] = run_dot(to_dot(model, findings, machines=[machine.usr]), "svg").decode("utf-8")
    except (GraphvizMissing, DotError) as err:
        drawn["error"] = str(err)
    return drawn


def diagram_command(snapshot: Snapshot, arguments: tuple) -> dict | None:
    """``[{"machine": NAME}]`` (qualified or not), or ``[{"uri": ..., "position": {...}}]``
    for the machine under the cursor: its diagram, or None when there is no such machine."""
    argument = arguments[0] if arguments and isinstance(arguments[0], dict) else {}
    machines = snapshot.model.machines.values()
    wanted = argument.get("machine")
    if isinstance(wanted, str):
        machine = next((m for m in machines if wanted in (m.name, short_name(m.name))), None)
    else:
        path = path_of(str(argument.get("uri", "")))
        spot = argument.get("position")
        spot = spot if isinstance(spot, dict) else {}
        position = types.Position(int(spot.get("line", 0)), int(spot.get("character", 0)))
        machine = machine_at(snapshot, path, position) if path else None
    return diagram_of(snapshot, machine) if machine else None
