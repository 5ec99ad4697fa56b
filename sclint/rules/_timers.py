"""What the timer rules share: when a timer's event can arrive, and who reacts to it.

A timer armed in a state S and stopped when S is exited (by stopTimer or cancel in its
destructor, by the thesis' wrappers, or by destroying a timer that is S's member, whose
handler then checks for ``operation_aborted``) delivers only while S is active: to S,
its outer and inner states, and the states of other regions beside it.  Any other timer
may deliver whenever its machine runs.
"""

from __future__ import annotations

from collections.abc import Iterator

from sclint.model import Machine, Model, State, Timer, TimerDelivery
from sclint.rules._semantics import handler, known_machines, may_be_active_together

#: How a timer ends with its state when it is stopped there (model.TIMER_EXITS).
STOPPED_ON_EXIT = ("stopped", "wrapper")


def timers_in_known_machines(model: Model) -> Iterator[tuple[Machine, set[str], Timer, State]]:
    """(machine, its reachable states, timer, the state that armed it) for every timer
    armed in a reachable state of a machine whose reachability is known, and whose facts
    are not a best reading."""
    for machine, _, reachable in known_machines(model):
        for timer in machine.timers:
            if timer.state in reachable and not timer.recovered and timer.unresolved is None:
                yield machine, reachable, timer, machine.states[timer.state]


def own_deliveries(machine: Machine, timer: Timer) -> list[TimerDelivery]:
    """The deliveries that reach the machine whose state armed the timer."""
    return [d for d in timer.deliveries if d.machine == machine.usr]


def active_with(machine: Machine, usr: str, reachable: set[str]) -> list[State]:
    """The reachable states that may be active while ``usr`` is (``usr`` included)."""
    return [machine.states[o] for o in sorted(reachable) if may_be_active_together(machine, o, usr)]


def reacting(states: list[State], event: str) -> list[State]:
    """Those of the states whose own reactions take the event (a catch-all included)."""
    return [s for s in states if handler(s, event) is not None]


def inside(machine: Machine, usr: str, outer: str) -> bool:
    """Whether ``usr`` is ``outer`` or one of its inner states."""
    return usr == outer or outer in machine.ancestors(usr)
