"""Timers in the model: what `sclint model` says of each timer the fixtures arm, read
from their C++ (the thesis' runTimer, asio's three timers, a project function that arms
one), in a full build and in a partial one, and what `check -v` names instead of a
timer it cannot see."""

from __future__ import annotations

import json

from in_process import run
from models import model_of
from paths import FIXTURES
from sclint.analyzer import Request, analyze
from sclint.model import shown_duration
from sclint.reporters import diagram, table


def timers(path, machine: str) -> list[dict]:
    """The model JSON's timers of one machine, without locations."""
    shown = model_of(path).to_json()
    found = next(m for m in shown["machines"] if m["name"] == machine)
    return [
        {k: v for k, v in t.items() if k != "location"}
        | {
            "deliveries": [(d["event"], d["machine"]) for d in t["deliveries"]],
            "stops": [(s["call"], s["state"], s["context"]) for s in t["stops"]],
        }
        for t in found["timers"]
    ]


def brief(timer: dict, *keys: str) -> tuple:
    return tuple(timer[k] for k in keys)


RULES = FIXTURES / "rules"
KEYS = ("timer", "api", "state", "context", "duration_ns", "deliveries", "on_exit")
MS = 1_000_000  # nanoseconds


def test_the_thesis_two_machines_timers_deliver_to_their_own_machine_or_the_other():
    path = FIXTURES / "document/two_machines.cpp"
    first = [brief(t, *KEYS) for t in timers(path, "first::MyStateMachine")]
    assert first == [
        ("TIMER_STEP", "runTimer", "first::state_1", "entry", 1000 * MS, [("Ev1", "first::MyStateMachine")], "wrapper"),
        ("TIMER_STEP", "runTimer", "first::state_2", "entry", 500 * MS, [("Ev2", "first::MyStateMachine")], "wrapper"),
        # runTimer( ..., target ): in the other machine's list, which this state does not stop
        ("TIMER_PEER", "runTimer", "first::state_2", "entry", 0, [("Ev1", "second::MyStateMachine2")], "runs"),
    ]
    second = [brief(t, *KEYS) for t in timers(path, "second::MyStateMachine2")]
    assert second == [
        (
            "TIMER_STEP",
            "runTimer",
            "second::state_4",
            "entry",
            200 * MS,
            [("Ev2", "second::MyStateMachine2")],
            "wrapper",
        ),
        ("TIMER_PEER", "runTimer", "second::state_4", "entry", 100 * MS, [("Ev2", "first::MyStateMachine")], "runs"),
    ]
    shown = timers(path, "first::MyStateMachine")
    assert all(t["duration_ns"] == int(t["written"]) * MS for t in shown)  # runTimer counts milliseconds
    assert all(t["duration"] == shown_duration(t["duration_ns"]) for t in shown)


def test_a_project_function_template_arms_the_timer_it_is_handed():
    path = FIXTURES / "constructs/timer_project_wrapper.cpp"
    found = timers(path, "pumping::Pump")
    assert [brief(t, "timer", "api", "state", "context", "react_event", "duration_ns") for t in found] == [
        ("pumping::Pump::timeout", "steady_timer", "pumping::Priming", "entry", None, 300 * MS),
        ("pumping::Pump::watchdog", "steady_timer", "pumping::Running", "entry", None, 2000 * MS),
        ("pumping::Pump::timeout", "steady_timer", "pumping::Running", "react", "pumping::EvFed", 500 * MS),
    ]
    assert [t["deliveries"] for t in found] == [
        [("pumping::EvPrimed", "pumping::Pump")],
        [("pumping::EvRestart", "pumping::Supervisor")],  # the watchdog reaches the other machine
        [("pumping::EvStarved", "pumping::Pump")],
    ]
    # disarm( timer ) cancels the timer it is handed, in each state's destructor
    assert found[0]["stops"] == [
        ("cancel", "pumping::Priming", "exit"),
        ("cancel", "pumping::Running", "exit"),
    ]
    assert found[1]["stops"] == [("cancel", "pumping::Running", "exit")]
    assert {t["on_exit"] for t in found} == {"stopped"}
    assert all(t["checks_error"] for t in found)  # the template's lambda tests operation_aborted
    assert timers(path, "pumping::Supervisor") == []  # armed by a Pump state: the Pump's timer


def test_asio_timers_of_each_kind_with_their_handlers():
    steady = timers(RULES / "stale-timeout/machine_timer.cpp", "dial::Modem")
    assert [brief(t, "timer", "api", "state", "duration_ns", "on_exit", "checks_error") for t in steady] == [
        ("dial::Modem::limit", "steady_timer", "dial::Dialing", 60 * MS, "runs", True),
        ("dial::Modem::idle", "steady_timer", "dial::Online", 1000 * MS, "stopped", True),
        # main()'s own timer, which plays the line coming up: armed in no state
        ("answer", "steady_timer", None, 10 * MS, None, False),
    ]
    assert steady[0]["written"] == "std::chrono::milliseconds(60)"
    assert steady[2]["function"] == "main" and steady[2]["context"] == "function"

    deadline = timers(RULES / "stale-timeout/aborted_wait.cpp", "kettle::Kettle")
    assert [brief(t, "timer", "api", "state", "duration_ns", "on_exit", "checks_error") for t in deadline[:2]] == [
        # a member of the state: destroyed with it, which cancels the wait
        ("kettle::Heating::limit", "deadline_timer", "kettle::Heating", 200 * MS, "destroyed", False),
        ("kettle::Keeping::limit", "deadline_timer", "kettle::Keeping", 30_000 * MS, "destroyed", True),
    ]
    # the bound handler, Kettle::on_limit, posts through the machine's own this
    assert deadline[0]["deliveries"] == [("kettle::EvLimit", "kettle::Kettle")]

    system = timers(RULES / "stale-timeout/state_this.cpp", "lamp::Lamp")
    assert [brief(t, "timer", "api", "on_exit", "checks_error", "uses_this") for t in system] == [
        ("lamp::Lamp::blink", "system_timer", "runs", True, True),
    ]


def test_a_timer_armed_in_a_react_and_again_on_entry_is_two_timers_of_one_member():
    found = timers(RULES / "timer-restarted-without-stop/restarted.cpp", "bell::Button")
    settle = [t for t in found if t["timer"] == "bell::Pressed::settle"]
    assert [brief(t, "context", "react_event", "function") for t in settle] == [
        ("entry", None, "bell::Pressed::Pressed"),
        ("react", "bell::EvBounce", "bell::Pressed::react"),
    ]


def test_a_partial_build_recovers_the_event_a_timer_delivers(tmp_path):
    """Ev2 declared in a header the build does not have: clang gives runTimer's argument
    no type, and the event is read as written, as the reactions read it."""
    source = (FIXTURES / "document/two_machines.cpp").read_text()
    source = source.replace("struct Ev2 : sc::event< Ev2 > {};", '#include "events_elsewhere.hpp"')
    (tmp_path / "two_machines.cpp").write_text(source)
    (tmp_path / "two_machines_timed.hpp").write_text((FIXTURES / "document/two_machines_timed.hpp").read_text())
    model = analyze(Request(paths=[str(tmp_path / "two_machines.cpp")], extra_args=[], cache_dir=None))
    assert any(d.missing_header == "events_elsewhere.hpp" for d in model.diagnostics)
    machine = next(m for m in model.machines.values() if m.name == "first::MyStateMachine")
    shown = [(t.name, model.name(t.state), [model.name(e) for e in t.events], t.recovered) for t in machine.timers]
    assert shown == [
        ("TIMER_STEP", "first::state_1", ["Ev1"], False),
        ("TIMER_STEP", "first::state_2", ["first::Ev2"], True),  # as state_2's reaction names it
        ("TIMER_PEER", "first::state_2", ["Ev1"], False),
    ]
    reacted = {model.name(r.event) for r in machine.reactions()}
    assert "first::Ev2" in reacted  # the same event, so rules can join them


def test_check_v_names_the_events_handed_to_functions_it_cannot_see_into(capsys, monkeypatch):
    path = FIXTURES / "constructs/timer_unknown_wrapper.cpp"
    shown = model_of(path).to_json()
    assert [m["timers"] for m in shown["machines"]] == [[]]  # never guessed to be timers
    assert [(h["callee"], h["how"], h["events"]) for h in shown["handoffs"]] == [
        ("service::schedule", "the event", ["heater::EvWarm"]),
        ("service::every", "a handler that sends", ["heater::EvTick"]),
    ]
    monkeypatch.chdir(FIXTURES.parent)
    _, _, err = run(capsys, "check", "-v", "--no-cache", str(path.relative_to(FIXTURES.parent)))
    where = path.relative_to(FIXTURES.parent)
    assert [line for line in err.splitlines() if "service::" in line] == [
        f"sclint: unresolved: {where}:37: 'heater::EvWarm' is handed to "
        "'service::schedule', which sclint cannot see into: it may be a timer",
        f"sclint: unresolved: {where}:47: a handler that sends 'heater::EvTick' "
        "is handed to 'service::every', which sclint does not know as a timer",
    ]
    _, out, _ = run(capsys, "model", "--no-cache", str(where))
    assert json.loads(out)["schema"] == "sclint-model/3"


def test_diagrams_and_the_table_say_after_how_long_a_timeout_takes_an_edge():
    """Through the writers' shared diagram model: the thesis' two machines draw their
    timer edges with the duration, and the reaction to the peer's timer stays plain."""
    model = model_of(FIXTURES / "document/two_machines.cpp")
    labels = {(d.display_of(e.source), e.label) for d in diagram.diagram(model, []) for e in d.edges}
    after = shown_duration
    assert ("state_2", f"Ev2 after {after(500 * MS)}") in labels
    assert ("state_4", f"Ev2 after {after(200 * MS)}") in labels
    assert ("state_3", "Ev1") in labels  # Ev1 comes from the other machine's timer
    rows = {(r.state, r.event): r.timer for r in table.rows(model)}
    assert rows[("globalState/state_1", "Ev1")] == f"after {after(1000 * MS)}"
    assert rows[("globalState/state_3", "Ev1")] == ""
