"""sclint.replay on small charts (tests/support/charts.py's models, no parse): what
counts when two ways of the model explain a step, and what is said of records the
model cannot follow.  The compiled runs are tests/integration/test_trace.py's."""

from __future__ import annotations

from charts import Chart, ReactionSpec, Result, StateSpec, expected_model
from sclint.recording import Record
from sclint.replay import reaction_key, replay

#: Outer holds Idle; Idle's react() to Ev0 discards it or forwards it to Outer, which
#: takes it in place: both leave the machine as it was.  Ev1 takes Idle to Busy.
CHART = Chart(
    "t",
    "Machine",
    "Outer",
    ["Ev0", "Ev1"],
    [
        StateSpec("Outer", None, 0, 0, initial=["Idle"], reactions=[ReactionSpec("in_state", "Ev0")]),
        StateSpec(
            "Idle",
            "Outer",
            0,
            0,
            reactions=[
                ReactionSpec("custom", "Ev0", results=(Result("discard"), Result("forward"))),
                ReactionSpec("transition", "Ev1", target="Busy"),
            ],
        ),
        StateSpec("Busy", "Outer", 0, 0),
    ],
    {},
)
MODEL = expected_model([CHART])
[MACHINE] = MODEL.machines.values()


def record(line: int, kind: str, *leaves: str, event: str | None = None, instance=1, queue="folded", machine=None):
    states = tuple(("t::Outer", f"t::{leaf}") for leaf in leaves)
    name = machine or MACHINE.name
    return Record(line, name, instance, line - 1, line, kind, queue, states, event and f"t::{event}")


RUN = [record(1, "start"), record(2, "initiate", "Idle"), record(3, "event", "Idle", event="Ev0")]


def test_two_ways_that_take_different_reactions_count_only_what_both_take():
    done = replay(MODEL, [("run.sctrace", RUN + [record(4, "event", "Busy", event="Ev1")])])
    assert (done.unexplained, done.errors, done.notes, done.records) == ([], [], [], 4)
    coverage = done.coverage[MACHINE.usr]
    taken = {(MODEL.name(r.state), r.kind): coverage.taken[reaction_key(r)] for r in MACHINE.reactions()}
    # Ev0: Idle's react() or Outer's in-state reaction, the run cannot tell which
    assert taken == {("t::Outer", "in_state"): 0, ("t::Idle", "custom"): 0, ("t::Idle", "transition"): 1}
    assert {MODEL.name(usr): n for usr, n in coverage.entered.items()} == {"t::Outer": 1, "t::Idle": 1, "t::Busy": 1}


def test_an_unexplained_step_names_the_line_and_the_replay_goes_on_from_the_recorded_states():
    run = RUN + [record(4, "event", "Busy", event="Ev0"), record(5, "event", "Busy", event="Ev1")]
    done = replay(MODEL, [("run.sctrace", run)])
    [step] = done.unexplained
    assert (step.recording, step.line) == ("run.sctrace", 4)
    assert step.message == "after t::Ev0, from {t::Idle}, the model allows {t::Idle}, the run reached {t::Busy}"
    assert [said for _, said in step.candidates] == [
        "a candidate: 't::Idle' reacts to 't::Ev0' (react())",
        "a candidate: 't::Outer' takes 't::Ev0' in place",
    ]
    # the replay went on from Busy, which takes no Ev1: line 5 is explained, Busy stays


def test_another_machine_in_the_same_recording_is_one_sentence_and_the_rest_is_replayed():
    run = [
        record(1, "start", instance=2, machine="t::Other"),
        record(2, "start"),
        record(3, "initiate", "Idle"),
        record(4, "initiate", "Idle", instance=2, machine="t::Other"),
        record(5, "event", "Busy", event="Ev1"),
    ]
    done = replay(MODEL, [("mixed.sctrace", run)])
    assert done.errors == [
        "mixed.sctrace:1: the recording is of machine 't::Other', which the model does not have"
        " (its machines: t::Machine)"
    ]
    assert (done.unexplained, done.records) == ([], 3)


def test_a_state_the_model_does_not_have_stops_that_instance_only():
    run = RUN + [record(4, "event", "Gone", event="Ev1"), record(5, "event", "Busy", event="Ev1")]
    done = replay(MODEL, [("run.sctrace", run), ("other.sctrace", RUN)])
    assert done.errors == [
        "run.sctrace:4: the run reached state 't::Gone', which machine 't::Machine' of the model does not have"
    ]
    assert (done.recordings, done.records, done.unexplained) == (2, 6, [])
