"""The pre-filter (sclint/analyzer/prefilter.py) loses no fact: every fixture case and Boost
example program, and a generated mixed project, give the same model and findings with the
pre-filter as without it; each TU it skips, parsed anyway, gives no facts of the machines,
and every file clang read for it is one the scanner followed, a Boost header (not followed)
or a system header that only a Boost header included.  (What it follows, on tiny trees:
tests/unit/test_prefilter.py.)
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from fixture_cases import CASES, comparable
from models import model_of
from paths import FACTS_CACHE, ROOT
from sclint.analyzer import Request, analyze, plan
from sclint.analyzer.compdb import CompileCommand, load_database
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.flags import boost_include_flags
from sclint.analyzer.prefilter import Prefilter, Screening
from sclint.analyzer.unit import analyze_one
from sclint.config import Config
from sclint.lint import lint

sys.path.insert(0, str(ROOT / "bench"))
from generate import write_project  # noqa: E402


def test_no_boost_header_outside_statechart_names_it():
    """What not following Boost's other headers rests on, checked on the installed Boost."""
    boost = Path("/usr/include/boost")
    if not (boost / "statechart").is_dir():
        pytest.skip("Boost.Statechart is not installed")
    naming = [
        str(path)
        for path in boost.rglob("*")
        if path.is_file() and "statechart" not in path.relative_to(boost).parts and b"statechart" in path.read_bytes()
    ]
    assert naming == []


def without_prefilter(paths, extra=()):
    request = Request(paths=[str(p) for p in paths], extra_args=list(extra), cache_dir=FACTS_CACHE, prefilter=False)
    return analyze(request)


def assert_skipped_units_give_nothing(commands: list[CompileCommand]) -> int:
    """Parse each TU the pre-filter skips: no machine, state or event, no react() body
    or posted class that is one of the other TUs' classes, and no file clang read that
    the scanner did not follow; returns how many were skipped."""
    screening = Screening(commands, list(range(len(commands))))
    parsed = [analyze_one(commands[n]) for n in screening.to_parse]
    parsed += [analyze_one(commands[n]) for n in screening.also_to_parse(parsed)]
    classes = {
        f.usr for facts in parsed if isinstance(facts, TUFacts) for f in (*facts.machines, *facts.states, *facts.events)
    }
    for number in screening.skipped:
        command = commands[number]
        facts = analyze_one(command)
        assert isinstance(facts, TUFacts), facts
        assert (facts.machines, facts.states, facts.events) == ([], [], []), command.file
        assert classes.isdisjoint({b.state for b in facts.react_bodies} | {p.event for p in facts.posts})
        alone = Prefilter()
        assert not alone.verdict(command, boost_include_flags(command.args)).parse
        search = alone.search_path(command.args)
        followed = {os.path.realpath(path) for path in alone._scanned}
        unseen = [f for f in facts.includes if f not in followed and alone.classify(f, search) != "boost"]
        # what Boost's headers include (libstdc++'s <version>): system headers, no Statechart
        system = [os.path.realpath(folder) + os.sep for folder in search.system]
        unseen = [f for f in unseen if not f.startswith(tuple(system)) or b"statechart" in Path(f).read_bytes()]
        assert unseen == [], (command.file, unseen[:5])
    return len(screening.skipped)


@pytest.mark.parametrize("paths, extra", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_fixtures_and_boost_examples_give_the_same_model_without_the_prefilter(paths, extra):
    usual = model_of(*paths, extra=extra)
    unfiltered = without_prefilter(paths, extra)
    assert comparable(usual) == comparable(unfiltered)
    assert lint(usual, Config()) == lint(unfiltered, Config())
    commands = plan(Request(paths=[str(p) for p in paths], extra_args=list(extra)))
    if len(usual.skipped) + len(usual.in_doubt):  # the skipped and the examples' Handcrafted
        assert_skipped_units_give_nothing(commands)


def test_mixed_project_gives_the_same_model_and_skips_the_plain_units(tmp_path):
    project = tmp_path / "mixed"
    write_project(project, [("unit_0", 6, 2, 2), ("unit_1", 6, 2, 1)], plain=4)
    commands = load_database(project / "compile_commands.json")
    assert assert_skipped_units_give_nothing(commands) == 4
    usual = analyze(Request(build_dir=str(project), cache_dir=FACTS_CACHE))
    unfiltered = analyze(Request(build_dir=str(project), cache_dir=FACTS_CACHE, prefilter=False))
    assert len(usual.skipped) == 4 and usual.in_doubt == []
    assert comparable(usual) == comparable(unfiltered)
    assert lint(usual, Config()) == lint(unfiltered, Config())


def test_verbose_check_says_how_many_were_skipped_and_why(tmp_path):
    project = tmp_path / "mixed"
    write_project(project, [("unit_0", 4, 2, 1)], plain=2)
    (project / "plain_1.cpp").write_text('#include "generated/config.h"\n' + (project / "plain_1.cpp").read_text())
    run = subprocess.run(
        [sys.executable, "-m", "sclint", "check", "-v", "-p", str(project), "--no-cache", "--exit-zero"],
        capture_output=True,
        text=True,
        cwd=project,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    assert "sclint: skipped 1 of 3 translation units: no file they include names Boost.Statechart" in run.stderr
    why = "plain_1.cpp:1: 'generated/config.h' is in none of its include folders"
    assert f"sclint: parsed plain_1.cpp, though it may not use Boost.Statechart: {why}" in run.stderr
    assert "Traceback" not in run.stderr
