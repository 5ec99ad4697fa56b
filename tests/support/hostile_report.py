"""A report page of a machine whose names, path and finding hold HTML and JSON breakers."""

from __future__ import annotations

from pathlib import Path

from sclint.findings import Finding, Subject
from sclint.graphviz import run_dot
from sclint.model import Location, Machine, Model, Reaction, State
from sclint.reporters import report
from sclint.reporters.dot import dot_of, to_dot

#: What a hostile name or path would need to run script in a page that did not escape it.
HOSTILE = "</script><img src=x onerror=alert(1)>"


def hostile_model() -> tuple[Model, list[Finding]]:
    """A machine whose names, file and finding message hold HTML and JSON breakers (no
    C++ names a class so, but a path or a message may hold anything)."""
    at = Location(f"src/{HOSTILE}/m.cpp", 3, 1)
    machine = Machine("c:@S@M", f"M{HOSTILE}", "sync", at, initial=["c:@S@A"])
    first = State("c:@S@A", f"A{HOSTILE}", machine.usr, machine.usr, at, has_reactions_typedef=True)
    second = State("c:@S@B", 'B"\u2028</style>', machine.usr, machine.usr, at, has_reactions_typedef=True)
    first.reactions = [Reaction(first.usr, "transition", "c:@S@E", at, targets=(second.usr,), action="a<&>")]
    machine.states = {first.usr: first, second.usr: second}
    names = {machine.usr: machine.name, first.usr: first.name, second.usr: second.name, "c:@S@E": f"E{HOSTILE}"}
    finding = Finding("SC102", "x", "note", f"state '{second.name}' {HOSTILE}", at, Subject.of(second))
    return Model(machines={machine.usr: machine}, names=names), [finding]


def hostile_page(folder: Path) -> Path:
    model, findings = hostile_model()
    svgs = {usr: run_dot(to_dot(model, findings, machines=[usr]), "svg").decode() for usr in model.machines}
    page = folder / "hostile.html"
    page.write_text(report.render(model, findings, svgs, legend=run_dot(dot_of([]), "svg").decode()))
    return page
