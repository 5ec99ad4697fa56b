"""Timing figures live in bench/RESULTS.md, with the commands that measured them, not in
code comments, where they go stale unseen (CONTRIBUTING.md says why)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Milliseconds (or a range of them), seconds "a TU" or "against" others, a ratio "N.NNx".
FIGURE = re.compile(
    r"\b\d+(?:\.\d+)?(?:-\d+)? ?(?:ms|µs)\b|\b\d+(?:\.\d+)? ?s (?:a|of|each|per|against)\b|\b\d+\.\d+x\b"
)
CODE = sorted([*(ROOT / "sclint").rglob("*.py"), *(ROOT / "tests").rglob("*.py")])


@pytest.mark.parametrize("path", CODE, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_comment_or_docstring_carries_a_timing_figure(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    found = [f"{path.relative_to(ROOT)}:{n}: {line.strip()}" for n, line in enumerate(lines, 1) if FIGURE.search(line)]
    assert found == []
