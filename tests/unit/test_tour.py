"""sclint.tour on small charts: what the sequences take, in which order, and why the
reactions they leave are left; and the C++ the reporter writes of them (compiled and run
by tests/integration/test_generated_tests.py)."""

from __future__ import annotations

from charts import Chart, ReactionSpec, Result, StateSpec, expected_model
from sclint.reporters import cpp_test
from sclint.simulator import Simulator
from sclint.tour import AFTER_UNTOLD, Tour, tour


def chart_of(initial: str, *states: StateSpec, events=("Ev0", "Ev1", "Ev2")) -> Chart:
    return Chart("t", "Machine", initial, list(events), list(states), {})


def state(name, parent=None, region=0, initial=(), reactions=(), **more) -> StateSpec:
    return StateSpec(name, parent, region, 0, initial=list(initial), reactions=list(reactions), **more)


def toured(chart: Chart):
    model = expected_model([chart])
    machine = next(iter(model.machines.values()))
    return model, tour(Simulator(model, machine))


def events_of(found: Tour) -> list[list[str | None]]:
    return [[step.edge.event and step.edge.event.removeprefix("t::") for step in s] for s in found.sequences]


def why(found: Tour) -> list[tuple[str, str]]:
    return [(u.reaction.state.removeprefix("t::"), u.why) for u in found.untaken]


def go(event: str, target: str) -> ReactionSpec:
    return ReactionSpec("transition", event, target=target)


def test_one_sequence_takes_every_reaction_when_none_ends_the_machine():
    _, found = toured(
        chart_of("A", state("A", reactions=[go("Ev0", "B")]), state("B", reactions=[go("Ev1", "A"), go("Ev2", "B")]))
    )
    assert events_of(found) == [[None, "Ev0", "Ev1", "Ev0", "Ev2"]]
    assert (found.taken, found.reactions, found.untaken) == (3, 3, [])
    assert [len(step.first_taken) for step in found.sequences[0]] == [0, 1, 1, 0, 1]


def test_a_termination_ends_a_sequence_and_the_next_starts_from_initiate():
    _, found = toured(
        chart_of(
            "A",
            state("A", reactions=[ReactionSpec("termination", "Ev0"), go("Ev1", "B")]),
            state("B", reactions=[go("Ev2", "A")]),
        )
    )
    assert events_of(found) == [[None, "Ev0"], [None, "Ev1", "Ev2"]]
    assert found.taken == found.reactions == 3


def test_what_no_sequence_takes_is_said_with_why():
    _, found = toured(
        chart_of(
            "A",
            state("A", initial=["A1"], reactions=[go("Ev0", "A")]),
            state("A1", parent="A", reactions=[go("Ev0", "A1"), go("Ev0", "A1")]),
            state("Lost", reactions=[go("Ev1", "A")]),
        )
    )
    reasons = why(found)
    assert [s for s, _ in reasons] == ["A", "A1", "Lost"]
    assert "is taken first by the reaction of 't::A1'" in reasons[0][1]
    assert reasons[1][1].startswith("shadowed: the reaction at line")
    assert reasons[2][1] == "'t::Lost' is never active"
    assert (found.taken, found.reactions) == (1, 4)


def idle_and_busy(results: tuple[Result, ...], ev1_to: str):
    """Idle, whose react() for Ev0 has ``results`` and whose Ev1 goes to ``ev1_to``; Busy,
    whose Ev2 goes back to Idle."""
    return chart_of(
        "Idle",
        state("Idle", reactions=[ReactionSpec("custom", "Ev0", results=results), go("Ev1", ev1_to)]),
        state("Busy", reactions=[go("Ev2", "Idle")]),
    )


def test_a_may_step_keeps_every_outcome_and_is_taken_last_when_a_certain_way_exists():
    """Idle's react() may go to Busy or stay: the check accepts either; the certain
    reaction is taken before the sequence goes through the may step."""
    _, found = toured(idle_and_busy((Result("transit", "Busy"), Result("discard")), ev1_to="Idle"))
    [sequence] = found.sequences
    assert [step.edge.event for step in sequence][1] == "t::Ev1"
    may = [step for step in sequence if len(step.outcomes) > 1]
    assert len(may) == 1 and may[0].edge.event == "t::Ev0"
    assert {o.configuration.leaves for o in may[0].outcomes} == {("t::Busy",), ("t::Idle",)}
    assert found.taken == found.reactions == 3


def test_a_step_a_test_cannot_tell_apart_ends_its_sequence():
    """Discard and defer leave the same state active but differ in what is deferred:
    nothing is taken after such a step in the same sequence."""
    _, found = toured(idle_and_busy((Result("discard"), Result("defer")), ev1_to="Busy"))
    for sequence in found.sequences:
        untold = [n for n, step in enumerate(sequence) if step.edge.event == "t::Ev0"]
        assert all(n == len(sequence) - 1 for n in untold)
    assert AFTER_UNTOLD not in [u.why for u in found.untaken]


def test_the_cpp_checks_every_step_and_lists_what_is_left():
    model, found = toured(
        chart_of(
            "A",
            state("A", reactions=[go("Ev0", "B")]),
            state("B", reactions=[go("Ev1", "A")]),
            state("Lost", reactions=[go("Ev1", "A")]),
        )
    )
    includes = [(f, f) for f in cpp_test.files_to_include(model, [found.machine])]
    for framework in cpp_test.FRAMEWORKS:
        text = cpp_test.render(model, [found], framework, includes, [])
        assert text.count('SCLINT_STEP( "t::Machine tour 1, step') == 3
        assert "step 1: Ev0 (sc::transition< Ev0, B > of 'A', " in text
        assert "state_cast< const ::t::Lost * >()" in text
        assert "of 'Lost': 't::Lost' is never active" in text
        assert "they take 2 of its 3 reactions" in text
        assert "static_assert( std::is_default_constructible< ::t::Ev0 >::value" in text
    assert "int main()" in cpp_test.render(model, [found], "plain", includes, [])
    assert "TEST( t_Machine, tour_1 )" in cpp_test.render(model, [found], "gtest", includes, [])
