"""The findings pipeline: every command that shows findings gets them from ``lint()``.

rules -> configuration -> suppressions -> scope -> baseline:

1. the enabled model-phase rules run over the model;
2. the configuration drops the findings its ``per-file-ignores`` ignore and sets the
   configured severities;
3. ``NOSCLINT`` comments silence findings on their lines, and the suppressions-phase
   rule (SC901) reports the comments that silenced nothing;
4. with a scope (the paths given when the model is the whole compile database), only
   the findings located in it are kept;
5. with a baseline, only the findings whose fingerprint it does not hold are kept.
"""

from __future__ import annotations

from collections.abc import Callable

from sclint import suppress
from sclint.analyzer import in_scope
from sclint.baseline import new_findings
from sclint.config import Config
from sclint.findings import Finding
from sclint.fingerprint import Fingerprint
from sclint.model import Model
from sclint.rules import run_all


def lint(
    model: Model,
    config: Config,
    *,
    scope: list[str] | None = None,
    baseline: set[Fingerprint] | None = None,
    read_source: Callable[[str], str] = suppress.read_source,
) -> list[Finding]:
    """The findings to show, sorted by location.  ``scope``: the paths whose findings
    alone are kept (``Session.scope``; None: all); ``read_source(path)`` gives the text
    whose ``NOSCLINT`` comments count (an editor's unsaved text, for ``sclint lsp``)."""
    enabled = config.enabled_rules()
    findings = config.apply(run_all(model, enabled))
    files = sorted(suppress.project_files(model) | {finding.location.file for finding in findings})
    comments = [c for path in files for c in suppress.parse(path, read_source(path))]
    kept = suppress.apply(findings, comments, {r.id for r in enabled})
    for current in enabled:
        if current.phase == "suppressions":
            kept += config.apply(list(current.check(comments)))
    kept.sort(key=Finding.sort_key)
    if scope is not None:
        kept = [f for f in kept if in_scope(f.location.file, scope)]
    if baseline is not None:
        kept = new_findings(kept, baseline)
    return kept
