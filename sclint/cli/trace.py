"""``sclint trace``: recordings of running machines (``sclint/trace.hpp``) against the model.

``sclint trace --cflags`` prints the flag that finds the recorder's header;
``sclint trace check`` replays recordings through the model and reports the steps it
cannot explain (SC601); ``sclint trace coverage`` says what of each machine the
recordings entered and took.  A recording is read as data (``sclint.recording``): JSON,
checked field by field, never evaluated.
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, EXIT_FINDINGS, ArgumentParser, UsageError
from sclint.cli.inputs import (
    add_input_arguments,
    add_machine_argument,
    analyze_showing_progress,
    chosen_machines,
    print_failures,
    session_of,
)
from sclint.cli.output import write_output
from sclint.recording import INCLUDE_FOLDER

if TYPE_CHECKING:
    from sclint.model import Model
    from sclint.replay import Replay

#: A recording's name ends so (docs/trace-format.md's examples); any file whose first
#: character is a JSON object's is taken for one too, since no C++ source starts so.
RECORDING_SUFFIX = ".sctrace"
RECORDINGS_HELP = (
    "RECORDING... are the recordings (a file named *.sctrace, or any file whose first character is '{'); "
    "the other paths are the sources of their machines, as for 'sclint check'"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.usage = "%(prog)s --cflags | check | coverage ..."
    parser.add_argument(
        "--cflags", action="store_true", help="print the compiler flag that finds <sclint/trace.hpp> and exit"
    )
    actions = parser.add_subparsers(dest="action", metavar="ACTION", parser_class=ArgumentParser, prog=parser.prog)
    check = actions.add_parser("check", help="replay recordings through the model; report the steps it cannot explain")
    add_recording_arguments(check, "trace check")
    from sclint.cli.check import FORMATS

    check.add_argument("--format", choices=FORMATS, default="text", help="output format (default: text)")
    check.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")
    coverage = actions.add_parser("coverage", help="the states entered and reactions taken of each machine")
    add_recording_arguments(coverage, "trace coverage")
    add_machine_argument(coverage, "count")
    coverage.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    coverage.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")
    coverage.add_argument(
        "--fail-under",
        type=percent,
        metavar="PERCENT",
        help="exit 1 when a machine's states or reactions covered are under PERCENT",
    )


def add_recording_arguments(parser: argparse.ArgumentParser, command: str) -> None:
    add_input_arguments(parser, command, merge=False)
    parser.usage = "%(prog)s [options] RECORDING... [paths ...] [-- CLANG_FLAGS ...]"
    parser.description = RECORDINGS_HELP


def percent(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a percentage") from None
    if not 0 <= value <= 100:  # also NaN
        raise argparse.ArgumentTypeError(f"must be from 0 to 100, not {text}")
    return value


def run(args: argparse.Namespace, extra: list[str]) -> int:
    if args.cflags:
        if args.action:
            raise UsageError("--cflags is said alone: 'sclint trace --cflags'")
        print(f"-I{INCLUDE_FOLDER}")
        return EXIT_CLEAN
    if args.action is None:
        raise UsageError("say what to do: 'sclint trace --cflags', 'sclint trace check' or 'sclint trace coverage'")
    return check(args, extra) if args.action == "check" else coverage(args, extra)


def is_recording(path: str) -> bool:
    """A recording, not a source or a folder: named ``*.sctrace``, or a file whose first
    character is ``{`` (a JSON line's)."""
    if path.endswith(RECORDING_SUFFIX):
        return True
    try:
        with open(path, "rb") as file:
            return file.read(1) == b"{"
    except OSError:  # a folder, a missing file: a path, which the session says what is wrong with
        return False


def replayed(args: argparse.Namespace, extra: list[str]):
    """(session, model, replay) of the recordings on the command line, against the model
    of its other paths."""
    recordings = [path for path in args.paths if is_recording(path)]
    if not recordings:
        raise UsageError(f"no recording given: name one or more files (*{RECORDING_SUFFIX}) a recorder wrote")
    sources = [path for path in args.paths if not is_recording(path)]
    session = session_of(args, extra, paths=sources)
    model = analyze_showing_progress(session)
    print_failures(model)
    return session, model, replay_recordings(model, recordings)


def replay_recordings(model: Model, recordings: list[str]) -> Replay:
    """The recordings replayed through the model; each error and note said on stderr."""
    from sclint.recording import read_records
    from sclint.replay import replay

    done = replay(model, ((path, read_records(path)) for path in recordings))
    for error in done.errors:
        print(f"sclint: error: {error}", file=sys.stderr)
    for note in done.notes:
        print(f"sclint: note: {note}", file=sys.stderr)
    return done


def note_unexplained(done: Replay) -> None:
    """What coverage leaves out, said where it is shown (``check`` reports each step)."""
    if done.unexplained:
        print(
            f"sclint: note: {len(done.unexplained):,} step{'s' if len(done.unexplained) != 1 else ''} of the"
            " recordings the model cannot explain (sclint trace check says which): coverage counts the steps"
            " it explains",
            file=sys.stderr,
        )


def check(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 2 for a recording that is not one, a machine or a state the model lacks, or
    files that gave no facts; else 1 when a step is unexplained."""
    from sclint.cli.check import render_findings
    from sclint.reporters.trace import check_summary
    from sclint.rules import unexplained_step

    session, model, done = replayed(args, extra)
    findings = session.config.apply(list(unexplained_step.check(done.unexplained)))
    if args.format == "sarif":  # code scanning hears of the recordings that could not be read
        from sclint.reporters import sarif
        from sclint.rules import REGISTRY

        write_output(args.output, sarif.render(model, findings, REGISTRY, problems=tuple(done.errors)))
    else:
        write_output(args.output, render_findings(args.format, model, findings))
    print(check_summary(done, findings), file=sys.stderr)
    if model.failures or done.errors:
        return EXIT_FAILURE
    return EXIT_FINDINGS if findings else EXIT_CLEAN


def coverage(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 2 as ``check`` does; else 1 when --fail-under is not reached."""
    from sclint.reporters import trace

    session, model, done = replayed(args, extra)
    machines = chosen_machines(model, session, args.machine)
    write_output(args.output, trace.render_coverage(model, machines, done, args.format))
    note_unexplained(done)
    if model.failures or done.errors:
        return EXIT_FAILURE
    if args.fail_under is not None:
        under = trace.under(model, machines, done, args.fail_under)
        for line in under:
            print(f"sclint: {line}", file=sys.stderr)
        if under:
            return EXIT_FINDINGS
    return EXIT_CLEAN
