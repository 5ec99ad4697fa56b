"""The models of tests/expected/, written by reading the fixtures' C++ (its README.md
says how), and the part of a model they state."""

from __future__ import annotations

from paths import ROOT

EXPECTED = ROOT / "tests" / "expected"
STATE_FIELDS = ("name", "parent", "region", "initial", "history", "has_reactions_typedef")
REACTION_FIELDS = ("state", "kind", "event", "targets", "history", "action")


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
