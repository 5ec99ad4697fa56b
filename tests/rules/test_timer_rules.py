"""The timer rules (SC501-SC503) beyond their fixtures' markers: their declarations, and
silence where the model's timer facts are a best reading."""

from __future__ import annotations

import copy
from dataclasses import replace

import pytest

from models import model_of
from paths import FIXTURES
from sclint.rules import find_rule, stale_timeout, timer_restarted_without_stop, unhandled_timeout

RULES = FIXTURES / "rules"
BROKEN = [
    (unhandled_timeout, RULES / "unhandled-timeout/unhandled.cpp"),
    (unhandled_timeout, RULES / "unhandled-timeout/other_machine.cpp"),
    (stale_timeout, RULES / "stale-timeout/machine_timer.cpp"),
    (timer_restarted_without_stop, RULES / "timer-restarted-without-stop/restarted.cpp"),
]


@pytest.mark.parametrize(
    "id, name",
    [("SC501", "unhandled-timeout"), ("SC502", "stale-timeout"), ("SC503", "timer-restarted-without-stop")],
)
def test_rule_is_declared_with_its_id_name_and_severity(id, name):
    declared = find_rule(id)
    assert (declared.name, declared.severity) == (name, "warning")
    assert find_rule(name) is declared


def with_timers(model, **changed):
    """A copy of the model whose every timer has the given fields changed."""
    model = copy.deepcopy(model)
    for machine in model.machines.values():
        machine.timers = [replace(t, **changed) for t in machine.timers]
    return model


@pytest.mark.parametrize("rule, path", BROKEN, ids=["SC501", "SC501-other-machine", "SC502", "SC503"])
def test_no_finding_rests_on_timers_read_from_tokens_or_unresolved(rule, path):
    model = model_of(path)
    assert list(rule.check(model))  # the fixture triggers it
    assert list(rule.check(with_timers(model, recovered=True))) == []
    assert list(rule.check(with_timers(model, unresolved="its handler is a function object"))) == []


def test_a_timer_that_delivers_to_another_machine_is_no_stale_timeout():
    """The thesis' runTimer with a target puts the timer in the other machine's list,
    which the arming state does not stop: by design, as figure 6.1's machines do."""
    model = model_of(FIXTURES / "document/two_machines.cpp")
    running = [t for m in model.machines.values() for t in m.timers if t.on_exit == "runs"]
    assert [t.name for t in running] == ["TIMER_PEER", "TIMER_PEER"]
    assert list(stale_timeout.check(model)) == []
    assert list(unhandled_timeout.check(model)) == []


def test_a_timeout_for_another_machine_is_checked_against_that_machines_states():
    """The kiln's deadline reaches the panel whichever of its states is active: reported
    while none of them reacts to it, silent once one does, or when the panel's states
    are not all known."""
    model = model_of(RULES / "unhandled-timeout/other_machine.cpp")
    [finding] = unhandled_timeout.check(model)
    assert "delivers 'kiln::EvDeadline' to 'kiln::Panel'" in finding.message
    reacting = copy.deepcopy(model)
    panel = next(m for m in reacting.machines.values() if m.name == "kiln::Panel")
    ringing = next(s for s in panel.states.values() if s.name == "kiln::Ringing")
    deadline = next(u for u in reacting.events if reacting.name(u) == "kiln::EvDeadline")
    ringing.reactions.append(replace(ringing.reactions[0], event=deadline, index=1))
    assert list(unhandled_timeout.check(reacting)) == []
    unknown = copy.deepcopy(model)
    panel = next(m for m in unknown.machines.values() if m.name == "kiln::Panel")
    next(iter(panel.states.values())).unresolved.append("a base class sclint could not read")
    assert list(unhandled_timeout.check(unknown)) == []
