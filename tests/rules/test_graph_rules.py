"""The graph and event rules (SC101-SC103, SC301-SC303, SC402-SC404), one check() at a time.

Fixtures show each rule on real Boost.Statechart code; the semantic corners (a second
reaction to an event, a catch-all, unresolved facts) are pinned on small models built
here, where nothing else can get in the way.
"""

from __future__ import annotations

import pytest

from models import model_of
from paths import FIXTURES
from sclint.model import EVENT_BASE_USR, Event, Failure, Location, Machine, Model, Post, Reaction, State, Unplaced
from sclint.rules import (
    dead_end_state,
    deferred_never_handled,
    equivalent_events,
    event_never_posted,
    find_rule,
    history_not_enabled,
    invalid_orthogonal_region,
    transition_to_foreign_state,
    unreachable_state,
    unused_event,
)

RULES = FIXTURES / "rules"


def findings(rule_module, model):
    return list(rule_module.check(model))


def summary(found):
    """(line, subject, message) of each finding, in the order check() yields them."""
    return [(f.location.line, f.subject.name, f.message) for f in found]


# -- small models -------------------------------------------------------------------

MACHINE = "M"


def at(line: int) -> Location:
    return Location("chart.cpp", line, 1)


def reaction(kind, event, *targets, history=None, results=(), action=None):
    """A reaction without its state and index; ``build`` fills them in."""
    return Reaction("", kind, event, at(0), targets=targets, history=history, action=action, results=frozenset(results))


def state(name, parent=MACHINE, *reactions, initial=(), region=0, declared_region=None, history="none", unresolved=()):
    return State(
        name,
        name,
        MACHINE,
        parent,
        at(0),
        region=region,
        declared_region=declared_region,
        initial=list(initial),
        history=history,
        has_reactions_typedef=bool(reactions),
        reactions=list(reactions),
        unresolved=list(unresolved),
    )


def build(*states, initial="A", events=("EvX", "EvY"), posted=True) -> Model:
    """A one-machine model; each state, reaction and event gets its own line, in order."""
    lines = iter(range(1, 1000))
    machine = Machine(MACHINE, MACHINE, "sync", at(next(lines)), initial=[initial])
    for current in states:
        current.location = at(next(lines))
        for index, listed in enumerate(current.reactions):
            listed.state, listed.index, listed.location = current.usr, index, at(next(lines))
        machine.states[current.usr] = current
    model = Model(machines={MACHINE: machine})
    for name in events:
        posts = [Post(at(999), name, "post_event", "function")] if posted else []
        model.events[name] = Event(name, name, at(next(lines)), posts)
    model.names = {usr: usr for usr in [MACHINE, *machine.states, *model.events]}
    return model


# -- the registry -------------------------------------------------------------------


@pytest.mark.parametrize(
    "id, name, severity",
    [
        ("SC101", "unreachable-state", "warning"),
        ("SC102", "dead-end-state", "warning"),
        ("SC103", "deferred-never-handled", "warning"),
        ("SC301", "unused-event", "warning"),
        ("SC302", "event-never-posted", "note"),
        ("SC303", "equivalent-events", "note"),
        ("SC402", "invalid-orthogonal-region", "error"),
        ("SC403", "history-not-enabled", "error"),
        ("SC404", "transition-to-foreign-state", "error"),
    ],
)
def test_rule_is_declared_with_its_id_name_and_severity(id, name, severity):
    declared = find_rule(id)
    assert (declared.name, declared.severity) == (name, severity)
    assert find_rule(name) is declared


# -- SC101 unreachable-state --------------------------------------------------------


def test_unreachable_states_say_why(in_root):
    found = findings(unreachable_state, model_of(RULES / "unreachable-state/unreachable.cpp"))
    assert summary(found) == [
        (
            45,
            "unentered::Charging",
            "state 'unentered::Charging' cannot be entered: entered only from unreachable states",
        ),
        (37, "unentered::Docking", "state 'unentered::Docking' cannot be entered: no transition enters it"),
        (50, "unentered::Service", "state 'unentered::Service' cannot be entered: no transition enters it"),
    ]
    charging = found[0]
    assert [(r.location.line, r.message) for r in charging.related] == [
        (41, "entered from 'unentered::Docking', which cannot be entered")
    ]


def test_inner_states_of_an_unreachable_state_go_with_it(in_root):
    found = findings(unreachable_state, model_of(RULES / "unreachable-state/unreachable.cpp"))
    assert "unentered::Inspecting" not in {f.subject.name for f in found}


def test_initial_states_outer_reactions_custom_reactions_history_and_regions_enter_states(in_root):
    assert findings(unreachable_state, model_of(RULES / "unreachable-state/clean.cpp")) == []


def test_only_the_first_reaction_a_state_lists_for_an_event_counts():
    model = build(
        state("A", MACHINE, reaction("transition", "EvX", "B"), reaction("transition", "EvX", "C")),
        state("B", MACHINE, reaction("transition", "EvY", "A")),
        state("C", MACHINE, reaction("transition", "EvY", "A")),
    )
    assert [f.subject.name for f in findings(unreachable_state, model)] == ["C"]


def test_reactions_listed_after_a_catch_all_enter_nothing():
    model = build(
        state(
            "A", MACHINE, reaction("custom", EVENT_BASE_USR, results={"discard"}), reaction("transition", "EvX", "B")
        ),
        state("B", MACHINE, reaction("transition", "EvY", "A")),
    )
    assert [f.subject.name for f in findings(unreachable_state, model)] == ["B"]


def test_a_reachable_unresolved_state_silences_its_machine():
    model = build(
        state("A", MACHINE, reaction("custom", "EvX", results={"transit"}), unresolved=["react() returns 'helper()'"]),
        state("B", MACHINE, reaction("transition", "EvY", "A")),
    )
    assert findings(unreachable_state, model) == []
    assert findings(dead_end_state, model) == []


def test_a_machine_that_starts_in_a_state_sclint_does_not_know_is_not_judged():
    model = build(state("A", MACHINE, reaction("deferral", "EvX")), initial="Unknown")
    for rule_module in (unreachable_state, dead_end_state, deferred_never_handled, equivalent_events):
        assert findings(rule_module, model) == []


def test_an_unreachable_unresolved_state_is_not_reported():
    model = build(
        state("A", MACHINE, reaction("transition", "EvX", "A")),
        state("B", MACHINE, reaction("transition", "EvY", "A"), unresolved=["context: template parameter 'C'"]),
        state("C", MACHINE, reaction("transition", "EvY", "A")),
    )
    assert [f.subject.name for f in findings(unreachable_state, model)] == ["C"]


# -- SC102 dead-end-state -----------------------------------------------------------


def test_dead_end_states_point_at_what_they_handle_in_place(in_root):
    found = findings(dead_end_state, model_of(RULES / "dead-end-state/dead_end.cpp"))
    message = "state '{}' can never be left: no transition, termination or custom reaction leaves it"
    assert summary(found) == [
        (39, "stuck::Blocked", message.format("stuck::Blocked")),
        (44, "stuck::Finished", message.format("stuck::Finished")),
    ]
    assert [(r.location.line, r.message) for f in found for r in f.related] == [
        (41, "'stuck::EvObstacle' is handled here without leaving 'stuck::Blocked'"),
        (46, "'stuck::EvGo' is handled here without leaving 'stuck::Finished'"),
    ]


def test_states_left_through_another_region_termination_or_react_are_no_dead_ends(in_root):
    assert findings(dead_end_state, model_of(RULES / "dead-end-state/clean.cpp")) == []


def test_an_outer_state_whose_inner_states_keep_changing_is_no_dead_end():
    model = build(
        state("P", MACHINE, reaction("in_state", "EvY"), initial=["A"]),
        state("A", "P", reaction("transition", "EvX", "B")),
        state("B", "P", reaction("transition", "EvX", "A")),
        initial="P",
    )
    assert findings(dead_end_state, model) == []


def test_only_the_innermost_stuck_state_is_reported():
    model = build(
        state("P", MACHINE, reaction("in_state", "EvY"), initial=["A"]),
        state("A", "P", reaction("in_state", "EvX")),
        initial="P",
    )
    assert [f.subject.name for f in findings(dead_end_state, model)] == ["A"]


def test_a_region_that_never_changes_beside_one_that_does_is_not_stuck():
    model = build(
        state("P", MACHINE, reaction("in_state", "EvY"), initial=["A", "Monitor"]),
        state("A", "P", reaction("transition", "EvX", "B"), declared_region=0),
        state("B", "P", reaction("transition", "EvX", "A"), declared_region=0),
        state("Monitor", "P", reaction("in_state", "EvX"), region=1, declared_region=1),
        initial="P",
    )
    assert findings(dead_end_state, model) == []


def test_a_custom_reaction_whose_results_are_unknown_may_leave():
    model = build(
        state("A", MACHINE, reaction("transition", "EvX", "B")),
        state("B", MACHINE, reaction("custom", "EvY")),
    )
    assert findings(dead_end_state, model) == []


# -- SC103 deferred-never-handled ---------------------------------------------------


def test_a_deferral_nothing_after_the_state_reacts_to(in_root):
    found = findings(deferred_never_handled, model_of(RULES / "deferred-never-handled/never_handled.cpp"))
    assert summary(found) == [
        (
            31,
            "dropped::EvPrint",
            "event 'dropped::EvPrint' is deferred in state 'dropped::Busy' but no state active after "
            "leaving 'dropped::Busy' reacts to it: it is never handled",
        )
    ]


def test_deferred_events_taken_by_a_following_state_or_by_an_outer_state(in_root):
    assert findings(deferred_never_handled, model_of(RULES / "deferred-never-handled/clean.cpp")) == []


def test_a_state_that_is_never_left_never_hands_its_deferred_events_back():
    model = build(
        state("A", MACHINE, reaction("deferral", "EvX"), reaction("in_state", "EvY")),
        state("B", MACHINE, reaction("transition", "EvX", "A")),
    )
    assert [f.subject.name for f in findings(deferred_never_handled, model)] == ["EvX"]


def test_a_transition_in_one_region_does_not_leave_the_other():
    model = build(
        state("P", MACHINE, reaction("in_state", "EvZ"), initial=["A", "Busy"]),
        state("A", "P", reaction("transition", "EvX", "B"), declared_region=0),
        state("B", "P", reaction("transition", "EvX", "A"), reaction("transition", "EvY", "A"), declared_region=0),
        state("Busy", "P", reaction("deferral", "EvY"), region=1, declared_region=1),
        initial="P",
        events=("EvX", "EvY", "EvZ"),
    )
    assert [(f.subject.name, f.location.line) for f in findings(deferred_never_handled, model)] == [("EvY", 10)]


def test_deferring_again_is_not_handling():
    model = build(
        state("A", MACHINE, reaction("deferral", "EvX"), reaction("transition", "EvY", "B")),
        state("B", MACHINE, reaction("deferral", "EvX"), reaction("transition", "EvY", "A")),
    )
    assert [f.subject.name for f in findings(deferred_never_handled, model)] == ["EvX", "EvX"]


# -- SC301 unused-event / SC302 event-never-posted ----------------------------------


def test_an_event_no_reaction_names(in_root):
    found = findings(unused_event, model_of(RULES / "unused-event/unused.cpp"))
    assert summary(found) == [(13, "unheard::EvPause", "event 'unheard::EvPause' is defined but no state reacts to it")]


def test_any_unresolved_state_may_name_the_event():
    model = build(state("A", MACHINE, reaction("transition", "EvX", "A"), unresolved=["history mode"]))
    assert findings(unused_event, model) == []
    resolved = build(state("A", MACHINE, reaction("transition", "EvX", "A")))
    assert [f.subject.name for f in findings(unused_event, resolved)] == ["EvY"]


def test_a_state_in_no_machine_may_name_the_event():
    """A state whose context sclint could not resolve is in no machine: its reactions
    are not in the model, and it may be the one reacting to the event."""
    model = build(state("A", MACHINE, reaction("transition", "EvX", "A")))
    model.unplaced = [Unplaced(at(50), "B", "its context is unknown")]
    assert findings(unused_event, model) == []


def test_a_file_that_gave_no_facts_may_name_or_post_any_event():
    model = build(state("A", MACHINE, reaction("transition", "EvX", "A")), posted=False)
    assert [f.rule for f in findings(unused_event, model) + findings(event_never_posted, model)] == ["SC301", "SC302"]
    model.failures = [Failure("other.cpp", "the parser crashed")]
    assert findings(unused_event, model) + findings(event_never_posted, model) == []


def test_an_event_reacted_to_but_never_sent(in_root):
    found = findings(event_never_posted, model_of(RULES / "event-never-posted/never_posted.cpp"))
    assert summary(found) == [
        (15, "unsent::EvTimeout", "event 'unsent::EvTimeout' is reacted to but never posted, processed or queued")
    ]
    assert [(r.location.line, r.message) for r in found[0].related] == [(30, "'unsent::Waiting' reacts to it here")]


def test_an_event_only_handed_to_code_sclint_cannot_see_into_is_not_said_never_posted(in_root):
    """audio::after() has no body sclint reads: it may post the event, so the note names
    it and where the event is handed to it, after which come the reactions."""
    found = findings(event_never_posted, model_of(RULES / "event-never-posted/handed_off.cpp"))
    quiet = next(f for f in found if f.subject.name == "doorbell::EvQuiet")
    assert "never posted" not in quiet.message and "'audio::after'" in quiet.message
    assert [(r.location.line, r.message) for r in quiet.related] == [
        (39, "handed to 'audio::after' here"),
        (37, "'doorbell::Chiming' reacts to it here"),
    ]
    assert quiet.severity == "note"


def test_events_sent_by_main_entry_actions_and_react(in_root):
    assert findings(event_never_posted, model_of(RULES / "event-never-posted/clean.cpp")) == []


def posted_lines(model) -> dict[str, list[int]]:
    return {e.name: [loc.line for loc in e.posted_at] for e in model.events.values()}


def test_an_event_handed_to_a_call_that_does_not_send_it_is_not_posted(in_root):
    """transit<>( &M::action, e ) and a function that keeps nothing send nothing; a
    function template that hands its argument to post_event() does; each sending
    call is one place in posted_at, however its event is wrapped."""
    model = model_of(RULES / "event-never-posted/passed_as_argument.cpp")
    assert posted_lines(model) == {
        "argued::EvProbe": [],
        "argued::EvRetry": [77],
        "argued::EvStart": [],
        "argued::EvStop": [67],
    }
    assert [f.subject.name for f in findings(event_never_posted, model)] == ["argued::EvProbe", "argued::EvStart"]


def test_an_event_handed_to_the_thesis_timer_is_posted():
    """runTimer( timer, ms, event ) of the 2013 thesis's timer states posts the event when
    the timer expires: the call counts, besides main()'s process_event()."""
    model = model_of(FIXTURES / "constructs/timer_wrapper.cpp")
    assert posted_lines(model) == {"timed::EvArm": [102, 103], "timed::EvDisarm": [105], "timed::EvTimeout": [87, 104]}


def test_an_event_only_a_catch_all_takes_needs_no_sender():
    model = build(state("A", MACHINE, reaction("custom", EVENT_BASE_USR, results={"discard"})), posted=False)
    assert findings(event_never_posted, model) == []


# -- SC303 equivalent-events --------------------------------------------------------


def test_each_group_of_equivalent_events_is_reported_once(in_root):
    found = findings(equivalent_events, model_of(FIXTURES / "document/motion_new.cpp"))
    assert summary(found) == [
        (
            32,
            "evObstacle",
            "events 'evObstacle', 'evObstacleSide' and 'evObstacleBehind' are handled identically in every state",
        )
    ]
    assert [r.message for r in found[0].related] == [
        "'evObstacleSide' is handled like 'evObstacle'",
        "'evObstacleBehind' is handled like 'evObstacle'",
    ]


def test_unreachable_states_do_not_tell_events_apart(in_root):
    # close_to_target handles evObstacle but not its siblings; it is never entered.
    found = findings(equivalent_events, model_of(FIXTURES / "document/motion_old.cpp"))
    assert [f.subject.name for f in found] == ["evTrajectoryDone", "evObstacle"]


def test_a_difference_in_one_state_or_in_the_action_tells_events_apart(in_root):
    assert findings(equivalent_events, model_of(RULES / "equivalent-events/clean.cpp")) == []


def test_custom_reactions_are_never_equivalent():
    model = build(
        state(
            "A",
            MACHINE,
            reaction("custom", "EvX", "A", results={"transit"}),
            reaction("custom", "EvY", "A", results={"transit"}),
        ),
    )
    assert findings(equivalent_events, model) == []
    same = build(state("A", MACHINE, reaction("transition", "EvX", "A"), reaction("transition", "EvY", "A")))
    assert [f.subject.name for f in findings(equivalent_events, same)] == ["EvX"]


# -- SC402 invalid-orthogonal-region ------------------------------------------------


def test_a_region_beyond_the_outer_states_initial_states():
    model = build(
        state("A", MACHINE, reaction("transition", "EvX", "A"), initial=["L", "R"]),
        state("L", "A", reaction("transition", "EvY", "L"), declared_region=0),
        state("R", "A", reaction("transition", "EvY", "R"), region=1, declared_region=1),
        state("S", "A", reaction("transition", "EvY", "S"), region=2, declared_region=2),
    )
    assert [(f.subject.name, f.message) for f in findings(invalid_orthogonal_region, model)] == [
        ("S", "state 'S' is in region 2 of 'A', which has 2 regions (0 to 1)")
    ]


def test_inner_states_without_an_initial_state():
    model = build(
        state("A", MACHINE, reaction("transition", "EvX", "A")),
        state("B", "A", reaction("transition", "EvY", "B")),
    )
    found = findings(invalid_orthogonal_region, model)
    expected = [("A", "state 'A' has inner states but no inner initial state")]
    assert [(f.subject.name, f.message) for f in found] == expected
    assert [r.message for r in found[0].related] == ["'B' is an inner state of 'A'"]


def test_an_outer_state_with_unresolved_initial_states_is_not_judged():
    model = build(
        state(
            "A", MACHINE, reaction("transition", "EvX", "A"), unresolved=["inner initial state: template parameter 'I'"]
        ),
        state("B", "A", reaction("transition", "EvY", "B"), declared_region=1),
    )
    assert findings(invalid_orthogonal_region, model) == []


def test_invalid_regions_in_cpp(in_root):
    """Boost rejects these bases with static assertions, and clang drops them; the
    analyzer reads them from their tokens so that the states and the mistake remain."""
    found = findings(invalid_orthogonal_region, model_of(RULES / "invalid-orthogonal-region/invalid_region.cpp"))
    assert [f.location.line for f in found] == [46, 51]


# -- SC403 history-not-enabled / SC404 transition-to-foreign-state ------------------


def test_history_targets_whose_outer_state_keeps_no_history(in_root):
    found = findings(history_not_enabled, model_of(RULES / "history-not-enabled/not_enabled.cpp"))
    assert summary(found) == [
        (
            49,
            "forgetful::Paused",
            "transition to shallow_history< forgetful::First >, "
            "but 'forgetful::Playing' does not enable shallow history",
        ),
        (
            54,
            "forgetful::Stopped",
            "transition to deep_history< forgetful::First >, but 'forgetful::Playing' does not enable deep history",
        ),
    ]


def test_full_history_enables_both_kinds(in_root):
    assert findings(history_not_enabled, model_of(RULES / "history-not-enabled/clean.cpp")) == []


def test_a_history_of_an_outermost_state_is_the_machines():
    model = build(state("A", MACHINE, reaction("transition", "EvX", "A", history="deep")))
    assert [f.message for f in findings(history_not_enabled, model)] == [
        "transition to deep_history< A >, but the machine 'M' does not enable deep history"
    ]


def test_transitions_and_transits_to_another_machines_states(in_root):
    found = findings(transition_to_foreign_state, model_of(RULES / "transition-to-foreign-state/foreign.cpp"))
    assert summary(found) == [
        (
            31,
            "crossed::Idle",
            "transition from 'crossed::Idle' to 'crossed::Heating', a state of machine 'crossed::Boiler', "
            "not of 'crossed::Pump'",
        ),
        (
            38,
            "crossed::Priming",
            "transition from 'crossed::Priming' to 'crossed::Cold', a state of machine 'crossed::Boiler', "
            "not of 'crossed::Pump'",
        ),
    ]
    assert [r.location.line for f in found for r in f.related] == [47, 42]


def test_a_target_that_is_no_state():
    model = build(state("A", MACHINE, reaction("transition", "EvX", "Helper")))
    model.names["Helper"] = "Helper"
    assert [f.message for f in findings(transition_to_foreign_state, model)] == [
        "transition from 'A' to 'Helper', which is not a state"
    ]
