"""SARIF 2.1.0 for code scanning (``sclint check --format sarif``).

One run; the rules are described from their docs; each finding is a result with one
primary location relative to ``%SRCROOT%``.  GitHub's limits are kept: at most
MAX_RESULTS results (the most severe first) and descriptions of at most
MAX_DESCRIPTION characters.  Nothing time-dependent is written, so the same input
gives the same file.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from sclint import __version__
from sclint.docs import help_uri
from sclint.findings import SEVERITIES, Finding
from sclint.fingerprint import Sources, file_uri, line_hashes
from sclint.model import Location, Model

if TYPE_CHECKING:
    from sclint.rules import Rule

SCHEMA_URI = "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
INFORMATION_URI = "https://github.com/sclint/sclint"
SRCROOT = "%SRCROOT%"
MAX_RESULTS = 25_000
MAX_DESCRIPTION = 1_024
#: How sure a rule's finding is real, by the rule's default severity: sclint's notes
#: point at code that is often written so on purpose (a state left only through its
#: outer state), so code scanning may rank them below the warnings.
PRECISION = {"error": "very-high", "warning": "high", "note": "medium"}
IDENTIFIER = re.compile(r"[A-Za-z_]\w*")


def truncate(text: str, limit: int = MAX_DESCRIPTION) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def doc_section(doc: str, heading: str) -> str:
    """The text under ``## heading`` in a rule's doc, joined into one paragraph."""
    match = re.search(rf"^## {re.escape(heading)}\s*$(.*?)(?=^## |\Z)", doc, re.MULTILINE | re.DOTALL)
    return " ".join(match.group(1).split()) if match else ""


def rule_descriptor(rule: Rule) -> dict:
    return {
        "id": rule.id,
        "name": rule.name,
        "shortDescription": {"text": truncate(rule.summary)},
        "fullDescription": {"text": truncate(doc_section(rule.doc, "What it does") or rule.summary)},
        "help": {"text": rule.doc, "markdown": rule.doc},
        "helpUri": help_uri(rule.id, rule.name),
        "defaultConfiguration": {"level": rule.severity},
        "properties": {"tags": list(rule.tags), "precision": PRECISION[rule.severity]},
    }


class Locator:
    """SARIF physical locations: paths under the source root relative to ``%SRCROOT%``,
    others as absolute file URIs."""

    def __init__(self, root: str, sources: Sources):
        self.root = os.path.abspath(root)
        self.sources = sources

    def artifact(self, path: str) -> dict:
        uri, below_root = file_uri(path, self.root)
        return {"uri": uri, "uriBaseId": SRCROOT} if below_root else {"uri": uri}

    def region(self, location: Location) -> dict | None:
        """From the location to the end of the name that starts there (one column if none)."""
        if location.line < 1:
            return None
        if location.column < 1:
            return {"startLine": location.line}
        name = IDENTIFIER.match(self.sources.line(location.file, location.line), location.column - 1)
        end = location.column + (len(name.group()) if name else 1)
        return {
            "startLine": location.line,
            "startColumn": location.column,
            "endLine": location.line,
            "endColumn": end,
        }

    def physical(self, location: Location) -> dict:
        physical = {"artifactLocation": self.artifact(location.file)}
        region = self.region(location)
        if region:
            physical["region"] = region
        return physical


def most_severe(findings: list[Finding], limit: int) -> list[Finding]:
    """At most ``limit`` findings, the most severe kept, in location order."""
    if len(findings) <= limit:
        return findings
    ranked = sorted(findings, key=lambda f: (-SEVERITIES.index(f.severity), f.sort_key()))
    return sorted(ranked[:limit], key=Finding.sort_key)


def notifications(model: Model, locator: Locator, left_out: int) -> list[dict]:
    """What went wrong while analysing: files without facts, clang's errors, results cut."""
    found = [
        {
            "level": "error",
            "message": {"text": f"no facts from this file: {failure.message}"},
            "locations": [{"physicalLocation": {"artifactLocation": locator.artifact(failure.file)}}],
        }
        for failure in sorted(model.failures)
    ]
    found += [
        {
            "level": "error",
            "message": {"text": f"clang {diagnostic.severity}: {diagnostic.message}"},
            "locations": [
                {"physicalLocation": locator.physical(Location(diagnostic.file, diagnostic.line, diagnostic.column))}
            ],
        }
        for diagnostic in sorted(model.diagnostics)
        if diagnostic.severity in ("error", "fatal")
    ]
    if left_out:
        found.append(
            {
                "level": "warning",
                "message": {"text": f"{left_out} results left out: code scanning takes at most {MAX_RESULTS} a run"},
            }
        )
    return found


def render(
    model: Model,
    findings: list[Finding],
    rules: list[Rule],
    *,
    source_root: str | None = None,
    read_source: Callable[[str], str] | None = None,
    problems: tuple[str, ...] = (),
) -> str:
    """The SARIF log of one run as JSON text.

    ``source_root`` is the folder ``%SRCROOT%`` stands for (default: the current folder,
    which the model's relative paths are relative to); ``read_source(path)`` gives a
    file's text, for regions and fingerprints.  ``problems``: inputs other than the
    sources that could not be used (a recording that is not one), each a sentence, as
    error notifications of an unsuccessful run.  ``rules`` are the rules the log
    describes (the command line gives every rule sclint has).
    """
    root = os.path.abspath(source_root or os.getcwd())
    sources = Sources(read_source)
    locator = Locator(root, sources)
    rule_index = {rule.id: index for index, rule in enumerate(rules)}
    ordered = sorted(findings, key=Finding.sort_key)
    kept = most_severe(ordered, MAX_RESULTS)

    results = []
    for finding, line_hash in zip(kept, line_hashes(kept, sources), strict=True):
        result: dict[str, object] = {"ruleId": finding.rule}
        if finding.rule in rule_index:
            result["ruleIndex"] = rule_index[finding.rule]
        result |= {
            "level": finding.severity,
            "message": {"text": finding.message},
            "locations": [{"physicalLocation": locator.physical(finding.location)}],
            "partialFingerprints": {"primaryLocationLineHash": line_hash},
        }
        if finding.related:
            result["relatedLocations"] = [
                {
                    "id": index,
                    "physicalLocation": locator.physical(related.location),
                    "message": {"text": related.message},
                }
                for index, related in enumerate(finding.related)
            ]
        results.append(result)

    run = {
        "tool": {
            "driver": {
                "name": "sclint",
                "version": __version__,
                "semanticVersion": __version__,
                "informationUri": INFORMATION_URI,
                "rules": [rule_descriptor(rule) for rule in rules],
            }
        },
        "invocations": [
            {
                "executionSuccessful": not model.failures and not problems,
                "toolExecutionNotifications": notifications(model, locator, len(ordered) - len(kept))
                + [{"level": "error", "message": {"text": problem}} for problem in problems],
            }
        ],
        "originalUriBaseIds": {SRCROOT: {"uri": Path(root).as_uri().rstrip("/") + "/"}},
        "results": results,
    }
    log = {"$schema": SCHEMA_URI, "version": "2.1.0", "runs": [run]}
    return json.dumps(log, indent=2, ensure_ascii=False) + "\n"
