"""sclint's command line: the only place that reads argv, opens output files and sets exit codes."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile

from sclint import __version__
from sclint.analyzer import AnalysisError, DatabaseError, Request, analyze
from sclint.render import GraphvizMissing, RenderError, render
from sclint.reporters import table
from sclint.reporters.dot import to_dot
from sclint.reporters.mermaid import to_mermaid
from sclint.rules import run_all

EXIT_CLEAN = 0
EXIT_FINDINGS = 1
EXIT_FAILURE = 2


class UsageError(Exception):
    """Bad command-line use: reported in one line, exit 2."""


class ArgumentParser(argparse.ArgumentParser):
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
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{os.path.basename(path)}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(text.encode("utf-8") if isinstance(text, str) else text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="*", help="C++ files or folders (default: every TU of the compile database)")
    parser.add_argument("-p", dest="build_dir", metavar="DIR", help="build folder holding compile_commands.json")


def build_parser() -> ArgumentParser:
    parser = ArgumentParser(prog="sclint", description="Static analyzer for Boost.Statechart state machines.")
    parser.add_argument("--version", action="version", version=f"sclint {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    model = commands.add_parser("model", help="print the statechart model as JSON")
    add_input_arguments(model)
    add_table_parser(commands)
    add_diagram_parser(commands)
    return parser


def split_extra_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """Flags after ``--`` go to clang, as with clang-tidy."""
    if "--" in argv:
        at = argv.index("--")
        return argv[:at], argv[at + 1 :]
    return argv, []


def request_from(args, extra: list[str]) -> Request:
    return Request(paths=list(args.paths), build_dir=args.build_dir, extra_args=extra)


def run_model(args, extra) -> int:
    model = analyze(request_from(args, extra))
    json.dump(model.to_json(), sys.stdout, indent=2)
    sys.stdout.write("\n")
    return EXIT_CLEAN


def add_table_parser(commands) -> None:
    parser = commands.add_parser("table", help="print the transition table and the statistics of each machine")
    add_input_arguments(parser)
    parser.add_argument("--format", choices=table.FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run_table(args, extra) -> int:
    """Informational, so never exit 1; files that gave no facts make the table partial: exit 2."""
    model = analyze(request_from(args, extra))
    write_output(args.output, table.render(model, run_all(model), args.format))
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    return EXIT_FAILURE if model.failures else EXIT_CLEAN


#: Diagram formats by the output's extension; Graphviz renders all but dot and Mermaid.
DIAGRAM_FORMATS = {".dot": "dot", ".svg": "svg", ".png": "png", ".pdf": "pdf", ".mmd": "mermaid"}


def add_diagram_parser(commands) -> None:
    parser = commands.add_parser("diagram", help="draw the machines: dot, SVG, PNG, PDF or Mermaid")
    add_input_arguments(parser)
    parser.add_argument("--machine", metavar="NAME", help="draw only this machine (qualified or unqualified name)")
    parser.add_argument(
        "-o",
        dest="output",
        metavar="OUT",
        default="-",
        help="output file; its extension picks the format (" + ", ".join(DIAGRAM_FORMATS) + "); "
        "{machine} in it gives one file per machine; - writes dot to stdout (default)",
    )


def diagram_format(output: str) -> str:
    if output == "-":
        return "dot"
    extension = os.path.splitext(output)[1].lower()
    if extension not in DIAGRAM_FORMATS:
        raise UsageError(f"{output}: unknown diagram format '{extension}' (use one of {', '.join(DIAGRAM_FORMATS)})")
    return DIAGRAM_FORMATS[extension]


def machine_file_name(name: str) -> str:
    """A machine's name as a file name part: ``ns::Machine`` -> ``ns_Machine``."""
    return "".join(ch if ch.isalnum() or ch in "_-." else "_" for ch in name.replace("::", "_"))


def diagram_outputs(model, output: str, wanted: str | None) -> list[tuple[str, list[str]]]:
    """(file, machine USRs) pairs: one file per machine with ``{machine}``, else one for all."""
    machines = list(model.machines.values())
    if wanted:
        machines = [m for m in machines if wanted in (m.name, m.name.rpartition("::")[2])]
        if not machines:
            known = ", ".join(m.name for m in model.machines.values()) or "none"
            raise UsageError(f"no machine named '{wanted}' (machines: {known})")
    if not machines:
        raise UsageError("no state machine found in the input")
    if "{machine}" in output:
        return [(output.replace("{machine}", machine_file_name(m.name)), [m.usr]) for m in machines]
    return [(output, [m.usr for m in machines])]


def run_diagram(args, extra) -> int:
    """Without Graphviz, each drawing is still written as .dot next to where it was asked
    for, and one line says what to install; exit 2 then, as for unparseable files."""
    fmt = diagram_format(args.output)
    model = analyze(request_from(args, extra))
    findings = run_all(model)
    missing: GraphvizMissing | None = None
    for path, machines in diagram_outputs(model, args.output, args.machine):
        if fmt == "mermaid":
            write_output(path, to_mermaid(model, findings, machines=machines))
            continue
        folder = "." if path == "-" else os.path.relpath(os.path.dirname(os.path.abspath(path)))
        dot_text = to_dot(model, findings, machines=machines, link_from=folder)
        if fmt == "dot":
            write_output(path, dot_text)
            continue
        try:
            write_output(path, render(dot_text, fmt))
        except GraphvizMissing as err:
            missing = err
            write_output(os.path.splitext(path)[0] + ".dot", dot_text)
        except RenderError as err:
            print(f"sclint: error: {path}: {err}", file=sys.stderr)
            return EXIT_FAILURE
    if missing:
        print(f"sclint: error: {missing}; wrote the .dot file(s) instead", file=sys.stderr)
    for failure in model.failures:
        print(f"sclint: error: {failure.file}: {failure.message}", file=sys.stderr)
    return EXIT_FAILURE if missing or model.failures else EXIT_CLEAN


COMMANDS = {"model": run_model, "table": run_table, "diagram": run_diagram}


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ours, extra = split_extra_args(argv)
    parser = build_parser()
    try:
        args = parser.parse_args(ours)
        if args.command is None:
            raise UsageError("missing command (try 'sclint --help')")
        return COMMANDS[args.command](args, extra)
    except (UsageError, AnalysisError, DatabaseError) as err:
        print(f"sclint: error: {err}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print("sclint: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
