"""The ``sclint diff`` formats that are text: a terminal summary and the JSON, both pure
functions of the diff's plain data (sclint/diff.py)."""

from __future__ import annotations

import json

SIGNS = {"added": "+", "removed": "-", "changed": "~", "new": "+", "fixed": "-"}


def reaction_text(reaction: dict) -> str:
    targets = f" -> {', '.join(reaction['targets'])}" if reaction["targets"] else ""
    action = f" / {reaction['action']}" if reaction.get("action") else ""
    return f"{reaction['state']}: {reaction['kind']} {reaction['event']}{targets}{action}"


def reaction_change_text(reaction: dict) -> str:
    was = reaction["base"]
    why = []
    if was["action"] != reaction["action"]:
        why.append(f"action {was['action'] or 'none'} -> {reaction['action'] or 'none'}")
    if was["history"] != reaction["history"]:
        why.append(f"history {was['history'] or 'none'} -> {reaction['history'] or 'none'}")
    if was["position"] != reaction["position"]:
        why.append(f"moved from place {was['position'] + 1} to {reaction['position'] + 1} in the list")
    return f"{reaction_text(reaction)} ({'; '.join(why)})"


def aspect_text(value) -> str:
    """A state's parent, region, history or initial states (a list) as words."""
    if isinstance(value, list):
        return ", ".join(value) or "none"
    return str(value)


def state_change_text(state: dict) -> str:
    aspects = [
        f"{aspect} {aspect_text(state[aspect]['base'])} -> {aspect_text(state[aspect]['head'])}"
        for aspect in state
        if aspect != "name"
    ]
    return f"{state['name']}: {'; '.join(aspects)}"


def renaming_text(state: dict) -> str:
    return f"{state['base']} renamed {state['head']}"


def finding_text(finding: dict) -> str:
    return f"{finding['file']}:{finding['line']}: {finding['rule']} {finding['message']}"


def machine_lines(machine: dict) -> list[str]:
    lines = [f"{machine['name']} ({machine['change']})"]
    if "initial" in machine:
        initial = machine["initial"]
        lines.append(f"  ~ initial {aspect_text(initial['base'])} -> {aspect_text(initial['head'])}")
    for change in ("added", "removed"):
        lines += [f"  {SIGNS[change]} state {name}" for name in machine["states"][change]]
    lines += [f"  ~ state {renaming_text(state)}" for state in machine["states"]["renamed"]]
    lines += [f"  ~ state {state_change_text(state)}" for state in machine["states"]["changed"]]
    for change in ("added", "removed"):
        lines += [f"  {SIGNS[change]} reaction {reaction_text(r)}" for r in machine["reactions"][change]]
    lines += [f"  ~ reaction {reaction_change_text(r)}" for r in machine["reactions"]["changed"]]
    lines += [f"  + finding {finding_text(f)}" for f in machine["findings"]["new"]]
    lines += [f"  - fixed {finding_text(f)}" for f in machine["findings"]["fixed"]]
    return lines


def counts(data: dict) -> str:
    changes = [m["change"] for m in data["machines"]]
    if not changes:
        return "no machine changed"
    parts = [f"{changes.count(c)} {c}" for c in ("added", "removed", "changed") if changes.count(c)]
    return f"{len(changes)} machine{'s differ' if len(changes) != 1 else ' differs'} ({', '.join(parts)})"


def render_text(data: dict) -> str:
    lines = [f"sclint diff {data['base']} -> {data['head']}: {counts(data)}"]
    for machine in data["machines"]:
        lines += machine_lines(machine)
    other = data["findings"]
    lines += [f"+ finding {finding_text(f)}" for f in other["new"]]
    lines += [f"- fixed {finding_text(f)}" for f in other["fixed"]]
    return "\n".join(lines) + "\n"


def render_json(data: dict) -> str:
    return json.dumps(data, indent=2) + "\n"


#: The first line of the Markdown: CI finds its earlier comment by it, to update it.
MARKDOWN_MARKER = "<!-- sclint-diff -->"


def cell(value: str) -> str:
    return value.replace("|", "\\|")


def tally(part: dict, keys: tuple[str, ...]) -> str:
    return " ".join(f"{SIGNS[key]}{len(part[key])}" for key in keys)


def renamed_tally(states: dict) -> str:
    return f", {len(states['renamed'])} renamed" if states["renamed"] else ""


def markdown_list(title: str, items: list[str]) -> list[str]:
    return [f"- {title}:", *[f"  - {item}" for item in items]] if items else []


def render_markdown(data: dict, mermaid_blocks: dict[str, str]) -> str:
    """The diff as a pull-request comment: a summary table, then per machine its
    Mermaid drawing (``mermaid_blocks`` by machine name) and what changed in words."""
    lines = [MARKDOWN_MARKER, f"### State machine changes: `{data['base']}` → `{data['head']}`", ""]
    if not data["machines"]:
        lines.append("No state machine changed.")
    else:
        lines += [
            "| Machine | Change | States | Reactions | Findings |",
            "|---|---|---|---|---|",
        ]
        for machine in data["machines"]:
            findings = machine["findings"]
            lines.append(
                f"| `{cell(machine['name'])}` | {machine['change']} "
                f"| {tally(machine['states'], ('added', 'removed', 'changed'))}{renamed_tally(machine['states'])} "
                f"| {tally(machine['reactions'], ('added', 'removed', 'changed'))} "
                f"| {len(findings['new'])} new, {len(findings['fixed'])} fixed |"
            )
    for machine in data["machines"]:
        lines += ["", f"#### `{machine['name']}` ({machine['change']})", ""]
        if machine["name"] in mermaid_blocks:
            lines += ["```mermaid", mermaid_blocks[machine["name"]].rstrip("\n"), "```", ""]
        states, reactions = machine["states"], machine["reactions"]
        lines += markdown_list("States added", [f"`{name}`" for name in states["added"]])
        lines += markdown_list("States removed", [f"`{name}`" for name in states["removed"]])
        lines += markdown_list("States renamed", [f"`{renaming_text(state)}`" for state in states["renamed"]])
        lines += markdown_list("States changed", [f"`{state_change_text(state)}`" for state in states["changed"]])
        lines += markdown_list("Reactions added", [f"`{reaction_text(r)}`" for r in reactions["added"]])
        lines += markdown_list("Reactions removed", [f"`{reaction_text(r)}`" for r in reactions["removed"]])
        lines += markdown_list("Reactions changed", [f"`{reaction_change_text(r)}`" for r in reactions["changed"]])
        lines += markdown_findings(machine["findings"])
    if data["findings"]["new"] or data["findings"]["fixed"]:
        lines += ["", "#### Other findings", ""] + markdown_findings(data["findings"])
    return "\n".join(lines) + "\n"


def markdown_findings(findings: dict) -> list[str]:
    def item(finding: dict) -> str:
        return f"`{finding['file']}:{finding['line']}` **{finding['rule']}** {finding['message']}"

    return markdown_list("New findings", [item(f) for f in findings["new"]]) + markdown_list(
        "Fixed findings", [item(f) for f in findings["fixed"]]
    )
