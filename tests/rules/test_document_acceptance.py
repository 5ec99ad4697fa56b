"""Acceptance: `sclint check` alone finds the bugs of the 2013 thesis's machines, and valid code gets no warning.

The 2013 thesis on timers for Boost.Statechart (digest §5.2.5) found two bugs in its old motion machine by staring at a
diagram: `close_to_target` can never be entered, and `evMotionDoneAndClose` is handled
exactly like `evTrajectoryDone`. The new machine fixed both, leaving only the obstacle
trio that the figure itself draws as one edge. Every other machine of the thesis,
and every Boost example, is valid code. (The clean rule fixtures are held to zero
findings by the fixture harness.)
"""

from __future__ import annotations

import json

import pytest

from boost_examples import PROGRAMS
from models import model_of
from paths import BOOST_EXAMPLES, FIXTURES
from sclint.cli import EXIT_CLEAN, EXIT_FINDINGS, main
from sclint.config import Config
from sclint.lint import lint
from sclint.reporters import github
from sclint.rules import run_all

DOCUMENT = FIXTURES / "document"
FAILING = ("warning", "error")


def check(path, capsys):
    """(exit code, findings as (rule, subject, message, related subjects)) of `sclint check`."""
    code = main(["check", "--format", "json", str(path.relative_to(FIXTURES.parent))])
    report = json.loads(capsys.readouterr().out)
    return code, [
        (f["rule"], f["subject"], f["message"], [r["message"] for r in f["related"]]) for f in report["findings"]
    ]


def test_old_motion_machine_gives_the_unreachable_state_and_both_redundancies(in_root, capsys):
    code, found = check(DOCUMENT / "motion_old.cpp", capsys)
    assert found == [
        (
            "SC303",
            "evTrajectoryDone",
            "events 'evTrajectoryDone' and 'evMotionDoneAndClose' are handled identically in every state",
            ["'evMotionDoneAndClose' is handled like 'evTrajectoryDone'"],
        ),
        (
            "SC303",
            "evObstacle",
            "events 'evObstacle', 'evObstacleSide' and 'evObstacleBehind' are handled identically in every state",
            ["'evObstacleSide' is handled like 'evObstacle'", "'evObstacleBehind' is handled like 'evObstacle'"],
        ),
        ("SC101", "close_to_target", "state 'close_to_target' cannot be entered: no transition enters it", []),
    ]
    assert code == EXIT_FINDINGS


def test_the_old_motion_machines_findings_each_give_one_github_annotation(in_root):
    model = model_of(FIXTURES / "document" / "motion_old.cpp")
    findings = run_all(model)
    lines = github.render(model, findings).splitlines()
    assert len(lines) == len(findings) > 0
    assert any("title=SC101 unreachable-state" in line and "close_to_target" in line for line in lines)


def test_new_motion_machine_gives_only_the_obstacle_note(in_root, capsys):
    code, found = check(DOCUMENT / "motion_new.cpp", capsys)
    assert [(rule, subject) for rule, subject, _, _ in found] == [("SC303", "evObstacle")]
    assert code == EXIT_CLEAN


@pytest.mark.parametrize(
    "name",
    sorted(p.name for p in DOCUMENT.glob("*.cpp") if p.stem not in ("motion_old", "motion_new")),
)
def test_other_document_machines_get_no_finding(name, in_root, capsys):
    assert check(DOCUMENT / name, capsys) == (EXIT_CLEAN, [])


@pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="libboost1.74-doc is not installed")
@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_boost_examples_get_no_warning_or_error(name):
    model = model_of(*(BOOST_EXAMPLES / f for f in PROGRAMS[name]))
    failing = [f for f in lint(model, Config()) if f.severity in FAILING]
    assert failing == []
