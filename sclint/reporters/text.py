"""Findings as GCC-style lines, which editors and CI logs already know how to parse:

path:line:col: warning: message [SC101 unreachable-state]
path:line:col: note: related message
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable

from sclint.findings import SEVERITIES, Finding
from sclint.model import Diagnostic, Handoff, Location, Model, project_errors


def render(model: Model, findings: list[Finding]) -> str:
    lines = []
    for finding in findings:
        at = finding.location
        lines.append(f"{at.file}:{at.line}:{at.column}: {finding.severity}: {finding.message} [{finding.label}]")
        lines += [
            f"{r.location.file}:{r.location.line}:{r.location.column}: note: {r.message}" for r in finding.related
        ]
    return "".join(line + "\n" for line in lines + instantiation_errors(model))


def instantiation_errors(model: Model) -> list[str]:
    """clang's errors inside Boost's headers, each at the project line that instantiated
    the failing template: no rule reports them (they are not in the project's files) and
    SARIF has them as notifications, so without these lines the text would hide that the
    code does not compile.  The errors of one line (often a cascade) are one line."""
    by_line: dict[Location, list[Diagnostic]] = {}
    for diagnostic in model.diagnostics:
        if diagnostic.instantiated_at is not None:
            by_line.setdefault(diagnostic.instantiated_at, []).append(diagnostic)
    lines = []
    for at, errors in sorted(by_line.items()):
        # Boost's static assertions say what is wrong; the errors after one are its fallout
        first = next((e for e in errors if e.message.startswith("static assertion failed")), errors[0])
        more = f"; and {plural(len(errors) - 1, 'more error')} there" if len(errors) > 1 else ""
        lines.append(
            f"{at.file}:{at.line}:{at.column}: error: {first.message} "
            f"(clang, in {first.file}:{first.line}, instantiated from here{more})"
        )
    return lines


def plural(count: int, word: str) -> str:
    return f"{count} {word}" if count == 1 else f"{count} {word}s"


def handoff_line(model: Model, handoff: Handoff) -> str:
    """What ``check -v`` says of an event that may reach a machine through a timer sclint
    does not know (or of a timer whose machine it cannot tell)."""
    at = f"{handoff.location.file}:{handoff.location.line}"
    events = ", ".join(f"'{model.name(e)}'" for e in handoff.events) or "an event sclint cannot tell"
    if handoff.how == "a timer of no machine":
        return f"{at}: the timer {handoff.callee} sends {events} to a machine sclint cannot tell"
    if handoff.how == "the event":
        return f"{at}: {events} is handed to '{handoff.callee}', which sclint cannot see into: it may be a timer"
    return f"{at}: a handler that sends {events} is handed to '{handoff.callee}', which sclint does not know as a timer"


def summary(model: Model, findings: list[Finding]) -> str:
    """One line for stderr: "2 warnings, 1 note in 12 files" (most severe first), and
    the translation units the pre-filter skipped, which were not analysed (", 11 skipped"),
    and those that gave no facts (", 1 failed")."""
    counts = Counter(f.severity for f in findings)
    parts = [plural(counts[s], s) for s in reversed(SEVERITIES) if counts[s]]
    analysed = len(model.files) - len(model.skipped)
    skipped = f", {len(model.skipped)} skipped" if model.skipped else ""
    # with the units that gave no facts, the counts add up to the progress bar's total
    failed = f", {len(model.failures)} failed" if model.failures else ""
    return f"{', '.join(parts) or 'no findings'} in {plural(analysed, 'file')}{skipped}{failed}"


def outside_database_notes(model: Model) -> list[str]:
    """A note for each named header that no unit of the compile database includes."""
    notes = []
    for header, units in model.outside_database:
        how = f"through the sources that include it: {', '.join(units)}" if units != [header] else "alone"
        notes.append(
            f"sclint: note: {header}: no translation unit of the compile database includes it, so analysed {how}"
        )
    return notes


def first_five(paths: list[str]) -> str:
    """Paths for a one-line note: the first five, then how many more."""
    return ", ".join(paths[:5]) + (f" and {len(paths) - 5} more" if len(paths) > 5 else "")


def included_headers_note(headers: list[str]) -> list[str]:
    """The note that a check reports on the project headers its named sources include."""
    if not headers:
        return []
    return [f"sclint: note: also reporting on the project headers the named sources include: {first_five(headers)}"]


def verbose_lines(model: Model, in_scope: Callable[[str], bool]) -> list[str]:
    """What ``check -v`` prints on stderr: what sclint could not resolve or did not
    parse, its notes on the parse (each once, with how many translation units it
    concerns) and every error clang reported in a project file, also those SC001 sums up.
    ``in_scope(path)``: whether the run reports on that file (``Session.in_scope``)."""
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
    for handoff in model.handoffs:
        lines.append(f"sclint: unresolved: {handoff_line(model, handoff)}")
    if model.skipped:
        lines.append(
            f"sclint: skipped {len(model.skipped)} of {len(model.files)} translation units: "
            "no file they include names Boost.Statechart or a class of the others' machines"
        )
    if model.left_out:
        left = plural(len(model.left_out), "source")
        lines.append(f"sclint: left out {left} that git ignores or does not track: {first_five(model.left_out)}")
    for file, why in model.in_doubt:
        lines.append(f"sclint: parsed {file}, though it may not use Boost.Statechart: {why}")
    for file, how in model.precompiled:
        lines.append(f"sclint: {file}: {how}")
    notes: dict[str, list[str]] = {}
    for diagnostic in model.diagnostics:
        if diagnostic.severity == "note" and in_scope(diagnostic.file):
            notes.setdefault(diagnostic.message, []).append(diagnostic.file)
    for message, files in notes.items():
        where = files[0] if len(files) == 1 else f"{len(files)} translation units"
        lines.append(f"sclint: note: {where}: {message}")
    for error in project_errors(model.diagnostics):
        if in_scope(error.file):
            where = f"{error.file}:{error.line}:{error.column}"
            lines.append(f"sclint: clang: {where}: {error.severity}: {error.message}")
    return lines
