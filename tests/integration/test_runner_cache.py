"""Worker processes (crash isolation, time-outs, parallelism) and the facts cache."""

from __future__ import annotations

import json
import multiprocessing.util
import os
import shutil
import signal
import time

import pytest

from paths import FIXTURES
from sclint.analyzer import Request, analyze, plan
from sclint.analyzer.cache import FactsCache
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.runner import run_parallel
from sclint.analyzer.unit import analyze_one
from sclint.model import Failure

OUT_OF_LINE = FIXTURES / "constructs" / "custom_reaction_out_of_line"


def command(name):
    return CompileCommand(name, "/", ())


def survive_or_die(cmd):
    """A stand-in for analyze_one that misbehaves on request."""
    if cmd.file == "segfault":
        os.kill(os.getpid(), signal.SIGSEGV)
    if cmd.file == "hang":
        time.sleep(60)
    if cmd.file == "bug":
        raise ValueError("boom")
    return TUFacts(file=cmd.file)


def test_a_crashing_or_hanging_worker_loses_only_its_translation_unit():
    names = ["a", "segfault", "b", "hang", "bug", "c"]
    started = time.monotonic()
    results = {c.file: r for c, r in run_parallel([command(n) for n in names], survive_or_die, 2, 2.0)}
    assert time.monotonic() - started < 20
    assert sorted(results) == sorted(names)
    assert all(isinstance(results[n], TUFacts) for n in "abc")
    assert "killed by SIGSEGV" in results["segfault"].message
    assert "timed out after 2 s" in results["hang"].message
    assert results["bug"].message == "internal error: ValueError: boom"


def parse_slowly(cmd):
    time.sleep(0.3)
    return TUFacts(file=cmd.file)


def test_the_callers_work_runs_once_while_the_first_worker_parses(tmp_path):
    seen = []

    def while_waiting():
        seen.append(time.monotonic())

    started = time.monotonic()
    results = list(run_parallel([command(n) for n in "abc"], parse_slowly, 1, None, while_waiting))
    assert [c.file for c, _ in results] == ["a", "b", "c"]
    assert len(seen) == 1 and seen[0] - started < 0.3  # before the first of the three was done
    assert list(run_parallel([], parse_slowly, 1, None, while_waiting)) == [] and len(seen) == 1


def parse_then_linger(cmd):
    """Facts at once; then, as the child exits, wait (at most 10 s) until the file
    ``<folder>/go`` exists, and write ``<folder>/<name> exited``: an exit that takes
    long, as freeing libclang's memory does."""
    multiprocessing.util.Finalize(None, linger, args=(cmd.directory, cmd.file), exitpriority=0)
    return TUFacts(file=cmd.file)


def linger(folder: str, name: str) -> None:
    deadline = time.monotonic() + 10
    while not os.path.exists(os.path.join(folder, "go")) and time.monotonic() < deadline:
        time.sleep(0.01)
    with open(os.path.join(folder, f"{name} exited"), "w"):
        pass


def test_the_next_translation_unit_does_not_wait_for_the_last_worker_s_exit(tmp_path):
    """The result is taken, and the next worker started, while the last one still exits;
    the last result's taking waits for every worker, so that none outlives the run."""
    results = run_parallel([CompileCommand(n, str(tmp_path), ()) for n in "ab"], parse_then_linger, 1, None)
    assert [next(results)[0].file, next(results)[0].file] == ["a", "b"]
    assert not (tmp_path / "a exited").exists()
    (tmp_path / "go").touch()
    assert list(results) == []  # the end waits for both
    assert (tmp_path / "a exited").exists() and (tmp_path / "b exited").exists()


def test_workers_done_are_let_go_so_that_a_large_database_runs_out_of_no_file_descriptors():
    def open_descriptors():
        return len(os.listdir("/proc/self/fd"))

    before = open_descriptors()
    most = before
    for _ in run_parallel([command(str(n)) for n in range(150)], survive_or_die, 2, None):
        most = max(most, open_descriptors())
    assert most - before < 20  # a few workers' pipes at a time, not one per TU


def test_an_analysis_calls_while_parsing_only_when_it_parses(project, tmp_path):
    calls = []
    request = Request(paths=[str(project)], cache_dir=tmp_path / "cache", while_parsing=lambda: calls.append(1))
    analyze(request)
    assert calls == [1] and request.while_parsing is None  # once, however many TUs
    request.while_parsing = lambda: calls.append(2)
    analyze(request)  # every TU from the cache: nothing to wait for
    assert calls == [1]


def test_while_parsing_is_called_when_no_precompiled_header_is_built(project, tmp_path):
    # with no cache, a TU alone gets no header: its parse, not the headers' builds, calls it
    calls = []
    only = project / "a.cpp"
    analyze(Request(paths=[str(only)], cache_dir=None, while_parsing=lambda: calls.append(1)))
    assert calls == [1]


def killed_mid_parse(cmd):
    """The real analysis, with SIGALRM (whose default action kills) arriving mid-parse."""
    signal.setitimer(signal.ITIMER_REAL, 0.05)
    return analyze_one(cmd)


def test_worker_killed_by_a_signal_mid_parse_is_a_failure_and_others_are_intact():
    sources = [FIXTURES / "document" / "traffic_light.cpp", FIXTURES / "document" / "keyboard.cpp"]
    victim = CompileCommand(str(sources[0]), "/", ("-x", "c++", "-std=c++17"))
    healthy = CompileCommand(str(sources[1]), "/", ("-x", "c++", "-std=c++17"))
    (result,) = [r for _, r in run_parallel([victim], killed_mid_parse, 1, None)]
    assert isinstance(result, Failure) and "killed by SIGALRM" in result.message
    (other,) = [r for _, r in run_parallel([healthy], analyze_one, 1, None)]
    assert isinstance(other, TUFacts) and other.states


def test_parallel_and_cached_runs_give_the_sequential_model(tmp_path):
    paths = [str(FIXTURES / "document" / "keyboard.cpp"), str(OUT_OF_LINE)]
    sequential = analyze(Request(paths=paths, jobs=1))
    parallel = analyze(Request(paths=paths, jobs=2))
    cold = analyze(Request(paths=paths, jobs=2, cache_dir=tmp_path))
    warm = analyze(Request(paths=paths, jobs=2, cache_dir=tmp_path))
    assert parallel.to_json() == sequential.to_json()
    assert cold.to_json() == sequential.to_json()
    assert warm.to_json() == sequential.to_json()
    assert cold.from_cache == []
    assert warm.from_cache == sequential.files


@pytest.fixture
def project(tmp_path):
    """A copy of the out-of-line fixture: a.cpp and b.cpp include machine.hpp."""
    folder = tmp_path / "project"
    shutil.copytree(OUT_OF_LINE, folder)
    return folder


def run_cached(project, cache):
    return analyze(Request(paths=[str(project)], jobs=2, cache_dir=cache))


def test_unsaved_text_is_parsed_and_kept_out_of_the_cache(project, tmp_path):
    """An editor's unsaved header (sclint lsp): every TU that includes it is parsed with
    that text, none of them read from the cache or written to it."""
    cache = tmp_path / "cache"
    run_cached(project, cache)
    header = str(project / "machine.hpp")
    text = (project / "machine.hpp").read_text()
    declared = "  struct Offline;\n"
    spare = text.replace(declared, declared + "  struct Spare : sc::simple_state< Spare, Link > {};\n")
    assert spare != text
    edited = analyze(Request(paths=[str(project)], jobs=2, cache_dir=cache, unsaved={header: spare}))
    assert edited.from_cache == []
    assert "ool::Spare" in {s.name for s in edited.states()}
    again = run_cached(project, cache)
    assert sorted(os.path.basename(f) for f in again.from_cache) == ["a.cpp", "b.cpp"]
    assert "ool::Spare" not in {s.name for s in again.states()}


MACHINE = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
namespace sc = boost::statechart;
struct Idle;
struct Unsaved : sc::state_machine< Unsaved, Idle > {};
struct Idle : sc::simple_state< Idle, Unsaved > {};
"""


def test_an_unsaved_buffer_never_saved_yet_is_analysed(tmp_path):
    """A file the editor created but has not saved: there is nothing on disk to read."""
    source = str(tmp_path / "new.cpp")
    model = analyze(Request(paths=[source], unsaved={source: MACHINE}))
    assert model.failures == [] and [m.name for m in model.machines.values()] == ["Unsaved"]


def test_the_language_server_analyses_buffers_not_saved_yet_with_the_others(tmp_path):
    """A file the editor created and has not saved (empty, or with text) must not turn
    the whole analysis into "no such file": its text is what clang reads."""
    from sclint.lsp.analysis import Settings, run_analysis

    chart = str(tmp_path / "chart.cpp")
    texts = {chart: MACHINE, str(tmp_path / "empty.cpp"): ""}
    analysis = run_analysis(texts, Settings())
    assert analysis.problem == ""
    assert [m.name for m in analysis.model.machines.values()] == ["Unsaved"]
    assert analysis.model.failures == []


def test_the_pre_filter_reads_an_unsaved_header_as_clang_will(tmp_path):
    """On disk the header names no Boost.Statechart, so the TU including it would be
    skipped; the editor's text of it declares a machine."""
    (tmp_path / "chart.hpp").write_text("// nothing yet\n")
    (tmp_path / "main.cpp").write_text('#include "chart.hpp"\n')
    header = str(tmp_path / "chart.hpp")
    assert analyze(Request(paths=[str(tmp_path / "main.cpp")])).machines == {}
    model = analyze(Request(paths=[str(tmp_path / "main.cpp")], unsaved={header: MACHINE}))
    assert [m.name for m in model.machines.values()] == ["Unsaved"] and model.skipped == []


def test_another_libclang_or_other_bindings_key_other_entries(project, tmp_path, monkeypatch):
    from sclint.analyzer import libclang

    assert libclang.version().startswith("clang version ") and ", bindings " in libclang.version()
    command = plan(Request(paths=[str(project / "a.cpp")]))[0]
    keys = {FactsCache(tmp_path / "cache").key(command)}
    monkeypatch.setattr(libclang, "version", lambda: "clang version 99.0.0, bindings 0")
    keys.add(FactsCache(tmp_path / "cache").key(command))
    assert len(keys) == 2 and None not in keys


def test_touching_one_source_parses_only_that_translation_unit(project, tmp_path):
    cache = tmp_path / "cache"
    run_cached(project, cache)
    source = project / "a.cpp"
    source.write_text(source.read_text() + "\n// edited\n")
    again = run_cached(project, cache)
    assert [os.path.basename(f) for f in again.from_cache] == ["b.cpp"]


def test_same_content_with_a_new_mtime_is_still_a_hit(project, tmp_path):
    cache = tmp_path / "cache"
    run_cached(project, cache)
    os.utime(project / "machine.hpp", (1, 1))
    assert len(run_cached(project, cache).from_cache) == 2


def test_a_changed_header_invalidates_the_units_that_include_it(project, tmp_path):
    cache = tmp_path / "cache"
    first = run_cached(project, cache)
    header = project / "machine.hpp"
    header.write_text(header.read_text() + "\nstruct AddedLater {};\n")
    again = run_cached(project, cache)
    assert again.from_cache == []
    assert again.to_json()["machines"] == first.to_json()["machines"]


def test_corrupt_entries_are_ignored_and_rebuilt(project, tmp_path):
    cache = tmp_path / "cache"
    expected = run_cached(project, cache).to_json()
    spoilt = entries(cache)
    assert len(spoilt) == 2
    spoilt[0].write_bytes(b"{ not json")
    spoilt[1].write_bytes(b"")
    again = run_cached(project, cache)
    assert again.from_cache == [] and again.to_json() == expected
    assert len(run_cached(project, cache).from_cache) == 2


def test_eviction_keeps_the_folder_under_its_limit(project, tmp_path):
    cache_dir = tmp_path / "cache"
    run_cached(project, cache_dir)
    sizes = sorted(p.stat().st_size for p in cache_dir.glob("*/*.json"))
    FactsCache(cache_dir, limit=sizes[-1]).evict()
    assert len(list(cache_dir.glob("*/*.json"))) == 1


def test_other_flags_are_another_entry(project, tmp_path):
    cache = tmp_path / "cache"
    run_cached(project, cache)
    again = analyze(Request(paths=[str(project)], jobs=2, cache_dir=cache, extra_args=["-DOTHER"]))
    assert again.from_cache == []


# -- entries from a stranger: the cache is data ---------------------------------------


class Payload:
    """What a planted pickle does when unpickled: here, leave a marker file."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


@pytest.fixture(scope="module")
def filled(tmp_path_factory):
    """The out-of-line project analysed once into a cache: (project, cache, model json)."""
    root = tmp_path_factory.mktemp("filled")
    project = root / "project"
    shutil.copytree(OUT_OF_LINE, project)
    cache = root / "cache"
    model = run_cached(project, cache)
    return project, cache, model.to_json()


@pytest.fixture
def shared(filled, tmp_path):
    """A copy of the filled cache for one test to spoil: (project, cache, model json, commands)."""
    project, cache, expected = filled
    copy = tmp_path / "cache"
    shutil.copytree(cache, copy, symlinks=True)
    return project, copy, expected, plan(Request(paths=[str(project)]))


def entries(cache):
    """The facts entries, not those of the precompiled headers beside them (pch.py)."""
    return sorted(p for p in cache.glob("*/*.json") if not p.with_suffix(".pch").exists())


def test_a_planted_pickle_in_every_entry_never_runs(shared, tmp_path):
    import pickle

    project, cache, expected, commands = shared
    marker = tmp_path / "pwned"
    payload = pickle.dumps(Payload(marker))
    pickle.loads(payload)  # the payload is live: unpickled, it leaves the marker
    assert marker.exists()
    marker.unlink()
    for entry in entries(cache):
        entry.write_bytes(payload)
        entry.with_suffix(".pickle").write_bytes(payload)  # where sclint before JSON looked
    reader = FactsCache(cache)
    assert [reader.get(c) for c in commands] == [None, None]
    assert [why for _, why in reader.rejected] == ["not valid JSON (not UTF-8 text)"] * 2
    again = run_cached(project, cache)
    assert not marker.exists()
    assert again.from_cache == [] and again.to_json() == expected
    assert len(run_cached(project, cache).from_cache) == 2  # rewritten as data


def spoil_entry(cache, change):
    """Rewrite every entry as ``change`` makes its parsed JSON."""
    for entry in entries(cache):
        data = json.loads(entry.read_bytes())
        change(data)
        entry.write_text(json.dumps(data))


SPOILED_ENTRIES = {
    "truncated": (None, "not valid JSON"),
    "another format": (lambda d: d.update(format="sclint-cache/0"), "not an entry of the sclint-cache/1 format"),
    "facts of the wrong type": (lambda d: d["facts"].update(states={}), "states: expected a list, found an object"),
    "a stamp of the wrong type": (
        lambda d: d["inputs"]["size"].__setitem__(0, str(d["inputs"]["size"][0])),
        "inputs.size: an item that is not an integer",
    ),
    "one stamp short": (lambda d: d["inputs"]["sha1"].pop(), "inputs.sha1: not a list of one item per stamped file"),
    "an absurd string": (
        lambda d: d["facts"]["names"].update({"c:@S@Huge": "x" * 10_000_000}),
        "a string of 10,000,000 characters",
    ),
    "a location outside the project": (
        lambda d: d["facts"]["states"][0]["location"].__setitem__(0, "/etc/passwd"),
        "names a file it does not stamp, or stamps one it does not name: /etc/passwd",
    ),
    "a stamp of a file it does not name": (
        lambda d: [
            d["inputs"][column].append(value)
            for column, value in (("also", "/etc/passwd"), ("size", 1), ("mtime_ns", 1), ("sha1", "0" * 40))
        ],
        "names a file it does not stamp, or stamps one it does not name: /etc/passwd",
    ),
    "another unit's facts": (
        lambda d: d["facts"].update(file="/etc/passwd"),
        "holds the facts of /etc/passwd, not of this translation unit",
    ),
}


@pytest.mark.parametrize("spoil", SPOILED_ENTRIES.values(), ids=SPOILED_ENTRIES.keys())
def test_a_spoiled_entry_is_a_miss_with_a_reason_and_the_findings_stay(shared, spoil):
    project, cache, expected, commands = shared
    change, reason = spoil
    if change is None:
        for entry in entries(cache):
            entry.write_bytes(entry.read_bytes()[: entry.stat().st_size // 2])
    else:
        spoil_entry(cache, change)
    reader = FactsCache(cache)
    assert [reader.get(c) for c in commands] == [None, None]
    assert len(reader.rejected) == 2 and all(reason in why for _, why in reader.rejected), reader.rejected
    again = run_cached(project, cache)
    assert again.from_cache == [] and again.to_json() == expected


def test_an_oversized_entry_is_not_read(shared):
    _, cache, _, commands = shared
    for entry in entries(cache):
        with open(entry, "r+b") as f:
            f.truncate(100 * 1024 * 1024)  # sparse: 100 MiB that cost no disk
    reader = FactsCache(cache)
    assert [reader.get(c) for c in commands] == [None, None]
    assert [why for _, why in reader.rejected] == ["104,857,600 bytes, more than an entry can be"] * 2


def test_a_stamp_of_a_device_is_a_miss_and_never_read(shared):
    """/dev/zero has size 0 and another mtime: hashing it to compare would never end."""
    _, cache, _, commands = shared

    def stamp_dev_zero(data):
        data["facts"]["includes"].insert(0, "/dev/zero")
        for column, value in (("size", 0), ("mtime_ns", 1), ("sha1", "0" * 40)):
            data["inputs"][column].insert(0, value)

    spoil_entry(cache, stamp_dev_zero)
    reader = FactsCache(cache)
    assert [reader.get(c) for c in commands] == [None, None]
    assert reader.rejected == []  # a well-formed entry whose inputs changed: a plain miss


def outside_folder(tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "keep.json").write_text("precious")
    return outside


def test_a_symlinked_sub_folder_is_neither_read_nor_written_nor_evicted_through(shared, tmp_path):
    project, cache, expected, commands = shared
    outside = outside_folder(tmp_path)
    for sub in {e.parent for e in entries(cache)}:
        for entry in sub.iterdir():
            shutil.copy(entry, outside / entry.name)  # valid entries, out there
        shutil.rmtree(sub)
        sub.symlink_to(outside)
    before = sorted(p.name for p in outside.iterdir())
    reader = FactsCache(cache)
    assert [reader.get(c) for c in commands] == [None, None]
    assert [why for _, why in reader.rejected] == ["cannot be read: a symlink or no regular file (Not a directory)"] * 2
    again = run_cached(project, cache)  # parses, tries to write through the links, evicts
    assert again.to_json() == expected
    FactsCache(cache, limit=0).evict()
    assert sorted(p.name for p in outside.iterdir()) == before
    assert (outside / "keep.json").read_text() == "precious"


def test_a_symlinked_entry_is_replaced_not_written_through_nor_evicted(shared, tmp_path):
    project, cache, expected, commands = shared
    outside = outside_folder(tmp_path)
    for entry in entries(cache):
        entry.unlink()
        entry.symlink_to(outside / "keep.json")
    reader = FactsCache(cache)
    assert [reader.get(c) for c in commands] == [None, None]
    assert [why for _, why in reader.rejected] == [
        "cannot be read: a symlink or no regular file (Too many levels of symbolic links)"
    ] * 2
    FactsCache(cache, limit=0).evict()
    assert all(e.is_symlink() for e in entries(cache))  # a link is no entry: not counted, not removed
    assert run_cached(project, cache).to_json() == expected
    assert not any(e.is_symlink() for e in entries(cache)) and len(entries(cache)) == 2
    assert (outside / "keep.json").read_text() == "precious"


def test_a_symlinked_cache_folder_or_marker_is_not_written_through(project, tmp_path):
    outside = outside_folder(tmp_path)
    linked = tmp_path / "linked-cache"
    linked.symlink_to(outside)
    assert run_cached(project, linked).from_cache == []
    assert sorted(p.name for p in outside.iterdir()) == ["keep.json"]
    cache = tmp_path / "cache"
    cache.mkdir()
    (cache / ".gitignore").symlink_to(outside / "keep.json")
    run_cached(project, cache)
    assert (outside / "keep.json").read_text() == "precious"
    assert (cache / "CACHEDIR.TAG").is_file()


def test_the_cache_folder_is_marked_so_git_and_backups_skip_it(project, tmp_path):
    import subprocess

    subprocess.run(["git", "init", "-q", str(project)], check=True)
    run_cached(project, project / ".sclint_cache")
    assert (project / ".sclint_cache" / ".gitignore").read_text().splitlines()[-1] == "*"
    tag = (project / ".sclint_cache" / "CACHEDIR.TAG").read_bytes()
    assert tag.startswith(b"Signature: 8a477f597d28d172789f06886806bc55")
    status = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=all"],
        cwd=project,
        capture_output=True,
        text=True,
        check=True,
    )
    assert ".sclint_cache" not in status.stdout and "a.cpp" in status.stdout


CONCURRENT_WRITER_AND_READER = """
import json, sys, time
from pathlib import Path
from sclint.analyzer.cache import FactsCache
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import PostFact, TUFacts
from sclint.model import Location

role, folder, source = sys.argv[1:]
command = CompileCommand(source, "/", ())
# two versions of large facts (~500 kB of JSON): a torn write would be read half-way
versions = [
    TUFacts(file=source, posts=[PostFact(f"c:@S@Event{n}_{v}", Location(source, n + 1, 1)) for n in range(8_000)])
    for v in range(2)
]
cache = FactsCache(Path(folder))
deadline = time.monotonic() + 4
writes = hits = 0
while time.monotonic() < deadline:
    if role == "writer":
        cache.put(command, versions[writes % 2])
        writes += 1
    else:
        cache._checked.clear()
        facts = cache.get(command)
        hits += facts is not None
        assert facts is None or facts in versions
print(json.dumps({"writes": writes, "hits": hits, "rejected": cache.rejected}))
"""


def test_two_processes_sharing_one_cache_never_read_a_torn_entry(tmp_path):
    import subprocess
    import sys

    source = tmp_path / "unit.cpp"
    source.write_text("int x;\n")
    args = [sys.executable, "-c", CONCURRENT_WRITER_AND_READER]
    writer = subprocess.Popen([*args, "writer", str(tmp_path / "cache"), str(source)], stdout=subprocess.PIPE)
    time.sleep(1)  # the first entry is there before the reader starts
    reader = subprocess.run([*args, "reader", str(tmp_path / "cache"), str(source)], capture_output=True, check=True)
    written = json.loads(writer.communicate()[0])
    read = json.loads(reader.stdout)
    assert written["writes"] > 3 and read["hits"] > 3
    assert read["rejected"] == []


def test_two_concurrent_runs_sharing_one_cache_give_one_run_s_findings(project, tmp_path):
    import subprocess

    from cli_process import sclint_command

    cache = tmp_path / "cache"
    args = sclint_command("check", "--format", "json", "--cache-dir", str(cache), "--jobs", "1", ".")
    runs = [subprocess.Popen(args, cwd=project, stdout=subprocess.PIPE, stderr=subprocess.PIPE) for _ in range(2)]
    outputs = [run.communicate(timeout=300) for run in runs]
    solo = sclint_command("check", "--format", "json", "--no-cache", ".")
    alone = subprocess.run(solo, cwd=project, capture_output=True)
    assert [out for out, _ in outputs] == [alone.stdout, alone.stdout]
    # one entry a TU, and the findings memo's one entry that both runs wrote whole
    formats = sorted(json.loads(entry.read_text())["format"] for entry in entries(cache))
    assert formats == ["sclint-cache/1", "sclint-cache/1", "sclint-findings/3"]
    assert not list(cache.glob("*/.*.tmp"))
    assert len(run_cached(project, cache).from_cache) == 2
