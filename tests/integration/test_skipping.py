"""Skipping the preamble's function bodies gives the model a full parse gives.

sclint skips them only where it predicts that this pays (``skipping_preamble_bodies_pays``);
a speed-up counts only if the model stays the same.  So every fixture case and Boost
example program of test_boost_decls is analysed here each TU the other way than
predicted (skipping where sclint parses in full, in full where it skips) and compared
with its model as sclint builds it: the ``sclint model`` JSON, the diagnostics in the
project, and every finding.
"""

from __future__ import annotations

import pytest

from fixture_cases import CASES, comparable
from models import model_of
from sclint.analyzer import Request, plan
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.merge import Merger
from sclint.analyzer.preamble import skipping_preamble_bodies_pays
from sclint.analyzer.unit import analyze_one
from sclint.config import Config
from sclint.lint import lint


def model_parsed_the_other_way(paths, extra):
    merger = Merger()
    for command in plan(Request(paths=[str(p) for p in paths], extra_args=list(extra))):
        facts = analyze_one(command, skip_preamble_bodies=not skipping_preamble_bodies_pays(command))
        assert isinstance(facts, TUFacts), facts
        merger.add(facts)
    return merger.build([])


@pytest.mark.parametrize("paths, extra", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_skipping_preamble_bodies_gives_the_full_parse_model(paths, extra):
    usual = model_of(*paths, extra=extra)
    other_way = model_parsed_the_other_way(paths, extra)
    assert comparable(other_way) == comparable(usual)
    assert lint(other_way, Config()) == lint(usual, Config())
