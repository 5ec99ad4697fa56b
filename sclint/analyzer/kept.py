"""The translation units an editor has open, kept parsed between its edits.

The language server analyses the open files again after every edit.  Parsed from
scratch, an edit costs a whole parse of its file, Boost's headers and all.  Here each
open file's translation unit lives on in a worker process of its own, parsed with
libclang's precompiled preamble (the #include lines heading the file, precompiled in
memory once), and an edit reparses it with the editor's text
(``clang_reparseTranslationUnit``), as clangd does: while the file's leading #includes
and the headers they name are unchanged the preamble is reused, so an edit in a
function body costs the parse of the file's own code.

The first parse of a file is an ordinary one (opening a file costs what it did); the
worker then builds the preamble by reparsing at once, in the background, while the
editor shows the first diagnostics.  A file whose facts come from the cache is parsed
so too, in the background, so that its first edit is a reparse.  A worker is a fork of
the server, as the batch's are: a crash or a hang loses that file's kept unit only (a
Failure, as for any TU; its next analysis starts a new worker).  At most
``MAX_KEPT`` units are kept, the least recently analysed going first, and a file's
unit goes when the editor closes it: the memory is bounded by that many units with
their preambles (bench/RESULTS.md has what one weighs).
"""

from __future__ import annotations

import os
import time
from collections import OrderedDict
from multiprocessing.connection import Connection

from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.runner import _CONTEXT, become_worker, interrupts_held, receive, send
from sclint.model import Failure

#: Open files whose units are kept at once.
MAX_KEPT = 4


class Worker:
    """One kept unit's process, and the requests it has not answered yet."""

    def __init__(self, command: CompileCommand):
        self.command = command
        self.conn, child = _CONTEXT.Pipe()
        with interrupts_held():
            self.process = _CONTEXT.Process(target=_serve, args=(child, self.conn), daemon=True)
            self.process.start()
        child.close()
        self.unanswered = 0

    def ask(self, unsaved: dict[str, str], reply: bool) -> None:
        send(self.conn, (self.command, unsaved, reply))
        self.unanswered += reply

    def answer(self, timeout: float | None):
        """The facts (or Failure) of the last request; None when the worker died or took longer than ``timeout``."""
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


class KeptUnits:
    """The kept units of the files an editor has open, by file (see the module's doc)."""

    def __init__(self, limit: int = MAX_KEPT):
        self.limit = limit
        self.workers: OrderedDict[str, Worker] = OrderedDict()

    def submit(self, command: CompileCommand, unsaved: dict[str, str], reply: bool = True) -> None:
        """Have the file's unit parsed (or reparsed) with ``unsaved``; with ``reply``, its
        facts are then ``result``'s to take."""
        worker = self.workers.pop(command.file, None)
        if worker is not None and (worker.command != command or not worker.process.is_alive()):
            worker.stop()
            worker = None
        if worker is None:
            worker = Worker(command)
        self.workers[command.file] = worker
        worker.ask(unsaved, reply)
        while len(self.workers) > self.limit:
            self.workers.popitem(last=False)[1].stop()

    def warm(self, command: CompileCommand, unsaved: dict[str, str]) -> None:
        """Have a unit parsed in the background unless it is kept already."""
        worker = self.workers.get(command.file)
        if worker is None or worker.command != command:
            self.submit(command, unsaved, reply=False)

    def result(self, command: CompileCommand, timeout: float | None):
        """The facts of the file's last submitted parse, or a Failure."""
        worker = self.workers[command.file]
        result = worker.answer(timeout)
        if result is not None:
            return result
        alive = worker.process.is_alive()
        self.workers.pop(command.file).stop()
        why = f"timed out after {timeout:g} s (--tu-timeout); skipped" if alive else "the parser crashed"
        return Failure(command.file, why)

    def keep(self, files: set[str]) -> None:
        """Let go of the units of files no longer open."""
        for file in [f for f in self.workers if f not in files]:
            self.workers.pop(file).stop()

    def close(self) -> None:
        self.keep(set())


def _serve(conn: Connection, servers_end: Connection) -> None:
    """A worker's loop: one unit, parsed, then reparsed for each request, until the
    server's end of the pipe closes (the server let go of the unit, or ended)."""
    become_worker()
    servers_end.close()  # the fork's copy: else the worker would hold its own pipe open, and outlive the server
    from sclint.analyzer.unit import KeptParse

    unit = None
    while True:
        try:
            command, unsaved, reply = receive(conn)
        except (EOFError, OSError):
            os._exit(0)
        if unit is None:
            unit = KeptParse(command)
        try:
            result = unit.facts(unsaved)
        except BaseException as err:  # a bug in sclint must not leave the editor without an answer
            result = Failure(command.file, f"internal error: {type(err).__name__}: {err}")
        if reply:
            send(conn, result)
        if unit.preamble_pending and not conn.poll():
            unit.build_preamble(unsaved)  # before the next edit, which then reparses with it
