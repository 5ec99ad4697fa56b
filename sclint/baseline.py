"""Baselines: adopting sclint on existing code without fixing everything first.

``sclint check --format sarif -o old.sarif`` records today's findings; a later
``sclint check --baseline old.sarif`` reports only the findings whose fingerprint is
not in it.  A fingerprint is the finding's file (its SARIF artifact URI) with the
``primaryLocationLineHash`` that the SARIF reporter writes: the rule, the subject and
the text of the line, not the line number, so that edits elsewhere in the file keep
old findings recognised.  Make and use a baseline from the same folder: URIs are
relative to it.
"""

from __future__ import annotations

import json
import os

from sclint.reporters.sarif import Locator, Sources, line_hashes
from sclint.rules import Finding

Fingerprint = tuple[str, str]  # (artifact URI, primaryLocationLineHash)


class BaselineError(Exception):
    """A baseline file that cannot be read as sclint's SARIF output."""


def load_baseline(path: str) -> set[Fingerprint]:
    try:
        with open(path, encoding="utf-8") as file:
            log = json.load(file)
    except OSError as err:
        raise BaselineError(f"cannot read baseline {path}: {err.strerror or err}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise BaselineError(f"baseline {path} is not JSON ({err})") from None
    try:
        return {
            (
                result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"],
                result["partialFingerprints"]["primaryLocationLineHash"],
            )
            for run in log["runs"]
            for result in run["results"]
        }
    except (KeyError, IndexError, TypeError) as err:
        missing = f" (missing {err})" if isinstance(err, KeyError) else ""
        raise BaselineError(f"baseline {path} is not a SARIF log of 'sclint check --format sarif'{missing}") from None


def fingerprints(findings: list[Finding], root: str | None = None) -> list[Fingerprint]:
    """The fingerprint of each finding, as the SARIF reporter writes it for the same
    findings run from ``root`` (default: the current folder).  ``findings`` are in
    location order, as ``lint()`` returns them: the hash numbers repeats in that order."""
    sources = Sources()
    locator = Locator(root or os.getcwd(), sources)
    return [
        (locator.artifact(finding.location.file)["uri"], line_hash)
        for finding, line_hash in zip(findings, line_hashes(findings, sources))
    ]


def new_findings(findings: list[Finding], baseline: set[Fingerprint]) -> list[Finding]:
    """The findings (in location order) whose fingerprint is not in the baseline."""
    return [f for f, fingerprint in zip(findings, fingerprints(findings)) if fingerprint not in baseline]
