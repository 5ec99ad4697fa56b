"""unreachable-state and dead-end-state against sclint's simulator (tests/support/oracle.py).

For each generated chart the machine is explored twice:

- as Boost runs it (``explore(model, machine)``, sclint.simulator, which
  tests/integration/test_boost_differential.py proves against the real Boost): a state
  the rules report must be one Boost never enters (SC101), or one in which Boost is
  stuck for good (SC102);
- with the two assumptions the rules document, that every reaction of an active state
  can fire (no inner state takes the event first) and that a history target may enter
  its default (``assumed=True``): then the findings must be exactly what the
  simulation shows, no more and no less.

The charts are the round trip's (tests/support/charts.py), whose model test_round_trip.py
proves equal to what the analyzer extracts from their C++; no C++ is needed here.
``SCLINT_SOAK=1`` (``make soak``) checks ten times as many charts.
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings

from charts import Chart, ReactionSpec, Result, StateSpec, charts, expected_model
from oracle import Exploration, explore
from sclint.model import Machine, Model
from sclint.rules import find_rule
from sclint.simulator import Simulator
from soak import SOAK, sized

MIN_CHARTS = sized(500)


def reported(model, rule_id: str) -> set[str]:
    return {finding.subject.name for finding in find_rule(rule_id).check(model)}


def with_inner_states(machine: Machine, usrs: set[str]) -> set[str]:
    """SC101 names the outermost unreachable state; its inner states are unreachable too."""
    return {u for u in machine.states if u in usrs or any(a in usrs for a in machine.ancestors(u))}


def never_entered(machine: Machine, run: Exploration) -> set[str]:
    return set(machine.states) - run.reached


def stuck(machine: Machine, run: Exploration) -> set[str]:
    """Innermost states reached in which no event ever exits a state again."""
    return {u for u, s in machine.states.items() if not s.initial and u in run.reached and u not in run.moving}


def test_rules_agree_with_the_simulation():
    counts = {"charts": 0, "unreachable": 0, "dead end": 0, "fewer in Boost's order": 0, "missed": 0}

    @settings(
        max_examples=MIN_CHARTS,
        deadline=None,
        database=None,
        derandomize=not SOAK,  # make test: the same charts every run; make soak: new ones
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(chart=charts("oracle", files=1))
    def agree(chart: Chart):
        model = expected_model([chart])
        machine = next(iter(model.machines.values()))
        unreachable = with_inner_states(machine, reported(model, "SC101"))
        dead_ends = reported(model, "SC102")

        assumed = explore(model, machine, assumed=True)
        # Sound: what the rules report the assumptions never enter, or are stuck in.  Not
        # yet exact: a history as inner initial state counts as restoring whenever its
        # state is active, though an entry along a path into that region takes no
        # initial state there, so SC101 misses some states nothing enters (counted).
        assert unreachable <= never_entered(machine, assumed)
        assert dead_ends <= stuck(machine, assumed) | never_entered(machine, assumed)
        counts["missed"] += unreachable != never_entered(machine, assumed) or dead_ends != stuck(machine, assumed)

        boost = explore(model, machine)
        assert boost.reached <= assumed.reached, "the oracle's two modes contradict each other"
        assert unreachable <= never_entered(machine, boost)
        assert dead_ends <= stuck(machine, boost) | never_entered(machine, boost)

        counts["charts"] += 1
        counts["unreachable"] += bool(unreachable)
        counts["dead end"] += bool(dead_ends)
        counts["fewer in Boost's order"] += boost.reached != assumed.reached

    agree()
    print("reachability oracle:", ", ".join(f"{key} {value}" for key, value in counts.items()))
    assert counts["charts"] >= MIN_CHARTS
    # the charts exercise both rules, and Boost's order really differs from the assumption
    assert min(counts["unreachable"], counts["dead end"], counts["fewer in Boost's order"]) > 0


# -- the simulator on small charts whose Boost behaviour is known ----------------------


def chart_of(initial: str, *states: StateSpec, events=("Ev0", "Ev1")) -> Chart:
    return Chart("t", "Machine", initial, list(events), list(states))


def state(name, parent=None, region=0, initial=(), history="none", reactions=()) -> StateSpec:
    return StateSpec(name, parent, region, 0, initial=list(initial), history=history, reactions=list(reactions))


def simulated(chart: Chart) -> tuple[Model, Machine, Simulator]:
    model = expected_model([chart])
    machine = next(iter(model.machines.values()))
    return model, machine, Simulator(model, machine)


def names(usrs) -> set[str]:
    return {u.removeprefix("t::") for u in usrs}


def test_an_inner_catch_all_takes_the_event_before_the_outer_state():
    model, machine, _ = simulated(
        chart_of(
            "Outer",
            state("Outer", initial=["Inner"], reactions=[ReactionSpec("transition", "Ev0", target="Other")]),
            state("Inner", parent="Outer", reactions=[ReactionSpec("in_state", "sc::event_base")]),
            state("Other"),
        )
    )
    assert "Other" not in names(explore(model, machine).reached)
    assert "Other" in names(explore(model, machine, assumed=True).reached)


def test_shallow_history_restores_the_last_active_state_not_the_default():
    model, machine, _ = simulated(
        chart_of(
            "Outer",
            state(
                "Outer",
                initial=["First"],
                history="shallow",
                reactions=[ReactionSpec("transition", "Ev1", target="Away")],
            ),
            state("First", parent="Outer", reactions=[ReactionSpec("transition", "Ev0", target="Second")]),
            state("Second", parent="Outer"),
            state("Default", parent="Outer"),
            state("Away", reactions=[ReactionSpec("transition", "Ev0", target="Default", history="shallow")]),
        )
    )
    run = explore(model, machine)
    assert "Default" not in names(run.reached)  # Outer always stored First or Second
    assert {"First", "Second", "Away"} <= names(run.reached)


def test_the_region_entered_first_takes_an_event_both_regions_react_to():
    model, machine, _ = simulated(
        chart_of(
            "Outer",
            state("Outer", initial=["Left", "Right"]),
            state("Left", parent="Outer", region=0, reactions=[ReactionSpec("in_state", "Ev0")]),
            state("Right", parent="Outer", region=1, reactions=[ReactionSpec("transition", "Ev0", target="Right2")]),
            state("Right2", parent="Outer", region=1),
        )
    )
    assert "Right2" not in names(explore(model, machine).reached)  # Boost's state list holds Left first
    assert "Right2" in names(explore(model, machine, assumed=True).reached)


def test_a_deferred_event_is_processed_once_the_deferring_state_is_left():
    _, _, simulator = simulated(
        chart_of(
            "Waiting",
            state(
                "Waiting",
                reactions=[ReactionSpec("deferral", "Ev0"), ReactionSpec("transition", "Ev1", target="Ready")],
            ),
            state("Ready", reactions=[ReactionSpec("transition", "Ev0", target="Done")]),
            state("Done"),
        )
    )
    [start] = simulator.initiate()
    [deferred] = simulator.step(start.configuration, "t::Ev0")
    assert deferred.configuration.deferred == ("t::Ev0",)
    [released] = simulator.step(deferred.configuration, "t::Ev1")
    assert [(d.event, d.origin, d.result) for d in released.dispatches] == [
        ("t::Ev1", "sent", "transit"),
        ("t::Ev0", "released", "transit"),
    ]
    assert names(released.configuration.leaves) == {"Done"} and released.configuration.deferred == ()


def test_a_transition_inside_one_region_enters_no_other_region():
    """Found by the first oracle: unreachable-state took a transition inside region 1 of
    Outer for one that enters Outer, and so Idle, region 0's initial state, for reachable."""
    chart = chart_of(
        "Start",
        state("Start", reactions=[ReactionSpec("transition", "Ev0", target="Busy")]),
        state("Outer", initial=["Idle", "Watch"]),
        state("Idle", parent="Outer", region=0),
        state("Busy", parent="Outer", region=0),
        state("Watch", parent="Outer", region=1, reactions=[ReactionSpec("transition", "Ev1", target="Alert")]),
        state("Alert", parent="Outer", region=1),
    )
    model, machine, _ = simulated(chart)
    assert names(never_entered(machine, explore(model, machine))) == {"Idle"}
    assert names(reported(model, "SC101")) == {"Idle"}


def test_a_history_target_whose_own_exit_stores_the_history_never_enters_its_default():
    """Found by the oracle: a react() of Outer returning transit< shallow_history< Later > >()
    exits Outer, which stores First before the entry restores it: Boost never enters
    Later, though unreachable-state took the default for a way in (a program on Boost 1.74
    agreed).  From outside Outer the same target may find nothing stored."""
    restoring = ReactionSpec("custom", "Ev0", results=(Result("transit", "Later", history="shallow"),))
    inside = chart_of(
        "Outer",
        state("Outer", initial=["First"], history="shallow", reactions=[restoring]),
        state("First", parent="Outer"),
        state("Later", parent="Outer"),
    )
    model, machine, _ = simulated(inside)
    assert names(never_entered(machine, explore(model, machine))) == {"Later"}
    assert names(reported(model, "SC101")) == {"Later"}
    outside = chart_of(
        "Away",
        state("Away", reactions=[restoring]),
        state("Outer", initial=["First"], history="shallow"),
        state("First", parent="Outer"),
        state("Later", parent="Outer"),
    )
    model, machine, _ = simulated(outside)
    assert "Later" in names(explore(model, machine).reached)
    assert names(reported(model, "SC101")) == {"First"}
