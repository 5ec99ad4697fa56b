"""sclint.simulator on small charts whose Boost behaviour is known (each one's behaviour
is Boost's by tests/integration/test_boost_differential.py; these name it)."""

from __future__ import annotations

from charts import Chart, PostSpec, ReactionSpec, Result, StateSpec, expected_model
from sclint.model import Machine, Model
from sclint.simulator import ANY_OTHER_EVENT, Simulator, explore, holding


def chart_of(initial: str, *states: StateSpec, events=("Ev0", "Ev1", "Ev2"), action_posts=None) -> Chart:
    return Chart("t", "Machine", initial, list(events), list(states), action_posts or {})


def state(name, parent=None, region=0, initial=(), history="none", reactions=(), **more) -> StateSpec:
    return StateSpec(name, parent, region, 0, initial=list(initial), history=history, reactions=list(reactions), **more)


def simulated(chart: Chart, **bounds) -> tuple[Model, Machine, Simulator]:
    model = expected_model([chart])
    machine = next(iter(model.machines.values()))
    return model, machine, Simulator(model, machine, **bounds)


def names(usrs) -> list[str]:
    return [u.removeprefix("t::") for u in usrs]


def after(simulator: Simulator, *events: str):
    """The one outcome of initiate() and then ``events``, each step certain."""
    [outcome] = simulator.initiate()
    for event in events:
        [outcome] = simulator.step(outcome.configuration, f"t::{event}")
    return outcome


def test_an_exited_state_s_place_in_boost_s_list_is_taken_by_the_last_one():
    _, _, simulator = simulated(
        chart_of(
            "Outer",
            state("Outer", initial=["A", "B", "C"]),
            state("A", parent="Outer", region=0, reactions=[ReactionSpec("transition", "Ev0", target="A2")]),
            state("A2", parent="Outer", region=0),
            state("B", parent="Outer", region=1),
            state("C", parent="Outer", region=2),
        )
    )
    assert names(after(simulator).configuration.leaves) == ["A", "B", "C"]
    assert names(after(simulator, "Ev0").configuration.leaves) == ["C", "B", "A2"]


def test_the_state_first_in_the_list_takes_an_event_two_regions_react_to():
    """Which region reacts depends on the order the states were entered in."""
    _, _, simulator = simulated(
        chart_of(
            "Outer",
            state("Outer", initial=["Left", "Right"]),
            state("Left", parent="Outer", region=0, reactions=[ReactionSpec("transition", "Ev0", target="Left2")]),
            state("Left2", parent="Outer", region=0, reactions=[ReactionSpec("transition", "Ev1", target="Left")]),
            state("Right", parent="Outer", region=1, reactions=[ReactionSpec("in_state", "Ev1")]),
        )
    )
    first = after(simulator, "Ev1")  # Left first: Right takes Ev1 only because Left has no reaction
    assert [(d.state, d.result) for d in first.dispatches] == [("t::Right", "discard")]
    back = after(simulator, "Ev0", "Ev1")  # [Right, Left2]: Right is first and takes Ev1
    assert names(back.configuration.leaves) == ["Right", "Left2"]
    assert back.dispatches[0].state == "t::Right"


def test_terminating_one_region_keeps_the_outer_state_and_the_other_region():
    _, _, simulator = simulated(
        chart_of(
            "Outer",
            state("Outer", initial=["Left", "Right"]),
            state("Left", parent="Outer", region=0, reactions=[ReactionSpec("termination", "Ev0")]),
            state("Right", parent="Outer", region=1, reactions=[ReactionSpec("termination", "Ev1")]),
        )
    )
    [dispatch] = after(simulator, "Ev0").dispatches
    assert (dispatch.result, names(dispatch.exited)) == ("terminate", ["Left"])
    assert sorted(names(simulator.active(after(simulator, "Ev0").configuration))) == ["Outer", "Right"]
    assert names(after(simulator, "Ev0").configuration.leaves) == ["Right"]
    ended = after(simulator, "Ev0", "Ev1")  # the last innermost state: the machine ends
    assert names(ended.dispatches[0].exited) == ["Right", "Outer"] and ended.configuration.terminated


def test_deferred_events_go_before_the_events_already_posted():
    _, _, simulator = simulated(
        chart_of(
            "Waiting",
            state(
                "Waiting",
                reactions=[
                    ReactionSpec("deferral", "Ev0"),
                    ReactionSpec("custom", "Ev1", results=(Result("transit", "Ready"),), posts=(PostSpec("Ev2"),)),
                ],
            ),
            state(
                "Ready",
                reactions=[ReactionSpec("in_state", "Ev0"), ReactionSpec("in_state", "Ev2")],
            ),
        )
    )
    deferred = after(simulator, "Ev0")
    assert deferred.configuration.deferred == ("t::Ev0",) and deferred.configuration.deferring == {"t::Waiting"}
    [released] = simulator.step(deferred.configuration, "t::Ev1")
    assert [(d.event, d.origin) for d in released.dispatches] == [
        ("t::Ev1", "sent"),
        ("t::Ev0", "released"),  # react() posted Ev2 first, yet Ev0 comes first
        ("t::Ev2", "posted"),
    ]
    assert released.configuration.deferred == () and released.configuration.deferring == frozenset()


def test_a_custom_reaction_gives_one_outcome_for_each_result_its_react_may_return():
    _, _, simulator = simulated(
        chart_of(
            "Idle",
            state(
                "Idle",
                reactions=[
                    ReactionSpec(
                        "custom", "Ev0", results=(Result("transit", "Busy"), Result("forward"), Result("terminate"))
                    )
                ],
            ),
            state("Busy"),
        )
    )
    [start] = simulator.initiate()
    outcomes = simulator.step(start.configuration, "t::Ev0")
    assert sorted(sorted(names(simulator.active(o.configuration))) for o in outcomes) == [[], ["Busy"], ["Idle"]]
    assert sorted(c.result for o in outcomes for c in o.choices) == ["forward", "terminate", "transit"]
    assert [d.result for d in next(o for o in outcomes if o.choices[0].result == "forward").dispatches] == [
        "unconsumed"
    ]


def test_a_post_that_runs_only_sometimes_is_two_outcomes():
    _, _, simulator = simulated(
        chart_of(
            "Idle",
            state("Idle", reactions=[ReactionSpec("transition", "Ev0", target="Busy", action_class="Machine")]),
            state("Busy", reactions=[ReactionSpec("transition", "Ev1", target="Idle")]),
            action_posts={("Machine", "Ev0"): (PostSpec("Ev1", always=False),)},
        )
    )
    [start] = simulator.initiate()
    outcomes = simulator.step(start.configuration, "t::Ev0")
    assert sorted((o.choices[0].result, names(o.configuration.leaves)[0]) for o in outcomes) == [
        ("not posted", "Busy"),
        ("posted", "Idle"),
    ]


def test_entry_and_exit_posts_run_in_boost_s_order():
    _, _, simulator = simulated(
        chart_of(
            "Idle",
            state("Idle", reactions=[ReactionSpec("transition", "Ev0", target="Busy")], exit_posts=(PostSpec("Ev1"),)),
            state(
                "Busy",
                base="state",
                entry_posts=(PostSpec("Ev2"),),
                reactions=[ReactionSpec("in_state", "Ev1"), ReactionSpec("transition", "Ev2", target="Done")],
            ),
            state("Done"),
        )
    )
    outcome = after(simulator, "Ev0")
    assert [(d.event, d.result) for d in outcome.dispatches] == [
        ("t::Ev0", "transit"),
        ("t::Ev1", "discard"),  # the destructor of Idle ran before Busy's constructor
        ("t::Ev2", "transit"),
    ]
    assert names(outcome.configuration.leaves) == ["Done"]


def test_history_as_inner_initial_state_restores_the_state_left():
    _, _, simulator = simulated(
        chart_of(
            "Player",
            state("Player", initial=["Stopped"], history="shallow", initial_history=["shallow"]),
            state("Stopped", parent="Player", reactions=[ReactionSpec("transition", "Ev0", target="Playing")]),
            state("Playing", parent="Player", reactions=[ReactionSpec("transition", "Ev1", target="Off")]),
            state("Off", reactions=[ReactionSpec("transition", "Ev2", target="Player")]),
        )
    )
    assert names(after(simulator, "Ev2").configuration.leaves) == ["Stopped"]  # nothing stored: its default
    assert names(after(simulator, "Ev0", "Ev1", "Ev2").configuration.leaves) == ["Playing"]


def test_deep_history_restores_the_innermost_state_and_the_path_to_it():
    _, _, simulator = simulated(
        chart_of(
            "Job",
            state(
                "Job",
                initial=["Warming"],
                history="deep",
                reactions=[ReactionSpec("transition", "Ev1", target="Paused")],
            ),
            state("Warming", parent="Job", reactions=[ReactionSpec("transition", "Ev0", target="Printing")]),
            state("Printing", parent="Job", initial=["Head"]),
            state("Head", parent="Printing", reactions=[ReactionSpec("transition", "Ev0", target="Tail")]),
            state("Tail", parent="Printing"),
            state("Paused", reactions=[ReactionSpec("transition", "Ev2", target="Warming", history="deep")]),
        )
    )
    resumed = after(simulator, "Ev0", "Ev0", "Ev1", "Ev2")
    assert names(resumed.configuration.leaves) == ["Tail"]
    assert names(resumed.dispatches[0].entered) == ["Job", "Printing", "Tail"]


def test_a_catch_all_takes_events_no_reaction_names():
    _, _, simulator = simulated(
        chart_of(
            "Idle",
            state("Idle", reactions=[ReactionSpec("transition", "sc::event_base", target="Busy")]),
            state("Busy"),
        )
    )
    assert simulator.events() == [ANY_OTHER_EVENT]
    [start] = simulator.initiate()
    [outcome] = simulator.step(start.configuration, ANY_OTHER_EVENT)
    assert names(outcome.configuration.leaves) == ["Busy"]


def test_what_the_model_does_not_know_stops_the_outcome_and_says_why():
    model, machine, simulator = simulated(
        chart_of("Idle", state("Idle", reactions=[ReactionSpec("custom", "Ev0", results=(Result("discard"),))]))
    )
    machine.states["t::Idle"].reactions[0].results = frozenset()  # react() not read
    [start] = simulator.initiate()
    [outcome] = simulator.step(start.configuration, "t::Ev0")
    assert outcome.limit == "what react( const t::Ev0 & ) of 't::Idle' returns is not known"


def test_events_posted_without_end_stop_at_the_bound():
    _, _, simulator = simulated(
        chart_of(
            "Ping",
            state(
                "Ping",
                base="state",
                entry_posts=(PostSpec("Ev0"),),
                reactions=[ReactionSpec("transition", "Ev0", target="Ping")],
            ),
        ),
        max_posts=5,
    )
    [outcome] = simulator.initiate()
    assert outcome.limit == "more than 5 events posted while processing one event"
    assert len(outcome.dispatches) == 6  # initiate() and the five posts it allowed


def test_exploration_finds_a_shortest_path_and_says_when_a_bound_stops_it():
    _, _, simulator = simulated(
        chart_of(
            "A",
            state(
                "A",
                reactions=[
                    ReactionSpec("transition", "Ev0", target="B"),
                    ReactionSpec("transition", "Ev1", target="C"),
                ],
            ),
            state("B", reactions=[ReactionSpec("transition", "Ev0", target="C")]),
            state("C", reactions=[ReactionSpec("deferral", "Ev2")]),
        )
    )
    found = explore(simulator, until=holding(simulator, "t::C"))
    assert [edge.event for edge in found.path(found.found)] == [None, "t::Ev1"]
    everything = explore(simulator, max_deferred=2)
    assert everything.bounds == ["a configuration with more than 2 deferred events is not explored"]
    assert explore(simulator, max_configurations=2).bounds == ["more than 2 configurations"]


def test_histories_stored_in_any_order_are_sorted_and_each_outcome_keeps_its_own():
    """Exiting Both stores Zeta's histories (the last region first), then Alpha's: the
    configuration holds them sorted; the react() that transits or discards forks the
    run, and what the transit stored is not in the discard's configuration."""
    _, _, simulator = simulated(
        chart_of(
            "Both",
            state(
                "Both",
                initial=["Alpha", "Zeta"],
                history="deep",
                reactions=[ReactionSpec("custom", "Ev0", results=(Result("transit", "Off"), Result("discard")))],
            ),
            state("Alpha", parent="Both", region=0, initial=["A"], history="shallow"),
            state("A", parent="Alpha"),
            state("Zeta", parent="Both", region=1, initial=["Z"], history="shallow"),
            state("Z", parent="Zeta"),
            state("Off", reactions=[ReactionSpec("transition", "Ev1", target="Both")]),
        )
    )
    [start] = simulator.initiate()
    outcomes = simulator.step(start.configuration, "t::Ev0")
    transit, discard = sorted(outcomes, key=lambda o: o.choices[0].result, reverse=True)
    assert names(transit.dispatches[0].exited) == ["Z", "Zeta", "A", "Alpha", "Both"]
    assert transit.configuration.shallow == (("t::Alpha", 0, "t::A"), ("t::Zeta", 0, "t::Z"))
    assert transit.configuration.deep == (("t::Both", 0, ("t::Alpha", "t::A")), ("t::Both", 1, ("t::Zeta", "t::Z")))
    assert discard.configuration.shallow == discard.configuration.deep == ()
    again = simulator.step(transit.configuration, "t::Ev1")[0].configuration
    assert (again.shallow, again.deep) == (transit.configuration.shallow, transit.configuration.deep)


def test_a_step_past_its_bound_stops_without_building_every_way_its_posts_may_go():
    """Busy's constructor makes twelve posts that run only sometimes: 4,096 ways.  With
    at most 4 outcomes, the way that skips them all ends; the others stop at the bound,
    each with the one dispatch they share, and a way with a post queued no longer
    doubles (the way without the next post stands for both)."""
    posts = tuple(PostSpec(f"Ev{1 + n % 2}", always=False) for n in range(12))
    _, _, simulator = simulated(
        chart_of(
            "Idle",
            state("Idle", reactions=[ReactionSpec("transition", "Ev0", target="Busy")]),
            state("Busy", base="state", entry_posts=posts, reactions=[ReactionSpec("in_state", "Ev1")]),
        ),
        max_outcomes=4,
    )
    [start] = simulator.initiate()
    outcomes = simulator.step(start.configuration, "t::Ev0")
    assert len(outcomes) <= 4 + len(posts)  # one more way for each post the first way skips
    first, *stopped = outcomes
    assert first.limit is None and [c.result for c in first.choices] == ["not posted"] * 12
    assert names(first.configuration.leaves) == ["Busy"]
    assert {o.limit for o in stopped} == {"more than 4 outcomes of one step"}
    assert {tuple((d.event, d.result, d.entered) for d in o.dispatches) for o in outcomes} == {
        (("t::Ev0", "transit", ("t::Busy",)),)
    }
    assert len({o.choices for o in outcomes}) == len(outcomes)
    # a replay that follows one way is never cut: the way that posts them all
    [replayed] = simulator.step(start.configuration, "t::Ev0", keep=lambda c: all(x.result == "posted" for x in c))
    assert [c.result for c in replayed.choices] == ["posted"] * 12
