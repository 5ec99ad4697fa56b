"""sclint's command line: the only place that reads argv, opens output files and sets exit codes."""

from __future__ import annotations

import argparse
import contextlib
import gc
import importlib
import json
import os
import re
import shlex
import signal
import sys
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

# Only what building the parser and reporting errors need: each function imports what it
# runs (the analyzer, the configuration, networkx, libclang, the reporters), so that
# `sclint --version`, `--help` and `rules` load none of sclint's own modules but this
# one, and a warm `check` only those it uses.
from sclint import UserError, __version__

if TYPE_CHECKING:
    from sclint.analyzer import Request
    from sclint.config import Config
    from sclint.diff import Side
    from sclint.model import Model

EXIT_CLEAN = 0
EXIT_FINDINGS = 1
EXIT_FAILURE = 2


class UsageError(UserError):
    """Bad command-line use: reported in one line, exit 2."""


class OutputError(UserError):
    """An output file that cannot be written (a full disk, a folder in the way): one line, exit 2."""


class Terminated(BaseException):
    """SIGTERM, raised where the run is, so that it unwinds as for Ctrl-C: workers
    stopped, temporary files removed, the old output left in place.  A BaseException,
    so that no ``except Exception`` on the way swallows it."""


def raise_terminated(signum, frame):
    raise Terminated


class HelpFormatter(argparse.HelpFormatter):
    """argparse's, given the terminal's width: argparse makes a formatter for each option
    it adds and would ask shutil for the width, and importing shutil (with zlib, bz2 and
    lzma) is 2.5 ms of every start."""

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
    try:
        return os.get_terminal_size(sys.__stdout__.fileno()).columns or 80
    except (AttributeError, ValueError, OSError):  # no stdout, or not a terminal
        return 80


class ArgumentParser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, formatter_class=HelpFormatter, **kwargs)

    def error(self, message):  # argparse would exit itself; we want one line and exit 2
        raise UsageError(message)


def write_output(path: str, text: str | bytes) -> None:
    """Write a whole file or none: a temporary file beside it, renamed over it at the end,
    so an interrupted run leaves the old file (or no file), never half of one.
    ``-`` writes to stdout."""
    if path == "-":
        if isinstance(text, bytes):
            sys.stdout.buffer.write(text)
        else:
            sys.stdout.write(text)
        return
    folder = os.path.dirname(os.path.abspath(path))
    # named before it exists (not mkstemp), so that an interrupt at any point knows what to remove
    tmp = os.path.join(folder, f".{os.path.basename(path)}.{os.urandom(6).hex()}.tmp")
    try:
        os.makedirs(folder, exist_ok=True)
        with open(tmp, "xb") as out:
            out.write(text.encode("utf-8") if isinstance(text, str) else text)
        os.chmod(tmp, existing_mode(path))  # a replaced file keeps its mode
        os.replace(tmp, path)
    except BaseException as err:  # a full disk, or SIGINT/SIGTERM (after the rename, nothing to remove)
        with contextlib.suppress(OSError):  # not there: renamed already, or never made
            os.unlink(tmp)
        if isinstance(err, OSError):
            raise OutputError(f"cannot write {path}: {err.strerror or err}") from None
        raise


def existing_mode(path: str) -> int:
    try:
        return os.stat(path).st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


#: The facts cache's environment variable and folder, as cache.py reads them (named here
#: so that building the parser imports no analyzer: tests/test_startup.py holds them equal).
CACHE_ENV = "SCLINT_CACHE_DIR"
CACHE_DEFAULT = ".sclint_cache"

#: Said under every command that parses code: argparse cannot show what follows ``--``.
CLANG_FLAGS_HELP = (
    "Flags after -- go to clang, after the compile database's or the defaults (-x c++ -std=c++17), "
    "as with clang-tidy: e.g. sclint {command} src/ -- -Iinclude -DNDEBUG"
)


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
        type=float,
        default=300.0,
        metavar="SECONDS",
        help="give up a translation unit after this long (default: 300)",
    )
    parser.add_argument(
        "--no-cache", action="store_true", help="parse everything again; neither read nor write the cache"
    )
    parser.add_argument("--cache-dir", metavar="DIR", help=f"facts cache (default: ${CACHE_ENV} or {CACHE_DEFAULT})")
    if merge:
        parser.add_argument(
            "--facts",
            nargs="+",
            metavar="FILE",
            help="instead of analysing, merge the files of every 'sclint facts --shard K/N' of a CI matrix",
        )


def build_parser(command: str | None = None) -> ArgumentParser:
    """The command line's parser, with ``command`` (of ``COMMANDS``) and its options only:
    the options of all ten cost a start 25 ms of argparse and gettext, and each command's
    own parser half a millisecond.  None: every command's name and help line but none of
    their options, for ``sclint --help``, ``--version`` and a command line naming none."""
    parser = ArgumentParser(prog="sclint", description="Static analyzer for Boost.Statechart state machines.")
    parser.add_argument("--version", action="version", version=f"sclint {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    for name, (summary, add_arguments, _) in COMMANDS.items():
        if command is None:
            commands.add_parser(name, help=summary)
        elif name == command:
            add_arguments(commands.add_parser(name, help=summary))
    return parser


def parse_arguments(argv: list[str]) -> argparse.Namespace:
    """The options of a command line (without what follows ``--``), read by the parser of
    the command it names."""
    return build_parser(argv[0] if argv and argv[0] in COMMANDS else None).parse_args(argv)


def add_model_arguments(model: argparse.ArgumentParser) -> None:
    add_input_arguments(model, "model")
    model.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def add_facts_arguments(facts: argparse.ArgumentParser) -> None:
    add_input_arguments(facts, "facts", merge=False)
    facts.add_argument("--shard", type=shard_spec, metavar="K/N", help="analyse the K-th of N shares (default: all)")
    facts.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def add_lsp_arguments(lsp: argparse.ArgumentParser) -> None:
    lsp.add_argument("--stdio", action="store_true", help="accepted for the clients that pass it: stdio is the default")


def shard_spec(text: str) -> tuple[int, int]:
    from sclint.analyzer.shards import MAX_SHARDS

    match = re.fullmatch(r"(\d{1,9})/(\d{1,9})", text)
    if not match or not 1 <= int(match[1]) <= int(match[2]):
        raise argparse.ArgumentTypeError(f"'{text}' is not K/N with 1 <= K <= N, e.g. 2/3")
    if int(match[2]) > MAX_SHARDS:
        raise argparse.ArgumentTypeError(f"{match[2]} shards are more than the {MAX_SHARDS:,} sclint shares out")
    return int(match[1]), int(match[2])


def split_extra_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """Flags after ``--`` go to clang, as with clang-tidy."""
    if "--" in argv:
        at = argv.index("--")
        return argv[:at], argv[at + 1 :]
    return argv, []


def analyze_showing_progress(request: Request, notes: bool = True):
    """analyze(), with a progress bar on stderr when it is a terminal (nothing otherwise,
    so that CI logs and pre-commit output stay clean).  A run in which no translation
    unit gave facts says so, lest "no findings in 0 files" read as a clean result.
    ``notes``: first print the includer notes (the caller did, when False)."""
    if notes:
        print_includer_notes(request)
    from sclint.analyzer import analyze

    model = analyze_with_progress_bar(request) if sys.stderr.isatty() else analyze(request)
    if model.failures and not model.files:
        units = f"{len(model.failures)} translation unit" + ("" if len(model.failures) == 1 else "s")
        print(
            f"sclint: error: nothing was analysed: none of the {units} gave facts (each is named below)",
            file=sys.stderr,
        )
    return model


def analyze_for_linting(request: Request, notes: bool = True):
    """(model, lint): the model as analyze_showing_progress() gives it, and lint(), which
    the caller applies to it next, imported while the translation units parse."""
    request.while_parsing = import_linting
    model = analyze_showing_progress(request, notes)
    from sclint.lint import lint

    return model, lint


def import_linting() -> None:
    """Import the rules and networkx, which lint() needs and which take 0.15 s of a
    start's CPU (networkx alone): done while the first translation units parse, that
    time is not waited for.  A configuration that turns off every graph rule still
    pays networkx's import then, where nobody waits for it."""
    import networkx  # noqa: F401

    import sclint.lint  # noqa: F401


def print_includer_notes(request: Request) -> None:
    """One note on stderr for each named header analysed through the sources that include it."""
    from sclint.analyzer import display_path, headers_through_includers

    for header, (sources, folders) in headers_through_includers(request).items():
        here = os.getcwd()
        flags = "".join(f" -I {display_path(folder, here)}" for folder in folders)
        print(
            f"sclint: note: {display_path(header, here)}: no compile database, so analysed through the sources "
            f"that include it{' with' + flags if flags else ''}: {', '.join(display_path(s, here) for s in sources)}",
            file=sys.stderr,
        )


def analyze_with_progress_bar(request: Request):
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from sclint.analyzer import analyze

    columns = (TextColumn("analysing"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("analysing", total=None)
        return analyze(request, progress=lambda done, total: bar.update(task, completed=done, total=total))


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def request_from(args, extra: list[str]) -> Request:
    from sclint.analyzer import Request
    from sclint.analyzer.cache import default_dir as default_cache_dir

    cache = None if args.no_cache else Path(args.cache_dir) if args.cache_dir else default_cache_dir()
    return Request(
        paths=list(args.paths),
        build_dir=args.build_dir,
        extra_args=extra,
        jobs=args.jobs,
        tu_timeout=args.tu_timeout,
        cache_dir=cache,
        facts=getattr(args, "facts", None) or [],
    )


def run_model(args, extra) -> int:
    """Files that gave no facts are in the model's failures, each also one line: exit 2."""
    model = analyze_showing_progress(request_from(args, extra))
    if args.output == "-":  # streamed: `sclint model | head` stops it early
        json.dump(model.to_json(), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        write_output(args.output, json.dumps(model.to_json(), indent=2) + "\n")
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN


#: The table reporter's FORMATS, named here so that building the parser imports no
#: reporter (tests/test_startup.py holds the two equal).
TABLE_FORMATS = ("text", "markdown", "csv", "json")


def add_table_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "table")
    parser.add_argument("--format", choices=TABLE_FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run_table(args, extra) -> int:
    """Informational, so never exit 1; files that gave no facts make the table partial: exit 2."""
    from sclint.reporters import table

    model, lint = analyze_for_linting(request_from(args, extra))
    findings = lint(model, file_config(args.paths))  # counted as `check` reports them
    write_output(args.output, table.render(model, findings, args.format))
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN


CHECK_FORMATS = ("text", "json", "sarif", "github", "gitlab")


def comma_list(text: str) -> list[str]:
    return [item.strip() for item in text.split(",") if item.strip()]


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


def add_check_arguments(check: argparse.ArgumentParser) -> None:
    from sclint.findings import SEVERITIES

    add_input_arguments(check, "check")
    check.add_argument("--format", choices=CHECK_FORMATS, default="text", help="output format (default: text)")
    check.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")
    check.add_argument(
        "--fail-on", choices=SEVERITIES, default="warning", help="exit 1 on findings this severe (default: warning)"
    )
    check.add_argument("--exit-zero", action="store_true", help="exit 0 even when there are findings")
    check.add_argument("-v", "--verbose", action="store_true", help="also list what sclint could not resolve")
    baseline = add_findings_arguments(check)
    baseline.add_argument(
        "--write-baseline",
        metavar="SARIF",
        help="record today's findings as the baseline for --baseline and exit 0 (2 when a file could not be analysed)",
    )


def add_rules_arguments(rules: argparse.ArgumentParser) -> None:
    rules.add_argument("--markdown", action="store_true", help="print the rules reference (docs/rules.md)")
    rules.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def add_rule_arguments(rule: argparse.ArgumentParser) -> None:
    rule.add_argument(
        "key", metavar="ID|NAME", help="a rule's id (SC101) or name (unreachable-state), as 'sclint rules' lists them"
    )


def file_config(paths: list[str]) -> Config:
    """The configuration file's settings for these inputs (the defaults without one)."""
    from sclint.config import Config, find_config, load_config

    found = find_config(paths)
    return load_config(found) if found else Config()


def check_config(args, extra: list[str]) -> tuple[Config, Request]:
    """The configuration file's settings with the command line's on top, and what to analyse."""
    from sclint.config import check_selectors

    config = file_config(args.paths)
    if args.select is not None:
        config.select = check_selectors(args.select, "--select")
    if args.ignore is not None:
        config.ignore = check_selectors(args.ignore, "--ignore")
    return config, analysis_request(args, extra, config)


def analysis_request(args, extra: list[str], config: Config) -> Request:
    """What to analyse, with the configuration's flags, database and exclusions."""
    from sclint.analyzer import plan

    request = request_from(args, config.extra_args + extra)  # the command line's flags last, so they win
    request.build_dir = args.build_dir or config.compile_commands
    if config.exclude and not request.facts:  # the shards' files are of the TUs left
        request.exclude = config.excluded
        if not plan(request):
            raise UsageError(f"every input is excluded by {config.path}")
    return request


def run_facts(args, extra) -> int:
    """Exit 0 once the file is written, with the TUs that gave no facts in it: those are
    ``check --facts``'s to report, as one run reports them (exit 2)."""
    from sclint.analyzer.shards import analyse_shard, shard_document
    from sclint.model import Failure

    shard = args.shard or (1, 1)
    analysis, owned = analyse_shard(analysis_request(args, extra, file_config(args.paths)), shard)
    write_output(args.output, shard_document(analysis, owned, shard))
    failed = sum(isinstance(analysis.results[n], Failure) for n in owned)
    skipped = len(analysis.screening.skipped) if analysis.screening else 0
    cached = len(analysis.from_cache)
    print(
        f"sclint: shard {shard[0]}/{shard[1]}: {len(owned)} of {len(analysis.commands)} translation units: "
        f"{len(owned) - cached - skipped - failed} parsed, {cached} from the cache, {skipped} skipped by the "
        f"pre-filter, {failed} gave no facts",
        file=sys.stderr,
    )
    return EXIT_CLEAN


def render_findings(output_format: str, model, findings) -> str:
    # imported when asked for, so that one format's module cannot break the others
    return importlib.import_module(f"sclint.reporters.{output_format}").render(model, findings)


def run_check(args, extra) -> int:
    """Exit 2 when some file gave no facts, else 1 when a finding reaches --fail-on
    (never with --write-baseline)."""
    from sclint.findings import SEVERITIES
    from sclint.reporters.text import summary as findings_summary

    if args.write_baseline:  # recording is not checking: today's findings are the baseline, not a failure
        if args.output != "-" or args.format != "text":
            raise UsageError("--write-baseline writes SARIF to its own file: leave out -o and --format")
        args.output, args.format, args.exit_zero = args.write_baseline, "sarif", True
    config, request = check_config(args, extra)
    model, findings, verbose = checked(request, config, baseline_of(args))
    write_output(args.output, render_findings(args.format, model, findings))
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    if args.verbose:
        for line in verbose:
            print(line, file=sys.stderr)
    print(findings_summary(model, findings), file=sys.stderr)
    if model.failures:
        return EXIT_FAILURE
    threshold = SEVERITIES.index(args.fail_on)
    failing = any(SEVERITIES.index(f.severity) >= threshold for f in findings)
    return EXIT_FINDINGS if failing and not args.exit_zero else EXIT_CLEAN


def baseline_of(args):
    """The fingerprints --baseline names, read before the analysis (a bad file fails
    fast); None without --baseline, and then the baseline's module, with the hashlib
    that fingerprints need (OpenSSL, 3 ms), is not loaded."""
    if not args.baseline:
        return None
    from sclint.baseline import load_baseline

    return load_baseline(args.baseline)


#: What ``check -v`` says first when nothing was analysed because no input changed.
REUSED = "sclint: findings reused from the previous run: no file, flag, setting or rule changed since"


def checked(request: Request, config: Config, baseline) -> tuple[Model, list, list[str]]:
    """The model, the findings and what ``-v`` says of a check: those of the previous
    run when no input changed since (``sclint.memo``: the model then holds only what
    the formats show of it, its translation units and clang's diagnostics), else
    analysed and linted now, and remembered for the next run."""
    from sclint.analyzer import in_scope, plan, report_scope
    from sclint.memo import FindingsMemo, Report
    from sclint.model import Model

    scope = report_scope(request)  # the model may be the whole database's; report on the paths given
    print_includer_notes(request)
    # the shards' facts files are no input the memo stamps: their findings are made anew
    remembers = request.cache_dir and not request.facts
    memo = FindingsMemo(request.cache_dir, plan(request), config, scope, baseline) if remembers else None
    reused = memo.get() if memo else None
    if reused is not None:
        return Model(files=reused.files, diagnostics=reused.diagnostics), reused.findings, [REUSED, *reused.verbose]

    model, lint = analyze_for_linting(request, notes=False)
    findings = lint(model, config, in_scope=lambda path: in_scope(path, scope), baseline=baseline)
    verbose = verbose_lines(model, scope)
    if memo and not model.failures:  # a TU that gave no facts is tried again next time
        memo.put(Report(findings, model.files, model.diagnostics, verbose), model.inputs)
    return model, findings, verbose


def verbose_lines(model, scope: list[str] | None) -> list[str]:
    """What ``check -v`` prints on stderr: what sclint could not resolve or did not
    parse, its notes on the parse (each once, with how many translation units it
    concerns) and every error clang reported in a project file, also those SC001 sums up."""
    from sclint.analyzer import in_scope
    from sclint.model import project_errors

    lines = []
    for machine in model.machines.values():
        if not machine.states:
            at = machine.location
            why = "no state sclint saw has it as context"
            lines.append(f"sclint: unresolved: {at.file}:{at.line}: machine '{machine.name}': {why}")
    for unplaced in model.unplaced:
        at = unplaced.location
        where = f"{at.file}:{at.line}: state '{unplaced.name}'"
        lines.append(f"sclint: unresolved: {where} is in no machine: {unplaced.reason}")
    for state in model.states():
        for reason in state.unresolved:
            at = state.location
            lines.append(f"sclint: unresolved: {at.file}:{at.line}: state '{state.name}': {reason}")
    if model.skipped:
        lines.append(
            f"sclint: skipped {len(model.skipped)} of {len(model.files)} translation units: "
            "no file they include names Boost.Statechart or a class of the others' machines"
        )
    for file, why in model.in_doubt:
        lines.append(f"sclint: parsed {file}, though it may not use Boost.Statechart: {why}")
    notes: dict[str, list[str]] = {}
    for diagnostic in model.diagnostics:
        if diagnostic.severity == "note" and in_scope(diagnostic.file, scope):
            notes.setdefault(diagnostic.message, []).append(diagnostic.file)
    for message, files in notes.items():
        where = files[0] if len(files) == 1 else f"{len(files)} translation units"
        lines.append(f"sclint: note: {where}: {message}")
    for error in project_errors(model.diagnostics):
        if in_scope(error.file, scope):
            at = f"{error.file}:{error.line}:{error.column}"
            lines.append(f"sclint: clang: {at}: {error.severity}: {error.message}")
    return lines


def run_rules(args, extra) -> int:
    from sclint.docs import reference_markdown
    from sclint.rules import REGISTRY

    if args.markdown:
        text = reference_markdown(REGISTRY)
    else:
        width = max(len(r.name) for r in REGISTRY)
        text = "".join(f"{r.id}  {r.name:<{width}}  {r.severity:<7}  {r.summary}\n" for r in REGISTRY)
    write_output(args.output, text)
    return EXIT_CLEAN


def run_rule(args, extra) -> int:
    from sclint.docs import rule_markdown
    from sclint.rules import find_rule

    found = find_rule(args.key)
    if found is None:
        raise UsageError(f"no rule {args.key!r} (try 'sclint rules')")
    sys.stdout.write(rule_markdown(found))
    return EXIT_CLEAN


#: Diagram formats by the output's extension; Graphviz renders all but dot and Mermaid.
DIAGRAM_FORMATS = {".dot": "dot", ".svg": "svg", ".png": "png", ".pdf": "pdf", ".mmd": "mermaid"}


def add_diagram_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "diagram")
    parser.add_argument("--machine", metavar="NAME", help="draw only this machine (qualified or unqualified name)")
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


#: The one placeholder of diagram -o: each machine's name, giving one file per machine.
PLACEHOLDER = "{machine}"


def diagram_format(output: str) -> str:
    if output == "-":
        return "dot"
    unknown = sorted(set(re.findall(r"\{[^{}]*\}", output)) - {PLACEHOLDER})
    if unknown:
        raise UsageError(f"-o {output}: unknown placeholder {', '.join(unknown)} (the only one is {PLACEHOLDER})")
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


def diagram_outputs(model, output: str, wanted: str | None) -> list[tuple[str, list[str]]]:
    """(file, machine USRs) pairs: one file per machine with ``{machine}``, else one for all.
    Machines whose names would give one file get one each, and a line says so."""
    machines = list(model.machines.values())
    if wanted:
        machines = [m for m in machines if wanted in (m.name, m.name.rpartition("::")[2])]
        if not machines:
            known = ", ".join(m.name for m in model.machines.values()) or "none"
            raise UsageError(f"no machine named '{wanted}' (machines: {known})")
    if not machines:
        raise UsageError("no state machine found in the input")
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


def run_diagram(args, extra) -> int:
    """Without Graphviz, each drawing is still written as .dot next to where it was asked
    for, and one line says what to install; exit 2 then, as for unparseable files.

    With ``--check`` nothing is written: each file that differs from what would be
    written (or is missing) is named in one line, and the exit code is 1."""
    from sclint.render import GraphvizMissing, RenderError, render
    from sclint.reporters.dot import to_dot
    from sclint.reporters.mermaid import to_mermaid

    fmt = diagram_format(args.output)
    if args.check and args.output == "-":
        raise UsageError("--check compares diagram files: name them with -o")
    config = file_config(args.paths)  # read before the analysis: a bad file fails fast
    model, lint = analyze_for_linting(request_from(args, extra))
    findings = lint(model, config)  # drawn as `check` reports them
    missing: GraphvizMissing | None = None
    stale: list[str] = []

    def emit(path: str, content: str | bytes) -> None:
        if not args.check:
            write_output(path, content)
        elif read_bytes(path) != (content.encode("utf-8") if isinstance(content, str) else content):
            stale.append(path)

    for path, machines in diagram_outputs(model, args.output, args.machine):
        if fmt == "mermaid":
            emit(path, to_mermaid(model, findings, machines=machines, shared_from=args.group_shared))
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
            emit(path, render(dot_text, fmt))
        except GraphvizMissing as err:
            if args.check:
                print(f"sclint: error: {err}; cannot compare {path}", file=sys.stderr)
                return EXIT_FAILURE
            missing = err
            write_output(os.path.splitext(path)[0] + ".dot", dot_text)
        except RenderError as err:
            print(f"sclint: error: {path}: {err}", file=sys.stderr)
            return EXIT_FAILURE
    if missing:
        print(f"sclint: error: {missing}; wrote the .dot file(s) instead", file=sys.stderr)
    for path in stale:
        exists = os.path.exists(path)
        state, verb = ("differs from the code's diagram", "update") if exists else ("is missing", "create")
        print(f"sclint: {path} {state}; to {verb} it, run: {updating_command(args.argv)}", file=sys.stderr)
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    if missing or model.failures:
        return EXIT_FAILURE
    return EXIT_FINDINGS if stale else EXIT_CLEAN


def updating_command(argv: list[str]) -> str:
    """The ``diagram --check`` command line without ``--check``: what writes the files it
    compares (a pre-commit user never typed the command the hook ran)."""
    ours, extra = split_extra_args(argv)
    words = ["sclint", *(word for word in ours if word != "--check")]
    return shlex.join(words + (["--", *extra] if extra else []))


DIFF_FORMATS = ("text", "json", "markdown", "svg", "png", "dot")


class SideFailed(UserError):
    """A TU that gave no facts on one side: a diff without it would show its machines as
    added or removed, so none is shown."""


def add_diff_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "diff", merge=False)  # two revisions' analyses: no one run's shards
    parser.add_argument("--base", required=True, metavar="REV", help="the git revision to compare with")
    parser.add_argument("--head", metavar="REV", help="the revision compared (default: the working tree)")
    parser.add_argument("--format", choices=DIFF_FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def analyse_side(args, extra: list[str], config: Config, top: str, root: str, label: str) -> Side:
    """One revision's model, findings and fingerprints, its tree at ``root`` (``top``
    itself for the working tree); SideFailed when a TU gave no facts."""
    from sclint.analyzer import in_scope, report_scope
    from sclint.analyzer.cache import relocate
    from sclint.analyzer.compdb import find_database
    from sclint.checkout import mapped_database, mapped_paths, moved
    from sclint.diff import Side
    from sclint.fingerprint import fingerprints
    from sclint.model import Model

    build_dir = args.build_dir or config.compile_commands
    paths = list(args.paths) or ([] if find_database(build_dir, []) else ["."])  # default: this folder
    request = request_from(args, config.extra_args + extra)
    if root != top:  # the database and the paths name the working tree: moved onto the checkout
        build_dir = mapped_database(build_dir, paths, top, root)
        paths = mapped_paths(paths, top, root)
        if build_dir == "" or (build_dir is None and not paths):
            return Side(Model(), [], [])  # no TU of the run exists at that revision
    request.paths, request.build_dir, request.root = paths, build_dir, root
    if config.exclude:
        request.exclude = lambda file: config.excluded(moved(file, root, top))
    model, lint = analyze_for_linting(request)
    # a TU clang could not parse whole has machines missing: its diff would be wrong
    broken = [(f.file, f.message) for f in model.failures] + [
        (d.file, f"clang {d.severity}: {d.message}") for d in model.diagnostics if d.severity in ("error", "fatal")
    ]
    first: dict[str, str] = {}
    for file, message in broken:
        first.setdefault(file, message)
    if first:
        for file, message in first.items():
            print(f"sclint: error: {label}: {os.path.relpath(moved(file, root, top))}: {message}", file=sys.stderr)
        files = len(first)
        raise SideFailed(f"{label}: {files} file{'s' if files > 1 else ''} could not be analysed whole; no diff made")
    scope = report_scope(request)
    findings = lint(model, config, in_scope=lambda path: in_scope(path, scope))
    prints = fingerprints(findings, root=root)
    if root != top:  # the checkout is removed after the run: point at the working tree's files
        model, findings = relocate(model, root, top), relocate(findings, root, top)
    return Side(model, findings, prints)


def run_diff(args, extra) -> int:
    """Exit 0 when the diff was made (changes or not), 2 when it could not be."""
    from sclint.checkout import checked_out, resolve, toplevel
    from sclint.diff import compare
    from sclint.render import GraphvizMissing, RenderError, render
    from sclint.reporters import diff as diff_reporter
    from sclint.reporters.diagram import diff_diagrams
    from sclint.reporters.dot import dot_of
    from sclint.reporters.mermaid import mermaid_of

    top = toplevel()
    base_commit = resolve(args.base, top)
    head_commit = resolve(args.head, top) if args.head else None
    config = file_config(args.paths)  # the working tree's, on both sides: one set of rules
    with contextlib.ExitStack() as checkouts:
        base_root = checkouts.enter_context(checked_out(base_commit, top))
        head_root = checkouts.enter_context(checked_out(head_commit, top)) if head_commit else top
        base = analyse_side(args, extra, config, top, base_root, f"base ({args.base})")
        head = analyse_side(args, extra, config, top, head_root, f"head ({args.head})" if args.head else "working tree")
    data = compare(base, head, args.base, args.head or "working tree")
    if args.format in ("text", "json"):
        render_text = diff_reporter.render_json if args.format == "json" else diff_reporter.render_text
        write_output(args.output, render_text(data))
        return EXIT_CLEAN
    names = [machine["name"] for machine in data["machines"]]
    drawings = diff_diagrams((base.model, base.findings), (head.model, head.findings), names)
    if args.format == "markdown":
        blocks = {drawing.name: mermaid_of([drawing]) for drawing in drawings}
        write_output(args.output, diff_reporter.render_markdown(data, blocks))
        return EXIT_CLEAN
    dot_text = dot_of(drawings, link_from=links_from(args.output), clickable=args.format in ("dot", "svg"))
    try:
        write_output(args.output, dot_text if args.format == "dot" else render(dot_text, args.format))
    except (GraphvizMissing, RenderError) as err:
        print(f"sclint: error: {err}", file=sys.stderr)
        return EXIT_FAILURE
    return EXIT_CLEAN


def add_report_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "report")
    parser.add_argument(
        "-o", dest="output", metavar="FILE", required=True, help="the HTML file to write (- writes to stdout)"
    )
    add_findings_arguments(parser)


def run_report(args, extra) -> int:
    """The findings are check's (configuration, --select/--ignore, suppressions, scope,
    baseline), the diagrams diagram's SVG.  Exit 0 when written; 2 when it could not be,
    or when some file gave no facts (the report names them, as its summary's "failed")."""
    from sclint.analyzer import in_scope, report_scope
    from sclint.render import GraphvizMissing, RenderError, render
    from sclint.reporters.dot import dot_of, to_dot
    from sclint.reporters.report import render as html_report
    from sclint.reporters.text import summary as findings_summary

    config, request = check_config(args, extra)
    baseline = baseline_of(args)
    model, lint = analyze_for_linting(request)
    scope = report_scope(request)
    findings = lint(model, config, in_scope=lambda path: in_scope(path, scope), baseline=baseline)
    folder = links_from(args.output)
    try:
        svgs = {
            usr: render(to_dot(model, findings, machines=[usr], link_from=folder, show_legend=False), "svg").decode()
            for usr in model.machines
        }
        legend = render(dot_of([], clickable=False), "svg").decode()  # a click in the report selects
    except (GraphvizMissing, RenderError) as err:
        print(f"sclint: error: {err}; no report written", file=sys.stderr)
        return EXIT_FAILURE
    write_output(args.output, html_report(model, findings, svgs, legend=legend, link_from=folder))
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    print(findings_summary(model, findings), file=sys.stderr)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN


def links_from(output: str) -> str:
    """The folder an output's links to source files are relative to: the output file's,
    or the current folder for stdout."""
    return "." if output == "-" else os.path.relpath(os.path.dirname(os.path.abspath(output)))


def read_bytes(path: str) -> bytes | None:
    try:
        with open(path, "rb") as file:
            return file.read()
    except OSError:
        return None


def run_lsp(args, extra) -> int:
    """Until the client says exit; its settings come in initializationOptions, not argv."""
    if extra:
        raise UsageError('sclint lsp takes no clang flags: give them in initializationOptions\' "flags"')
    from sclint.lsp import serve  # pygls loads only for the editor

    serve()
    return EXIT_CLEAN


#: Each command: its line in ``sclint --help``, the function that adds its options and
#: the one that runs it, in the order ``sclint --help`` lists them.
COMMANDS = {
    "model": ("print the statechart model as JSON", add_model_arguments, run_model),
    "table": ("print the transition table and the statistics of each machine", add_table_arguments, run_table),
    "check": ("report what the rules find", add_check_arguments, run_check),
    "rules": ("list the rules", add_rules_arguments, run_rules),
    "rule": ("print a rule's documentation", add_rule_arguments, run_rule),
    "diagram": ("draw the machines: dot, SVG, PNG, PDF or Mermaid", add_diagram_arguments, run_diagram),
    "diff": ("what changed in the machines since a git revision", add_diff_arguments, run_diff),
    "facts": ("analyse a share of the TUs for a CI matrix; write what it found", add_facts_arguments, run_facts),
    "report": ("write an interactive HTML report: diagrams, tables, findings", add_report_arguments, run_report),
    "lsp": ("serve the editor as a language server over stdio (docs/editors.md)", add_lsp_arguments, run_lsp),
}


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
        return COMMANDS[args.command][2](args, extra)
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
#: default is 700): a warm check's start makes some 16,000 that live until exit, and
#: walking them 22 times cost it 3 ms of 75.  Garbage is still collected, in fewer passes.
START_COLLECTION_THRESHOLD = 50_000


def entry_point() -> NoReturn:
    """The ``sclint`` script and ``python -m sclint``: main() in a process of its own,
    which may start and end faster than a program that calls main() can let it.  It
    collects garbage less often (START_COLLECTION_THRESHOLD), and a run that completed
    (exit 0 or 1, --help and --version too: every worker joined, every output written
    and closed) ends without freeing its objects one by one, as mypy's does: that
    interpreter shutdown cost a warm check 9 ms.  An error or an interrupt exits as
    Python does, with its clean-up."""
    gc.set_threshold(START_COLLECTION_THRESHOLD)
    try:
        code = main()
    except SystemExit as exited:  # argparse's end of --help and --version (usage errors: UsageError)
        code = exited.code
    if code not in (EXIT_CLEAN, EXIT_FINDINGS):
        sys.exit(code)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BrokenPipeError:  # the reader left before the buffered end of the output: as in main()
        code = 128 + signal.SIGPIPE
    os._exit(code)


if __name__ == "__main__":
    entry_point()
