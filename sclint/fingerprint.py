"""A finding's fingerprint: what SARIF, GitLab and the baseline recognise it by.

A fingerprint is the finding's file, as a URI relative to the source root, with a
line hash: the rule, the subject's display name and the stripped text of the line,
plus a counter for identical ones.  The line number is not in it, so that edits
elsewhere in the file keep old findings recognised.  SARIF writes the hash as
``primaryLocationLineHash``; a baseline is read back from that SARIF.
"""

from __future__ import annotations

import hashlib
import os
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from urllib.parse import quote

from sclint.findings import Finding

Fingerprint = tuple[str, str]  # (file URI, line hash)


class Sources:
    """Lines of the analysed files, read once each; a file that cannot be read has none."""

    def __init__(self, read_source: Callable[[str], str] | None = None):
        self.read_source = read_source or (lambda path: Path(path).read_text(encoding="utf-8", errors="replace"))
        self.cache: dict[str, list[str]] = {}

    def line(self, path: str, number: int) -> str:
        if path not in self.cache:
            try:
                self.cache[path] = self.read_source(path).splitlines()
            except OSError:
                self.cache[path] = []
        lines = self.cache[path]
        return lines[number - 1] if 1 <= number <= len(lines) else ""


def file_uri(path: str, root: str) -> tuple[str, bool]:
    """(URI, below root): a path below ``root`` relative to it, any other as an absolute file URI."""
    absolute = os.path.abspath(path)
    relative = os.path.relpath(absolute, os.path.abspath(root))
    if relative.split(os.sep)[0] == os.pardir:
        return Path(absolute).as_uri(), False
    return quote(Path(relative).as_posix()), True


def line_hashes(findings: list[Finding], sources: Sources) -> list[str]:
    """The line hash of each finding; ``findings`` in location order, as the pipeline
    gives them, since the counter numbers identical hashes in that order."""
    seen: Counter[tuple[str, str]] = Counter()
    hashes = []
    for finding in findings:
        text = sources.line(finding.location.file, finding.location.line).strip()
        digest = hashlib.sha256("\0".join((finding.rule, finding.subject.name, text)).encode()).hexdigest()[:16]
        seen[finding.location.file, digest] += 1
        hashes.append(f"{digest}:{seen[finding.location.file, digest]}")
    return hashes


def fingerprints(findings: list[Finding], root: str | None = None, sources: Sources | None = None) -> list[Fingerprint]:
    """The fingerprint of each finding (in location order) run from ``root`` (default:
    the current folder)."""
    sources = sources or Sources()
    root = root or os.getcwd()
    return [
        (file_uri(finding.location.file, root)[0], line_hash)
        for finding, line_hash in zip(findings, line_hashes(findings, sources), strict=True)
    ]
