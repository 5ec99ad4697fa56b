"""The models of tests/expected/, written by reading the fixtures' C++ (its README.md
says how), and the part of a model they state."""

from __future__ import annotations

from paths import ROOT

EXPECTED = ROOT / "tests" / "expected"
STATE_FIELDS = ("name", "parent", "region", "initial", "history", "has_reactions_typedef")
REACTION_FIELDS = ("state", "kind", "event", "targets", "history", "action")
TIMER_FIELDS = ("timer", "api", "state", "context", "react_event", "duration", "on_exit")


def comparable(model_json: dict, timers: bool = False) -> dict:
    """The model restricted to what the expected files state (with ``timers``, each
    machine's timers too: an expected file that lists them states them)."""
    return {
        "machines": [
            {
                "name": m["name"],
                "kind": m["kind"],
                "initial": m["initial"],
                "states": [{k: s[k] for k in STATE_FIELDS} for s in m["states"]],
                "reactions": [{k: r[k] for k in REACTION_FIELDS} for r in m["reactions"]],
            }
            | (
                {
                    "timers": [
                        {k: t[k] for k in TIMER_FIELDS}
                        | {"deliveries": [{"event": d["event"], "machine": d["machine"]} for d in t["deliveries"]]}
                        for t in m["timers"]
                    ]
                }
                if timers
                else {}
            )
            for m in model_json["machines"]
        ],
        "events": sorted(e["name"] for e in model_json["events"]),
    }
