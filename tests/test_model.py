"""`sclint model` gives exactly the expected model for every fixture of tests/expected/.

The expected JSON files were written by reading the fixtures' C++ (conventions in
tests/expected/README.md); locations are left out of them.
"""

from __future__ import annotations

import json

import pytest

from conftest import FIXTURES, ROOT, model_of

EXPECTED = ROOT / "tests" / "expected"
STATE_FIELDS = ("name", "parent", "region", "initial", "history", "has_reactions_typedef")
REACTION_FIELDS = ("state", "kind", "event", "targets", "history", "action")


def fixture_for(expected):
    """tests/expected/a/b.json describes fixtures/a/b.cpp, or the folder fixtures/a/b/."""
    stem = FIXTURES / expected.relative_to(EXPECTED).with_suffix("")
    return stem if stem.is_dir() else stem.with_suffix(".cpp")


def comparable(model_json: dict) -> dict:
    """The model restricted to what the expected files state."""
    return {
        "machines": [
            {
                "name": m["name"],
                "kind": m["kind"],
                "initial": m["initial"],
                "states": [{k: s[k] for k in STATE_FIELDS} for s in m["states"]],
                "reactions": [{k: r[k] for k in REACTION_FIELDS} for r in m["reactions"]],
            }
            for m in model_json["machines"]
        ],
        "events": sorted(e["name"] for e in model_json["events"]),
    }


CASES = sorted(EXPECTED.rglob("*.json"))


@pytest.mark.parametrize("expected", CASES, ids=lambda p: str(p.relative_to(EXPECTED)))
def test_model_matches_expectation(expected):
    model = model_of(fixture_for(expected))
    assert not [d for d in model.diagnostics if d.severity in ("error", "fatal")]
    assert comparable(model.to_json()) == json.loads(expected.read_text())


def test_every_fixture_of_constructs_and_document_has_an_expectation():
    fixtures = {p.with_suffix("") for p in (FIXTURES / "document").glob("*.cpp")}
    fixtures |= {p.with_suffix("") for p in (FIXTURES / "constructs").glob("*.cpp")}
    fixtures |= {p for p in (FIXTURES / "constructs").iterdir() if p.is_dir()}
    described = {FIXTURES / c.relative_to(EXPECTED).with_suffix("") for c in CASES}
    assert fixtures <= described, sorted(map(str, fixtures - described))
