"""Every fixture under fixtures/rules/ gives exactly the findings its comments expect.

``fixtures/rules/<rule-name>/`` holds C++ files, each analysed alone, and folders, each
analysed as one multi-file project. As clang-tidy's ``CHECK-MESSAGES``, a comment
``// expect: SC101:8 {{cannot be entered}}`` says a finding of SC101 lands on its line,
at column 8, with a message containing the text between the braces; several are
separated by commas (``expect: SC402:8 {{...}}, SC101:8 {{...}}``), and ``expect@+1:`` /
``expect@-1:`` are for the line below / above. All rules run, with sclint's default
configuration and the suppression comments, so a finding of any rule that no marker
expects fails the test as much as a missing one.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from expect_markers import Expected, expected_findings
from models import model_of
from paths import FIXTURES, ROOT
from sclint.config import Config
from sclint.findings import Finding, Subject
from sclint.lint import lint
from sclint.model import Location
from sclint.rules import REGISTRY

RULE_FIXTURES = FIXTURES / "rules"


def cases() -> list[Path]:
    """Each C++ file of a rule folder, and each folder inside one (a project)."""
    found = []
    for folder in sorted(p for p in RULE_FIXTURES.iterdir() if p.is_dir()):
        found += sorted(p for p in folder.iterdir() if p.is_dir() or p.suffix == ".cpp")
    return found


def matched(expected: list[Expected], findings: list) -> tuple[list[Expected], list]:
    """(expected findings no finding matches, findings no expectation matches)."""
    unmatched = list(findings)
    missing = []
    for expectation in expected:
        found = next((f for f in unmatched if expectation.matches(f)), None)
        if found is None:
            missing.append(expectation)
        else:
            unmatched.remove(found)
    return missing, unmatched


def describe_expected(missing: list[Expected]) -> str:
    lines = [
        f"    {e.path.relative_to(ROOT)}:{e.line}:{e.column}: {e.rule} {{{{{e.message}}}}}" for e in sorted(missing)
    ]
    return "\n".join(lines) or "    (none)"


def describe_found(findings: list) -> str:
    lines = [
        f"    {Path(f.location.file).resolve().relative_to(ROOT)}:{f.location.line}:{f.location.column}: "
        f"{f.rule} {{{{{f.message}}}}}"
        for f in findings
    ]
    return "\n".join(lines) or "    (none)"


CASES = cases()


@pytest.mark.parametrize("case", CASES, ids=lambda p: str(p.relative_to(RULE_FIXTURES)))
def test_findings_match_the_expect_markers(case, in_root):
    missing, unexpected = matched(expected_findings(case), lint(model_of(case), Config()))
    assert not missing and not unexpected, (
        f"{case.relative_to(ROOT)}: findings differ from its expect markers\n"
        f"  missing (rule, column and message as the marker says):\n{describe_expected(missing)}\n"
        f"  unexpected:\n{describe_found(unexpected)}"
    )


#: Rules of the ``recording`` phase read recordings of runs, not sources: their triggering
#: and clean cases are recordings (tests/integration/test_trace.py), not fixtures here.
SOURCE_RULES = [rule for rule in REGISTRY if rule.phase != "recording"]


@pytest.mark.parametrize("rule", SOURCE_RULES, ids=lambda r: r.id)
def test_every_rule_has_a_triggering_and_a_clean_fixture(rule):
    folder = RULE_FIXTURES / rule.name
    own = [case for case in CASES if case.parent == folder]
    assert own, f"no fixtures in {folder.relative_to(FIXTURES)}/"
    assert any(rule.id == e.rule for case in own for e in expected_findings(case)), (
        f"no fixture in {folder.relative_to(FIXTURES)}/ expects {rule.id}"
    )
    assert any(not expected_findings(case) for case in own), (
        f"no clean fixture (one without expect markers) in {folder.relative_to(FIXTURES)}/"
    )


def test_every_rule_folder_names_a_rule():
    names = {rule.name for rule in REGISTRY}
    strays = sorted(p.name for p in RULE_FIXTURES.iterdir() if p.is_dir() and p.name not in names)
    assert not strays, f"fixtures/rules/ folders that name no rule: {strays}"


def test_markers_read_offsets_lists_columns_and_messages(tmp_path):
    source = tmp_path / "marked.cpp"
    source.write_text(
        "int a; // expect: SC101:5 {{cannot be entered}}, SC202:5 {{no reactions, none}}\n"
        "// expect@+1: SC201:3 {{never used}}\nint b;\nint c; // expect@-2: SC401:1 {{itself}}\n"
    )
    at = source.resolve()
    assert expected_findings(source) == [
        Expected(at, 1, "SC101", 5, "cannot be entered"),
        Expected(at, 1, "SC202", 5, "no reactions, none"),
        Expected(at, 3, "SC201", 3, "never used"),
        Expected(at, 2, "SC401", 1, "itself"),
    ]


def test_a_finding_matches_only_at_its_column_and_with_its_message(tmp_path):
    source = (tmp_path / "m.cpp").resolve()
    about = Subject("state", "c:@S@A", "A")
    finding = Finding(
        "SC101", "unreachable-state", "warning", "state 'A' cannot be entered", Location(str(source), 4, 8), about
    )
    assert Expected(source, 4, "SC101", 8, "cannot be entered").matches(finding)
    assert not Expected(source, 4, "SC101", 9, "cannot be entered").matches(finding)
    assert not Expected(source, 4, "SC101", 8, "cannot be left").matches(finding)
    assert matched([Expected(source, 4, "SC101", 9, "cannot be entered")], [finding]) == (
        [Expected(source, 4, "SC101", 9, "cannot be entered")],
        [finding],
    )


def test_a_malformed_marker_fails_and_says_the_format(tmp_path):
    source = tmp_path / "bad.cpp"
    source.write_text("int a; // expect: SC101\n")
    with pytest.raises(AssertionError, match="SC101:COLUMN"):
        expected_findings(source)
