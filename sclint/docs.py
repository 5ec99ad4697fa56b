"""The rules reference in markdown, generated from the rules' docstrings.

``sclint rule ID`` prints one rule's page; ``sclint rules --markdown -o docs/rules.md``
writes the whole reference (a test fails when the committed file is stale).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # only named: the reporters that link to a rule's page load no rule module
    from sclint.rules import Rule

REFERENCE_COMMAND = "sclint rules --markdown -o docs/rules.md"
#: Where the rules reference is published (the project's home, pyproject.toml's Homepage).
REFERENCE_URI = "https://github.com/sclint/sclint/blob/main/docs/rules.md"


def rule_markdown(rule: Rule, depth: int = 1) -> str:
    """A rule's page: its title at heading ``depth``, its doc's sections one level below."""
    shift = "#" * (depth - 1)
    summary, _, body = rule.doc.partition("\n")
    lines, in_code = [], False
    for line in body.strip().splitlines():
        if line.startswith("```"):
            in_code = not in_code
        elif line.startswith("#") and not in_code:  # a section heading, not a C++ #include
            line = shift + line
        lines.append(line)
    title = f"{'#' * depth} {rule.id} {rule.name}"
    return f"{title}\n\n{summary}\n\nDefault severity: **{rule.severity}**.\n\n" + "\n".join(lines) + "\n"


def reference_markdown(rules: list[Rule]) -> str:
    table = ["| id | name | severity | what it reports |", "| --- | --- | --- | --- |"]
    table += [f"| {r.id} | [{r.name}](#{anchor(r.id, r.name)}) | {r.severity} | {r.summary} |" for r in rules]
    pages = [rule_markdown(r, depth=2) for r in rules]
    return (
        "# Rules\n\n"
        f"<!-- Generated from the rules' docstrings by `{REFERENCE_COMMAND}`; do not edit. -->\n\n"
        + "\n".join(table)
        + "\n\n"
        + "\n".join(pages)
    )


def anchor(rule_id: str, name: str) -> str:
    """GitHub's anchor for the rule's heading ("SC101 unreachable-state")."""
    return f"{rule_id.lower()}-{name}"


def help_uri(rule_id: str, name: str) -> str:
    """The rule's section of the published rules reference (SARIF's ``helpUri``, the
    editor's link from a finding's diagnostic)."""
    return f"{REFERENCE_URI}#{anchor(rule_id, name)}"
