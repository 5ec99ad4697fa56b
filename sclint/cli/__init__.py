"""sclint's command line: the only place that reads argv, opens output files and sets exit codes.

One module per command (``sclint/cli/check.py``, ...), each with ``add_arguments(parser)``
and ``run(args, extra) -> exit code``, named in ``COMMANDS``.  A command's module is
imported only when that command runs (as pip's ``commands_dict`` does), so that
``sclint --version``, ``--help`` and a command line naming no command load no module of
sclint's but this one, and each command only what it uses.  What the commands that
analyse code share (their options, the session, the analysis with its progress) is in
``inputs.py``; outputs written whole or not at all in ``output.py``.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import os
import signal
import sys
from typing import NamedTuple, NoReturn

from sclint import UserError, __version__

EXIT_CLEAN = 0
EXIT_FINDINGS = 1
EXIT_FAILURE = 2


class UsageError(UserError):
    """Bad command-line use: reported in one line, exit 2."""


class Terminated(BaseException):
    """SIGTERM, raised where the run is, so that it unwinds as for Ctrl-C: workers
    stopped, temporary files removed, the old output left in place.  A BaseException,
    so that no ``except Exception`` on the way swallows it."""


def raise_terminated(signum, frame):
    raise Terminated


class CommandInfo(NamedTuple):
    """A command: the module that declares and runs it, and its line in ``sclint --help``."""

    module: str
    summary: str


#: The commands, in the order ``sclint --help`` lists them.
COMMANDS = {
    "model": CommandInfo("sclint.cli.model", "print the statechart model as JSON"),
    "table": CommandInfo("sclint.cli.table", "print the transition table and the statistics of each machine"),
    "check": CommandInfo("sclint.cli.check", "report what the rules find"),
    "rules": CommandInfo("sclint.cli.rules", "list the rules"),
    "rule": CommandInfo("sclint.cli.rule", "print a rule's documentation"),
    "path": CommandInfo("sclint.cli.path", "the shortest event sequence that makes a state active"),
    "tests": CommandInfo("sclint.cli.tests", "write a C++ test that takes every reaction the machines can take"),
    "trace": CommandInfo("sclint.cli.trace", "check recordings of running machines against the model; coverage"),
    "diagram": CommandInfo("sclint.cli.diagram", "draw the machines: dot, SVG, PNG, PDF or Mermaid"),
    "export": CommandInfo("sclint.cli.export", "write each machine as PlantUML, SCXML or an XState config"),
    "diff": CommandInfo("sclint.cli.diff", "what changed in the machines since a git revision"),
    "facts": CommandInfo("sclint.cli.facts", "analyse a share of the TUs for a CI matrix; write what it found"),
    "report": CommandInfo("sclint.cli.report", "write an interactive HTML report: diagrams, tables, findings"),
    "lsp": CommandInfo("sclint.cli.lsp", "serve the editor as a language server over stdio (docs/editors.md)"),
}


class HelpFormatter(argparse.HelpFormatter):
    """argparse's, given the terminal's width: argparse makes a formatter for each option
    it adds and would ask shutil for the width, and importing shutil (with zlib, bz2 and
    lzma) costs every start more than the rest of --version."""

    def __init__(self, prog: str) -> None:
        super().__init__(prog, width=terminal_columns() - 2)  # argparse's margin


def terminal_columns() -> int:
    """The terminal's width as ``shutil.get_terminal_size()`` gives it: ``$COLUMNS``,
    else stdout's terminal's, else 80."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns > 0:
        return columns
    if sys.__stdout__ is None:  # no stdout
        return 80
    try:
        return os.get_terminal_size(sys.__stdout__.fileno()).columns or 80
    except (ValueError, OSError):  # not a terminal, or closed
        return 80


class ArgumentParser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message):  # argparse would exit itself; we want one line and exit 2
        raise UsageError(message)


def build_parser(command: str | None = None) -> ArgumentParser:
    """The command line's parser, with ``command`` (of ``COMMANDS``) and its options only,
    from its module.  None: every command's name and help line but none of their options
    (and none of their modules), for ``sclint --help``, ``--version`` and a command line
    naming none."""
    parser = ArgumentParser(prog="sclint", description="Static analyzer for Boost.Statechart state machines.")
    parser.add_argument("--version", action="version", version=f"sclint {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    for name, info in COMMANDS.items():
        if command is None:
            commands.add_parser(name, help=info.summary)
        elif name == command:
            command_module(name).add_arguments(commands.add_parser(name, help=info.summary))
    return parser


def command_module(name: str):
    return importlib.import_module(COMMANDS[name].module)


def parse_arguments(argv: list[str]) -> argparse.Namespace:
    """The options of a command line (without what follows ``--``), read by the parser of
    the command it names."""
    return build_parser(argv[0] if argv and argv[0] in COMMANDS else None).parse_args(argv)


def split_extra_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """Flags after ``--`` go to clang, as with clang-tidy."""
    if "--" in argv:
        at = argv.index("--")
        return argv[:at], argv[at + 1 :]
    return argv, []


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ours, extra = split_extra_args(argv)
    previous = signal.signal(signal.SIGTERM, raise_terminated)  # restored for in-process callers
    try:
        args = parse_arguments(ours)
        args.argv = argv  # for the commands that show how to run them again
        if args.command is None:
            raise UsageError("missing command (try 'sclint --help')")
        if getattr(args, "facts", None) and extra:
            raise UsageError("--facts reads what 'sclint facts' found: give the flags after -- to it")
        return command_module(args.command).run(args, extra)
    except UserError as err:
        print(f"sclint: error: {err}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print("sclint: interrupted", file=sys.stderr)
        return 128 + signal.SIGINT
    except Terminated:
        print("sclint: terminated", file=sys.stderr)
        return 128 + signal.SIGTERM
    except BrokenPipeError:  # `sclint model | head`: the reader has all it wanted
        # stdout is gone: point it at /dev/null so that Python's exit flush stays quiet
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    finally:
        signal.signal(signal.SIGTERM, previous)


#: How many new objects the collector lets a run make between two passes (Python's
#: default is 700): a warm check's start makes many thousands that live until exit, and
#: walking them again and again finds nothing to free.  Garbage is still collected, in
#: fewer passes (bench/RESULTS.md has the figures).
START_COLLECTION_THRESHOLD = 50_000


def entry_point() -> NoReturn:
    """The ``sclint`` script and ``python -m sclint``: main() in a process of its own,
    which may start and end faster than a program that calls main() can let it.  It
    collects garbage less often (START_COLLECTION_THRESHOLD), and a run that completed
    (exit 0 or 1, --help and --version too: every worker joined, every output written
    and closed) ends without freeing its objects one by one, as mypy's does.  An error
    or an interrupt exits as Python does, with its clean-up."""
    gc.set_threshold(START_COLLECTION_THRESHOLD)
    try:
        code: int | str | None = main()
    except SystemExit as exited:  # argparse's end of --help and --version (usage errors: UsageError)
        code = exited.code
    if not isinstance(code, int) or code not in (EXIT_CLEAN, EXIT_FINDINGS):
        sys.exit(code)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BrokenPipeError:  # the reader left before the buffered end of the output: as in main()
        code = 128 + signal.SIGPIPE
    os._exit(code)
