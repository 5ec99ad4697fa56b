"""The asio timer fixtures compiled with g++ against Debian's Boost and run: each broken
variant fails as its finding says (the stale timeout fires in the wrong state, the
restarted timer fires at once), and its clean variant does not.

Each program is compiled once for the module, all at once; the fixtures print the
states they enter and where the machine is when a report timer expires.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest

from models import model_of
from paths import FIXTURES
from sclint.rules import stale_timeout, timer_restarted_without_stop
from sclint.simulator import Configuration, Simulator

RULES = FIXTURES / "rules"
PROGRAMS = {
    "dial": RULES / "stale-timeout/machine_timer.cpp",
    "kettle": RULES / "stale-timeout/aborted_wait.cpp",
    "lamp": RULES / "stale-timeout/state_this.cpp",
    "stale_clean": RULES / "stale-timeout/clean.cpp",
    "bell": RULES / "timer-restarted-without-stop/restarted.cpp",
    "restart_clean": RULES / "timer-restarted-without-stop/clean.cpp",
}

pytestmark = pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, list[str]]:
    """Each program's output lines, compiled in parallel and run once."""
    folder = tmp_path_factory.mktemp("timer_runs")
    compiling = {
        name: subprocess.Popen(
            ["g++", "-std=c++17", "-O0", "-pthread", "-o", str(folder / name), str(source)],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        for name, source in PROGRAMS.items()
    }
    for name, process in compiling.items():
        output, _ = process.communicate()
        assert process.returncode == 0, f"{PROGRAMS[name]}:\n{output[-3000:]}"
    ran = {}
    for name in PROGRAMS:
        result = subprocess.run([str(folder / name)], capture_output=True, text=True, timeout=30)
        assert result.returncode == 0, result.stderr
        ran[name] = result.stdout.splitlines()
    return ran


def finding_messages(check, path) -> list[str]:
    return [f.message for f in check(model_of(path))]


def test_the_dial_limit_not_cancelled_hangs_up_the_line_that_came_up(runs):
    (message,) = finding_messages(stale_timeout.check, PROGRAMS["dial"])
    assert "can fire in 'dial::Online'" in message
    # the line comes up first; the dial limit armed in Dialing expires in Online
    assert runs["dial"] == ["Idle", "Dialing", "Online", "Idle", "at the report: Idle"]
    assert runs["stale_clean"][-1].startswith("at the report: Online,")


def test_the_aborted_wait_of_a_destroyed_timer_still_switches_the_kettle_off(runs):
    (message,) = finding_messages(stale_timeout.check, PROGRAMS["kettle"])
    assert "reaches 'kettle::Keeping'" in message
    # Heating is left first; destroying its timer runs the handler, which posts EvLimit
    assert runs["kettle"] == ["Off", "Heating", "Keeping", "Off", "at the report: Off"]
    assert ", Keeping," in runs["stale_clean"][-1]


def test_the_blink_timer_not_cancelled_blinks_in_the_steady_state(runs):
    (message,) = finding_messages(stale_timeout.check, PROGRAMS["lamp"])
    assert "uses the state's this" in message
    assert runs["lamp"] == ["Blinking", "Steady", "a blink in Steady"]
    assert runs["stale_clean"][-1].endswith("Steady with 0 stray blinks")


def test_the_settle_timer_armed_again_rings_at_the_first_bounce(runs):
    (message,) = finding_messages(timer_restarted_without_stop.check, PROGRAMS["bell"])
    assert "the cancelled wait still delivers 'bell::EvSettled'" in message
    # the first bounce re-arms the settle timer: its cancelled wait settles at once
    assert runs["bell"] == ["Released", "Pressed", "Ringing", "at the report: not Pressed"]
    assert runs["restart_clean"] == ["at the report: Pressed"]


def online_of(program: str) -> tuple[Simulator, Configuration]:
    """The simulated dial after main()'s EvDial and EvConnected."""
    model = model_of(PROGRAMS[program])
    simulator = Simulator(model, next(m for m in model.machines.values() if m.name == "dial::Modem"))
    [outcome] = simulator.initiate()
    for event in ("dial::EvDial", "dial::EvConnected"):
        [outcome] = simulator.step(outcome.configuration, next(u for u in model.events if model.name(u) == event))
    assert [model.name(u) for u in outcome.configuration.leaves] == ["dial::Online"]
    return simulator, outcome.configuration


def test_the_simulator_expires_in_online_what_the_compiled_dial_expires_there(runs):
    """The broken dial's limit still runs in Online, and its expiry takes Online to Idle,
    as the program prints; the clean dial cancelled it with Dialing, so only Online's own
    idle limit, which expires after the report, can expire there."""
    simulator, online = online_of("dial")
    limit, idle = simulator.running(online)
    assert (limit.name, idle.name) == ("dial::Modem::limit", "dial::Modem::idle")
    [hung_up] = simulator.expire(online, limit)
    assert [simulator.model.name(u) for u in hung_up.configuration.leaves] == ["dial::Idle"]
    assert runs["dial"][2:4] == ["Online", "Idle"]
    simulator, online = online_of("stale_clean")
    assert [t.name for t in simulator.running(online)] == ["dial::Modem::idle"]
    assert runs["stale_clean"][-1].startswith("at the report: Online,")
