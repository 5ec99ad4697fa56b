"""The editor's kept translation units (kept.py): reparsed with libclang's precompiled
preamble after an edit, with the facts a fresh parse of the same text gives; a crashed
or hung worker is one Failure, and the next analysis starts another; a closed file's
unit goes, and no more than the limit are kept."""

from __future__ import annotations

import os
import signal
import time

import pytest

from paths import BOOST_EXAMPLES, FIXTURES
from sclint.analyzer import Request, factsdata, plan
from sclint.analyzer.kept import KeptUnits
from sclint.analyzer.unit import analyze_one
from sclint.model import Failure

DOOR = FIXTURES / "projects" / "door"
#: (TU, flags): a project TU whose preamble is project headers, a Boost example, a build's
#: GCC flags (clang's word on them, which a reparse drops), clang errors.
UNITS = [
    (DOOR / "src" / "closed.cpp", ["-I", str(DOOR / "include")]),
    (BOOST_EXAMPLES / "StopWatch" / "StopWatch.cpp", []),
    (FIXTURES / "real" / "gcc_build" / "kettle.cpp", ["-fno-tree-vrp", "-Wno-psabi", "-fstack-clash-protection"]),
    (FIXTURES / "real" / "error_limit" / "oven.cpp", []),
]


def command_of(path, flags):
    (command,) = plan(Request(paths=[str(path)], extra_args=flags, use_database=False))
    return command


def edited(text: str, round_: int) -> str:
    """The text with a statement added in its last function body (before its last ``}``
    of a body that returns, else at the end as a comment)."""
    at = text.rfind("return ")
    if at == -1:
        return text + f"\n// edit {round_}\n"
    return text[:at] + f"(void){round_}; " + text[at:]


@pytest.fixture
def kept():
    units = KeptUnits()
    yield units
    units.close()


@pytest.mark.parametrize("path, flags", UNITS, ids=[p.name for p, _ in UNITS])
def test_a_reparse_gives_the_facts_of_a_fresh_parse(kept, path, flags):
    if not path.exists():
        pytest.skip(f"{path} is not installed")
    command = command_of(path, flags)
    text = path.read_text()
    first = [command.file]
    for round_ in range(3):  # the first parse (which builds the preamble), two reparses with it
        unsaved = {command.file: edited(text, round_)} if round_ else {}
        kept.submit(command, unsaved)
        facts = kept.result(command, 300)
        fresh = analyze_one(command, unsaved=unsaved or None)
        assert not isinstance(facts, Failure), facts
        assert factsdata.to_data(facts) == factsdata.to_data(fresh), round_
        first.append(kept.workers[command.file].process.pid)
    assert len(set(first[1:])) == 1  # one worker kept the unit throughout


def test_a_flag_clang_refuses_is_named_as_a_batch_parse_names_it(kept, tmp_path):
    source = tmp_path / "m.cpp"
    source.write_text("int x;\n")
    command = command_of(source, ["-std=c++99"])
    kept.submit(command, {})
    failure = kept.result(command, 300)
    assert isinstance(failure, Failure)
    assert failure.message == "clang refuses the flag -std=c++99 (the parse succeeds without it)"
    assert failure.message == analyze_one(command).message


def test_a_crashed_worker_is_one_failure_and_the_next_analysis_starts_another(kept):
    command = command_of(*UNITS[0])
    kept.submit(command, {})
    assert not isinstance(kept.result(command, 300), Failure)
    worker = kept.workers[command.file]
    os.kill(worker.process.pid, signal.SIGSEGV)
    worker.process.join()
    kept.workers[command.file] = worker  # as if it died while parsing the next edit
    worker.unanswered = 1
    failure = kept.result(command, 300)
    assert isinstance(failure, Failure) and "crashed" in failure.message
    assert command.file not in kept.workers
    kept.submit(command, {})
    assert not isinstance(kept.result(command, 300), Failure)


def test_a_hung_worker_is_stopped_at_the_timeout(kept, monkeypatch):
    command = command_of(*UNITS[0])
    kept.submit(command, {})
    kept.result(command, 300)
    worker = kept.workers[command.file]
    os.kill(worker.process.pid, signal.SIGSTOP)
    kept.submit(command, {})
    started = time.monotonic()
    failure = kept.result(command, 0.5)
    assert isinstance(failure, Failure) and "timed out" in failure.message
    assert time.monotonic() - started < 30
    assert not worker.process.is_alive()


def test_closed_files_and_those_past_the_limit_are_let_go(tmp_path):
    kept = KeptUnits(limit=2)
    try:
        commands = []
        for name in ("a", "b", "c"):
            source = tmp_path / f"{name}.cpp"
            source.write_text(f"int {name}() {{ return 1; }}\n")
            commands.append(command_of(source, []))
        for command in commands:
            kept.submit(command, {})
            kept.result(command, 300)
        assert list(kept.workers) == [commands[1].file, commands[2].file]  # the least recently analysed went
        kept.keep({commands[2].file})
        assert list(kept.workers) == [commands[2].file]
    finally:
        kept.close()
    assert kept.workers == {}


def test_a_worker_ends_with_the_server_that_started_it(tmp_path):
    """A server that dies (or ends without closing its units) leaves no worker behind:
    one would hold the editor's pipes open, and its memory, for ever."""
    source = tmp_path / "a.cpp"
    source.write_text("int a() { return 1; }\n")
    command = command_of(source, [])
    reader, writer = os.pipe()
    server = os.fork()
    if server == 0:  # the server: starts a unit's worker, says its pid, and dies at once
        kept = KeptUnits()
        kept.submit(command, {})
        kept.result(command, 300)
        os.write(writer, str(kept.workers[command.file].process.pid).encode())
        os._exit(0)
    os.close(writer)
    worker = int(os.read(reader, 32))
    os.close(reader)
    os.waitpid(server, 0)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            with open(f"/proc/{worker}/stat") as stat:
                if stat.read().rsplit(")", 1)[1].split()[0] == "Z":
                    return  # ended, and not reaped yet by the init of a container
        except FileNotFoundError:
            return
        time.sleep(0.1)
    os.kill(worker, signal.SIGKILL)
    pytest.fail("the worker outlived its server")
