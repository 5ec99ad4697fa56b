"""Findings as diagnostics, published for each open document."""

from __future__ import annotations

import os

from lsprotocol import types

from sclint.docs import help_uri
from sclint.findings import Finding
from sclint.lsp.analysis import Snapshot
from sclint.lsp.positions import range_of, uri_of

SEVERITY = {
    "error": types.DiagnosticSeverity.Error,
    "warning": types.DiagnosticSeverity.Warning,
    "note": types.DiagnosticSeverity.Information,
}


def diagnostic_of(finding: Finding, snapshot: Snapshot) -> types.Diagnostic:
    related = [
        types.DiagnosticRelatedInformation(
            location=types.Location(uri_of(r.location.file), range_of(r.location, snapshot.text_of(r.location.file))),
            message=r.message,
        )
        for r in finding.related
    ]
    return types.Diagnostic(
        range=range_of(finding.location, snapshot.text_of(finding.location.file)),
        message=finding.message,
        severity=SEVERITY[finding.severity],
        code=finding.rule,
        code_description=types.CodeDescription(href=help_uri(finding.rule, finding.rule_name)),
        source="sclint",
        related_information=related or None,
    )


def diagnostics_by_file(snapshot: Snapshot) -> dict[str, list[types.Diagnostic]]:
    """Each open document's diagnostics (an empty list clears the editor's)."""
    found: dict[str, list[types.Diagnostic]] = {path: [] for path in snapshot.texts}
    for finding in snapshot.findings:
        path = os.path.abspath(finding.location.file)
        if path in found:
            found[path].append(diagnostic_of(finding, snapshot))
    for failure in snapshot.model.failures:  # a TU that gave no facts: said where the user looks
        path = os.path.abspath(failure.file)
        if path in found:
            found[path].append(
                types.Diagnostic(
                    range=types.Range(types.Position(0, 0), types.Position(0, 0)),
                    message=f"sclint could not analyse this file: {failure.message}",
                    severity=types.DiagnosticSeverity.Error,
                    source="sclint",
                )
            )
    return found
