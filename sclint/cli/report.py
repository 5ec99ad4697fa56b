"""``sclint report``: one self-contained HTML file with the diagrams, tables and findings."""

from __future__ import annotations

import argparse
import sys

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE
from sclint.cli.inputs import (
    add_findings_arguments,
    add_input_arguments,
    add_machine_argument,
    analyze_for_linting,
    baseline_of,
    chosen_machines,
    print_failures,
    session_of,
)
from sclint.cli.output import links_from, write_output
from sclint.cli.trace import is_recording, note_unexplained, replay_recordings
from sclint.findings import Finding
from sclint.graphviz import DotError, GraphvizMissing, run_dot
from sclint.model import Model
from sclint.replay import Coverage, Replay
from sclint.reporters.diagram import MachineDiagram, diagram
from sclint.reporters.dot import dot_of
from sclint.reporters.report import render as html_report
from sclint.reporters.text import included_headers_note
from sclint.reporters.text import summary as findings_summary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "report")
    parser.add_argument(
        "-o", dest="output", metavar="FILE", required=True, help="the HTML file to write (required; - writes to stdout)"
    )
    add_findings_arguments(parser)
    add_machine_argument(parser, "report on")
    parser.add_argument(
        "--trace",
        nargs="+",
        metavar="RECORDING",
        help="colour the diagrams by what these recordings of runs (sclint/trace.hpp) entered and took;"
        " the paths after them that are no recordings are sources, as before",
    )


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """The findings are check's (configuration, --select/--ignore, suppressions, scope,
    baseline), the diagrams diagram's SVG.  Exit 0 when written; 2 when it could not be,
    or when some file gave no facts (the report names them, as its summary's "failed"),
    or a recording of --trace was not one (each said; the others are shown)."""
    recordings = [path for path in args.trace or [] if is_recording(path)]
    args.paths += [path for path in args.trace or [] if not is_recording(path)]
    session = session_of(args, extra)
    baseline = baseline_of(args)
    model, lint = analyze_for_linting(session)
    for note in included_headers_note(session.widen_to_included_headers(model)):
        print(note, file=sys.stderr)
    findings = lint(model, session.config, scope=session.scope, baseline=baseline)
    replay = replay_recordings(model, recordings) if args.trace else None  # of every machine: a recording names any
    model = model.with_machines(m.usr for m in chosen_machines(model, session, args.machine))
    folder = links_from(args.output)
    try:
        svgs = {
            usr: run_dot(
                dot_of(drawn(model, findings, usr, replay), link_from=folder, show_legend=False), "svg"
            ).decode()
            for usr in model.machines
        }
        legend = run_dot(dot_of([], clickable=False), "svg").decode()  # a click in the report selects
    except (GraphvizMissing, DotError) as err:
        print(f"sclint: error: {err}; no report written", file=sys.stderr)
        return EXIT_FAILURE
    write_output(args.output, html_report(model, findings, svgs, legend=legend, link_from=folder, replay=replay))
    if replay is not None:
        note_unexplained(replay)
    print_failures(model)
    print(findings_summary(model, findings), file=sys.stderr)
    return EXIT_FAILURE if model.failures or (replay and replay.errors) else EXIT_CLEAN


def drawn(model: Model, findings: list[Finding], usr: str, replay: Replay | None) -> list[MachineDiagram]:
    """The machine's diagram, with what the recordings took when there are some."""
    from sclint.reporters.trace import with_counts

    drawings = diagram(model, findings, [usr])
    if replay is None:
        return drawings
    return [with_counts(d, replay.coverage.get(usr) or Coverage(model.machines[usr])) for d in drawings]
