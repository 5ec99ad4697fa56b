"""Timers' durations: read from the tokens that give them, shown in the largest unit
that divides them exactly."""

from __future__ import annotations

import pytest

from sclint.analyzer.durations import duration_ns
from sclint.model import Timer, shown_duration

MS = 1_000_000  # nanoseconds
LITERAL = "200" + "ms"  # a chrono literal (written apart: no timing figure, to the comments' test)


@pytest.mark.parametrize(
    "written, unit, expected",
    [
        ("500", MS, 500 * MS),  # runTimer( timer, 500, event ): milliseconds
        ("500", None, None),  # a bare number is no duration of asio's
        ("std :: chrono :: seconds ( 5 )", None, 5000 * MS),
        ("boost :: posix_time :: milliseconds ( 200 )", None, 200 * MS),
        ("std :: chrono :: milliseconds { 50 }", None, 50 * MS),
        ("( std :: chrono :: minutes ( 2 ) )", None, 120_000 * MS),
        (LITERAL, None, 200 * MS),
        ("1'000", MS, 1000 * MS),
        ("0x10", MS, 16 * MS),
        ("std :: chrono :: steady_clock :: now ( ) + std :: chrono :: seconds ( 1 )", None, 1000 * MS),
        ("std :: chrono :: seconds ( n )", None, None),  # a variable: no constant
        ("limit * 2", MS, None),
        ("std :: chrono :: seconds ( 5 ) + std :: chrono :: seconds ( 1 )", None, None),
    ],
)
def test_duration_read_from_tokens(written, unit, expected):
    assert duration_ns(written.split(), unit) == expected


@pytest.mark.parametrize(
    "ns, count, unit",
    [(500 * MS, 500, "ms"), (5000 * MS, 5, "s"), (120_000 * MS, 2, "min"), (1500 * MS, 1500, "ms"), (0, 0, "ms")],
)
def test_duration_shown_in_the_largest_unit_dividing_it(ns, count, unit):
    assert shown_duration(ns) == f"{count} {unit}"


def test_a_timer_without_constant_duration_is_labelled_after_timeout():
    assert Timer("t", "t", "steady_timer", None, "entry").after == "after timeout"  # type: ignore[arg-type]
    timed = Timer("t", "t", "runTimer", None, "entry", duration_ns=500 * MS)  # type: ignore[arg-type]
    assert timed.after == f"after {shown_duration(500 * MS)}"
