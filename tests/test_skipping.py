"""Skipping the preamble's function bodies gives the model a full parse gives.

sclint skips them only where it predicts that this pays (``skipping_preamble_bodies_pays``),
so most fixtures parse in full by default; a speed-up counts only if the model stays
the same, so every fixture case and Boost example program of test_boost_decls is
analysed here with skipping forced and compared with its model as sclint builds it:
the ``sclint model`` JSON, the diagnostics in the project, and every finding.
"""

from __future__ import annotations

import pytest

from conftest import model_of
from sclint.analyzer import Request, analyze_one, plan
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.merge import Merger
from sclint.config import Config
from sclint.rules import lint
from test_boost_decls import CASES, comparable


def skipping_model(paths, extra):
    merger = Merger()
    for command in plan(Request(paths=[str(p) for p in paths], extra_args=list(extra))):
        facts = analyze_one(command, skip_preamble_bodies=True)
        assert isinstance(facts, TUFacts), facts
        merger.add(facts)
    return merger.build([])


@pytest.mark.parametrize("paths, extra", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_skipping_preamble_bodies_gives_the_full_parse_model(paths, extra):
    usual = model_of(*paths, extra=extra)
    skipping = skipping_model(paths, extra)
    assert comparable(skipping) == comparable(usual)
    assert lint(skipping, Config()) == lint(usual, Config())
