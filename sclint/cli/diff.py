"""``sclint diff``: what changed in the machines since a git revision."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys

from sclint import UserError
from sclint.analyzer.cache import relocate
from sclint.analyzer.compdb import find_database
from sclint.checkout import checked_out, moved, resolve, toplevel
from sclint.cli import EXIT_CLEAN, EXIT_FAILURE
from sclint.cli.inputs import add_input_arguments, analyze_for_linting, session_of
from sclint.cli.output import links_from, write_output
from sclint.diff import Side, compare
from sclint.fingerprint import fingerprints
from sclint.model import Model
from sclint.render import GraphvizMissing, RenderError, render
from sclint.reporters import diff as diff_reporter
from sclint.reporters.diagram import diff_diagrams
from sclint.reporters.dot import dot_of
from sclint.reporters.mermaid import mermaid_of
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
        write_output(args.output, dot_text if args.format == "dot" else render(dot_text, args.format))
    except (GraphvizMissing, RenderError) as err:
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
    findings = lint(model, session.config, scope=session.scope)
    prints = fingerprints(findings, root=root)
    if root != top:  # the checkout is removed after the run: point at the working tree's files
        model, findings = relocate(model, root, top), relocate(findings, root, top)
    return Side(model, findings, prints)
