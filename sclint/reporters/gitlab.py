"""GitLab Code Quality report (``sclint check --format gitlab``).

A JSON list of Code Climate issues, the subset GitLab reads from
``artifacts: reports: codequality``: description, check_name, fingerprint, severity
and location (path relative to the repository root, first line).  The fingerprint is
``sclint.fingerprint``'s (file and line hash, as in the SARIF output), so an
issue keeps its identity when lines move and GitLab can tell new issues from old.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import PurePath

from sclint.findings import Finding
from sclint.fingerprint import fingerprints
from sclint.model import Model

#: GitLab's scale is info, minor, major, critical, blocker.
SEVERITY = {"note": "info", "warning": "major", "error": "critical"}


def render(model: Model, findings: list[Finding]) -> str:
    ordered = sorted(findings, key=Finding.sort_key)
    issues = []
    for finding, (uri, line_hash) in zip(ordered, fingerprints(ordered), strict=True):
        issues.append(
            {
                "description": finding.message,
                "check_name": finding.label,
                "fingerprint": hashlib.sha256(f"{uri}\0{line_hash}".encode()).hexdigest()[:32],
                "severity": SEVERITY[finding.severity],
                "location": {
                    "path": PurePath(finding.location.file).as_posix(),
                    "lines": {"begin": max(finding.location.line, 1)},
                },
            }
        )
    return json.dumps(issues, indent=2, ensure_ascii=False) + "\n"
