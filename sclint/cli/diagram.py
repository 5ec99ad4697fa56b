"""``sclint diagram``: the machines drawn, as dot, SVG, PNG, PDF or Mermaid; ``--check``
compares the files on disk with what would be written."""

from __future__ import annotations

import argparse
import os
import re
import shlex
import sys
from pathlib import Path

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, EXIT_FINDINGS, UsageError, split_extra_args
from sclint.cli.inputs import (
    add_input_arguments,
    add_machine_argument,
    analyze_for_linting,
    chosen_machines,
    positive_int,
    print_failures,
    session_of,
)
from sclint.cli.output import links_from, read_bytes, write_output
from sclint.graphviz import DotError, GraphvizMissing, run_dot
from sclint.model import Machine, Model
from sclint.reporters.dot import to_dot
from sclint.reporters.mermaid import LAYOUTS, to_mermaid
from sclint.session import Session

#: Diagram formats by the output's extension; Graphviz renders all but dot and Mermaid.
DIAGRAM_FORMATS = {".dot": "dot", ".svg": "svg", ".png": "png", ".pdf": "pdf", ".mmd": "mermaid"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "diagram")
    add_machine_argument(parser, "draw")
    parser.add_argument(
        "-o",
        dest="output",
        metavar="OUT",
        default="-",
        help="output file; its extension picks the format (" + ", ".join(DIAGRAM_FORMATS) + "); "
        "{machine} in it gives one file per machine; - writes dot to stdout (default)",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 when a file on disk differs from what would be written (for pre-commit and CI)",
    )
    parser.add_argument(
        "--group-shared",
        type=positive_int,
        metavar="N",
        help="draw a reaction that N or more states of one region share (same event, same target there) "
        "as one arrow through a junction",
    )
    parser.add_argument(
        "--mermaid-layout",
        choices=LAYOUTS,
        help="the layout a .mmd asks Mermaid for (default: the configuration's mermaid-layout, else dagre); "
        "elk needs a Mermaid with ELK registered (mermaid-cli, an editor's preview), not GitHub's",
    )


#: The one placeholder of diagram -o: each machine's name, giving one file per machine.
PLACEHOLDER = "{machine}"


def check_placeholders(output: str) -> None:
    unknown = sorted(set(re.findall(r"\{[^{}]*\}", output)) - {PLACEHOLDER})
    if unknown:
        raise UsageError(f"-o {output}: unknown placeholder {', '.join(unknown)} (the only one is {PLACEHOLDER})")


def diagram_format(output: str) -> str:
    if output == "-":
        return "dot"
    check_placeholders(output)
    extension = os.path.splitext(output)[1].lower()
    if extension not in DIAGRAM_FORMATS:
        raise UsageError(f"{output}: unknown diagram format '{extension}' (use one of {', '.join(DIAGRAM_FORMATS)})")
    return DIAGRAM_FORMATS[extension]


def machine_file_name(name: str) -> str:
    """A machine's name as a file name part: ``ns::Machine`` -> ``ns_Machine``."""
    return "".join(ch if ch.isalnum() or ch in "_-." else "_" for ch in name.replace("::", "_"))


def machine_file_names(machines) -> dict[str, str]:
    """A file name part for each machine (by USR), distinct even where two machines' names
    give the same one (two programs of one project, each with its ``FSMMotion``): those
    add their source file's stem, and a number if that is not enough."""
    names = {m.usr: machine_file_name(m.name) for m in machines}
    for suffix in (lambda m, n: machine_file_name(Path(m.location.file).stem), lambda m, n: str(n)):
        alike: dict[str, list] = {}
        for machine in machines:
            alike.setdefault(names[machine.usr], []).append(machine)
        for group in (g for g in alike.values() if len(g) > 1):
            for n, machine in enumerate(sorted(group, key=lambda m: m.location), start=1):
                names[machine.usr] += "-" + suffix(machine, n)
    return names


def diagram_outputs(machines: list[Machine], output: str) -> list[tuple[str, list[str]]]:
    """(file, machine USRs) pairs: one file per machine with ``{machine}``, else one for all.
    Machines whose names would give one file get one each, and a line says so."""
    if PLACEHOLDER not in output:
        return [(output, [m.usr for m in machines])]
    names = machine_file_names(machines)
    files = {m.usr: output.replace(PLACEHOLDER, names[m.usr]) for m in machines}
    alike: dict[str, list] = {}
    for machine in machines:
        alike.setdefault(machine_file_name(machine.name), []).append(machine)
    for group in (g for g in alike.values() if len(g) > 1):
        in_order = sorted(group, key=lambda m: m.location)
        told = ", ".join(f"{files[m.usr]} ({m.name} of {m.location.file})" for m in in_order)
        print(f"sclint: {len(group)} machines would share one file name; writing {told}", file=sys.stderr)
    return [(files[m.usr], [m.usr]) for m in machines]


def drawn_machines(model: Model, session: Session, pattern: str | None) -> list[Machine]:
    """The machines to draw (``chosen_machines``); a usage error when there are none."""
    machines = chosen_machines(model, session, pattern)
    if not machines and model.machines:
        paths = ", ".join(session.request.paths)
        known = ", ".join(m.name for m in model.machines.values())
        raise UsageError(f"no machine is in {paths} or included by a source there (machines: {known})")
    if not machines:
        raise UsageError("no state machine found in the input")
    return machines


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Without Graphviz, each drawing is still written as .dot next to where it was asked
    for, and one line says what to install; exit 2 then, as for unparseable files.

    With ``--check`` nothing is written: each file that differs from what would be
    written (or is missing) is named in one line, and the exit code is 1."""
    fmt = diagram_format(args.output)
    if args.check and args.output == "-":
        raise UsageError("--check compares diagram files: name them with -o")
    session = session_of(args, extra)
    model, lint = analyze_for_linting(session)
    findings = lint(model, session.config)  # every finding about a state drawn, wherever it is located
    missing: GraphvizMissing | None = None
    stale: list[str] = []

    def emit(path: str, content: str | bytes) -> None:
        if not args.check:
            write_output(path, content)
        elif read_bytes(path) != (content.encode("utf-8") if isinstance(content, str) else content):
            stale.append(path)

    for path, machines in diagram_outputs(drawn_machines(model, session, args.machine), args.output):
        if fmt == "mermaid":
            layout = args.mermaid_layout or session.config.mermaid_layout
            emit(path, to_mermaid(model, findings, machines=machines, shared_from=args.group_shared, layout=layout))
            continue
        clickable = fmt in ("dot", "svg")  # a PNG's or a PDF's legend does not say "click"
        shared = args.group_shared
        dot_text = to_dot(
            model, findings, machines=machines, link_from=links_from(path), clickable=clickable, shared_from=shared
        )
        if fmt == "dot":
            emit(path, dot_text)
            continue
        try:
            emit(path, run_dot(dot_text, fmt))
        except GraphvizMissing as err:
            if args.check:
                print(f"sclint: error: {err}; cannot compare {path}", file=sys.stderr)
                return EXIT_FAILURE
            missing = err
            write_output(os.path.splitext(path)[0] + ".dot", dot_text)
        except DotError as err:
            print(f"sclint: error: {path}: {err}", file=sys.stderr)
            return EXIT_FAILURE
    if missing:
        print(f"sclint: error: {missing}; wrote the .dot file(s) instead", file=sys.stderr)
    for path in stale:
        exists = os.path.exists(path)
        state, verb = ("differs from the code's diagram", "update") if exists else ("is missing", "create")
        print(f"sclint: {path} {state}; to {verb} it, run: {updating_command(args.argv)}", file=sys.stderr)
    print_failures(model)
    if missing or model.failures:
        return EXIT_FAILURE
    return EXIT_FINDINGS if stale else EXIT_CLEAN


def updating_command(argv: list[str]) -> str:
    """The ``diagram --check`` command line without ``--check`` and the hook's
    ``--tracked``: what writes the files it compares (a pre-commit user never typed the
    command the hook ran)."""
    ours, extra = split_extra_args(argv)
    words = ["sclint", *(word for word in ours if word not in ("--check", "--tracked"))]
    return shlex.join(words + (["--", *extra] if extra else []))
