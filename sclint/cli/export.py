"""``sclint export``: each machine in a format other tools read: PlantUML, SCXML, XState."""

from __future__ import annotations

import argparse
import os

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, UsageError
from sclint.cli.diagram import PLACEHOLDER, check_placeholders, diagram_outputs, drawn_machines
from sclint.cli.inputs import add_input_arguments, add_machine_argument, analyze_for_linting, print_failures, session_of
from sclint.cli.output import links_from, write_output

#: The formats, and the extension each one's files usually have.
FORMATS = {"plantuml": ".puml", "scxml": ".scxml", "xstate": ".json"}
#: The format an output's extension picks when --format is not given.
EXTENSIONS = {".puml": "plantuml", ".plantuml": "plantuml", ".scxml": "scxml", ".json": "xstate"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "export")
    parser.add_argument(
        "--format",
        choices=list(FORMATS),
        help="plantuml (a state diagram), scxml (W3C State Chart XML) or xstate (an XState v5 machine config); "
        "default: by the extension of -o (" + ", ".join(f"{e} {f}" for e, f in EXTENSIONS.items()) + ")",
    )
    add_machine_argument(parser, "export")
    parser.add_argument(
        "-o",
        dest="output",
        metavar="OUT",
        default="-",
        help=f"output file; {PLACEHOLDER} in it gives one file per machine (e.g. 'docs/{PLACEHOLDER}.puml'); "
        "- writes one machine to stdout (default)",
    )
    parser.add_argument(
        "--findings",
        action="store_true",
        help="also show what the rules find: PlantUML colours the states and adds notes, "
        "SCXML adds comments, XState adds them to meta",
    )


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """One machine a file: an SCXML document and an XState config hold one machine, so
    several machines need ``{machine}`` in ``-o`` (or ``--machine``)."""
    check_placeholders(args.output)
    fmt = args.format or EXTENSIONS.get(os.path.splitext(args.output)[1].lower())
    if fmt is None:
        where = "stdout" if args.output == "-" else f"'{os.path.splitext(args.output)[1]}' files"
        raise UsageError(f"--format says what to write to {where}: plantuml, scxml or xstate")
    session = session_of(args, extra)
    model, lint = analyze_for_linting(session)
    outputs = diagram_outputs(drawn_machines(model, session, args.machine), args.output)
    if len(outputs) == 1 and len(outputs[0][1]) > 1:
        names = ", ".join(model.machines[usr].name for usr in outputs[0][1])
        where = "stdout" if args.output == "-" else args.output
        raise UsageError(
            f"{len(outputs[0][1])} machines ({names}) cannot share {where}: choose one with --machine, "
            f"or write one file each with -o 'DIR/{PLACEHOLDER}{FORMATS[fmt]}'"
        )
    findings = lint(model, session.config) if args.findings else None
    for path, (machine,) in outputs:
        write_output(path, exported(model, machine, findings, fmt, path))
    print_failures(model)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN


def exported(model, machine: str, findings, fmt: str, path: str) -> str:
    if fmt == "plantuml":
        from sclint.reporters.plantuml import to_plantuml

        return to_plantuml(model, machine, findings, link_from=links_from(path))
    if fmt == "scxml":
        from sclint.reporters.scxml import to_scxml

        return to_scxml(model, machine, findings)
    from sclint.reporters.xstate import to_xstate

    return to_xstate(model, machine, findings)
