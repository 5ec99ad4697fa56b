"""``sclint check --baseline old.sarif``: only findings that are not in the baseline."""

from __future__ import annotations

import json
import shutil

import pytest

from models import model_of
from paths import FACTS_CACHE, FIXTURES
from sclint import cli
from sclint.config import Config
from sclint.fingerprint import fingerprints
from sclint.lint import lint
from sclint.reporters import sarif
from sclint.rules import REGISTRY

UNREACHABLE = FIXTURES / "rules" / "unreachable-state" / "unreachable.cpp"  # three SC101
NEW_STATE = """
namespace unentered
{
struct Parked : sc::simple_state< Parked, Robot >
{
  typedef sc::transition< EvGo, Moving > reactions;
};
}
"""


def check(capsys, *argv):
    code = cli.main(["check", "--cache-dir", str(FACTS_CACHE), *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A copy of the unreachable-state fixture with its SARIF baseline, run from its folder."""
    shutil.copy(UNREACHABLE, tmp_path / "robot.cpp")
    monkeypatch.chdir(tmp_path)
    argv = ["check", "robot.cpp", "--format", "sarif", "-o", "old.sarif", "--cache-dir", str(FACTS_CACHE)]
    assert cli.main(argv) == 1
    return tmp_path


def test_fingerprints_are_those_the_sarif_reporter_writes(in_root):
    model = model_of(UNREACHABLE)
    findings = lint(model, Config())
    results = json.loads(sarif.render(model, findings, REGISTRY))["runs"][0]["results"]
    written = [
        (
            r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"],
            r["partialFingerprints"]["primaryLocationLineHash"],
        )
        for r in results
    ]
    assert fingerprints(findings) == written
    assert len(set(written)) == 3


def test_the_baseline_silences_what_it_holds(project, capsys):
    assert check(capsys, "robot.cpp", "--baseline", "old.sarif") == (cli.EXIT_CLEAN, "", "no findings in 1 file\n")


def test_a_new_finding_is_reported_although_lines_moved(project, capsys):
    # lines inserted above the old findings: they keep their fingerprints (no line numbers in them)
    source = (project / "robot.cpp").read_text()
    moved = source.replace("namespace unentered\n{\n", "namespace unentered\n{\n\n\n", 1)
    (project / "robot.cpp").write_text(moved + NEW_STATE)
    code, out, _ = check(capsys, "robot.cpp", "--baseline", "old.sarif")
    assert code == cli.EXIT_FINDINGS
    assert out.splitlines() == [
        "robot.cpp:76:8: warning: state 'unentered::Parked' cannot be entered: no transition enters it "
        "[SC101 unreachable-state]"
    ]


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (
            "{",
            "baseline bad.sarif is not JSON "
            "(Expecting property name enclosed in double quotes: line 1 column 2 (char 1))",
        ),
        (
            '{"runs": [{"results": [{"ruleId": "SC101"}]}]}',
            "baseline bad.sarif is not a SARIF log of 'sclint check --format sarif' (missing 'locations')",
        ),
        ("[]", "baseline bad.sarif is not a SARIF log of 'sclint check --format sarif'"),
    ],
)
def test_a_malformed_baseline_is_one_line_and_exit_2(project, capsys, content, message):
    (project / "bad.sarif").write_text(content)
    expected = (cli.EXIT_FAILURE, "", f"sclint: error: {message}\n")
    assert check(capsys, "robot.cpp", "--baseline", "bad.sarif") == expected


def test_a_missing_baseline_is_one_line_and_exit_2(project, capsys):
    code, out, err = check(capsys, "robot.cpp", "--baseline", "nowhere.sarif")
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err == "sclint: error: cannot read baseline nowhere.sarif: No such file or directory\n"
