"""``sclint model``: the statechart model as JSON."""

from __future__ import annotations

import argparse
import json
import sys

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE
from sclint.cli.inputs import (
    add_input_arguments,
    add_machine_argument,
    analyze_showing_progress,
    chosen_machines,
    print_failures,
    session_of,
)
from sclint.cli.output import write_output


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "model")
    add_machine_argument(parser, "show")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Files that gave no facts are in the model's failures, each also one line: exit 2."""
    session = session_of(args, extra)
    model = analyze_showing_progress(session)
    shown = model.with_machines(m.usr for m in chosen_machines(model, session, args.machine)).to_json()
    if args.output == "-":  # streamed: `sclint model | head` stops it early
        json.dump(shown, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        write_output(args.output, json.dumps(shown, indent=2) + "\n")
    print_failures(model)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN
