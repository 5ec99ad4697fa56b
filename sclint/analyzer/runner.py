"""Running translation units in worker processes.

libclang can crash (a segfault takes the whole process) or hang on hostile input, so
every translation unit is parsed in a forked child that sends its facts back through
a pipe and exits: a crash or a time-out loses that TU only, reported as a Failure,
and no translation unit outlives the taking of its facts.  Up to ``jobs`` children
run at once; each builds its own libclang Index.  A precompiled header (pch.py) is
built the same way, in a child of its own.  A child that sent its facts is
waited for only once the last TU's result is taken: the kernel's freeing of its memory
overlaps the next TU's parse.
"""

from __future__ import annotations

import faulthandler
import multiprocessing
import os
import pickle
import signal
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from multiprocessing.connection import Connection, wait
from typing import Any, Generic, Protocol, TypeVar

from sclint.model import Failure


class Task(Protocol):
    """What a worker is given: a TU's CompileCommand, or a precompiled header to build
    (pch.Header); ``file`` names it in a Failure."""

    @property
    def file(self) -> str: ...


T = TypeVar("T", bound=Task)

#: fork: children inherit the loaded bindings, so starting one costs milliseconds.
_CONTEXT = multiprocessing.get_context("fork")


INTERRUPTS = {signal.SIGINT, signal.SIGTERM}


@contextmanager
def interrupts_held():
    """SIGINT and SIGTERM wait until a worker is forked and known.  Their handlers raise;
    raised inside Python's at-fork hooks, the exception would be swallowed (printed as
    "Exception ignored") and the run go on; raised before the worker is listed, it would
    leave that worker unstopped."""
    held = signal.pthread_sigmask(signal.SIG_BLOCK, INTERRUPTS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)


def become_worker() -> None:
    """A forked worker's signals: Ctrl-C is the parent's to handle (it stops the
    children itself); and a crash is the parent's to report, as a Failure, without a
    dump from an inherited faulthandler."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's handler: a TERM ends a worker
    signal.pthread_sigmask(signal.SIG_UNBLOCK, INTERRUPTS)  # held by the parent while it forked
    faulthandler.disable()


# pickle here and only here, for the pipes between sclint and its workers (the batch's
# and the kept units' of kept.py): a pipe never touches disk, and both of its ends are
# this sclint (a forked child, its parent), so nothing from the analysed tree is ever
# unpickled; what is kept on disk is JSON (factsdata.py, cache.py).
def send(conn: Connection, message: Any) -> None:
    """``message`` to the other end of a worker's pipe."""
    conn.send_bytes(pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL))


def receive(conn: Connection) -> Any:
    """The next message from the other end of a worker's pipe (EOFError or OSError when
    that end is closed)."""
    return pickle.loads(conn.recv_bytes())


def _child(command: Task, analyze_one: Callable, conn: Connection) -> None:
    become_worker()
    try:
        result = analyze_one(command)
    except BaseException as err:  # a bug in sclint must not lose the other TUs either
        result = Failure(command.file, f"internal error: {type(err).__name__}: {err}")
    send(conn, result)
    conn.close()


def _signal_name(exitcode: int) -> str:
    try:
        return signal.Signals(-exitcode).name
    except ValueError:
        return f"signal {-exitcode}"


class _Running(Generic[T]):
    def __init__(self, command: T, analyze_one: Callable):
        self.command = command
        self.reader, writer = _CONTEXT.Pipe(duplex=False)
        self.process = _CONTEXT.Process(target=_child, args=(command, analyze_one, writer), daemon=True)
        self.process.start()
        writer.close()
        self.started = time.monotonic()

    def collect(self) -> Any:
        """The child's result; call when its pipe is readable (data, or closed by its death)."""
        try:
            return receive(self.reader)  # the child is exiting: waited for at the end (see the module's docstring)
        except (EOFError, OSError):
            pass  # closed by its death
        finally:
            self.reader.close()
        self.process.join()
        code = self.process.exitcode
        why = f"killed by {_signal_name(code)}" if code is not None and code < 0 else f"exit code {code}"
        return Failure(self.command.file, f"the parser crashed ({why}); this translation unit was skipped")

    def stop(self, why: str) -> Failure:
        self.process.kill()
        self.process.join()
        self.reader.close()
        return Failure(self.command.file, why)


def run_parallel(
    commands: list[T],
    analyze_one: Callable[[T], Any],
    jobs: int,
    timeout: float | None,
    while_waiting: Callable[[], object] | None = None,
) -> Iterator[tuple[T, Any]]:
    """Results in completion order; every command gives exactly one.  ``while_waiting``
    is called once, when the first workers have started."""
    pending = list(reversed(commands))
    running: list[_Running[T]] = []
    exiting: list[_Running[T]] = []  # results taken
    try:
        while pending or running:
            # those that have exited by now are let go (polled, not waited for): a child
            # held on to holds its file descriptors, and a database has thousands of TUs
            exiting = [unit for unit in exiting if unit.process.exitcode is None]
            while pending and len(running) < max(jobs, 1):
                with interrupts_held():
                    running.append(_Running(pending.pop(), analyze_one))
            if while_waiting and running:
                while_waiting()
                while_waiting = None
            wait_for = None
            if timeout is not None:
                soonest = min(r.started for r in running) + timeout
                wait_for = max(0.0, soonest - time.monotonic())
            ready = wait([r.reader for r in running], wait_for)
            for unit in list(running):
                if unit.reader in ready:
                    running.remove(unit)
                    exiting.append(unit)
                    yield unit.command, unit.collect()
                elif timeout is not None and time.monotonic() - unit.started > timeout:
                    running.remove(unit)
                    yield unit.command, unit.stop(f"timed out after {timeout:g} s (--tu-timeout); skipped")
    finally:  # done, interrupted or abandoned: leave no child behind
        for unit in running:
            unit.stop("interrupted")
        for unit in exiting:
            unit.process.join()


def default_jobs() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
