"""Semantics planted wrong in sclint's simulator, one at a time: the differential tests
(against Boost, against the SCXML and XState interpreters) must each see a difference,
which shows that their comparisons can fail.  ``PLANTED``: the Simulator method each
replaces."""

from __future__ import annotations

from sclint.model import EVENT_BASE_USR
from sclint.simulator import Simulator


def exit_keeping_order(self, run, usr):
    """An exited innermost state's place closed up (list.remove), not taken by the last one."""
    if self.states[usr].initial:
        return ORIGINAL["_exit_tree"](self, run, usr)
    run.leaves.remove(usr)
    self._exit_one(run, usr)


def restore_nothing(self, run, default, history):
    """History targets and history inner initial states enter their default."""
    self._enter(run, default)


def released_last(self, run, usr):
    """Deferred events posted again after the events already posted, not before them."""
    released = len(run.deferred) if usr in run.deferring else 0
    ORIGINAL["_exit_one"](self, run, usr)
    for _ in range(released):
        run.queue.append(run.queue.popleft())


def without_catch_alls(self, run, event, origin, leaf, usr, reaction, forwarding=True):
    """Reactions to sc::event_base take no event: the search goes on outward."""
    if reaction.event == EVENT_BASE_USR:
        return self._offer(run, event, origin, leaf, self.outer(usr))
    return ORIGINAL["_react"](self, run, event, origin, leaf, usr, reaction, forwarding)


PLANTED = {
    "_exit_tree": exit_keeping_order,
    "_restore": restore_nothing,
    "_exit_one": released_last,
    "_react": without_catch_alls,
}
ORIGINAL = {name: getattr(Simulator, name) for name in PLANTED}
