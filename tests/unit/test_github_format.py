"""GitHub Actions annotations (``sclint check --format github``): one workflow command a
finding, escaped as the Actions toolkit escapes them."""

from __future__ import annotations

from dataclasses import replace

from sclint.findings import Related, Subject
from sclint.model import Failure, Location, Model
from sclint.reporters import github
from sclint.rules import Rule

RULES = {
    rule.id: rule
    for rule in [
        Rule("SC101", "unreachable-state", "warning", "Doc.", check=None),
        Rule("SC202", "missing-reactions-typedef", "note", "Doc.", check=None),
    ]
}


def finding(message="state 'Idle' cannot be entered", rule="SC101", file="src/m.cpp", line=12, column=8, **fields):
    """A finding of one of RULES, as the pipeline gives it (``severity``: as configured)."""
    made = RULES[rule].finding(message, Location(file, line, column), Subject("state", "c:@S@Idle", "Idle"))
    return replace(made, **fields)


def test_a_finding_is_one_annotation_with_file_line_col_and_title():
    assert github.render(Model(), [finding()]) == (
        "::warning file=src/m.cpp,line=12,col=8,title=SC101 unreachable-state::state 'Idle' cannot be entered\n"
    )


def test_notes_are_notices_and_severity_follows_the_finding():
    lines = github.render(Model(), [finding(rule="SC202"), finding(severity="error", line=13)]).splitlines()
    assert [line.split(" ")[0] for line in lines] == ["::notice", "::error"]


def test_message_escapes_percent_and_newlines():
    (line,) = github.render(Model(), [finding(message="100% sure\r\nreally")]).splitlines()
    assert line.endswith("::100%25 sure%0D%0Areally")


def test_properties_escape_colon_and_comma():
    (line,) = github.render(Model(), [finding(file="src/a,b:c.cpp")]).splitlines()
    assert "file=src/a%2Cb%3Ac.cpp," in line


def test_related_notes_follow_the_message_on_their_own_lines():
    related = (Related(Location("src/m.cpp", 3, 1), "first listed here"),)
    (line,) = github.render(Model(), [finding(message="duplicate", related=related)]).splitlines()
    assert line.endswith("::duplicate%0Anote: src/m.cpp:3: first listed here")


def test_unknown_positions_are_left_out():
    (line,) = github.render(Model(), [finding(line=0, column=0)]).splitlines()
    assert line == "::warning file=src/m.cpp,title=SC101 unreachable-state::state 'Idle' cannot be entered"


def test_files_without_facts_are_error_annotations():
    model = Model(failures=[Failure("src/broken.cpp", "libclang could not parse it")])
    assert github.render(model, []) == (
        "::error file=src/broken.cpp,title=sclint::no facts from this file: libclang could not parse it\n"
    )


def test_annotations_are_in_location_order():
    lines = github.render(Model(), [finding(line=20), finding(line=3), finding(file="a.cpp")]).splitlines()
    assert [line.split(",")[0:2] for line in lines] == [
        ["::warning file=a.cpp", "line=12"],
        ["::warning file=src/m.cpp", "line=3"],
        ["::warning file=src/m.cpp", "line=20"],
    ]
