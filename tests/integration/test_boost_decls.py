"""The bundled declaration-only Boost.Statechart headers give the model real Boost gives.

sclint parses with sclint/analyzer/boost_decls/ when Boost is not installed; a speed-up
counts only if the model stays the same. Each fixture (document, constructs, rules,
the door project) and each Boost example program is analysed with the bundled headers
forced and compared with its model from real Boost: the whole ``sclint model`` JSON
less clang's diagnostics outside the project (real Boost's own deprecation warnings and
static assertions, which the bundled headers do not have), the diagnostics in the
project, and every finding. The fixtures marked ``// g++ rejects:`` are included: Boost
rejects them with static assertions located in Boost's headers, which the model leaves
out, and their models and findings are the same. The bundled parse time of each case
is printed (``pytest -rP`` shows it), never asserted.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

import sclint.analyzer as analyzer
from boost_examples import PROGRAMS
from fixture_cases import CASES, comparable
from models import model_of
from paths import FIXTURES
from sclint.analyzer import Request, includes, plan
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.flags import BUNDLED_BOOST, boost_include_flags
from sclint.analyzer.merge import Merger
from sclint.analyzer.unit import analyze_one
from sclint.config import Config
from sclint.lint import lint

REAL_BOOST = Path("/usr/include/boost/statechart/state_machine.hpp")
pytestmark = pytest.mark.skipif(not REAL_BOOST.is_file(), reason="real Boost is the reference")


def bundled_model(paths, extra):
    """The model with the bundled headers forced, parsed here (never from the cache),
    with the real Boost headers each TU read (none expected) and the parse time."""
    merger, real_headers, seconds = Merger(), [], 0.0
    for command in plan(Request(paths=[str(p) for p in paths], extra_args=list(extra))):
        start = time.perf_counter()
        facts = analyze_one(command, boost_headers="bundled")
        seconds += time.perf_counter() - start
        assert isinstance(facts, TUFacts), facts
        merger.add(facts)
        real_headers += [f for f in facts.includes if "/boost/" in f and not f.startswith(BUNDLED_BOOST)]
    return merger.build([]), real_headers, seconds


def uses_asio(paths) -> bool:
    """Whether a case includes Boost.Asio, which the bundled headers do not declare (the
    README: a program including other Boost libraries needs Boost installed)."""
    files = [f for p in paths for f in ([p] if p.is_file() else p.rglob("*.[ch]pp"))]
    return any("#include <boost/asio" in f.read_text(encoding="utf-8", errors="replace") for f in files)


BUNDLED_CASES = [c for c in CASES if not uses_asio(c[1])]


@pytest.mark.parametrize("paths, extra", [c[1:] for c in BUNDLED_CASES], ids=[c[0] for c in BUNDLED_CASES])
def test_bundled_headers_give_the_real_boost_model(paths, extra):
    real = model_of(*paths, extra=extra)
    bundled, real_headers, seconds = bundled_model(paths, extra)
    print(f"bundled-header parse: {seconds:.2f} s for {len(bundled.files)} TU(s)")
    assert real_headers == []  # the bundled set covers every Boost header included
    assert comparable(bundled) == comparable(real)
    assert lint(bundled, Config()) == lint(real, Config())


def test_cases_cover_every_fixture_set():
    ids = [c[0] for c in CASES]
    for topic in ("document/", "constructs/", "rules/", "projects/door", "boost-example:"):
        assert any(i.startswith(topic) for i in ids), topic
    assert "constructs/custom_reaction_out_of_line" in ids
    assert "rules/custom-reaction-without-react/out_of_line" in ids
    assert len([i for i in ids if i.startswith("boost-example:")]) == len(PROGRAMS)
    assert "document/traffic_light.cpp" in ids


# -- when the bundled headers are used ------------------------------------------------------


@pytest.fixture
def no_boost(tmp_path, monkeypatch):
    """A machine where clang finds no Boost: empty standard folders, no CPATH."""
    monkeypatch.setattr(includes, "STANDARD_INCLUDE_DIRS", (str(tmp_path / "usr" / "include"),))
    for variable in ("CPATH", "CPLUS_INCLUDE_PATH"):
        monkeypatch.delenv(variable, raising=False)
    return tmp_path


def installed_boost(root: Path) -> Path:
    probe = root / "boost" / "statechart" / "state_machine.hpp"
    probe.parent.mkdir(parents=True)
    probe.write_text("")
    return root


BUNDLED = ("-isystem", BUNDLED_BOOST)


def test_forced_modes_ignore_what_is_installed(no_boost):
    assert boost_include_flags((), "bundled") == BUNDLED
    assert boost_include_flags((), "system") == ()


def test_auto_uses_them_only_when_no_folder_has_boost(no_boost, monkeypatch):
    assert boost_include_flags(("-x", "c++")) == BUNDLED
    boost = str(installed_boost(no_boost / "third_party"))
    for flags in (("-I", boost), ("-I" + boost,), ("-isystem", boost), ("-isystem" + boost,), ("-idirafter", boost)):
        assert boost_include_flags(flags) == (), flags
    assert boost_include_flags(("-iquote", boost)) == BUNDLED  # "..." includes only: <boost/...> is not found there
    monkeypatch.setenv("CPLUS_INCLUDE_PATH", f"/nowhere:{boost}")
    assert boost_include_flags(()) == ()


def test_auto_looks_in_the_standard_folders_under_the_sysroot(no_boost, monkeypatch):
    sysroot = no_boost / "sysroot"
    installed_boost(sysroot / "usr" / "include")
    monkeypatch.setattr(includes, "STANDARD_INCLUDE_DIRS", ("/usr/include",))
    assert boost_include_flags((f"--sysroot={sysroot}",)) == ()
    assert boost_include_flags(("-isysroot", str(sysroot))) == ()
    assert boost_include_flags((f"--sysroot={no_boost / 'bare'}",)) == BUNDLED


def test_with_boost_installed_auto_parses_real_boost():
    assert boost_include_flags(("-x", "c++", "-std=c++17")) == ()
    (command,) = plan(Request(paths=[str(FIXTURES / "document" / "traffic_light.cpp")]))
    facts = analyze_one(command)
    assert str(REAL_BOOST) in facts.includes
    assert not any(f.startswith(BUNDLED_BOOST) for f in facts.includes)


def test_without_boost_a_run_parses_the_bundled_headers_and_says_nothing_different(no_boost):
    path = FIXTURES / "document" / "traffic_light.cpp"
    (command,) = plan(Request(paths=[str(path)]))
    facts = analyze_one(command)
    assert any(f.startswith(BUNDLED_BOOST) for f in facts.includes)
    assert str(REAL_BOOST) not in facts.includes
    # through the worker processes of a whole run too (they are forked: the patch holds)
    model = analyzer.analyze(Request(paths=[str(path)], jobs=1, cache_dir=None))
    assert comparable(model) == comparable(model_of(path))
    assert model.diagnostics == []


HEADERS = sorted(str(p.relative_to(BUNDLED_BOOST)) for p in Path(BUNDLED_BOOST).rglob("*.hpp"))


@pytest.mark.parametrize("header", HEADERS)
def test_each_bundled_header_stands_alone(header, tmp_path):
    """Included first and alone, as a user's file may, it parses without an error."""
    source = tmp_path / "user.cpp"
    source.write_text(f"#include <{header}>\n#include <{header}>\n")  # twice: the guard holds
    command = plan(Request(paths=[str(source)], use_database=False))[0]
    facts = analyze_one(command, boost_headers="bundled")
    # sclint's own note that the file holds no machine is no error of clang's
    assert [d.message for d in facts.diagnostics if d.severity != "note"] == []
    assert str(Path(BUNDLED_BOOST) / header) in facts.includes
