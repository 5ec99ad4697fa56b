"""Skipping the preamble's function bodies, and precompiled headers, give the model a
full parse gives.

sclint skips the bodies only where it predicts that this pays
(``skipping_preamble_bodies_pays``), and only for a TU parsed without a precompiled
header (a header holds the preamble parsed already); a speed-up counts only if the model
stays the same.  So every fixture case and Boost example program of test_boost_decls is
analysed here each TU the other way than predicted (skipping where sclint parses in full,
in full where it skips), without a precompiled header, and compared with its model as
sclint builds it with the facts cache the tests share, where each TU that begins with
Boost.Statechart's headers is parsed with a precompiled header (checked below): the
``sclint model`` JSON, the diagnostics in the project, and every finding.  This is also
``make test``'s comparison of every fixture with and without precompiled headers
(test_precompiled_headers compares the parse as predicted, on fewer inputs, and every
input in ``make soak``).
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
    """Each TU without a precompiled header, skipping the preamble's bodies where sclint
    would not and not where it would."""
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
    # not a comparison of two parses without headers: each TU that begins with Boost's
    # headers had one on the usual side
    how = dict(usual.precompiled)
    assert how or not usual.machines
    assert [f for f, text in how.items() if "no Boost" not in text and not text.startswith("parsed with")] == []
