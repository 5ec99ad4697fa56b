"""The ``expect:`` markers of a fixture: the findings its comments say it gives.

``// expect: SC101:8 {{cannot be entered}}`` says a finding of SC101 lands on its line, at
column 8, with a message containing the text between the braces; several are separated by
commas, and ``expect@+1:`` / ``expect@-1:`` are for the line below / above.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

SOURCE_SUFFIXES = (".cpp", ".hpp", ".h")
MARKER = re.compile(r"//.*?\bexpect(?:@(?P<offset>[+-]\d+))?:\s*(?P<items>SC\d{3}.*)$")
ITEM = re.compile(r"\s*(?P<id>SC\d{3}):(?P<column>\d+)\s*\{\{(?P<message>.*?)\}\}\s*(?:,|$)")


@dataclass(frozen=True, order=True)
class Expected:
    path: Path
    line: int
    rule: str
    column: int
    message: str  # a part of the finding's message

    def matches(self, finding) -> bool:
        return (
            Path(finding.location.file).resolve(),
            finding.location.line,
            finding.rule,
            finding.location.column,
        ) == (self.path, self.line, self.rule, self.column) and self.message in finding.message


def sources(case: Path) -> list[Path]:
    return sorted(p for p in case.rglob("*") if p.suffix in SOURCE_SUFFIXES) if case.is_dir() else [case]


def expected_findings(case: Path) -> list[Expected]:
    """Every finding the markers ask for; a marker that does not parse fails the test."""
    expected = []
    for path in sources(case):
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            marker = MARKER.search(line)
            if not marker:
                continue
            target, at, items = number + int(marker["offset"] or 0), 0, marker["items"]
            while at < len(items):
                item = ITEM.match(items, at)
                assert item, f"{path}:{number}: an expect marker reads SC101:COLUMN {{{{message}}}}"
                expected.append(Expected(path.resolve(), target, item["id"], int(item["column"]), item["message"]))
                at = item.end()
    return expected
