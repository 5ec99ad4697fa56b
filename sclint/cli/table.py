"""``sclint table``: the transition table and the statistics of each machine."""

from __future__ import annotations

import argparse

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE
from sclint.cli.inputs import (
    add_input_arguments,
    add_machine_argument,
    analyze_for_linting,
    chosen_machines,
    print_failures,
    session_of,
)
from sclint.cli.output import write_output
from sclint.reporters import table


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "table")
    add_machine_argument(parser, "list")
    parser.add_argument("--format", choices=table.FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Informational, so never exit 1; files that gave no facts make the table partial: exit 2."""
    session = session_of(args, extra)
    model, lint = analyze_for_linting(session)
    findings = lint(model, session.config, scope=session.scope)  # counted as `check` reports them
    shown = model.with_machines(m.usr for m in chosen_machines(model, session, args.machine))
    write_output(args.output, table.render(shown, findings, args.format))
    print_failures(model)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN
