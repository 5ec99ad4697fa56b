"""Fixtures every kind of test may use; the helpers themselves are in tests/support/."""

from __future__ import annotations

from pathlib import Path

import pytest

# The helpers' asserts explain their failures as the tests' own do: registered before any
# helper is imported, so this module imports them where it uses them.
pytest.register_assert_rewrite(*sorted(path.stem for path in (Path(__file__).parent / "support").glob("*.py")))


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Tests marked ``slow`` (a minute or so each: compilers, installs, whole runs) go
    first, so that neither of the workers is still in one when the other has run out
    of tests; the Makefile's ``--dist worksteal`` then moves the rest to whichever is
    free."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


@pytest.fixture
def in_root(monkeypatch):
    """Run with the repository as the current directory (model paths are relative to it)."""
    from paths import ROOT

    monkeypatch.chdir(ROOT)
    return ROOT


@pytest.fixture(scope="module")
def chromium():
    """Debian's chromium under Playwright (see tests/support/browser.py), one per test module: while
    Playwright's sync API is open its asyncio loop is the thread's running loop, so the
    language server's tests (pytest-asyncio) cannot run theirs in the same test process;
    pytest closes a module's fixtures before the process goes on to another module."""
    from browser import chromium_browser

    with chromium_browser() as browser:
        yield browser


@pytest.fixture(scope="session")
def drawn_models(tmp_path_factory) -> None:
    """Every input of renderers.drawn_inputs() analysed into the facts renderers.drawn_model
    reads (renderers.parse_drawn_inputs), once a run, whichever test process asks first;
    the other waits for it rather than parsing the same files beside it."""
    from renderers import parse_drawn_inputs, shared_between_workers

    with shared_between_workers(tmp_path_factory, "drawn-models") as (_, made):
        if not made:
            parse_drawn_inputs()


@pytest.fixture(scope="session")
def pictures(tmp_path_factory, drawn_models) -> Path:
    """The folder where every input of renderers.drawn_inputs() was drawn by every renderer, with its
    findings, and measured in one chromium (renderers.draw_pictures): made once a run,
    whichever test process asks first."""
    from renderers import draw_pictures, shared_between_workers

    with shared_between_workers(tmp_path_factory, "pictures") as (folder, made):
        if not made:
            draw_pictures(folder)
    return folder
