"""``sclint tests``: a C++ test that takes each machine through every reaction it can take."""

from __future__ import annotations

import argparse
import os
import sys

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, UsageError
from sclint.cli.inputs import (
    add_input_arguments,
    add_machine_argument,
    analyze_showing_progress,
    chosen_machines,
    print_failures,
    session_of,
)
from sclint.cli.output import write_output
from sclint.model import Machine
from sclint.reporters import cpp_test

#: Why an asynchronous machine gets no test.
ASYNC = (
    "an asynchronous_state_machine lives inside its fifo_scheduler, which gives no way to read its "
    "states from outside (state_cast needs the machine)"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "tests")
    add_machine_argument(parser, "test")
    parser.add_argument(
        "--framework", choices=cpp_test.FRAMEWORKS, required=True, help="GoogleTest, Boost.Test or plain checks"
    )
    parser.add_argument("-o", dest="output", metavar="FILE", required=True, help="the C++ test to write")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 0 when the test was written; 2 for a usage error, a machine that cannot be
    tested, or files that gave no facts (no test is written from part of a project)."""
    from sclint.simulator import Simulator
    from sclint.tour import tour

    session = session_of(args, extra)
    model = analyze_showing_progress(session)
    print_failures(model)
    if model.failures:
        print("sclint: no test written: a file that gave no facts may hold part of a machine", file=sys.stderr)
        return EXIT_FAILURE
    machines = chosen_machines(model, session, args.machine)
    driven: list[Machine] = [m for m in machines if m.kind != "async"]
    skipped = [(m, ASYNC) for m in machines if m.kind == "async"]
    if not driven:
        if skipped:
            raise UsageError(f"machine '{skipped[0][0].name}' cannot be tested: {ASYNC}")
        raise UsageError("no machine to test in the files given")
    tours = [tour(Simulator(model, machine)) for machine in driven]
    folder = os.path.dirname(os.path.abspath(args.output)) if args.output != "-" else os.getcwd()
    includes = [(file, include_spelling(file, folder)) for file in cpp_test.files_to_include(model, driven)]
    write_output(args.output, cpp_test.render(model, tours, args.framework, includes, skipped))
    for machine, why in skipped:
        print(f"sclint: {machine.name}: not tested: {why}", file=sys.stderr)
    return EXIT_CLEAN


def include_spelling(file: str, folder: str) -> str:
    """How the test includes ``file``: relative to the test's folder (``#include "..."``
    looks there first), so that it builds wherever the project is."""
    return os.path.relpath(os.path.abspath(file), folder).replace(os.sep, "/")
