"""Golden files under tests/snapshots/: compared byte for byte, rewritten with
SCLINT_UPDATE_SNAPSHOTS=1 (then review the diff before committing it)."""

from __future__ import annotations

import os

from paths import ROOT

SNAPSHOTS = ROOT / "tests" / "snapshots"


def assert_snapshot(name: str, text: str) -> None:
    path = SNAPSHOTS / name
    if os.environ.get("SCLINT_UPDATE_SNAPSHOTS") == "1":
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return
    assert path.is_file(), f"no snapshot {name}: run the test with SCLINT_UPDATE_SNAPSHOTS=1 to write it"
    differs = f"output differs from {name} (SCLINT_UPDATE_SNAPSHOTS=1 rewrites it)"
    assert text == path.read_text(encoding="utf-8"), differs
