"""``sclint diff``: what changed in the machines since a git revision."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Callable
from dataclasses import replace

from sclint import UserError
from sclint.analyzer import display_path
from sclint.analyzer.cache import map_strings
from sclint.analyzer.compdb import find_database
from sclint.checkout import checked_out, moved, resolve, toplevel
from sclint.cli import EXIT_CLEAN, EXIT_FAILURE
from sclint.cli.inputs import add_input_arguments, analyze_for_linting, session_of
from sclint.cli.output import links_from, write_output
from sclint.diff import Side, compare
from sclint.fingerprint import fingerprints
from sclint.graphviz import DotError, GraphvizMissing, run_dot
from sclint.model import Location, Model
from sclint.reporters import diff as diff_reporter
from sclint.reporters.diagram import diff_diagrams
from sclint.reporters.dot import dot_of
from sclint.reporters.mermaid import mermaid_of
from sclint.reporters.text import plural
from sclint.session import Session

FORMATS = ("text", "json", "markdown", "svg", "png", "dot")


class SideFailed(UserError):
    """A TU that gave no facts on one side: a diff without it would show its machines as
    added or removed, so none is shown."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "diff", merge=False)  # two revisions' analyses: no one run's shards
    parser.add_argument("--base", required=True, metavar="REV", help="the git revision to compare with")
    parser.add_argument("--head", metavar="REV", help="the revision compared (default: the working tree)")
    parser.add_argument("--format", choices=FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 0 when the diff was made (changes or not), 2 when it could not be."""
    top = toplevel()
    base_commit = resolve(args.base, top)
    head_commit = resolve(args.head, top) if args.head else None
    # the working tree's session (its configuration, database and paths) on both sides:
    # one set of rules; without paths or a database, this folder
    session = session_of(args, extra)
    if not session.request.paths and find_database(session.request.build_dir, []) is None:
        session = session_of(args, extra, paths=["."])
    with contextlib.ExitStack() as checkouts:
        base_root = checkouts.enter_context(checked_out(base_commit, top))
        head_root = checkouts.enter_context(checked_out(head_commit, top)) if head_commit else top
        base = analyse_side(session, top, base_root, f"base ({args.base})")
        head = analyse_side(session, top, head_root, f"head ({args.head})" if args.head else "working tree")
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
        write_output(args.output, dot_text if args.format == "dot" else run_dot(dot_text, args.format))
    except (GraphvizMissing, DotError) as err:
        print(f"sclint: error: {err}", file=sys.stderr)
        return EXIT_FAILURE
    return EXIT_CLEAN


def analyse_side(working_tree: Session, top: str, root: str, label: str) -> Side:
    """One revision's model, findings and fingerprints, its tree at ``root`` (``top``
    itself for the working tree); SideFailed when a TU gave no facts."""
    session = working_tree.at_checkout(top, root)
    if session is None:
        return Side(Model(), [], [])  # no TU of the run exists at that revision
    model, lint = analyze_for_linting(session)
    # a TU clang could not parse whole has machines missing: its diff would be wrong
    broken = side_errors(model, lambda file: display_path(moved(file, root, top), os.getcwd()))
    if broken:
        for where in sorted(broken):
            print(f"sclint: error: {label}: {broken[where][1]}", file=sys.stderr)
        files = {project for project, _ in broken.values() if project}
        what = f"{plural(len(files), 'file')} could not be analysed whole" if files else "clang reported errors"
        raise SideFailed(f"{label}: {what}; no diff made")
    findings = lint(model, session.config, scope=session.scope)
    prints = fingerprints(findings, root=root)
    if root != top:  # the checkout is removed after the run: point at the working tree's files
        model, findings = as_working_tree(model, root, top), as_working_tree(findings, root, top)
    return Side(model, findings, prints)


def as_working_tree(value, root: str, top: str):
    """``value`` (a model, findings) of the checkout at ``root`` with its files named as a
    run on the working tree ``top`` names them: relative to the current folder when below
    it, else absolute (never the checkout's temporary folder, nor an absolute path in a
    pull-request comment where the working tree's run gives a relative one)."""
    here = os.getcwd()

    def shown(text: str) -> str:
        if text == root or text.startswith(root + os.sep):
            return display_path(top + text[len(root) :], here)
        return text

    return map_strings(value, shown)


def side_errors(model: Model, shown: Callable[[str], str]) -> dict[tuple[str, int, int], tuple[str, str]]:
    """What keeps a side from being diffed, as ``sclint check`` shows it: the translation
    units that gave no facts, clang's errors in project files at their line, and an
    error inside a Boost or system header at the project line whose code made clang
    instantiate it (the header named in the line), else at the header's own.  Keyed by
    where, each (the project file, or "" for a header's own line; the line).
    ``shown(path)``: the path as the user knows it (the working tree's, not the checkout's)."""
    lines: dict[tuple[str, int, int], tuple[str, str]] = {}
    for failure in model.failures:
        file = shown(failure.file)
        lines[file, 0, 0] = (file, f"{file}: {failure.message}")
    for error in model.diagnostics:
        if error.severity not in ("error", "fatal"):
            continue
        where = ""
        if error.in_project:
            at = Location(shown(error.file), error.line, error.column)
        elif error.instantiated_at is not None:
            at = replace(error.instantiated_at, file=shown(error.instantiated_at.file))
            where = f" (in {shown(error.file)}:{error.line}, instantiated from here)"
        else:
            at = Location(shown(error.file), error.line, error.column)
        project = "" if not error.in_project and error.instantiated_at is None else at.file
        line = f"{at.file}:{at.line}:{at.column}: clang {error.severity}: {error.message}{where}"
        lines.setdefault((at.file, at.line, at.column), (project, line))
    return lines
