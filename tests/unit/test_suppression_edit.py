"""The editor's quick fix for a finding: what ``suppress.suppression_edit`` inserts into
a line, and that the line then silences the finding as ``suppress.apply`` reads it."""

from __future__ import annotations

import pytest

from sclint import suppress
from sclint.findings import Subject
from sclint.model import Location
from sclint.rules import dead_end_state, unreachable_state

UNREACHABLE = unreachable_state.check.RULE


def edited(line: str, code: str) -> str | None:
    edit = suppress.suppression_edit(line, code)
    if edit is None:
        return None
    index, inserted = edit
    return line[:index] + inserted + line[index:]


@pytest.mark.parametrize(
    ("line", "after"),
    [
        (
            "struct Lost : sc::simple_state< Lost, M > {};",
            "struct Lost : sc::simple_state< Lost, M > {};  // NOSCLINT(SC101)",
        ),
        ("struct Lost {};  // NOSCLINT(SC102)", "struct Lost {};  // NOSCLINT(SC102, SC101)"),
        ("struct Lost {};  /* NOSCLINT() */", "struct Lost {};  /* NOSCLINT(SC101) */"),
        (
            "struct Lost {};  // NOSCLINTNEXTLINE(SC102)",
            "struct Lost {};  // NOSCLINTNEXTLINE(SC102)  // NOSCLINT(SC101)",
        ),
        ("struct Lost {};  // NOSCLINT", None),  # silenced already
    ],
)
def test_the_line_then_names_the_rule(line, after):
    assert edited(line, "SC101") == after


def test_the_edited_line_silences_the_rule_added_and_those_named_before_on_that_line():
    line = edited("struct Lost {};  // NOSCLINT(dead-end-state)", UNREACHABLE.id)
    comments = suppress.parse("a.cpp", line + "\n")
    about = Subject("state", "c:@S@Lost", "Lost")
    unreachable = UNREACHABLE.finding("m", Location("a.cpp", 1, 8), about)
    next_line = UNREACHABLE.finding("m", Location("a.cpp", 2, 8), about)
    dead_end = dead_end_state.check.RULE.finding("m", Location("a.cpp", 1, 8), about)
    enabled = {UNREACHABLE.id, dead_end.rule}
    assert suppress.apply([unreachable, dead_end, next_line], comments, enabled) == [next_line]
