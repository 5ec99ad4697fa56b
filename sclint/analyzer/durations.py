"""A timer's duration read from the tokens that give it (plain data in, out).

What timers are armed with, when the code gives a constant: a number of milliseconds
(the thesis' ``runTimer( timer, 500, event )``), a ``std::chrono`` or
``boost::posix_time`` duration (``std::chrono::seconds( 5 )``,
``boost::posix_time::milliseconds( 200 )``, ``std::chrono::milliseconds{ 50 }``), a
chrono literal (with the suffix ``ms``, ``s``, ``min``...), or, for ``expires_at``, a clock's ``now()`` plus one
of those.  Anything else (a variable, arithmetic, a call) has no constant duration here;
the caller may look through a constant's initializer first.
"""

from __future__ import annotations

NS_PER = {
    "nanoseconds": 1,
    "nanosec": 1,
    "microseconds": 1_000,
    "microsec": 1_000,
    "milliseconds": 1_000_000,
    "millisec": 1_000_000,
    "seconds": 1_000_000_000,
    "minutes": 60_000_000_000,
    "hours": 3_600_000_000_000,
}
#: std::chrono's literal suffixes (``using namespace std::chrono_literals``).
LITERAL_SUFFIXES = {
    "ns": 1,
    "us": 1_000,
    "ms": 1_000_000,
    "s": 1_000_000_000,
    "min": 60_000_000_000,
    "h": 3_600_000_000_000,
}
#: Durations beyond this (some 290 years) are no constant sclint keeps: the facts' bound.
MAX_NS = 2**62


def integer(token: str) -> int | None:
    """The value of an integer literal token (``500``, ``1'000``, ``0x10``, ``500u``)."""
    text = token.replace("'", "").rstrip("uUlL")
    try:
        value = (
            int(text, 0)
            if text[:2].lower() in ("0x", "0b")
            else int(text, 8 if text[:1] == "0" and text != "0" else 10)
        )
    except ValueError:
        return None
    return value if value < MAX_NS else None


def literal_ns(token: str) -> int | None:
    """A chrono literal's nanoseconds (a count, then its unit's suffix)."""
    digits = len(token) - len(token.lstrip("0123456789'"))
    count, suffix = integer(token[:digits]) if digits else None, token[digits:]
    if count is None or suffix not in LITERAL_SUFFIXES:
        return None
    return bounded(count * LITERAL_SUFFIXES[suffix])


def bounded(ns: int) -> int | None:
    return ns if ns < MAX_NS else None


def unwrapped(tokens: list[str]) -> list[str]:
    """The tokens without the parentheses around all of them."""
    while len(tokens) > 2 and tokens[0] == "(" and tokens[-1] == ")" and closing(tokens, 0) == len(tokens) - 1:
        tokens = tokens[1:-1]
    return tokens


def closing(tokens: list[str], at: int) -> int:
    """The index of the bracket closing the one opened at ``at``."""
    pairs = {"(": ")", "{": "}", "[": "]"}
    depth = 0
    for n in range(at, len(tokens)):
        if tokens[n] in pairs:
            depth += 1
        elif tokens[n] in pairs.values():
            depth -= 1
            if depth == 0:
                return n
    return -1


def duration_ns(tokens: list[str], unit_ns: int | None = None) -> int | None:
    """The nanoseconds the tokens of a duration give, or None when they give no
    constant.  ``unit_ns``: what a bare integer counts (runTimer's milliseconds);
    without it, a bare integer is no duration."""
    tokens = unwrapped(tokens)
    if len(tokens) == 1:
        if tokens[0][:1].isdigit():
            count = integer(tokens[0])
            if count is not None and unit_ns is not None:
                return bounded(count * unit_ns)
            return literal_ns(tokens[0])
        return None
    if "+" in tokens:  # expires_at( clock::now() + d ): the duration after now
        plus = tokens.index("+")
        if plus >= 3 and tokens[plus - 3 : plus] == ["now", "(", ")"]:
            return duration_ns(tokens[plus + 1 :])
        return None
    # [ns ::]* unit ( count ) or { count }
    for n, token in enumerate(tokens):
        if token in NS_PER and n + 1 < len(tokens) and tokens[n + 1] in ("(", "{"):
            qualified = all(t == "::" or t.isidentifier() for t in tokens[:n])
            end = closing(tokens, n + 1)
            if qualified and end == len(tokens) - 1 and end == n + 3:
                count = integer(tokens[n + 2])
                return None if count is None else bounded(count * NS_PER[token])
            return None
    return None
