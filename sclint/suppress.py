"""Suppression comments, in clang-tidy's grammar with sclint's name.

``// NOSCLINT`` silences every finding on its line, ``// NOSCLINT(SC101, dead-end-state)``
the findings of the rules named (by id or by name); ``NOSCLINTNEXTLINE`` does the same
for the line below.  This is the one place that reads source text for comments (it
needs no libclang: a comment is the same text in every translation unit), and the one
that writes them (``suppression_edit``, the editor's quick fix).

Matching records, for each comment, which of its codes silenced something; the
``unused-suppression`` rule (SC901) reads that record afterwards.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from sclint.findings import Finding
from sclint.model import Location, Model
from sclint.rules import find_rule

#: ``//`` or ``/*``, then the marker, then an optional parenthesised list of codes.
COMMENT = re.compile(r"(?://|/\*)\s*NOSCLINT(?P<next>NEXTLINE)?\b(?:\((?P<codes>[^)]*)\))?")


@dataclass
class Suppression:
    """One suppression comment and what it silenced."""

    location: Location  # of the comment
    line: int  # the line whose findings it silences
    codes: tuple[str, ...]  # as written; empty for a bare NOSCLINT (every rule)
    rule_ids: dict[str, str] = field(default_factory=dict)  # code -> id of the rule it names
    #: What matching learnt about each code: "used", "unused", "unknown" (names no rule)
    #: or "disabled" (its rule did not run, so it cannot be called unused).
    status: dict[str, str] = field(default_factory=dict)
    used: bool = False  # silenced at least one finding

    @property
    def text(self) -> str:
        """The comment's marker as written (normalised spacing)."""
        marker = "NOSCLINT" if self.line == self.location.line else "NOSCLINTNEXTLINE"
        return f"{marker}({', '.join(self.codes)})" if self.codes else marker


def read_source(path: str) -> str:
    """A file's text, or "" when it cannot be read (its findings then stay unsuppressed)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as source:
            return source.read()
    except OSError:
        return ""


def parse(path: str, text: str) -> list[Suppression]:
    found = []
    for number, line in enumerate(text.splitlines(), start=1):
        for match in COMMENT.finditer(line):
            codes = tuple(c.strip() for c in (match["codes"] or "").split(",") if c.strip())
            target = number + 1 if match["next"] else number
            found.append(Suppression(Location(path, number, match.start() + 1), target, codes))
    return found


def suppression_edit(line: str, code: str) -> tuple[int, str] | None:
    """What to insert into ``line``, and where (a str index), so that it says
    ``NOSCLINT(code)``: the code added to a NOSCLINT(...) already there, else a comment
    at the end of the line; None when a bare NOSCLINT silences the line already."""
    existing = next((m for m in COMMENT.finditer(line) if not m["next"]), None)
    if existing is None:
        return len(line), f"  // NOSCLINT({code})"
    if existing["codes"] is None:
        return None
    return existing.end("codes"), f", {code}" if existing["codes"].strip() else code


def project_files(model: Model) -> set[str]:
    """Every file the model locates something in (translation units and project headers)."""
    files = set(model.files)
    files |= {m.location.file for m in model.machines.values()}
    files |= {e.location.file for e in model.events.values()}
    for state in model.states():
        files.add(state.location.file)
        files |= {r.location.file for r in state.reactions}
        files |= {r.location.file for r in state.react_methods}
    return files


def apply(findings: list[Finding], suppressions: list[Suppression], enabled: set[str]) -> list[Finding]:
    """The findings no suppression silences; records on each suppression what it silenced.

    ``enabled`` holds the ids of the rules that ran.
    """
    by_line: dict[tuple[str, int], list[Suppression]] = {}
    for suppression in suppressions:
        by_line.setdefault((suppression.location.file, suppression.line), []).append(suppression)
        for code in suppression.codes:
            found = find_rule(code)
            if found is None:
                suppression.status[code] = "unknown"
            else:
                suppression.rule_ids[code] = found.id
                suppression.status[code] = "unused" if found.id in enabled else "disabled"
    kept = []
    for finding in findings:
        silenced = False
        for suppression in by_line.get((finding.location.file, finding.location.line), ()):
            matching = [code for code, id in suppression.rule_ids.items() if id == finding.rule]
            if suppression.codes and not matching:
                continue
            silenced = suppression.used = True
            suppression.status.update(dict.fromkeys(matching, "used"))
        if not silenced:
            kept.append(finding)
    return kept
