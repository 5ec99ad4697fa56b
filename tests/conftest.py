"""Shared test helpers: analysing fixtures once per session."""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from sclint.analyzer import Request, analyze

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "fixtures"
BOOST_EXAMPLES = Path("/usr/share/doc/libboost1.74-doc/examples/libs/statechart/example")


#: Facts shared by every test process of a run (and by later runs: entries are checked
#: against the sources, their includes and the analyzer's code, as for users).
FACTS_CACHE = ROOT / ".pytest_cache" / "sclint-facts"


@functools.cache
def _model(paths: tuple[str, ...], extra: tuple[str, ...] = ()):
    return analyze(Request(paths=list(paths), extra_args=list(extra), cache_dir=FACTS_CACHE))


def model_of(*paths, extra=()):
    """The model of the given files or folders (cached: analysis costs ~0.5 s a TU)."""
    return _model(tuple(str(p) for p in paths), tuple(extra))


#: Every input a diagram is drawn of by the real renderers: each fixture file, each
#: Boost.Statechart example (by its folder), named "constructs/x.cpp" or "boost:Keyboard".
DRAWN = sorted(str(p.relative_to(FIXTURES)) for p in FIXTURES.rglob("*.cpp")) + sorted(
    f"boost:{p.name}" for p in BOOST_EXAMPLES.iterdir() if p.is_dir()
)


def drawn_path(name: str) -> Path:
    """The file or folder a name of DRAWN stands for."""
    return BOOST_EXAMPLES / name.removeprefix("boost:") if name.startswith("boost:") else FIXTURES / name


@pytest.fixture
def in_root(monkeypatch):
    """Run with the repository as the current directory (model paths are relative to it)."""
    monkeypatch.chdir(ROOT)
    return ROOT


@pytest.fixture(scope="module")
def chromium():
    """Debian's chromium under Playwright (see tests/browser.py), one per test module: while
    Playwright's sync API is open its asyncio loop is the thread's running loop, so the
    language server's tests (pytest-asyncio) cannot run theirs in the same test process;
    pytest closes a module's fixtures before the process goes on to another module."""
    from browser import chromium_browser

    with chromium_browser() as browser:
        yield browser


def diagram_name(name: str) -> str:
    """A name of DRAWN as a path for its pictures: ``boost:Keyboard`` -> ``boost/Keyboard``."""
    return name.replace("boost:", "boost/").removesuffix(".cpp")


@pytest.fixture(scope="session")
def pictures(tmp_path_factory) -> Path:
    """The folder where every input of DRAWN was drawn by every renderer, with its
    findings, and measured in one chromium (renderers.write_pictures): made once a run,
    whichever test process asks first."""
    from renderers import render_diagrams, shared_between_workers, write_pictures
    from sclint.rules import run_all

    with shared_between_workers(tmp_path_factory, "pictures") as (folder, made):
        if not made:
            for name in DRAWN:
                model = model_of(drawn_path(name))
                write_pictures(folder / diagram_name(name), model, run_all(model))
            render_diagrams(folder)
    return folder
