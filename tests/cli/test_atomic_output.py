"""Atomic output: a run interrupted while it writes its output (SIGTERM, SIGINT, SIGKILL)
leaves the old file, never half of a new one; a write that fails (a full disk) is one
line and exit 2, with the old file intact; a cache entry is never left half-written.

To interrupt a run exactly mid-write, the test watches the output's folder with inotify
and stops the process (SIGSTOP) the moment its temporary file appears, with a few
megabytes still to write; it then checks the state of the folder, sends the signal and
lets the process go on (SIGCONT).  Nothing in sclint is slowed down or hooked.
"""

from __future__ import annotations

import ctypes
import os
import resource
import select
import signal
import struct
import subprocess
import time
from pathlib import Path

import pytest

from cli_process import children, error_lines, run_sclint, sclint_command
from sclint.analyzer import cache as cache_module
from sclint.analyzer.cache import FactsCache
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import TUFacts

OLD = "the previous run's complete output\n"
STATES = 1500  # a SARIF log of ~2.5 MB, a dot file of ~0.5 MB: milliseconds of writing


def wide_chart(states: int) -> str:
    """One machine, every state unreachable but the first and without reactions: two
    findings a state, so that the outputs are large."""
    head = (
        "#include <boost/statechart/state_machine.hpp>\n"
        "#include <boost/statechart/simple_state.hpp>\n"
        "namespace sc = boost::statechart;\n"
        "struct S0;\n"
        "struct Machine : sc::state_machine< Machine, S0 > {};\n"
    )
    return head + "".join(f"struct S{n} : sc::simple_state< S{n}, Machine > {{}};\n" for n in range(states))


#: Signals sclint handles: (signal, exit code, its one line on stderr).
HANDLED = [(signal.SIGTERM, 143, "sclint: terminated"), (signal.SIGINT, 130, "sclint: interrupted")]
OUTPUTS = {
    "sarif": ("check", "--format", "sarif", "-o"),
    "dot": ("diagram", "-o"),
    "html": ("report", "-o"),
}


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    """The wide chart, its facts cached, and each output as a finished run writes it."""
    root = tmp_path_factory.mktemp("atomic")
    (root / "wide.cpp").write_text(wide_chart(STATES))
    for name, command in OUTPUTS.items():
        done = run_sclint(*command, f"complete.{name}", "--cache-dir", ".cache", "wide.cpp", cwd=root)
        assert done.returncode in (0, 1), done.stderr
    return root


class Inotify:
    """Just enough of inotify(7) to hear a file being created in one folder."""

    IN_CREATE = 0x100
    EVENT = struct.Struct("iIII")

    def __init__(self, folder: Path):
        self.libc = ctypes.CDLL(None, use_errno=True)
        self.fd = self.libc.inotify_init1(os.O_NONBLOCK | os.O_CLOEXEC)
        assert self.fd >= 0, os.strerror(ctypes.get_errno())
        assert self.libc.inotify_add_watch(self.fd, os.fsencode(folder), self.IN_CREATE) >= 0

    def created(self, timeout: float) -> list[str]:
        """Names created since the last call, waiting up to ``timeout`` for the first."""
        if not select.select([self.fd], [], [], timeout)[0]:
            return []
        data = os.read(self.fd, 65536)
        names = []
        while data:
            _, _, _, length = self.EVENT.unpack_from(data)
            end = self.EVENT.size + length
            names.append(data[self.EVENT.size : end].rstrip(b"\0").decode())
            data = data[end:]
        return names

    def close(self) -> None:
        os.close(self.fd)


def leftovers(folder: Path, name: str) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(f".{name}.") and p.name.endswith(".tmp"))


def default_sigint() -> None:
    """Python turns SIGINT into KeyboardInterrupt only where it was not ignored, and a
    test worker may ignore it: give the run what a terminal gives it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt_mid_write(project: Path, output: str, sig: signal.Signals) -> tuple[subprocess.Popen, str] | None:
    """Start a run, stop it once its temporary output file exists and the old file is
    still in place, send ``sig`` and let it go on.  Returns the process and stderr, or
    skips the attempt (None) when the run renamed its file before it could be stopped."""
    target = project / f"out.{output}"
    target.write_text(OLD)
    watch = Inotify(project)
    args = sclint_command(*OUTPUTS[output], target.name, "--cache-dir", ".cache", "wide.cpp")
    run = subprocess.Popen(
        args, cwd=project, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=default_sigint
    )
    try:
        while run.poll() is None:
            if any(name.startswith(f".{target.name}.") for name in watch.created(timeout=0.5)):
                run.send_signal(signal.SIGSTOP)
                break
        else:
            return None
        caught = target.read_text() == OLD and bool(leftovers(project, target.name))
        run.send_signal(sig)
        run.send_signal(signal.SIGCONT)
        stderr = run.communicate(timeout=60)[1].decode()
    finally:
        watch.close()
        run.kill()
        run.wait()
    return (run, stderr) if caught else None


@pytest.mark.parametrize("output", OUTPUTS)
@pytest.mark.parametrize("sig, code, line", [*HANDLED, (signal.SIGKILL, -9, None)], ids=["TERM", "INT", "KILL"])
def test_a_run_killed_mid_write_leaves_the_old_file(project, output, sig, code, line):
    for _attempt in range(5):  # the write takes milliseconds: the stop may come after the rename
        interrupted = interrupt_mid_write(project, output, sig)
        target = project / f"out.{output}"
        assert target.read_text() in (OLD, (project / f"complete.{output}").read_text()), "half a file"
        if interrupted:
            break
    else:
        pytest.fail("never caught a run between creating and renaming its output")
    run, stderr = interrupted
    assert target.read_text() == OLD
    assert run.returncode == code
    if line:  # handled: one line, the temporary file gone
        assert stderr.splitlines() == [line]
        assert leftovers(project, target.name) == []
    else:  # SIGKILL cannot be handled: only a hidden temporary file is left, never the target
        for name in leftovers(project, target.name):
            (project / name).unlink()


def test_a_write_that_fails_is_one_line_and_keeps_the_old_file(project):
    target = project / "out.sarif"
    target.write_text(OLD)

    def small_files_only():  # as a full disk does; Python ignores SIGXFSZ, so write() fails
        resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000))

    args = sclint_command("check", "--format", "sarif", "-o", target.name, "--cache-dir", ".cache", "wide.cpp")
    done = subprocess.run(args, cwd=project, capture_output=True, text=True, preexec_fn=small_files_only)
    assert done.returncode == 2
    assert error_lines(done.stderr) == ["sclint: error: cannot write out.sarif: File too large"]
    assert target.read_text() == OLD
    assert leftovers(project, target.name) == []


def test_an_output_whose_folder_cannot_be_made_is_one_line(project):
    done = run_sclint("check", "-o", "wide.cpp/out.txt", "--cache-dir", ".cache", "wide.cpp", cwd=project)
    assert done.returncode == 2
    why = "wide.cpp is a file, not a folder"
    assert error_lines(done.stderr) == [f"sclint: error: cannot write wide.cpp/out.txt: {why}"]


def test_an_interrupted_cache_write_leaves_the_old_entry(tmp_path, monkeypatch):
    source = tmp_path / "unit.cpp"
    source.write_text("int x;\n")
    command = CompileCommand(str(source), str(tmp_path), ("-x", "c++"))
    cache = FactsCache(tmp_path / "cache")
    old = TUFacts(file=str(source))
    cache.put(command, old)
    (entry,) = (tmp_path / "cache").glob("*/*.json")
    before = entry.read_bytes()

    def write_half_then_interrupt(fd, data):
        os.write(fd, data[: len(data) // 2])
        raise KeyboardInterrupt

    monkeypatch.setattr(cache_module, "_write_all", write_half_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        cache.put(command, TUFacts(file=str(source), includes=[]))
    assert entry.read_bytes() == before
    assert [p.name for p in entry.parent.iterdir()] == [entry.name]  # no temporary file left
    monkeypatch.undo()
    assert cache.get(command) == old


@pytest.mark.parametrize("sig, code, line", HANDLED, ids=["TERM", "INT"])
def test_a_run_interrupted_while_parsing_stops_its_workers_and_writes_nothing(tmp_path, sig, code, line):
    # naming Boost.Statechart in a comment is enough for the pre-filter to have it parsed
    slow = "// a unit of a boost::statechart project\n"
    slow += "".join(f"int value_{n}(int x) {{ return x * {n}; }}\n" for n in range(60_000))
    (tmp_path / "slow.cpp").write_text(slow)
    target = tmp_path / "out.txt"
    target.write_text(OLD)
    args = sclint_command("check", "--no-cache", "-o", target.name, "slow.cpp")
    run = subprocess.Popen(args, cwd=tmp_path, stderr=subprocess.PIPE, preexec_fn=default_sigint)
    try:
        deadline = time.monotonic() + 60
        while not children(run.pid) and time.monotonic() < deadline:
            time.sleep(0.01)
        (worker,) = children(run.pid)
        run.send_signal(sig)
        stderr = run.communicate(timeout=60)[1].decode()
    finally:
        run.kill()
        run.wait()
    assert run.returncode == code
    assert stderr.splitlines() == [line]
    assert not Path(f"/proc/{worker}").exists()  # stopped and reaped, not orphaned
    assert target.read_text() == OLD
