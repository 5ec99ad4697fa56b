"""Where the SCXML export's transitions to a history go, where Boost's histories and the
W3C's differ (the running proof is tests/integration/test_exports_simulated.py)."""

from __future__ import annotations

from charts import Chart, ReactionSpec, Result, StateSpec, expected_model
from sclint.reporters.scxml import chart_of, to_scxml


def machine(outer_history: str, *reactions: tuple[str, ReactionSpec]) -> Chart:
    """Outer (A, B with B1 inside) and Off beside it; each reaction added to its state."""
    states = [
        StateSpec("Outer", None, 0, 0, initial=["A"], history=outer_history),
        StateSpec("A", "Outer", 0, 0),
        StateSpec("B", "Outer", 0, 0, initial=["B1"]),
        StateSpec("B1", "B", 0, 0),
        StateSpec("Off", None, 0, 0),
    ]
    chart = Chart("h", "Machine", "Outer", ["Ev0", "Ev1"], states)
    for name, reaction in reactions:
        chart.state(name).reactions.append(reaction)
    return chart


def exported(chart: Chart):
    model = expected_model([chart])
    (usr,) = model.machines
    return chart_of(model, model.machines[usr]), to_scxml(model, usr)


def test_a_custom_reactions_history_result_targets_the_history():
    back = ReactionSpec("custom", "Ev0", results=(Result("transit", "A", history="shallow"), Result("discard")))
    chart, scxml = exported(machine("shallow", ("Off", back)))
    assert 'cond="_event.data == \'transit:h_Outer-history-h_A\'" target="h_Outer-history-h_A"' in scxml
    assert not chart.boost_only


def test_from_inside_the_state_a_history_is_the_inner_state_the_transition_exits():
    """Boost stores B as Outer's history as B exits (for B1's transition), and restores it."""
    back = ReactionSpec("custom", "Ev0", results=(Result("transit", "A", history="shallow"), Result("discard")))
    chart, scxml = exported(machine("shallow", ("B1", back)))
    assert 'cond="_event.data == \'transit:h_Outer-history-h_A\'" target="h_B"' in scxml
    assert "<history" not in scxml and not chart.boost_only


def test_a_deep_history_from_inside_over_inner_states_is_boost_only():
    back = ReactionSpec("transition", "Ev0", target="A", history="deep")
    chart, scxml = exported(machine("deep", ("B1", back)))
    assert chart.boost_only == ["history"] and 'target="h_Outer-deep-history-h_A"' in scxml
    chart, scxml = exported(machine("deep", ("A", back)))  # A has no inner states: A itself
    assert not chart.boost_only and 'event="Ev0" target="h_A"' in scxml


def test_a_final_that_a_history_would_record_is_boost_only():
    """Boost's history keeps the state that terminated; SCXML's, the region's <final>."""
    chart = machine("shallow", ("Off", ReactionSpec("transition", "Ev0", target="A", history="shallow")))
    chart.states.insert(1, StateSpec("Side", "Outer", 1, 0))
    chart.state("Outer").initial.append("Side")
    chart.state("A").reactions.append(ReactionSpec("termination", "Ev1"))
    assert exported(chart)[0].boost_only == ["terminated"]
    chart.state("A").reactions.clear()
    assert exported(chart)[0].boost_only == []
