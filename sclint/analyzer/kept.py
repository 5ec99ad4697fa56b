"""The translation units an editor has open, kept parsed between its edits.

The language server analyses the open files again after every edit.  Parsed from
scratch, an edit costs a whole parse of its file, Boost's headers and all.  Here each
open file's translation unit lives on in a worker process of its own, with libclang's
precompiled preamble (the #include lines heading the file, precompiled once), and an
edit reparses it with the editor's text (``clang_reparseTranslationUnit``), as clangd
does: while the file's leading #includes and the headers they name are unchanged the
preamble is reused, so an edit in a function body costs the parse of the file's own code.

The first diagnostics wait for one ordinary parse of the file, no more: opening a file
costs what it did before units were kept.  The preamble is built after them, when the
server has published them (``build_preambles``): the worker then reparses the text,
which builds it, while the editor shows the diagnostics; an edit that comes meanwhile
waits for the build, then reparses with it.  A file whose facts come from the cache is
parsed then too, its preamble built by that one parse, so that its first edit is a
reparse.  A worker is a fork of the server, as the batch's are: a crash or a hang loses
that file's kept unit only (a Failure, as for any TU; its next analysis starts a new
worker).  At most ``MAX_KEPT`` units are kept, the least recently analysed going first,
and a file's unit goes when the editor closes it: the memory is bounded by that many
units with their preambles (bench/RESULTS.md has what one weighs).
"""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
import time
from collections import OrderedDict
from multiprocessing.connection import Connection
from typing import TYPE_CHECKING, Any, NoReturn

from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.runner import _CONTEXT, become_worker, interrupts_held, receive, send
from sclint.model import Failure

if TYPE_CHECKING:
    from sclint.analyzer.facts import TUFacts
    from sclint.analyzer.unit import Flags

#: Open files whose units are kept at once.
MAX_KEPT = 4
#: What a worker is asked: the facts of a text (it answers), or to build its preamble now
#: (it does not).
FACTS, PREAMBLE = "facts", "preamble"


class Worker:
    """One kept unit's process, and the requests it has not answered yet."""

    def __init__(self, command: CompileCommand):
        self.command = command
        # libclang writes a unit's preamble to a file of the temporary folder, removed
        # only when the unit is disposed of, which a killed worker never does: each
        # worker has a folder of its own, removed with it.
        self.folder = tempfile.mkdtemp(prefix="sclint-kept-")
        self.conn, child = _CONTEXT.Pipe()
        with interrupts_held():
            self.process = _CONTEXT.Process(target=_serve, args=(child, self.conn, self.folder), daemon=True)
            self.process.start()
        child.close()
        self.unanswered = 0
        self.unsaved: dict[str, str] = {}  # the text of its last request
        #: Its last answer came from a unit without a preamble, and no build was asked since.
        self.needs_preamble = False

    def ask(self, what: str, unsaved: dict[str, str]) -> None:
        send(self.conn, (what, self.command, unsaved))
        self.unsaved = unsaved
        self.unanswered += what == FACTS
        self.needs_preamble &= what != PREAMBLE

    def answer(self, timeout: float | None) -> tuple[TUFacts | Failure, str] | None:
        """(the facts or Failure of the last request, how the unit was parsed); None when
        the worker died or took longer than ``timeout``."""
        deadline = None if timeout is None else time.monotonic() + timeout
        result = None
        while self.unanswered:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            try:
                if not self.conn.poll(left):
                    return None
                result = receive(self.conn)
            except (EOFError, OSError):
                return None
            self.unanswered -= 1
        if result is None:
            return None
        facts, how, has_preamble = result
        self.needs_preamble = not has_preamble
        return facts, how

    def stop(self) -> None:
        self.process.kill()
        self.process.join()
        self.conn.close()
        shutil.rmtree(self.folder, ignore_errors=True)


class KeptUnits:
    """The kept units of the files an editor has open, by file (see the module's doc)."""

    def __init__(self, limit: int = MAX_KEPT):
        self.limit = limit
        self.workers: OrderedDict[str, Worker] = OrderedDict()
        #: Files whose facts came from the cache, to be parsed by ``build_preambles``.
        self.to_warm: dict[str, tuple[CompileCommand, dict[str, str]]] = {}
        #: (file, how its unit was parsed) of each result taken since ``take_said``.
        self.said: list[tuple[str, str]] = []

    def submit(self, command: CompileCommand, unsaved: dict[str, str]) -> None:
        """Have the file's unit parsed (or reparsed) with ``unsaved``; its facts are then
        ``result``'s to take."""
        self.to_warm.pop(command.file, None)
        self.worker_for(command).ask(FACTS, unsaved)

    def worker_for(self, command: CompileCommand) -> Worker:
        """The file's worker, the most recently used now; a new one if it had none, or one
        of another command, or a dead one.  The least recently used past the limit go."""
        worker = self.workers.pop(command.file, None)
        if worker is not None and (worker.command != command or not worker.process.is_alive()):
            worker.stop()
            worker = None
        self.workers[command.file] = worker = worker or Worker(command)
        while len(self.workers) > self.limit:
            self.workers.popitem(last=False)[1].stop()
        return worker

    def warm(self, command: CompileCommand, unsaved: dict[str, str]) -> None:
        """Have a unit whose facts came from the cache parsed by ``build_preambles``,
        unless it is kept already."""
        worker = self.workers.get(command.file)
        if worker is None or worker.command != command:
            self.to_warm[command.file] = (command, unsaved)

    def build_preambles(self) -> list[str]:
        """Once the diagnostics are out: each unit parsed without a preamble builds it, and
        each unit to warm is parsed with one; the files they are of."""
        for command, unsaved in self.to_warm.values():
            self.worker_for(command).ask(PREAMBLE, unsaved)
        files = list(self.to_warm)
        self.to_warm.clear()
        for file, worker in list(self.workers.items()):
            if worker.needs_preamble:
                try:
                    worker.ask(PREAMBLE, worker.unsaved)
                except OSError:  # it died: its next analysis starts another
                    self.workers.pop(file).stop()
                    continue
                files.append(file)
        return files

    def result(self, command: CompileCommand, timeout: float | None) -> TUFacts | Failure:
        """The facts of the file's last submitted parse, or a Failure."""
        worker = self.workers[command.file]
        answer = worker.answer(timeout)
        if answer is not None:
            result, how = answer
            self.said.append((command.file, how))
            return result
        alive = worker.process.is_alive()
        self.workers.pop(command.file).stop()
        why = f"timed out after {timeout:g} s (--tu-timeout); skipped" if alive else "the parser crashed"
        return Failure(command.file, why)

    def take_said(self) -> list[tuple[str, str]]:
        """(file, how its unit was parsed) of each result taken since the last call."""
        said, self.said = self.said, []
        return said

    def keep(self, files: set[str]) -> None:
        """Let go of the units of files no longer open."""
        for file in [f for f in self.workers if f not in files]:
            self.workers.pop(file).stop()
        self.to_warm = {file: warm for file, warm in self.to_warm.items() if file in files}

    def close(self) -> None:
        self.keep(set())


class KeptParse:
    """An open file's translation unit, in its worker: parsed first without a preamble,
    then reparsed with libclang's precompiled preamble, which ``build_preamble`` builds
    (or the first reparse, if no build came before it)."""

    def __init__(self, command: CompileCommand):
        self.command = command
        self.tu: Any = None  # a cindex.TranslationUnit once parsed
        self.flags: Flags | None = None
        self.has_preamble = False
        self.parses = self.reparses = 0  # libclang's, for what the server logs (``said``)

    def facts(self, unsaved: dict[str, str]) -> tuple[TUFacts | Failure, str]:
        """(the facts of ``unsaved``'s text, or a Failure; how the unit was parsed)."""
        from sclint.analyzer.extract import Extractor
        from sclint.analyzer.unit import unreadable

        failure = unreadable(self.command, unsaved)
        if failure:
            return failure, "not parsed"
        try:
            if self.tu is None:
                self.parse(unsaved, preamble=False)
                how = "parsed, without a precompiled preamble yet"
            else:
                how = "reparsed with" if self.has_preamble else "reparsed, building"
                how += " its precompiled preamble"
                self.reparse(unsaved)
            facts = Extractor(self.tu, unsaved=unsaved).run()
        except Exception as err:  # libclang reports a failed parse as a bare error
            self.tu = None
            return Failure(self.command.file, f"clang could not parse it ({err})"), "not parsed"
        assert self.flags is not None
        # a parse with a preamble drops clang's word on the flags, asked before the first
        return self.flags.finished(facts, dropped=self.has_preamble), f"{how} ({self.counts()})"

    def build_preamble(self, unsaved: dict[str, str]) -> None:
        """Build the preamble now, with ``unsaved``'s text: a reparse, or the first parse
        of a unit not parsed yet; the next analysis reparses with it."""
        if self.has_preamble and self.tu is not None:
            return
        try:
            if self.tu is None:
                self.parse(unsaved, preamble=True)
            else:
                self.reparse(unsaved)
        except Exception:  # the next analysis parses anew and says what clang said
            self.tu = None

    def parse(self, unsaved: dict[str, str], preamble: bool) -> None:
        from sclint.analyzer import libclang
        from sclint.analyzer.flags import parse_arguments
        from sclint.analyzer.unit import Flags

        self.flags = Flags.asked(parse_arguments(self.command))
        options = libclang.PARSE_OPTIONS | libclang.PRECOMPILED_PREAMBLE
        options |= libclang.PREAMBLE_ON_FIRST_PARSE if preamble else 0
        self.tu = libclang.index().parse(
            self.command.file, self.flags.args, unsaved_files=list(unsaved.items()), options=options
        )
        self.parses += 1
        self.has_preamble = preamble

    def reparse(self, unsaved: dict[str, str]) -> None:
        self.tu.reparse(list(unsaved.items()))
        self.reparses += 1
        self.has_preamble = True

    def counts(self) -> str:
        parses = "1 parse" if self.parses == 1 else f"{self.parses} parses"
        return f"{parses} and {self.reparses} reparse{'' if self.reparses == 1 else 's'} by libclang so far"


def _serve(conn: Connection, servers_end: Connection, folder: str) -> None:
    """A worker's loop: one unit, parsed, then reparsed for each request, until the
    server's end of the pipe closes (the server let go of the unit, or ended)."""
    become_worker()
    servers_end.close()  # the fork's copy: else the worker would hold its own pipe open, and outlive the server
    os.environ["TMPDIR"] = folder  # where libclang writes the preamble

    def end(*_) -> NoReturn:  # the server ended without stopping the worker, or it is ending
        shutil.rmtree(folder, ignore_errors=True)
        os._exit(0)

    signal.signal(signal.SIGTERM, end)  # what multiprocessing sends a daemon's process when its parent exits
    unit = None
    while True:
        try:
            what, command, unsaved = receive(conn)
        except (EOFError, OSError):
            end()
        if unit is None:
            unit = KeptParse(command)
        if what == PREAMBLE:
            if not conn.poll():  # else the waiting edit's reparse builds it
                unit.build_preamble(unsaved)
            continue
        try:
            result, how = unit.facts(unsaved)
        except BaseException as err:  # a bug in sclint must not leave the editor without an answer
            result, how = Failure(command.file, f"internal error: {type(err).__name__}: {err}"), "not parsed"
        send(conn, (result, how, unit.has_preamble and unit.tu is not None))
