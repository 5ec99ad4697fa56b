"""Findings as one JSON document: ``{"findings": [...], "summary": {...}, "diagnostics": [...]}``,
the diagnostics being every error clang reported in a project file (SC001 sums up
those that followed a missing header)."""

from __future__ import annotations

import json
from collections import Counter

from sclint.findings import SEVERITIES, Finding
from sclint.model import Model, project_errors


def finding_to_json(finding: Finding) -> dict:
    return {
        "rule": finding.rule,
        "name": finding.rule_name,
        "severity": finding.severity,
        "message": finding.message,
        "subject": finding.subject.name,
        "location": finding.location.to_json(),
        "related": [{"message": r.message, "location": r.location.to_json()} for r in finding.related],
    }


def render(model: Model, findings: list[Finding]) -> str:
    counts = Counter(f.severity for f in findings)
    document = {
        "findings": [finding_to_json(f) for f in findings],
        "summary": {
            **{severity: counts[severity] for severity in SEVERITIES},
            "files": len(model.files),
            "failures": [{"file": f.file, "message": f.message} for f in model.failures],
        },
        "diagnostics": [d.to_json() for d in project_errors(model.diagnostics)],
    }
    return json.dumps(document, indent=2) + "\n"
