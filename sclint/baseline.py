"""Baselines: adopting sclint on existing code without fixing everything first.

``sclint check --format sarif -o old.sarif`` records today's findings; a later
``sclint check --baseline old.sarif`` reports only the findings whose fingerprint
(``sclint.fingerprint``) is not in it: the SARIF artifact URI with its
``primaryLocationLineHash``.  Make and use a baseline from the same folder: URIs are
relative to it.
"""

from __future__ import annotations

import json

from sclint import UserError
from sclint.findings import Finding
from sclint.fingerprint import Fingerprint, fingerprints


class BaselineError(UserError):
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


def new_findings(findings: list[Finding], baseline: set[Fingerprint]) -> list[Finding]:
    """The findings (in location order) whose fingerprint is not in the baseline."""
    return [f for f, fingerprint in zip(findings, fingerprints(findings), strict=True) if fingerprint not in baseline]
