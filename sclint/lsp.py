"""sclint as a language server (``sclint lsp``, over stdio), for the editors clangd serves.

The findings of the C++ files the editor has open are published as diagnostics, from
the editor's text: an unsaved buffer goes to clang as an unsaved file
(``Request.unsaved``), never into the facts cache.  Each analysis is the command line's:
the compile database found as ``sclint check`` finds it (the workspace folder being the
current folder), every TU of it analysed (the others from the shared facts cache), and
the findings from the one pipeline (``lint``), so whole-model findings (an unreachable
state, an unused event) follow an edit into every open file they land in.

On top: hover on a state's or an event's name (its place in the hierarchy, its
reactions, the findings about it), code actions (a ``NOSCLINT`` comment; the missing
``react()`` declaration), and the diagram of a machine (the ``sclint.diagram`` command,
offered as a code lens on each machine).  Nothing here touches libclang: positions are
matched to the model's locations.
"""

from __future__ import annotations

import asyncio
import logging
import os
import re
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse

from lsprotocol import types
from pygls.lsp.server import LanguageServer

from sclint import UserError, __version__, suppress
from sclint.analyzer import HEADER_SUFFIXES, OTHER_CODE_SUFFIXES, SOURCE_SUFFIXES, analyze
from sclint.analyzer.runner import default_jobs
from sclint.docs import help_uri
from sclint.findings import Finding
from sclint.graphviz import DotError, GraphvizMissing, run_dot
from sclint.lint import lint
from sclint.model import Event, Location, Machine, Model, State
from sclint.reporters import table
from sclint.reporters.dot import to_dot
from sclint.reporters.mermaid import to_mermaid
from sclint.reporters.names import Namer
from sclint.rules import custom_reaction_without_react
from sclint.session import prepare

#: After an edit, the analysis waits this long for the next keystroke (initializationOptions' debounceMs).
DEBOUNCE_MS = 300
DIAGRAM_COMMAND = "sclint.diagram"
#: The rule whose fix is the react() declaration it misses.
MISSING_REACT = custom_reaction_without_react.check.RULE
CPP_SUFFIXES = SOURCE_SUFFIXES + HEADER_SUFFIXES + OTHER_CODE_SUFFIXES
SEVERITY = {
    "error": types.DiagnosticSeverity.Error,
    "warning": types.DiagnosticSeverity.Warning,
    "note": types.DiagnosticSeverity.Information,
}
IDENTIFIER = re.compile(r"[A-Za-z_]\w*")
#: ``namespace sc = boost::statechart;``: the alias a declaration added to the file uses.
STATECHART_ALIAS = re.compile(r"\bnamespace\s+(\w+)\s*=\s*(?:::)?\s*boost\s*::\s*statechart\s*;")


#: The keys of ``initializationOptions`` the server reads (docs/editors.md says what each is).
OPTIONS = ("compileCommandsDir", "flags", "debounceMs")


@dataclass
class Settings:
    """What the client says in ``initializationOptions`` (all optional; OPTIONS)."""

    compile_commands_dir: str | None = None  # as -p
    flags: list[str] = field(default_factory=list)  # as after --
    debounce: float = DEBOUNCE_MS / 1000

    @classmethod
    def from_options(cls, options) -> Settings:
        options = options if isinstance(options, dict) else {}
        flags = options.get("flags") or []
        directory = options.get("compileCommandsDir")
        debounce = options.get("debounceMs", DEBOUNCE_MS)
        return cls(
            compile_commands_dir=directory if isinstance(directory, str) and directory else None,
            flags=[str(flag) for flag in flags] if isinstance(flags, list) else [],
            debounce=max(float(debounce), 0.0) / 1000 if isinstance(debounce, (int, float)) else DEBOUNCE_MS / 1000,
        )


@dataclass
class Analysis:
    """One run over the open documents' text: the model, its findings, and the text they
    were found in (positions are converted against that text, not the newer one)."""

    model: Model
    findings: list[Finding]
    texts: dict[str, str]  # absolute path -> the text analysed (open documents)
    problem: str = ""  # why there is no model (a bad configuration or database), else ""

    def text_of(self, path: str) -> str:
        return text_of(self.texts, path)


def text_of(texts: dict[str, str], path: str) -> str:
    """A file's text: the editor's when it is open, else the file on disk's."""
    path = os.path.abspath(path)
    return texts[path] if path in texts else suppress.read_source(path)


def run_analysis(texts: dict[str, str], settings: Settings) -> Analysis:
    """The model and findings of the open documents, as ``sclint check`` on them would
    give, with the editor's text of those that differ from the file on disk."""
    unsaved = {
        path: text for path, text in texts.items() if not os.path.isfile(path) or suppress.read_source(path) != text
    }
    try:
        session = prepare(
            sorted(texts),
            build_dir=settings.compile_commands_dir,
            extra_args=settings.flags,
            jobs=default_jobs(),
            unsaved=unsaved,
        )
        model = analyze(session.request)
        findings = lint(model, session.config, read_source=lambda path: text_of(texts, path))
    except UserError as err:  # a configuration, database or input sclint cannot use
        return Analysis(Model(), [], texts, problem=str(err))
    return Analysis(model, findings, texts)


# -- positions: the model's (1-based line, byte column) against LSP's (0-based, UTF-16) ----


def path_of(uri: str) -> str | None:
    parsed = urlparse(uri)
    return os.path.abspath(unquote(parsed.path)) if parsed.scheme == "file" else None


def uri_of(path: str) -> str:
    return Path(os.path.abspath(path)).as_uri()


def line_of(text: str, number: int) -> str:
    """Line ``number`` (1-based) of ``text``, "" past its end."""
    lines = text.splitlines()
    return lines[number - 1] if 0 < number <= len(lines) else ""


def character_of(line: str, byte_column: int) -> tuple[int, int]:
    """(index in the str, LSP character) of a 1-based byte column of ``line``."""
    prefix = line.encode("utf-8")[: max(byte_column - 1, 0)].decode("utf-8", "ignore")
    return len(prefix), utf16_length(prefix)


def utf16_length(text: str) -> int:
    return len(text.encode("utf-16-le")) // 2


def index_of(line: str, character: int) -> int:
    """The str index of an LSP character (UTF-16 units) of ``line``."""
    units = 0
    for index, ch in enumerate(line):
        if units >= character:
            return index
        units += 2 if ord(ch) > 0xFFFF else 1
    return len(line)


def range_of(location: Location, text: str) -> types.Range:
    """From the location to the end of the name that starts there (the whole line when the
    column is unknown, the first line when the line is)."""
    if location.line < 1:
        return types.Range(types.Position(0, 0), types.Position(0, 0))
    line = line_of(text, location.line)
    if location.column < 1:
        return types.Range(types.Position(location.line - 1, 0), types.Position(location.line - 1, utf16_length(line)))
    index, start = character_of(line, location.column)
    name = IDENTIFIER.match(line, index)
    end = start + (utf16_length(name.group()) if name else 1)
    return types.Range(types.Position(location.line - 1, start), types.Position(location.line - 1, end))


# -- diagnostics ------------------------------------------------------------------------


def diagnostic_of(finding: Finding, analysis: Analysis) -> types.Diagnostic:
    related = [
        types.DiagnosticRelatedInformation(
            location=types.Location(uri_of(r.location.file), range_of(r.location, analysis.text_of(r.location.file))),
            message=r.message,
        )
        for r in finding.related
    ]
    return types.Diagnostic(
        range=range_of(finding.location, analysis.text_of(finding.location.file)),
        message=finding.message,
        severity=SEVERITY.get(finding.severity, types.DiagnosticSeverity.Warning),
        code=finding.rule,
        code_description=types.CodeDescription(href=help_uri(finding.rule, finding.rule_name)),
        source="sclint",
        related_information=related or None,
    )


def diagnostics_by_file(analysis: Analysis) -> dict[str, list[types.Diagnostic]]:
    """Each open document's diagnostics (an empty list clears the editor's)."""
    found: dict[str, list[types.Diagnostic]] = {path: [] for path in analysis.texts}
    for finding in analysis.findings:
        path = os.path.abspath(finding.location.file)
        if path in found:
            found[path].append(diagnostic_of(finding, analysis))
    for failure in analysis.model.failures:  # a TU that gave no facts: said where the user looks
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


# -- what is under the cursor -----------------------------------------------------------


def word_at(text: str, position: types.Position) -> tuple[str, int] | None:
    """The identifier at ``position`` and its 1-based byte column, or None."""
    line = line_of(text, position.line + 1)
    index = index_of(line, position.character)
    for match in IDENTIFIER.finditer(line):
        if match.start() <= index <= match.end():
            return match.group(), len(line[: match.start()].encode("utf-8")) + 1
    return None


def short_name(name: str) -> str:
    """``ns::Outer<int>::Inner`` -> ``Inner``: the name a declaration spells."""
    return re.sub(r"<.*>", "", name).rsplit("::", 1)[-1]


def thing_at(analysis: Analysis, path: str, text: str, position: types.Position) -> Machine | State | Event | None:
    """The machine, state or event whose name is under the cursor (in ``text``, the
    document's): among those of that name in the model, the one defined right there, else
    one defined in this file, else the first."""
    found = word_at(text, position)
    if found is None:
        return None
    word, column = found
    model = analysis.model
    named = [
        thing
        for thing in [*model.machines.values(), *model.states(), *model.events.values()]
        if short_name(thing.name) == word
    ]

    def rank(thing) -> int:
        at = thing.location
        here = os.path.abspath(at.file) == path
        return 0 if here and at.line == position.line + 1 and at.column == column else 1 if here else 2

    return min(named, key=rank, default=None)


def machine_at(analysis: Analysis, path: str, position: types.Position) -> Machine | None:
    """The machine of the name under the cursor, else the last one defined above it in this
    file, else the file's first."""
    thing = thing_at(analysis, path, analysis.text_of(path), position)
    machines = analysis.model.machines
    if isinstance(thing, Machine):
        return thing
    if isinstance(thing, State):
        return machines.get(thing.machine)
    here = sorted((m for m in machines.values() if os.path.abspath(m.location.file) == path), key=lambda m: m.location)
    above = [m for m in here if m.location.line <= position.line + 1]
    return above[-1] if above else here[0] if here else None


# -- hover --------------------------------------------------------------------------------


def reactions_markdown(rows: list[table.Row], columns: tuple[str, ...]) -> str:
    """The table's ``columns`` (by ``table.COLUMNS``' names) of ``rows``, as a Markdown
    table headed by the table's own headings; "" for no rows."""
    at = [table.COLUMNS.index(name) for name in columns]
    heading = tuple(table.HEADINGS[i].lower() for i in at)
    cells = [tuple(row.cells()[i] for i in at) for row in rows]
    return table.markdown_table(heading, cells).rstrip() if rows else ""


def hover_markdown(analysis: Analysis, thing: Machine | State | Event) -> str:
    """A state: its path in its machine and its reactions; an event: the reactions to
    it; a machine: its kind and size.  Each with its findings.  The reactions are the
    rows ``sclint table`` shows, named as every output names them (reporters/names.py)."""
    model = analysis.model
    if isinstance(thing, State):
        machine = model.machines[thing.machine]
        parts = [f"**state** `{Namer(model, machine).path(thing.usr)}` of `{machine.name}`"]
        rows = [row for row in table.machine_rows(model, machine) if row.reaction.state == thing.usr]
        parts.append(reactions_markdown(rows, ("event", "kind", "targets", "action")) or "No reactions.")
    elif isinstance(thing, Event):
        parts = [f"**event** `{thing.name}`"]
        rows = [row for row in table.rows(model) if row.reaction.event == thing.usr]
        columns = ("machine", "state", "kind", "targets", "action")
        parts.append(reactions_markdown(rows, columns) or "No state reacts to it.")
    else:
        parts = [f"**state machine** `{thing.name}` ({thing.kind}, {len(thing.states)} states)"]
    about = [f for f in analysis.findings if f.subject.usr == thing.usr]
    if about:
        parts.append("**Findings**\n\n" + "\n".join(f"- {f.label}: {f.message}" for f in about))
    return "\n\n".join(parts)


# -- code actions -------------------------------------------------------------------------


def suppression_edit(text: str, line_number: int, rule: str) -> types.TextEdit | None:
    """The edit that makes line ``line_number`` (1-based) say ``NOSCLINT(rule)``: the rule
    added to a NOSCLINT(...) already there, else a comment at the end of the line; None
    when a bare NOSCLINT silences the line already."""
    line = line_of(text, line_number)
    existing = next((m for m in suppress.COMMENT.finditer(line) if not m["next"]), None)
    if existing is not None:
        if existing["codes"] is None:
            return None
        end = existing.end("codes")
        at = types.Position(line_number - 1, utf16_length(line[:end]))
        return types.TextEdit(types.Range(at, at), f", {rule}" if existing["codes"].strip() else rule)
    at = types.Position(line_number - 1, utf16_length(line))
    return types.TextEdit(types.Range(at, at), f"  // NOSCLINT({rule})")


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


def offset_of(text: str, location: Location) -> int:
    lines = text.splitlines(keepends=True)
    before = sum(len(line) for line in lines[: location.line - 1])
    return before + character_of(line_of(text, location.line), location.column)[0]


def spelled_in(event: str, state: str) -> str:
    """The event's name as code in the state's namespace spells it: ``ns::EvX`` -> ``EvX``
    when the state is in ``ns`` too."""
    scope = state.rsplit("::", 1)[0] + "::" if "::" in state else ""
    return event[len(scope) :] if scope and event.startswith(scope) else event


def react_declaration_edit(analysis: Analysis, finding: Finding) -> types.TextEdit | None:
    """The edit that declares ``react( const E & )`` in the state's class body."""
    model = analysis.model
    state = model.state(finding.subject.usr)
    if state is None:
        return None
    reaction = next((r for r in state.reactions if r.kind == "custom" and r.location == finding.location), None)
    if reaction is None:
        return None
    text = analysis.text_of(state.location.file)
    end = class_body_end(text, offset_of(text, state.location))
    if end is None:
        return None
    alias = STATECHART_ALIAS.search(text)
    result = f"{alias.group(1)}::result" if alias else "boost::statechart::result"
    line_start = text.rfind("\n", 0, end) + 1
    indent = re.match(r"[ \t]*", text[line_start:]).group()
    event = spelled_in(model.name(reaction.event), state.name)
    declaration = f"{indent}  {result} react( const {event} & );\n"
    line = text.count("\n", 0, line_start)
    if text[line_start:end].strip():  # the brace ends a line of code: a line of its own before it
        at = types.Position(line, utf16_length(text[line_start:end]))
        return types.TextEdit(types.Range(at, at), "\n" + declaration + indent)
    at = types.Position(line, 0)
    return types.TextEdit(types.Range(at, at), declaration)


def code_actions(analysis: Analysis, uri: str, path: str, diagnostics: list[types.Diagnostic]) -> list:
    actions = []
    text = analysis.text_of(path)
    for diagnostic in diagnostics:
        if diagnostic.source != "sclint" or not isinstance(diagnostic.code, str):
            continue
        line = diagnostic.range.start.line + 1
        edit = suppression_edit(text, line, diagnostic.code)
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
        for finding in analysis.findings:
            at = finding.location
            if finding.rule == diagnostic.code and os.path.abspath(at.file) == path and at.line == line:
                declaration = react_declaration_edit(analysis, finding)
                if declaration is not None:
                    state_uri = uri_of(analysis.model.state(finding.subject.usr).location.file)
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


# -- diagrams -----------------------------------------------------------------------------


def diagram_of(analysis: Analysis, machine: Machine) -> dict:
    """The machine's diagram as Mermaid text and as SVG (drawn by Graphviz's dot)."""
    model, findings = analysis.model, analysis.findings
    drawn = {"machine": machine.name, "mermaid": to_mermaid(model, findings, machines=[machine.usr]), "svg": ""}
    try:
        drawn["svg"] = run_dot(to_dot(model, findings, machines=[machine.usr]), "svg").decode("utf-8")
    except (GraphvizMissing, DotError) as err:
        drawn["error"] = str(err)
    return drawn


# -- the server ---------------------------------------------------------------------------


class SclintServer(LanguageServer):
    def __init__(self):
        super().__init__("sclint", __version__)
        self.settings = Settings()
        self.analysis = Analysis(Model(), [], {})
        self.lock = asyncio.Lock()
        self.timer: asyncio.TimerHandle | None = None
        self.analysed: dict[str, str] | None = None  # the texts of the last analysis

    def open_texts(self) -> dict[str, str]:
        texts = {}
        for uri, document in self.workspace.text_documents.items():
            path = path_of(uri)
            if path and path.endswith(CPP_SUFFIXES):
                texts[path] = document.source
        return texts

    def schedule(self, delay: float, files_changed: bool = False) -> None:
        """Analyse after ``delay`` seconds, unless asked again meanwhile (the debounce).
        ``files_changed``: files on disk may have changed (a save), so even the same
        open texts are analysed again."""
        if files_changed:
            self.analysed = None
        if self.timer is not None:
            self.timer.cancel()
        self.timer = asyncio.get_running_loop().call_later(delay, self.start_refresh)

    def start_refresh(self) -> None:
        self.timer = None
        asyncio.ensure_future(self.refresh())

    async def refresh(self) -> None:
        """Analyse the open documents' text and publish every open document's diagnostics;
        one analysis at a time, the latest text when it starts."""
        async with self.lock:
            texts = self.open_texts()
            if texts == self.analysed or not texts:
                return
            started = time.monotonic()
            try:
                analysis = await asyncio.to_thread(run_analysis, texts, self.settings)
            except Exception:  # a bug in sclint: said in one sentence, the details in the log, the server kept
                logging.exception("the analysis failed")
                message = "sclint: the analysis failed on an internal error (the server's log has the details)"
                self.window_show_message(types.ShowMessageParams(types.MessageType.Error, message))
                return
            self.analysis, self.analysed = analysis, texts
            if analysis.problem:
                message = types.ShowMessageParams(types.MessageType.Error, f"sclint: {analysis.problem}")
                self.window_show_message(message)
            model = analysis.model
            self.window_log_message(
                types.LogMessageParams(
                    types.MessageType.Log,
                    f"sclint: analysed {len(model.files)} translation units in {time.monotonic() - started:.2f} s "
                    f"({len(model.from_cache)} from the cache, {len(model.failures)} failed)",
                )
            )
            for path, diagnostics in diagnostics_by_file(analysis).items():
                document = self.workspace.text_documents.get(uri_of(path))
                version = document.version if document is not None and texts[path] == document.source else None
                self.text_document_publish_diagnostics(
                    types.PublishDiagnosticsParams(uri=uri_of(path), diagnostics=diagnostics, version=version)
                )


server = SclintServer()


@server.feature(types.INITIALIZE)
def initialize(ls: SclintServer, params: types.InitializeParams) -> None:
    """The workspace folder becomes the current folder, where ``sclint check`` would run:
    relative paths, the compile database's search and the cache folder are as there."""
    folders = params.workspace_folders or []
    root = path_of(folders[0].uri) if folders else path_of(params.root_uri) if params.root_uri else params.root_path
    if root and os.path.isdir(root):
        os.chdir(root)
    ls.settings = Settings.from_options(params.initialization_options)


@server.feature(types.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: SclintServer, params: types.DidOpenTextDocumentParams) -> None:
    ls.schedule(0, files_changed=True)


@server.feature(types.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: SclintServer, params: types.DidSaveTextDocumentParams) -> None:
    ls.schedule(0, files_changed=True)


@server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: SclintServer, params: types.DidChangeTextDocumentParams) -> None:
    ls.schedule(ls.settings.debounce)


@server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: SclintServer, params: types.DidCloseTextDocumentParams) -> None:
    """Its diagnostics go; the others are found again with the file on disk's text."""
    ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=params.text_document.uri, diagnostics=[]))
    ls.schedule(0)


@server.feature(types.TEXT_DOCUMENT_HOVER)
def hover(ls: SclintServer, params: types.HoverParams) -> types.Hover | None:
    path = path_of(params.text_document.uri)
    text = ls.workspace.get_text_document(params.text_document.uri).source
    thing = thing_at(ls.analysis, path, text, params.position) if path else None
    if thing is None:
        return None
    return types.Hover(types.MarkupContent(types.MarkupKind.Markdown, hover_markdown(ls.analysis, thing)))


@server.feature(
    types.TEXT_DOCUMENT_CODE_ACTION, types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix])
)
def code_action(ls: SclintServer, params: types.CodeActionParams) -> list:
    """None while the editor's buffer has changed since it was analysed: the edits would be
    made against text that is no longer there (the next analysis brings them back)."""
    uri = params.text_document.uri
    path = path_of(uri)
    if path is None or ls.analysis.texts.get(path) != ls.workspace.get_text_document(uri).source:
        return []
    return code_actions(ls.analysis, uri, path, params.context.diagnostics)


@server.feature(types.TEXT_DOCUMENT_CODE_LENS)
def code_lens(ls: SclintServer, params: types.CodeLensParams) -> list[types.CodeLens]:
    path = path_of(params.text_document.uri)
    lenses = []
    for machine in ls.analysis.model.machines.values():
        if path and os.path.abspath(machine.location.file) == path:
            argument = {"uri": params.text_document.uri, "machine": machine.name}
            lenses.append(
                types.CodeLens(
                    range=range_of(machine.location, ls.analysis.text_of(path)),
                    command=types.Command(title="Show diagram", command=DIAGRAM_COMMAND, arguments=[argument]),
                )
            )
    return lenses


@server.command(DIAGRAM_COMMAND)
def diagram_command(ls: SclintServer, *arguments) -> dict | None:
    """``[{"machine": NAME}]`` (qualified or not), or ``[{"uri": ..., "position": {...}}]``
    for the machine under the cursor: its diagram, or None when there is no such machine."""
    argument = arguments[0] if arguments and isinstance(arguments[0], dict) else {}
    machines = ls.analysis.model.machines.values()
    wanted = argument.get("machine")
    if isinstance(wanted, str):
        machine = next((m for m in machines if wanted in (m.name, short_name(m.name))), None)
    else:
        path = path_of(str(argument.get("uri", "")))
        spot = argument.get("position") if isinstance(argument.get("position"), dict) else {}
        position = types.Position(int(spot.get("line", 0)), int(spot.get("character", 0)))
        machine = machine_at(ls.analysis, path, position) if path else None
    return diagram_of(ls.analysis, machine) if machine else None


def serve() -> None:
    """Serve one client over stdin and stdout until it says exit; pygls's warnings and
    errors go to stderr, which editors show in the server's log."""
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr, format="sclint lsp: %(levelname)s: %(message)s")
    # The protocol gets file objects of its own.  pygls's reader thread holds its file's
    # lock while it waits for the client; a worker forked meanwhile closes sys.stdin
    # (multiprocessing does) and would wait for that lock forever, were it sys.stdin's.
    # Stdin and stdout become /dev/null and stderr, so that nothing a worker or a library
    # prints can corrupt the protocol.
    channel_in, channel_out = os.fdopen(os.dup(0), "rb"), os.fdopen(os.dup(1), "wb")
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    os.close(null)
    os.dup2(2, 1)
    sys.stdin = open(os.devnull, encoding="utf-8")  # the process's, for its life
    server.start_io(channel_in, channel_out)
