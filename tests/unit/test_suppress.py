"""Suppression comments: the grammar, what they silence, and what SC901 makes of the rest."""

from __future__ import annotations

from sclint import suppress
from sclint.findings import Finding, Subject
from sclint.model import Location
from sclint.rules.unused_suppression import check as unused_suppressions

ALL = {"SC101", "SC201", "SC202"}


def finding(rule_id: str, line: int, file: str = "a.cpp") -> Finding:
    return Finding(rule_id, "made-up", "warning", "message", Location(file, line, 3), Subject("state", "c:@S@S", "S"))


def parse(text: str, path: str = "a.cpp"):
    return suppress.parse(path, text)


def test_grammar_codes_next_line_and_block_comments():
    found = parse(
        "int a; // NOSCLINT\n"
        "int b; // NOSCLINT(SC101, dead-end-state)\n"
        "// NOSCLINTNEXTLINE(SC202)\n"
        "int c; /* NOSCLINT(SC201) */\n"
        "int d; // NOSCLINTX is not the marker\n"
    )
    assert [(s.location.line, s.line, s.codes) for s in found] == [
        (1, 1, ()),
        (2, 2, ("SC101", "dead-end-state")),
        (3, 4, ("SC202",)),
        (4, 4, ("SC201",)),
    ]
    assert found[2].text == "NOSCLINTNEXTLINE(SC202)"
    assert found[2].location == Location("a.cpp", 3, 1)


def test_a_code_silences_its_rule_by_id_or_name_and_nothing_else():
    comments = parse("x // NOSCLINT(unreachable-state)\ny // NOSCLINT(SC202)\n")
    kept = suppress.apply(
        [finding("SC101", 1), finding("SC201", 1), finding("SC202", 2), finding("SC202", 3)], comments, ALL
    )
    assert [(f.rule, f.location.line) for f in kept] == [("SC201", 1), ("SC202", 3)]
    assert [c.status for c in comments] == [{"unreachable-state": "used"}, {"SC202": "used"}]


def test_bare_marker_silences_every_rule_on_its_line_only():
    comments = parse("x // NOSCLINT\n")
    kept = suppress.apply([finding("SC101", 1), finding("SC202", 1), finding("SC202", 2)], comments, ALL)
    assert [f.location.line for f in kept] == [2]
    assert comments[0].used


def test_next_line_marker_silences_the_line_below_not_its_own():
    comments = parse("// NOSCLINTNEXTLINE\nx\n")
    kept = suppress.apply([finding("SC101", 1), finding("SC101", 2)], comments, ALL)
    assert [f.location.line for f in kept] == [1]


def test_comments_in_another_file_do_not_apply():
    comments = parse("x // NOSCLINT\n", path="b.cpp")
    assert suppress.apply([finding("SC101", 1)], comments, ALL) == [finding("SC101", 1)]


def test_unused_suppression_reports_stale_codes_unknown_codes_and_bare_markers():
    comments = parse("a // NOSCLINT\nb // NOSCLINT(SC101, SC202)\nc // NOSCLINT(no-such-rule)\nd // NOSCLINT(SC201)\n")
    suppress.apply([finding("SC202", 2), finding("SC201", 4)], comments, ALL)
    reported = [(f.location.line, f.message) for f in unused_suppressions(comments)]
    assert reported == [
        (1, "'NOSCLINT' suppresses no finding"),
        (2, "'NOSCLINT(SC101, SC202)' suppresses no SC101 finding"),
        (3, "'NOSCLINT(no-such-rule)' names no rule 'no-such-rule'"),
    ]


def test_codes_of_rules_that_did_not_run_are_not_called_unused():
    comments = parse("a // NOSCLINT(SC101)\n")
    suppress.apply([], comments, enabled={"SC202"})
    assert comments[0].status == {"SC101": "disabled"}
    assert list(unused_suppressions(comments)) == []
