"""The protocol: pygls's server, what it does on each request and notification, the
debounce of edits, and ``serve()`` over stdio."""

from __future__ import annotations

import asyncio
import logging
import os
import sys
import time

from lsprotocol import types
from pygls.lsp.server import LanguageServer

from sclint import __version__
from sclint.analyzer import HEADER_SUFFIXES, OTHER_CODE_SUFFIXES, SOURCE_SUFFIXES
from sclint.lsp.actions import code_actions
from sclint.lsp.analysis import Settings, Snapshot, build_preambles, let_go_of_units, run_analysis
from sclint.lsp.commands import DIAGRAM_COMMAND, code_lenses, diagram_command
from sclint.lsp.diagnostics import diagnostics_by_file
from sclint.lsp.hover import hover
from sclint.lsp.positions import path_of, uri_of
from sclint.model import Model

CPP_SUFFIXES = SOURCE_SUFFIXES + HEADER_SUFFIXES + OTHER_CODE_SUFFIXES


class SclintServer(LanguageServer):
    def __init__(self):
        super().__init__("sclint", __version__)
        self.settings = Settings()
        self.snapshot = Snapshot(Model(), [], {})
        self.lock = asyncio.Lock()
        self.timer: asyncio.TimerHandle | None = None
        self.analyzed: dict[str, str] | None = None  # the texts of the last analysis

    def open_texts(self) -> dict[str, str]:
        texts = {}
        for uri, document in self.workspace.text_documents.items():
            path = path_of(uri)
            if path and path.endswith(CPP_SUFFIXES):
                texts[path] = document.source
        return texts

    def schedule(self, delay: float, files_changed: bool = False) -> None:
        """Analyze after ``delay`` seconds, unless asked again meanwhile (the debounce).
        ``files_changed``: files on disk may have changed (a save), so even the same
        open texts are analyzed again."""
        if files_changed:
            self.analyzed = None
        if self.timer is not None:
            self.timer.cancel()
        self.timer = asyncio.get_running_loop().call_later(delay, self.start_refresh)

    def start_refresh(self) -> None:
        self.timer = None
        asyncio.ensure_future(self.refresh())

    async def refresh(self) -> None:
        """Analyze the open documents' text and publish every open document's diagnostics;
        one analysis at a time, the latest text when it starts."""
        async with self.lock:
            texts = self.open_texts()
            if not texts:
                let_go_of_units()  # else the next analysis would (kept.py): the editor closed every file
            if texts == self.analyzed or not texts:
                return
            started = time.monotonic()
            try:
                snapshot = await asyncio.to_thread(run_analysis, texts, self.settings)
            except Exception:  # a bug in sclint: said in one sentence, the details in the log, the server kept
                logging.exception("the analysis failed")
                message = "sclint: the analysis failed on an internal error (the server's log has the details)"
                self.window_show_message(types.ShowMessageParams(types.MessageType.Error, message))
                return
            self.snapshot, self.analyzed = snapshot, texts
            if snapshot.problem:
                problem = f"sclint: {snapshot.problem}"
                self.window_show_message(types.ShowMessageParams(types.MessageType.Error, problem))
            model = snapshot.model
            self.log(
                f"analysed {len(model.files)} translation units in {time.monotonic() - started:.2f} s "
                f"({len(model.from_cache)} from the cache, {len(model.failures)} failed)"
            )
            for path, how in snapshot.kept:
                self.log(f"{shown(path)}: {how}")
            for path, diagnostics in diagnostics_by_file(snapshot).items():
                document = self.workspace.text_documents.get(uri_of(path))
                version = document.version if document is not None and texts[path] == document.source else None
                self.text_document_publish_diagnostics(
                    types.PublishDiagnosticsParams(uri=uri_of(path), diagnostics=diagnostics, version=version)
                )
            # off the way to the diagnostics: the next edit of each file reparses its unit
            building = build_preambles()
            if building:
                self.log(f"building the precompiled preamble of {', '.join(map(shown, building))} in the background")

    def log(self, message: str) -> None:
        """``message`` in the client's log of the server (window/logMessage)."""
        self.window_log_message(types.LogMessageParams(types.MessageType.Log, f"sclint: {message}"))


def shown(path: str) -> str:
    """A path as the log shows it: relative to the workspace folder when inside it."""
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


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
def on_hover(ls: SclintServer, params: types.HoverParams) -> types.Hover | None:
    path = path_of(params.text_document.uri)
    if path is None:
        return None
    return hover(ls.snapshot, path, ls.workspace.get_text_document(params.text_document.uri).source, params.position)


@server.feature(
    types.TEXT_DOCUMENT_CODE_ACTION, types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix])
)
def on_code_action(ls: SclintServer, params: types.CodeActionParams) -> list:
    """None while the editor's buffer has changed since it was analyzed: the edits would be
    made against text that is no longer there (the next analysis brings them back)."""
    uri = params.text_document.uri
    path = path_of(uri)
    if path is None or ls.snapshot.texts.get(path) != ls.workspace.get_text_document(uri).source:
        return []
    return code_actions(ls.snapshot, uri, path, params.context.diagnostics)


@server.feature(types.TEXT_DOCUMENT_CODE_LENS)
def on_code_lens(ls: SclintServer, params: types.CodeLensParams) -> list[types.CodeLens]:
    path = path_of(params.text_document.uri)
    return code_lenses(ls.snapshot, params.text_document.uri, path) if path else []


@server.command(DIAGRAM_COMMAND)
def on_diagram_command(ls: SclintServer, *arguments) -> dict | None:
    return diagram_command(ls.snapshot, arguments)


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
