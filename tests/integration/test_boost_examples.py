"""The Boost.Statechart examples Debian ships (libboost1.74-doc): a corpus nobody here wrote.

Each program is analysed over its own translation units, and its structure, derived
by reading the example's sources, is asserted.
"""

from __future__ import annotations

import pytest

from boost_examples import PROGRAMS
from models import model_of
from paths import BOOST_EXAMPLES, ROOT

pytestmark = pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="libboost1.74-doc is not installed")


def program(name):
    return model_of(*(BOOST_EXAMPLES / f for f in PROGRAMS[name]))


def states(model):
    """{state: (parent, region, initial, has_reactions_typedef)} of the only machine."""
    (machine,) = model.machines.values()
    return {
        s.name: (model.name(s.parent), s.region, [model.name(u) for u in s.initial], s.has_reactions_typedef)
        for s in machine.states.values()
    }


def reactions(model):
    return sorted(
        (model.name(r.state), r.kind, model.name(r.event), tuple(sorted(model.name(t) for t in r.targets)))
        for r in model.reactions()
    )


@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_parses_without_errors(name):
    model = program(name)
    assert not model.failures
    assert not [d for d in model.diagnostics if d.severity in ("error", "fatal")]


def test_camera():
    model = program("Camera")
    assert [m.name for m in model.machines.values()] == ["Camera"]
    assert states(model) == {
        "NotShooting": ("Camera", 0, ["Idle"], True),
        "Idle": ("NotShooting", 0, [], True),
        "Configuring": ("NotShooting", 0, [], True),
        "Shooting": ("Camera", 0, ["Focusing"], True),
        "Focusing": ("Shooting", 0, [], True),
        "Focused": ("Shooting", 0, [], True),
        "Storing": ("Shooting", 0, [], False),  # left only through Shooting's reactions
    }
    assert reactions(model) == [
        ("Configuring", "transition", "EvConfig", ("Idle",)),
        ("Focused", "custom", "EvShutterFull", ("Storing",)),
        ("Focusing", "custom", "EvInFocus", ("Focused",)),
        ("Focusing", "deferral", "EvShutterFull", ()),
        ("Idle", "custom", "EvConfig", ("Configuring",)),
        ("NotShooting", "custom", "EvShutterHalf", ("Shooting",)),
        ("Shooting", "transition", "EvShutterRelease", ("NotShooting",)),
    ]
    results = {(model.name(r.state), model.name(r.event)): r.results for r in model.reactions()}
    assert results[("NotShooting", "EvShutterHalf")] == {"transit", "forward"}
    assert results[("Focused", "EvShutterFull")] == {"transit", "discard"}
    assert sorted(e.name for e in model.events.values()) == [
        "EvConfig",
        "EvInFocus",
        "EvShutterFull",
        "EvShutterHalf",
        "EvShutterRelease",
    ]
    assert all(state.unresolved == [] for state in model.states())


def test_camera_states_from_three_translation_units_are_one_state_each():
    """Camera.hpp is included by every TU; its states are merged by USR."""
    model = program("Camera")
    assert len(model.files) == 4
    assert len(model.states()) == 7


def test_keyboard_has_three_orthogonal_regions_of_two_states():
    model = program("Keyboard")
    table = states(model)
    assert table["Active"] == ("Keyboard", 0, ["NumLockOff", "CapsLockOff", "ScrollLockOff"], True)
    regions = {}
    for name, (parent, region, _, _) in table.items():
        if parent == "Active":
            regions.setdefault(region, set()).add(name)
    assert regions == {
        0: {"NumLockOn", "NumLockOff"},
        1: {"CapsLockOn", "CapsLockOff"},
        2: {"ScrollLockOn", "ScrollLockOff"},
    }
    (shutdown,) = [r for r in model.reactions() if model.name(r.state) == "Active"]
    assert (shutdown.kind, shutdown.results) == ("custom", {"terminate", "discard"})


def test_stopwatch_has_three_states_and_three_transitions():
    model = program("StopWatch")
    assert states(model) == {
        "Active": ("StopWatch", 0, ["Stopped"], True),
        "Running": ("Active", 0, [], True),
        "Stopped": ("Active", 0, [], True),
    }
    assert reactions(model) == [
        ("Active", "transition", "EvReset", ("Active",)),
        ("Running", "transition", "EvStartStop", ("Stopped",)),
        ("Stopped", "transition", "EvStartStop", ("Running",)),
    ]


def test_stopwatch2_adds_custom_reactions_that_discard():
    model = program("StopWatch2")
    customs = [r for r in model.reactions() if r.kind == "custom"]
    assert sorted(model.name(r.state) for r in customs) == ["Running", "Stopped"]
    assert all(r.results == {"discard"} and r.targets == () for r in customs)


def test_pingpong_follows_a_helper_that_terminates():
    model = program("PingPong")
    (machine,) = model.machines.values()
    assert (machine.name, machine.kind) == ("Player", "async")
    assert states(model) == {"Waiting": ("Player", 0, [], True)}
    results = {model.name(r.event): r.results for r in model.reactions()}
    assert results == {"BallReturned": {"discard", "terminate"}, "GameAborted": {"terminate"}}
    assert all(model.events[usr].posted_at for usr in model.events)


@pytest.mark.parametrize("name", ["BitMachine", "Performance"])
def test_metaprogrammed_reactions_are_marked_unresolved(name):
    """BitState<N>'s reactions are computed by mpl::copy: the model says so, guesses nothing."""
    model = program(name)
    (state,) = model.states()
    assert state.name == "BitState"
    assert state.reactions == []
    assert any(why.startswith("reactions is 'typename mpl::copy<") for why in state.unresolved)


def test_handcrafted_has_no_statechart():
    assert program("Handcrafted").machines == {}


def test_two_programs_in_one_folder_stay_two_machines():
    """StopWatch.cpp and StopWatch2.cpp define the same global classes: one USR, two
    definitions. Merged, StopWatch2's custom reactions would look like dead react()s."""
    from sclint.rules import run_all

    model = model_of(BOOST_EXAMPLES / "StopWatch")
    machines = sorted(model.machines.values(), key=lambda m: len(m.reactions()))
    assert [m.name for m in machines] == ["StopWatch", "StopWatch"]
    assert [len(m.reactions()) for m in machines] == [3, 5]
    assert [f for f in run_all(model) if f.severity != "note"] == []


def test_a_machine_sclint_cannot_see_into_does_not_silence_the_others():
    """BitMachine's reactions are metaprogrammed; the old motion machine's redundant
    events are still found when both are analysed in one run."""
    from sclint.rules import run_all

    model = model_of(BOOST_EXAMPLES / "BitMachine", ROOT / "fixtures" / "document" / "motion_old.cpp")
    notes = [f.subject.name for f in run_all(model) if f.rule == "SC303"]
    assert notes == ["evTrajectoryDone", "evObstacle"]
