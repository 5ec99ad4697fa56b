"""`sclint trace` on the command line: its usage, and recordings written by hand (the
compiled runs are tests/integration/test_trace.py's)."""

from __future__ import annotations

import json

import pytest

from in_process import run
from paths import FACTS_CACHE, FIXTURES
from sclint import cli
from sclint.recording import INCLUDE_FOLDER

LIGHT = str(FIXTURES / "document" / "traffic_light.cpp")


def record(seq: int, kind: str, states: list[list[str]], event: str | None = None, machine="synchronous") -> str:
    fields = {"schema": "sclint-trace/1", "machine": machine, "instance": 1, "seq": seq, "time_ns": 1000 + seq}
    fields |= {"kind": kind} | ({"event": event} if event else {}) | {"queue": "folded", "states": states}
    return json.dumps(fields, separators=(",", ":")) + "\n"


#: The traffic light initiated, started, and given two timeouts: red, green, orange.
RUN = [
    record(0, "start", []),
    record(1, "initiate", [["stopped"]]),
    record(2, "event", [["running", "red"]], "evStartStop"),
    record(3, "event", [["running", "green"]], "evTimeout"),
    record(4, "event", [["running", "orange"]], "evTimeout"),
]


def trace(capsys, *args):
    return run(capsys, "trace", *args[:1], "--cache-dir", str(FACTS_CACHE), *args[1:])


def test_cflags_prints_the_include_flag(capsys):
    assert run(capsys, "trace", "--cflags") == (cli.EXIT_CLEAN, f"-I{INCLUDE_FOLDER}\n", "")


@pytest.mark.parametrize(
    "argv, error",
    [
        (["trace"], "say what to do: 'sclint trace --cflags', 'sclint trace check' or 'sclint trace coverage'"),
        (["trace", "--cflags", "check"], "--cflags is said alone: 'sclint trace --cflags'"),
        (["trace", "check", LIGHT], "no recording given: name one or more files (*.sctrace) a recorder wrote"),
        (
            ["trace", "coverage", "--fail-under", "101", "x.sctrace"],
            "argument --fail-under: must be from 0 to 100, not 101",
        ),
    ],
)
def test_usage_errors_are_one_line_and_exit_2(capsys, argv, error):
    assert run(capsys, *argv) == (cli.EXIT_FAILURE, "", f"sclint: error: {error}\n")


def test_a_recording_named_otherwise_is_known_by_its_first_character(capsys, tmp_path):
    path = tmp_path / "light.log"
    path.write_text("".join(RUN))
    code, out, err = trace(capsys, "check", str(path), LIGHT)
    assert (code, out, err) == (cli.EXIT_CLEAN, "", "no unexplained step in 5 records of 1 recording\n")


def test_a_timeout_that_the_model_does_not_take_there(capsys, tmp_path):
    """Orange's react() goes back to red; a run that says it went to green is not the model's."""
    path = tmp_path / "run.sctrace"
    path.write_text("".join([*RUN, record(5, "event", [["running", "green"]], "evTimeout")]))
    code, out, _ = trace(capsys, "check", str(path), LIGHT, "--format", "json")
    assert code == cli.EXIT_FINDINGS
    [finding] = json.loads(out)["findings"]
    assert (finding["rule"], finding["location"]["line"], finding["subject"]) == ("SC601", 6, "synchronous")
    assert finding["message"] == ("after evTimeout, from {orange}, the model allows {red}, the run reached {green}")
    assert [r["message"] for r in finding["related"]] == [
        "a candidate: 'orange' reacts to 'evTimeout' (react(), which may go to 'red')"
    ]


def test_coverage_counts_what_the_run_took(capsys, tmp_path):
    path = tmp_path / "run.sctrace"
    path.write_text("".join(RUN))
    code, out, _ = trace(capsys, "coverage", str(path), LIGHT)
    assert code == cli.EXIT_CLEAN
    assert out.splitlines()[:2] == [
        "machine      states entered  reactions taken  records",
        "synchronous  5/5 100.0%      3/5 60.0%        5",
    ]
    assert "  never taken: 'running' takes 'evStartStop' to 'stopped' (" in out


@pytest.mark.parametrize("action", ["check", "coverage"])
def test_each_action_s_help_names_it_and_its_recordings(capsys, action):
    with pytest.raises(SystemExit):
        cli.main(["trace", action, "--help"])
    out = capsys.readouterr().out
    assert out.startswith(f"usage: sclint trace {action} [options] RECORDING... [paths ...] [-- CLANG_FLAGS ...]\n")
