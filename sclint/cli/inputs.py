"""What the commands that analyse code share: their options, their session, and the
analysis with its progress bar and notes."""

from __future__ import annotations

import argparse
import fnmatch
import os
import sys
from collections.abc import Callable

from sclint.analyzer.cache import CACHE_ENV, DEFAULT_DIR
from sclint.cli import UsageError
from sclint.model import Machine, Model
from sclint.session import Session, prepare

#: Said under every command that parses code: argparse cannot show what follows ``--``.
CLANG_FLAGS_HELP = (
    "Flags after -- go to clang, after the compile database's or the defaults (-x c++ -std=c++17), "
    "as with clang-tidy: e.g. sclint {command} src/ -- -Iinclude -DNDEBUG"
)


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def positive_seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds") from None
    if not value > 0:  # also NaN
        raise argparse.ArgumentTypeError(f"must be more than 0 seconds, not {text}")
    return value


def comma_list(text: str) -> list[str]:
    return [item.strip() for item in text.split(",") if item.strip()]


def add_input_arguments(parser: argparse.ArgumentParser, command: str, merge: bool = True) -> None:
    """The options of every command that analyses code; ``merge``: also ``--facts``."""
    parser.usage = "%(prog)s [options] [paths ...] [-- CLANG_FLAGS ...]"
    parser.epilog = CLANG_FLAGS_HELP.format(command=command)
    parser.add_argument("paths", nargs="*", help="C++ files or folders (default: every TU of the compile database)")
    parser.add_argument("-p", dest="build_dir", metavar="DIR", help="build folder holding compile_commands.json")
    parser.add_argument(
        "-j",
        "--jobs",
        type=positive_int,
        help="translation units parsed at once (default: the number of CPUs)",
    )
    parser.add_argument(
        "--tu-timeout",
        type=positive_seconds,
        default=300.0,
        metavar="SECONDS",
        help="give up a translation unit after this long (default: 300)",
    )
    parser.add_argument(
        "--no-cache", action="store_true", help="parse everything again; neither read nor write the cache"
    )
    parser.add_argument("--cache-dir", metavar="DIR", help=f"facts cache (default: ${CACHE_ENV} or {DEFAULT_DIR})")
    parser.add_argument(
        "--tracked",
        action="store_true",
        help="in folders named, only the files git tracks (what is staged; the pre-commit hooks pass it)",
    )
    parser.add_argument(
        "--no-pch", action="store_true", help="parse Boost's headers in every translation unit, not once (pch = false)"
    )
    if merge:
        parser.add_argument(
            "--facts",
            nargs="+",
            metavar="FILE",
            help="instead of analysing, merge the files of every 'sclint facts --shard K/N' of a CI matrix",
        )


def add_findings_arguments(parser: argparse.ArgumentParser):
    """The options that choose the findings shown, as ``check`` takes them; the group
    holding --baseline, which ``check`` adds --write-baseline to."""
    parser.add_argument("--select", type=comma_list, metavar="RULES", help="rule ids, id prefixes or names to run")
    parser.add_argument("--ignore", type=comma_list, metavar="RULES", help="rule ids, id prefixes or names not to run")
    baseline = parser.add_mutually_exclusive_group()
    baseline.add_argument(
        "--baseline",
        metavar="SARIF",
        help="report only findings not in this earlier 'sclint check --format sarif' output",
    )
    return baseline


def session_of(args: argparse.Namespace, extra: list[str], paths: list[str] | None = None) -> Session:
    """The session of a command line: its inputs (``paths`` instead of the ones given, when
    set), its analysis options, the configuration file's settings and, for the commands
    that take them, ``--select`` and ``--ignore``."""
    return prepare(
        list(args.paths) if paths is None else paths,
        build_dir=args.build_dir,
        extra_args=extra,
        select=getattr(args, "select", None),
        ignore=getattr(args, "ignore", None),
        jobs=args.jobs,
        tu_timeout=args.tu_timeout,
        tracked_only=getattr(args, "tracked", False),
        cache=not args.no_cache,
        cache_dir=args.cache_dir,
        facts=getattr(args, "facts", None) or [],
        precompile=not args.no_pch,
    )


def baseline_of(args: argparse.Namespace):
    """The fingerprints --baseline names, read before the analysis (a bad file fails
    fast); None without --baseline, and then the baseline's module, with the hashlib
    that fingerprints need (OpenSSL), is not loaded."""
    if not getattr(args, "baseline", None):
        return None
    from sclint.baseline import load_baseline

    return load_baseline(args.baseline)


def analyze_showing_progress(session: Session, notes: bool = True) -> Model:
    """The session's model, with a progress bar on stderr when it is a terminal (nothing
    otherwise, so that CI logs and pre-commit output stay clean).  A run in which no
    translation unit gave facts says so, lest "no findings in 0 files" read as a clean
    result.  ``notes``: first print the includer notes (the caller did, when False)."""
    from sclint.analyzer import analyze

    if notes:
        print_includer_notes(session)
    model = analyze_with_progress_bar(session) if sys.stderr.isatty() else analyze(session.request)
    print_outside_database_notes(model)
    if model.failures and not model.files:
        units = f"{len(model.failures)} translation unit" + ("" if len(model.failures) == 1 else "s")
        print(
            f"sclint: error: nothing was analysed: none of the {units} gave facts (each is named below)",
            file=sys.stderr,
        )
    return model


def analyze_for_linting(session: Session, notes: bool = True) -> tuple[Model, Callable]:
    """(model, lint): the model as analyze_showing_progress() gives it, and lint(), which
    the caller applies to it next, imported while the translation units parse."""
    session.request.while_parsing = import_linting
    model = analyze_showing_progress(session, notes)
    from sclint.lint import lint

    return model, lint


def import_linting() -> None:
    """Import the rules and networkx, which lint() needs and which take a good share of
    a start's CPU (networkx above all): done while the first translation units parse,
    that time is not waited for.  A configuration that turns off every graph rule still
    pays networkx's import then, where nobody waits for it."""
    import networkx  # noqa: F401

    import sclint.lint  # noqa: F401


def print_includer_notes(session: Session) -> None:
    """One note on stderr for each named header analysed through the sources that include it."""
    from sclint.analyzer import display_path, headers_through_includers

    for header, (sources, folders) in headers_through_includers(session.request).items():
        here = os.getcwd()
        flags = "".join(f" -I {display_path(folder, here)}" for folder in folders)
        print(
            f"sclint: note: {display_path(header, here)}: no compile database, so analysed through the sources "
            f"that include it{' with' + flags if flags else ''}: {', '.join(display_path(s, here) for s in sources)}",
            file=sys.stderr,
        )


def print_outside_database_notes(model: Model) -> None:
    """One note on stderr for each named header that no unit of the database includes."""
    from sclint.reporters.text import outside_database_notes

    for line in outside_database_notes(model):
        print(line, file=sys.stderr)


def analyze_with_progress_bar(session: Session) -> Model:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from sclint.analyzer import analyze

    columns = (TextColumn("analysing"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("analysing", total=None)
        return analyze(session.request, progress=lambda done, total: bar.update(task, completed=done, total=total))


def print_failures(model: Model) -> None:
    """One line on stderr for each translation unit that gave no facts."""
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)


def add_machine_argument(parser: argparse.ArgumentParser, verb: str) -> None:
    parser.add_argument(
        "--machine",
        metavar="NAME",
        help=f"{verb} only the machines of this name, qualified or not; a glob ('Cam*', 'robot::*')",
    )


def chosen_machines(model: Model, session: Session, pattern: str | None) -> list[Machine]:
    """The machines a command shows: those ``--machine`` names (a glob matched against
    the qualified and the unqualified name), and of those, when paths narrow the report
    (a compile database's model, paths given), the ones with the machine class or a
    state in a named file or folder, or seen by a named source (``sclint diagram src/``
    with the machine in headers of ``include/``).  A pattern that matches no machine is a usage
    error naming the machines there are."""
    machines = list(model.machines.values())
    if pattern:
        machines = [m for m in machines if matches_name(m.name, pattern)]
        if not machines:
            known = ", ".join(m.name for m in model.machines.values()) or "none"
            raise UsageError(f"no machine named '{pattern}' (machines: {known})")
    if session.scope is not None:
        machines = [
            m
            for m in machines
            if any(session.in_scope(at.file) for at in parts_of(m)) or any(map(session.in_scope, m.units))
        ]
    return machines


def matches_name(name: str, pattern: str) -> bool:
    return any(fnmatch.fnmatchcase(candidate, pattern) for candidate in (name, name.rpartition("::")[2]))


def parts_of(machine: Machine):
    """Where a machine is written: its class and each of its states."""
    yield machine.location
    for state in machine.states.values():
        yield state.location
