"""The translation units an editor has open, kept parsed between its edits.

The language server analyses the open files again after every edit.  Parsed from
scratch, an edit costs a whole parse of its file, Boost's headers and all.  Here each
open file's translation unit lives on in a worker process of its own, with libclang's
precompiled preamble (the #include lines heading the file, precompiled once), and an
edit reparses it with the editor's text (``clang_reparseTranslationUnit``), as clangd
does: while the file's leading #includes and the headers they name are unchanged the
preamble is reused, so an edit in a function body costs the parse of the file's own code.

The first diagnostics of a file wait for no more than one parse, the one ``sclint
check`` would make (with its precompiled header, run.py), its facts or the cache's:
opening a file costs no more than it did before units were kept.  Its unit is parsed
after them, once the server has published them (``build_preambles``), by one parse that
builds its preamble, while the editor shows the diagnostics; an edit that comes
meanwhile waits for it, then reparses with the preamble.  A worker is a fork of the
server, as the batch's are: a crash or a hang loses that file's kept unit only (a
Failure, as for any TU; its next analysis parses it as any TU, and starts another).  At
most ``MAX_KEPT`` units are kept, the least recently analysed going first, and a file's
unit goes when the editor closes it: the memory is bounded by that many units with their
preambles (bench/RESULTS.md has what one weighs).
"""

from __future__ import annotations

import contextlib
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
#: What a worker is asked: the facts of a text (it answers), or to parse its unit now,
#: building the preamble (it does not answer).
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

    def ask(self, what: str, unsaved: dict[str, str]) -> None:
        send(self.conn, (what, self.command, unsaved))
        self.unanswered += what == FACTS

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
        return result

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
        #: Open files analysed without a kept unit, whose units ``build_preambles`` parses.
        self.to_warm: dict[str, tuple[CompileCommand, dict[str, str]]] = {}
        #: (file, how its unit was parsed) of each result taken since ``take_said``.
        self.said: list[tuple[str, str]] = []

    def holds(self, command: CompileCommand) -> bool:
        """Whether the file's unit is kept (for this command, in a worker alive)."""
        worker = self.workers.get(command.file)
        return worker is not None and worker.command == command and worker.process.is_alive()

    def submit(self, command: CompileCommand, unsaved: dict[str, str]) -> None:
        """Have the file's unit reparsed with ``unsaved`` (parsed, if it is not kept);
        its facts are then ``result``'s to take."""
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
        """Have the unit of an open file analysed without it (its facts parsed as any
        TU's, or the cache's) parsed by ``build_preambles``, unless it is kept already."""
        if not self.holds(command):
            self.to_warm[command.file] = (command, unsaved)

    def build_preambles(self) -> list[str]:
        """Once the diagnostics are out: the units to warm are parsed, each by one parse
        that builds its preamble, in their workers; the files they are of."""
        for command, unsaved in self.to_warm.values():
            self.worker_for(command).ask(PREAMBLE, unsaved)
        files = list(self.to_warm)
        self.to_warm.clear()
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
    """An open file's translation unit, in its worker: parsed once, which builds its
    precompiled preamble, then reparsed with it for each analysis."""

    def __init__(self, command: CompileCommand):
        self.command = command
        self.tu: Any = None  # a cindex.TranslationUnit once parsed
        self.flags: Flags | None = None
        self.parses = self.reparses = 0  # libclang's, for what the server logs

    def facts(self, unsaved: dict[str, str]) -> tuple[TUFacts | Failure, str]:
        """(the facts of ``unsaved``'s text, or a Failure; how the unit was parsed)."""
        from sclint.analyzer.extract import Extractor
        from sclint.analyzer.flags import parse_arguments
        from sclint.analyzer.unit import failed_parse, unreadable

        failure = unreadable(self.command, unsaved)
        if failure:
            return failure, "not parsed"
        try:
            if self.tu is None:
                self.parse(unsaved)
                how = "parsed, building its precompiled preamble"
            else:
                self.tu.reparse(list(unsaved.items()))
                self.reparses += 1
                how = "reparsed with its precompiled preamble"
            facts = Extractor(self.tu).run()
        except Exception as err:  # libclang reports a failed parse as a bare error
            self.tu = None
            return failed_parse(self.command.file, parse_arguments(self.command), err), "not parsed"
        assert self.flags is not None
        # a parse with a preamble drops clang's word on the flags, asked before it
        return self.flags.finished(facts, dropped=True), f"{how} ({self.counts()})"

    def parse(self, unsaved: dict[str, str]) -> None:
        """The unit parsed with ``unsaved``'s text, its preamble built by that parse."""
        from sclint.analyzer import libclang
        from sclint.analyzer.flags import parse_arguments
        from sclint.analyzer.unit import Flags

        self.flags = Flags.asked(parse_arguments(self.command))
        options = libclang.PARSE_OPTIONS | libclang.PRECOMPILED_PREAMBLE | libclang.PREAMBLE_ON_FIRST_PARSE
        self.tu = libclang.index().parse(
            self.command.file, self.flags.args, unsaved_files=list(unsaved.items()), options=options
        )
        self.parses += 1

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
            with contextlib.suppress(Exception):  # else its first analysis parses it and says what clang said
                unit.parse(unsaved)
            continue
        try:
            answer = unit.facts(unsaved)
        except BaseException as err:  # a bug in sclint must not leave the editor without an answer
            answer = Failure(command.file, f"internal error: {type(err).__name__}: {err}"), "not parsed"
        send(conn, answer)
