"""Precompiled headers (pch.py) change how fast a model comes, never the model.

Analysed with and without precompiled headers, the models, every diagnostic (clang's
errors in the instantiations of Boost's templates too), the files read and the findings
must be the same: every fixture file and folder alone, each Boost example program, and
Boost's examples as one project (the headers TUs share), the bundled machines
(fixtures/document), the door project and the patterns of fixtures/real that
``QUICK_REAL`` names; with ``SCLINT_SOAK=1`` (``make soak``), each pattern of
fixtures/real.  The runs with headers use
the facts cache the tests share (tests/support/paths.py): most of their TUs are parsed
with headers by other tests too, and the facts say how each was parsed; with a cache, a
TU that no other one shares a preamble with gets a header too, and each TU must say it
was parsed with one.  The side without is parsed here.  Then the cache: a header kept for
later runs is used only while it is this user's sclint's and whole; a corrupt, foreign
or planted one is a miss, and a header it holds that changed makes it one too.
``--no-cache`` builds the headers in a folder of the run's own and removes it.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from pathlib import Path

import pytest

from fixture_cases import CASES
from in_process import run as run_cli
from paths import BOOST_EXAMPLES, FACTS_CACHE, FIXTURES
from sclint.analyzer import Request, analyze, pch, plan
from sclint.analyzer.flags import BUNDLED_BOOST
from sclint.analyzer.prefilter import Prefilter
from sclint.config import Config
from sclint.lint import lint

REAL = FIXTURES / "real"
SOAK = os.environ.get("SCLINT_SOAK") == "1"


def real_cases() -> list[tuple[str, tuple[Path, ...], tuple[str, ...]]]:
    """Each pattern of fixtures/real with its include folder and flags, as test_real_fixtures
    analyses it."""
    cases = []
    for case in sorted(p for p in REAL.iterdir() if p.is_dir()):
        flags = case / "flags"
        extra = ("-I", str(case / "include"), *(flags.read_text(encoding="utf-8").split() if flags.exists() else ()))
        cases.append((f"real/{case.name}", tuple(sorted(case.rglob("*.cpp"))), extra))
    return cases


#: The patterns of fixtures/real that ``make test`` compares: Boost in the project's own
#: folder, clang errors, headers that are missing (a preamble that ends there), a build's
#: GCC flags, two TUs sharing a header.
QUICK_REAL = {
    "boost_folder",
    "error_limit",
    "missing_headers",
    "events_from_missing_header",
    "gcc_build",
    "event_in_two_units",
}


def quick_cases() -> list[tuple[str, tuple[Path, ...], tuple[str, ...]]]:
    cases = [("document", (FIXTURES / "document",), ())]
    cases += [c for c in CASES if c[0] == "projects/door"]
    if BOOST_EXAMPLES.is_dir():
        cases.append(("boost-examples", (BOOST_EXAMPLES,), ()))
    return cases + [c for c in real_cases() if c[0].removeprefix("real/") in QUICK_REAL]


COMPARED = quick_cases() + [c for c in CASES if c[0] != "projects/door"]
if SOAK:
    COMPARED += [c for c in real_cases() if c[0].removeprefix("real/") not in QUICK_REAL]


def everything(model) -> dict:
    """The model as ``sclint model`` gives it, with every diagnostic, the TUs and the
    files it was built from."""
    shown = model.to_json()
    shown["diagnostics"] = [d.to_json() for d in model.diagnostics]
    shown["files"], shown["inputs"], shown["failures"] = model.files, model.inputs, model.failures
    return shown


def analysed(paths, extra=(), precompile=True, **more):
    request = Request(paths=[str(p) for p in paths], extra_args=list(extra), jobs=1, precompile=precompile, **more)
    return analyze(request)


@pytest.mark.parametrize("paths, extra", [c[1:] for c in COMPARED], ids=[c[0] for c in COMPARED])
def test_precompiled_headers_give_the_model_a_parse_without_them_gives(paths, extra):
    """With headers, from the facts cache the tests share (test_prefilter_no_loss.py
    parses the same files with headers, as these requests do: the facts say which header
    each TU was parsed with, checked below); without, parsed here.  Without the
    pre-filter, whose reads count among the files read when it screens a TU, as it does
    none whose facts are cached."""
    with_headers = analysed(paths, extra, cache_dir=FACTS_CACHE, prefilter=False)
    without = analysed(paths, extra, precompile=False, prefilter=False)
    assert everything(with_headers) == everything(without)
    assert lint(with_headers, Config()) == lint(without, Config())
    assert without.precompiled == []
    how = dict(with_headers.precompiled)
    assert len(how) == len(with_headers.files)
    # not a vacuous comparison: each TU that begins with Boost.Statechart's headers had one
    assert [f for f, text in how.items() if "no Boost" not in text and not text.startswith("parsed with")] == []


@pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="Debian's libboost1.74-doc is not installed")
def test_the_boost_examples_share_their_headers(tmp_path):
    """As one project: the Camera TUs share one header, Keyboard's is StopWatch's two's,
    PingPong's two TUs share one, Performance, alone, gets one of its own (a cache can
    keep it), and BitMachine, alone and with no machine header among its leading
    #includes, and the one TU that does not begin with Boost.Statechart say why they get
    none (the plan alone: what the comparison above parses)."""
    commands = plan(Request(paths=[str(BOOST_EXAMPLES)]))
    headers = pch.plan_headers(commands, list(range(len(commands))), Prefilter(), str(tmp_path))
    shared: dict[str, set[str]] = {}
    for number, key in headers.uses.items():
        shared.setdefault(key, set()).add(Path(commands[number].file).name)
    assert set(map(frozenset, shared.values())) == {
        frozenset({"Camera.cpp", "Configuring.cpp", "Main.cpp", "Precompiled.cpp", "Shooting.cpp"}),
        frozenset({"Keyboard.cpp", "StopWatch.cpp", "StopWatch2.cpp"}),
        frozenset({"PingPong.cpp", "Player.cpp"}),
        frozenset({"Performance.cpp"}),  # built though alone: a cache can keep it
    }
    assert {Path(commands[number].file).name: use.said for number, use in headers.none.items()} == {
        "Handcrafted.cpp": "no precompiled header: no Boost.Statechart header is among its leading #includes",
        "BitMachine.cpp": "no precompiled header: only 1 of the run's translation units begins as it does, and its"
        " leading #includes hold no Boost.Statechart machine header: a header of them saves nothing",
    }


# -- the cache ---------------------------------------------------------------------------

MACHINE = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
namespace sc = boost::statechart;
struct Idle;
struct Machine : sc::state_machine< Machine, Idle > {};
struct Idle : sc::simple_state< Idle, Machine > {};
"""


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A machine parsed with a copy of the bundled Boost declarations (quick to
    precompile, and a header of it can change), a cache folder, and a user cache folder
    of the test's own for the entries' key."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "home"))
    boost = tmp_path / "boost"
    shutil.copytree(BUNDLED_BOOST, boost)
    source = tmp_path / "src" / "machine.cpp"
    source.parent.mkdir()
    source.write_text(MACHINE)
    # the same preamble: with no cache, a header is built only for two TUs or more
    (tmp_path / "src" / "other.cpp").write_text(MACHINE.replace("Machine", "Other").replace("Idle", "Off"))
    (tmp_path / "src" / "third.cpp").write_text(MACHINE.replace("Machine", "Third").replace("Idle", "Waiting"))
    return source, ["-isystem", str(boost)], tmp_path / "cache"


@pytest.fixture
def builds(monkeypatch, tmp_path):
    """How many headers the runs built so far (each in a worker: counted in a file)."""
    log = tmp_path / "builds"
    built = pch.build

    def logged(header):
        with open(log, "a") as f:
            f.write(header.key + "\n")
        return built(header)

    monkeypatch.setattr(pch, "build", logged)
    return lambda: len(log.read_text().splitlines()) if log.exists() else 0


def run(project, touch: bool = False):
    """A run over the project with its cache; ``touch``: the source changed first, so
    that its facts are parsed again (and its header looked for)."""
    source, extra, cache = project
    if touch:
        source.write_text(source.read_text() + "// again\n")
    model = analysed([source], extra, cache_dir=cache)
    (how,) = (text for _, text in model.precompiled)  # the other TU is not parsed: it is not named
    return model, how


def test_a_header_is_kept_for_the_next_run_and_used_from_a_folder_of_the_run(project, builds):
    first, how = run(project)
    # alone: its #includes up to its machine header, which other files most often begin with
    assert how == "parsed with the precompiled header of <boost/statechart/state_machine.hpp>"
    (header,) = project[2].rglob("*.pch")
    again, again_how = run(project, touch=True)
    assert (builds(), again_how) == (1, how)  # the same header, not built again
    assert everything(again)["machines"] == everything(first)["machines"]
    entry = json.loads(header.with_suffix(".json").read_text())
    assert entry["size"] == header.stat().st_size
    assert str(project[1][1]) in " ".join(entry["inputs"]["path"])  # it stamps the Boost headers it holds


def test_a_header_kept_for_one_file_alone_serves_another_that_begins_alike(project, builds):
    """A TU alone, with a cache (a pre-commit hook's run of one changed file): its header
    holds its #includes up to its machine header, so that the next run's file, which
    goes on with other #includes, is parsed with that header, not one of its own."""
    source, extra, cache = project
    run(project)
    other = source.parent / "other.cpp"
    other.write_text("#include <boost/statechart/state_machine.hpp>\n#include <boost/statechart/transition.hpp>\n")
    model = analysed([other], extra, cache_dir=cache)
    assert [text for _, text in model.precompiled] == [
        "parsed with the precompiled header of <boost/statechart/state_machine.hpp>"
    ]
    assert builds() == 1 and len(list(cache.rglob("*.pch"))) == 1


def test_a_tu_alone_with_no_machine_header_among_its_leading_includes_gets_none(project, builds):
    """Its header would hold too little of its parse to pay for its build, even kept
    (bench/RESULTS.md: BitMachine.cpp): none is built, and -v says why."""
    source, extra, cache = project
    source.write_text("#include <boost/statechart/event.hpp>\nstruct Early {};\n" + MACHINE)
    model = analysed([source], extra, cache_dir=cache)
    assert [text for _, text in model.precompiled] == [
        "no precompiled header: only 1 of the run's translation units begins as it does, and its leading #includes"
        " hold no Boost.Statechart machine header: a header of them saves nothing"
    ]
    assert builds() == 0 and list(cache.rglob("*.pch")) == []


@pytest.mark.parametrize("damage", ["corrupt", "truncated", "planted", "foreign", "symlink"])
def test_a_corrupt_foreign_or_planted_header_is_a_miss(project, damage, tmp_path, monkeypatch, builds):
    first, _ = run(project)
    (header,) = project[2].rglob("*.pch")
    entry_file = header.with_suffix(".json")
    entry = json.loads(entry_file.read_text())
    if damage == "corrupt":  # same size, other bytes
        header.write_bytes(bytes(header.stat().st_size))
    elif damage == "truncated":
        header.write_bytes(header.read_bytes()[:1000])
    elif damage in ("planted", "foreign"):
        # a header and an entry that names its size and hash: what a stranger can write,
        # but not the keyed hash of this user's key (a planted one has none of its own)
        header.write_bytes(b"CPCH" + bytes(5000))
        entry["size"], entry["sha256"] = 5004, hashlib.sha256(header.read_bytes()).hexdigest()
        entry["mac"] = "0" * 64 if damage == "planted" else other_users_mac(entry, tmp_path, monkeypatch)
        entry_file.write_text(json.dumps(entry))
    else:
        outside = tmp_path / "outside.pch"
        outside.write_bytes(header.read_bytes())
        header.unlink()
        header.symlink_to(outside)
    again, how = run(project, touch=True)
    assert builds() == 2 and how.startswith("parsed with the precompiled header")  # built again
    assert everything(again)["machines"] == everything(first)["machines"]
    assert not header.is_symlink()  # replaced by this run's own header, never written through
    assert json.loads(entry_file.read_text())["sha256"] == hashlib.sha256(header.read_bytes()).hexdigest()
    if damage == "symlink":
        assert (tmp_path / "outside.pch").read_bytes()[:4] == b"CPCH"  # untouched


def other_users_mac(entry: dict, tmp_path: Path, monkeypatch) -> str:
    """The keyed hash another user's sclint would give ``entry``."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "other-home"))
    from sclint.analyzer.cache import FactsCache

    mac = pch.HeaderCache(FactsCache(tmp_path / "unused"), pch.user_key())._mac(entry)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "home"))
    return mac


def test_a_header_of_a_changed_boost_header_is_built_again(project, builds):
    run(project)
    machine = Path(project[1][1]) / "boost" / "statechart" / "state_machine.hpp"  # a header the header holds
    machine.write_text(machine.read_text() + "\n// changed\n")
    run(project, touch=True)
    assert builds() == 2
    _, how = run(project, touch=True)
    assert builds() == 2 and how.startswith("parsed with the precompiled header")  # kept


def test_without_a_key_only_this_user_can_read_no_header_is_kept(project, tmp_path, builds):
    run(project)
    key = tmp_path / "home" / "sclint" / "pch.key"
    key.chmod(0o644)
    (kept,) = project[2].rglob("*.pch")
    before = kept.stat()
    _, how = run(project, touch=True)
    assert builds() == 1 and how.startswith("no precompiled header: only 1 of the run's translation units")
    assert (kept.stat().st_ino, kept.stat().st_mtime_ns) == (before.st_ino, before.st_mtime_ns)  # left as it was


def test_no_cache_builds_the_headers_in_a_folder_of_the_run_and_removes_it(project, tmp_path, monkeypatch, builds):
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    source, extra, cache = project
    model = analysed([source.parent], extra)
    assert [text for _, text in model.precompiled] == [
        "parsed with the precompiled header of <boost/statechart/state_machine.hpp> and 1 more #includes"
    ] * 3
    assert builds() == 1  # one header for the three
    assert list(scratch.iterdir()) == []
    assert not cache.exists()


def test_with_no_cache_a_tu_alone_gets_no_header(project):
    """Building a header costs about a parse: with no cache to keep it, a TU that no
    other of the run begins as it does is parsed without one, and -v says why."""
    source, extra, _ = project
    (source.parent / "third.cpp").unlink()
    (source.parent / "other.cpp").write_text("#include <boost/statechart/event.hpp>\n" + MACHINE)
    model = analysed([source.parent], extra)
    assert [text for _, text in model.precompiled] == [
        "no precompiled header: only 1 of the run's translation units begins as it does; with no cache to keep it,"
        " a header pays when 2 do"
    ] * 2


def test_a_header_clang_does_not_take_is_parsed_without(project, monkeypatch):
    """A header clang rejects when the TU loads it (here: not a header at all): the TU is
    parsed again without it, with the same facts, and -v says why."""
    built = pch.build

    def broken(header):
        result = built(header)
        Path(result.path).write_bytes(b"not a precompiled header")
        return result

    monkeypatch.setattr(pch, "build", broken)
    source, extra, _ = project
    model = analysed([source.parent], extra)
    assert {text for _, text in model.precompiled} == {
        "parsed without its precompiled header: clang did not take it (the parse with it failed)"
    }
    assert everything(model) == everything(analysed([source.parent], extra, precompile=False))


def test_v_says_which_header_each_tu_used_and_no_pch_or_pch_false_turn_them_off(project, capsys, monkeypatch):
    source, extra, _ = project
    monkeypatch.chdir(source.parent.parent)
    check = ["check", "-v", "--no-cache", "src"]
    code, out, err = run_cli(capsys, *check, "--", *extra)
    header = "the precompiled header of <boost/statechart/state_machine.hpp> and 1 more #includes"
    said = [line for line in err.splitlines() if "precompiled" in line]
    assert said == [f"sclint: src/{name}: parsed with {header}" for name in ("machine.cpp", "other.cpp", "third.cpp")]
    without = (code, out, "\n".join(line for line in err.splitlines() if line not in said) + "\n")
    assert run_cli(capsys, *check, "--no-pch", "--", *extra) == without
    (source.parent.parent / ".sclint.toml").write_text("pch = false\n")
    assert run_cli(capsys, *check, "--", *extra) == without
