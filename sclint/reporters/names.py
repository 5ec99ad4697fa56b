"""How every output names things inside one machine: the one naming rule.

Names are shown relative to the machine's namespace (``washer::Running`` in machine
``washer::Washer`` is ``Running``; ``::`` inside template arguments is no namespace),
and a state can also be shown by its path from the machine (``Shooting/Focusing``),
so that same-named states in different composites stay apart.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TypeVar

from sclint.model import Machine, Model

K = TypeVar("K")


def split_scope(name: str) -> list[str]:
    """``a::b<c::d>::e`` -> ``["a", "b<c::d>", "e"]``: ``::`` inside template arguments stays."""
    parts, depth, start, at = [], 0, 0, 0
    while at < len(name):
        char = name[at]
        if char == "<":
            depth += 1
        elif char == ">":
            depth -= 1
        elif depth == 0 and name.startswith("::", at):
            parts.append(name[start:at])
            start = at + 2
            at += 1
        at += 1
    parts.append(name[start:])
    return parts


class Namer:
    """Display names inside one machine: relative to its namespace, states as paths."""

    def __init__(self, model: Model, machine: Machine):
        self.model = model
        self.machine = machine
        scope = split_scope(machine.name)[:-1]
        self.prefix = "::".join(scope) + "::" if scope else ""

    def name(self, usr: str) -> str:
        name = self.model.name(usr)
        return name[len(self.prefix) :] if self.prefix and name.startswith(self.prefix) else name

    def path(self, state_usr: str) -> str:
        """A state of this machine by its path from the machine; any other USR by its name."""
        if state_usr not in self.machine.states:
            return self.model.name(state_usr)
        chain = [state_usr, *self.machine.ancestors(state_usr)]
        return "/".join(self.name(usr) for usr in reversed(chain))


def distinct_ids(named: Iterable[tuple[K, str]], mangle: Callable[[str], str], joiner: str = "_") -> dict[K, str]:
    """An identifier for each key from its name by a format's rule (``mangle``); names
    that the rule makes alike (``a::S`` and ``a_S``) stay apart by a number after the
    later ones (``a_S``, ``a_S_2``).  A name the rule leaves as it is keeps it (``a_S``);
    the others take theirs in the order given, so the same model always gives the same
    identifiers."""
    pairs = [(key, name, mangle(name)) for key, name in named]
    ids: dict[K, str] = {}
    taken: set[str] = set()
    for key, _, base in sorted(pairs, key=lambda pair: pair[1] != pair[2]):  # stable: in order otherwise
        ident, n = base, 1
        while ident in taken:
            n += 1
            ident = f"{base}{joiner}{n}"
        ids[key] = ident
        taken.add(ident)
    return {key: ids[key] for key, _, _ in pairs}
