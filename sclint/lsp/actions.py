"""Code actions: the quick fixes offered on sclint's diagnostics.  Every diagnostic can
be silenced by a ``NOSCLINT`` comment (``suppress.suppression_edit``); a custom reaction
without its ``react()`` gets the declaration added to its state's class."""

from __future__ import annotations

import os
import re
from collections.abc import Sequence

from lsprotocol import types

from sclint import suppress
from sclint.findings import Finding
from sclint.lsp.analysis import Snapshot
from sclint.lsp.positions import line_of, offset_of, uri_of, utf16_length
from sclint.rules import custom_reaction_without_react

#: The rule whose fix is the react() declaration it misses.
MISSING_REACT = custom_reaction_without_react.check.RULE
#: ``namespace sc = boost::statechart;``: the alias a declaration added to the file uses.
STATECHART_ALIAS = re.compile(r"\bnamespace\s+(\w+)\s*=\s*(?:::)?\s*boost\s*::\s*statechart\s*;")


def suppression_text_edit(text: str, line_number: int, code: str) -> types.TextEdit | None:
    """The edit that makes line ``line_number`` (1-based) of ``text`` say ``NOSCLINT(code)``."""
    line = line_of(text, line_number)
    edit = suppress.suppression_edit(line, code)
    if edit is None:
        return None
    index, inserted = edit
    at = types.Position(line_number - 1, utf16_length(line[:index]))
    return types.TextEdit(types.Range(at, at), inserted)


def class_body_end(text: str, start: int) -> int | None:
    """The offset of the ``}`` closing the class whose name is at ``start`` (skipping
    comments, strings and nested braces); None when there is no body."""
    body = None
    depth, at = 0, start
    token = re.compile(r"//[^\n]*|/\*.*?\*/|\"(?:\\.|[^\"\\])*\"|'(?:\\.|[^'\\])*'|[{};]", re.S)
    for match in token.finditer(text, at):
        piece = match.group()
        if piece == "{":
            depth += 1
            body = match.start() if body is None else body
        elif piece == "}":
            depth -= 1
            if depth == 0 and body is not None:
                return match.start()
        elif piece == ";" and body is None:
            return None  # a declaration, not the definition
    return None


def spelled_in(event: str, state: str) -> str:
    """The event's name as code in the state's namespace spells it: ``ns::EvX`` -> ``EvX``
    when the state is in ``ns`` too."""
    scope = state.rsplit("::", 1)[0] + "::" if "::" in state else ""
    return event[len(scope) :] if scope and event.startswith(scope) else event


def react_declaration_edit(snapshot: Snapshot, finding: Finding) -> types.TextEdit | None:
    """The edit that declares ``react( const E & )`` in the state's class body."""
    model = snapshot.model
    state = model.state(finding.subject.usr)
    if state is None:
        return None
    reaction = next((r for r in state.reactions if r.kind == "custom" and r.location == finding.location), None)
    if reaction is None:
        return None
    text = snapshot.text_of(state.location.file)
    end = class_body_end(text, offset_of(text, state.location))
    if end is None:
        return None
    alias = STATECHART_ALIAS.search(text)
    result = f"{alias.group(1)}::result" if alias else "boost::statechart::result"
    line_start = text.rfind("\n", 0, end) + 1
    closing = text[line_start:end]  # the line of the class's closing brace, up to the brace
    indent = closing[: len(closing) - len(closing.lstrip(" \t"))]
    event = spelled_in(model.name(reaction.event), state.name)
    declaration = f"{indent}  {result} react( const {event} & );\n"
    line = text.count("\n", 0, line_start)
    if text[line_start:end].strip():  # the brace ends a line of code: a line of its own before it
        at = types.Position(line, utf16_length(text[line_start:end]))
        return types.TextEdit(types.Range(at, at), "\n" + declaration + indent)
    at = types.Position(line, 0)
    return types.TextEdit(types.Range(at, at), declaration)


def code_actions(snapshot: Snapshot, uri: str, path: str, diagnostics: Sequence[types.Diagnostic]) -> list:
    actions = []
    text = snapshot.text_of(path)
    for diagnostic in diagnostics:
        if diagnostic.source != "sclint" or not isinstance(diagnostic.code, str):
            continue
        line = diagnostic.range.start.line + 1
        edit = suppression_text_edit(text, line, diagnostic.code)
        if edit is not None:
            actions.append(
                types.CodeAction(
                    title=f"Suppress with // NOSCLINT({diagnostic.code})",
                    kind=types.CodeActionKind.QuickFix,
                    diagnostics=[diagnostic],
                    edit=types.WorkspaceEdit(changes={uri: [edit]}),
                )
            )
        if diagnostic.code != MISSING_REACT.id:
            continue
        for finding in snapshot.findings:
            at = finding.location
            if finding.rule == MISSING_REACT.id and os.path.abspath(at.file) == path and at.line == line:
                declaration = react_declaration_edit(snapshot, finding)
                state = snapshot.model.state(finding.subject.usr)
                if declaration is not None and state is not None:
                    state_uri = uri_of(state.location.file)
                    actions.append(
                        types.CodeAction(
                            title="Add the missing react()",
                            kind=types.CodeActionKind.QuickFix,
                            diagnostics=[diagnostic],
                            is_preferred=True,
                            edit=types.WorkspaceEdit(changes={state_uri: [declaration]}),
                        )
                    )
                break
    return actions
