"""`sclint model` gives exactly the expected model for every fixture of tests/expected/.

The expected JSON files were written by reading the fixtures' C++ (conventions in
tests/expected/README.md); locations are left out of them.
"""

from __future__ import annotations

import json

import pytest

from expected_models import EXPECTED, comparable
from models import model_of
from paths import FIXTURES


def fixture_for(expected):
    """tests/expected/a/b.json describes fixtures/a/b.cpp, or the folder fixtures/a/b/."""
    stem = FIXTURES / expected.relative_to(EXPECTED).with_suffix("")
    return stem if stem.is_dir() else stem.with_suffix(".cpp")


CASES = sorted(EXPECTED.rglob("*.json"))


@pytest.mark.parametrize("expected", CASES, ids=lambda p: str(p.relative_to(EXPECTED)))
def test_model_matches_expectation(expected):
    model = model_of(fixture_for(expected))
    assert not [d for d in model.diagnostics if d.severity in ("error", "fatal")]
    stated = json.loads(expected.read_text())
    timers = any("timers" in machine for machine in stated["machines"])
    assert comparable(model.to_json(), timers=timers) == stated


def test_every_fixture_of_constructs_and_document_has_an_expectation():
    fixtures = {p.with_suffix("") for p in (FIXTURES / "document").glob("*.cpp")}
    fixtures |= {p.with_suffix("") for p in (FIXTURES / "constructs").glob("*.cpp")}
    fixtures |= {p for p in (FIXTURES / "constructs").iterdir() if p.is_dir()}
    described = {FIXTURES / c.relative_to(EXPECTED).with_suffix("") for c in CASES}
    assert fixtures <= described, sorted(map(str, fixtures - described))
