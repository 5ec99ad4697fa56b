"""``sclint check``: what the rules find, in the format asked for."""

from __future__ import annotations

import argparse
import importlib
import sys

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, EXIT_FINDINGS, UsageError
from sclint.cli.inputs import (
    add_findings_arguments,
    add_input_arguments,
    analyze_for_linting,
    baseline_of,
    print_failures,
    print_includer_notes,
    session_of,
)
from sclint.cli.output import write_output
from sclint.findings import SEVERITIES, Finding
from sclint.model import Model
from sclint.session import Session

FORMATS = ("text", "json", "sarif", "github", "gitlab")

#: What ``check -v`` says first when nothing was analysed because no input changed.
REUSED = "sclint: findings reused from the previous run: no file, flag, setting or rule changed since"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "check")
    parser.add_argument("--format", choices=FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")
    parser.add_argument(
        "--fail-on", choices=SEVERITIES, default="warning", help="exit 1 on findings this severe (default: warning)"
    )
    parser.add_argument("--exit-zero", action="store_true", help="exit 0 even when there are findings")
    parser.add_argument("-v", "--verbose", action="store_true", help="also list what sclint could not resolve")
    baseline = add_findings_arguments(parser)
    baseline.add_argument(
        "--write-baseline",
        metavar="SARIF",
        help="record today's findings as the baseline for --baseline and exit 0 (2 when a file could not be analysed)",
    )


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 2 when some file gave no facts, else 1 when a finding reaches --fail-on
    (never with --write-baseline)."""
    from sclint.reporters.text import summary as findings_summary

    if args.write_baseline:  # recording is not checking: today's findings are the baseline, not a failure
        if args.output != "-" or args.format != "text":
            raise UsageError("--write-baseline writes SARIF to its own file: leave out -o and --format")
        args.output, args.format, args.exit_zero = args.write_baseline, "sarif", True
    session = session_of(args, extra)
    model, findings, verbose = check_findings(session, baseline_of(args))
    write_output(args.output, render_findings(args.format, model, findings))
    print_failures(model)
    if args.verbose:
        for line in verbose:
            print(line, file=sys.stderr)
    print(findings_summary(model, findings), file=sys.stderr)
    if model.failures:
        return EXIT_FAILURE
    threshold = SEVERITIES.index(args.fail_on)
    failing = any(SEVERITIES.index(f.severity) >= threshold for f in findings)
    return EXIT_FINDINGS if failing and not args.exit_zero else EXIT_CLEAN


def render_findings(output_format: str, model: Model, findings: list[Finding]) -> str:
    # imported when asked for, so that one format's module cannot break the others
    reporter = importlib.import_module(f"sclint.reporters.{output_format}")
    if output_format == "sarif":  # the one format that describes the rules: every rule sclint has
        from sclint.rules import REGISTRY  # here: a check whose findings are reused loads no rule

        return reporter.render(model, findings, REGISTRY)
    return reporter.render(model, findings)


def check_findings(session: Session, baseline) -> tuple[Model, list[Finding], list[str]]:
    """The model, the findings and what ``-v`` says of a check: those of the previous
    run when no input changed since (``sclint.memo``: the model then holds only what
    the formats show of it, its translation units and clang's diagnostics), else
    analysed and linted now, and remembered for the next run."""
    from sclint.analyzer import plan
    from sclint.memo import FindingsMemo, Report
    from sclint.reporters.text import included_headers_note, outside_database_notes, verbose_lines

    request = session.request
    print_includer_notes(session)
    # the shards' facts files are no input the memo stamps: their findings are made anew
    memo = (
        FindingsMemo(request.cache_dir, plan(request), session.config, session.scope, baseline)
        if request.cache_dir and not request.facts
        else None
    )
    reused = memo.get() if memo else None
    if reused is not None:
        for note in reused.notes:
            print(note, file=sys.stderr)
        model = Model(files=reused.files, diagnostics=reused.diagnostics, skipped=reused.skipped)
        return model, reused.findings, [REUSED, *reused.verbose]

    model, lint = analyze_for_linting(session, notes=False)
    notes = included_headers_note(session.widen_to_included_headers(model))
    for note in notes:
        print(note, file=sys.stderr)
    findings = lint(model, session.config, scope=session.scope, baseline=baseline)
    verbose = verbose_lines(model, session.in_scope)
    if memo and not model.failures:  # a TU that gave no facts is tried again next time
        notes = outside_database_notes(model) + notes
        memo.put(Report(findings, model.files, model.diagnostics, verbose, model.skipped, notes), model.inputs)
    return model, findings, verbose
