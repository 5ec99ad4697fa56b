"""GitHub Actions workflow commands (``sclint check --format github``).

Each finding becomes ``::warning file=F,line=L,col=C,title=SC101 unreachable-state::message``,
which a workflow run shows as an annotation on the line.  Escaping follows the Actions
toolkit (``@actions/core`` command.ts): ``%``, CR and LF in the message; also ``:`` and
``,`` in property values, where they would end the value.
"""

from __future__ import annotations

from sclint.findings import Finding
from sclint.model import Location, Model

#: Workflow commands know error, warning and notice.
COMMAND = {"error": "error", "warning": "warning", "note": "notice"}


def escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def escape_property(text: str) -> str:
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


def command(level: str, message: str, properties: dict[str, str | int]) -> str:
    listed = ",".join(f"{key}={escape_property(str(value))}" for key, value in properties.items())
    return f"::{COMMAND[level]} {listed}::{escape_data(message)}"


def position(location: Location) -> dict[str, str | int]:
    """file, and line and col where known (0 means unknown in the model)."""
    known: dict[str, str | int] = {"file": location.file}
    if location.line >= 1:
        known["line"] = location.line
        if location.column >= 1:
            known["col"] = location.column
    return known


def render(model: Model, findings: list[Finding]) -> str:
    """One annotation per finding (its notes appended to the message), then one error per
    file that gave no facts; in location order."""
    lines = []
    for finding in sorted(findings, key=Finding.sort_key):
        message = "\n".join(
            [finding.message] + [f"note: {r.location.file}:{r.location.line}: {r.message}" for r in finding.related]
        )
        lines.append(command(finding.severity, message, position(finding.location) | {"title": finding.label}))
    lines += [
        command("error", f"no facts from this file: {failure.message}", {"file": failure.file, "title": "sclint"})
        for failure in sorted(model.failures)
    ]
    return "".join(line + "\n" for line in lines)
