"""`sclint trace` on real runs: the bundled machines and four of Boost's examples
(tests/support/recorded_runs.py), compiled with the recorder and driven by their own
main()s, and a machine of ours that posts to its own queue, recorded event by event
(trace/queued.cpp).  Every recording checks with no unexplained step; a recording
edited by hand, and sources changed after the run, give an unexplained step at the
line that shows it; a recording that is not one is one sentence and the others are
still checked; coverage figures of a known run.  The programs are built once for the
module (g++ is the costly part) and each is run once."""

from __future__ import annotations

import json
import subprocess

import pytest

from in_process import run
from paths import BOOST_EXAMPLES, FACTS_CACHE, ROOT
from recorded_runs import Recorded, built_once, have_compilers, programs
from sarif_schema import VALIDATOR
from sclint import cli
from sclint.recording import INCLUDE_FOLDER

pytestmark = [
    pytest.mark.skipif(not have_compilers(), reason="recording a run needs g++"),
    pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="libboost1.74-doc is not installed"),
]

QUEUED = Recorded("queued", [ROOT / "tests" / "integration" / "trace" / "queued.cpp"], records_itself=True)
PROGRAMS = {program.name: program for program in [*programs(), QUEUED]}


@pytest.fixture(scope="module")
def recordings(tmp_path_factory) -> dict[str, str]:
    """Each program's recording of one run, by program name."""
    root = tmp_path_factory.mktemp("recorded")
    return {program.name: str(program.run(root / program.name)) for program in built_once(list(PROGRAMS.values()))}


def sources(name: str) -> list[str]:
    return [str(path) for path in PROGRAMS[name].sources]


def trace(capsys, *args: str):
    return run(capsys, "trace", *args[:1], "--cache-dir", str(FACTS_CACHE), *args[1:], "--", f"-I{INCLUDE_FOLDER}")


@pytest.mark.parametrize("name", PROGRAMS)
def test_every_recording_of_a_real_run_checks_with_no_unexplained_step(capsys, recordings, name):
    code, out, err = trace(capsys, "check", recordings[name], *sources(name))
    assert (code, out) == (cli.EXIT_CLEAN, ""), err
    records = sum(1 for _ in open(recordings[name]))
    assert err == f"no unexplained step in {records} records of 1 recording\n"


def edited(recordings, name: str, tmp_path, line: int, old: str, new: str):
    """The recording with ``old`` replaced by ``new`` on one line (1-based), in a file
    named after the edit."""
    lines = open(recordings[name]).read().splitlines(keepends=True)
    assert old in lines[line - 1], lines[line - 1]
    lines[line - 1] = lines[line - 1].replace(old, new)
    path = tmp_path / f"{name}-{line}-{len(list(tmp_path.iterdir()))}.sctrace"
    path.write_text("".join(lines))
    return str(path)


def test_a_state_name_swapped_by_hand_is_an_unexplained_step_at_its_line(capsys, recordings, tmp_path):
    """Camera's third record (the shutter pressed half-way: Focusing posts EvInFocus, so
    the run is in Focused) edited to say Storing."""
    path = edited(recordings, "Camera", tmp_path, 3, '"Focused"', '"Storing"')
    code, out, err = trace(capsys, "check", path, *sources("Camera"))
    assert code == cli.EXIT_FINDINGS, err
    lines = out.splitlines()
    assert lines[0] == (
        f"{path}:3:1: error: after EvShutterHalf, from {{Idle}}, the model allows {{Idle}} or {{Focused}},"
        " the run reached {Storing} [SC601 unexplained-step]"
    )
    # the candidates: NotShooting's custom reaction to the event
    assert [line.split(": note: ")[1] for line in lines[1:]] == [
        "a candidate: 'NotShooting' reacts to 'EvShutterHalf' (react(), which may go to 'Shooting')"
    ]
    assert lines[1].startswith(str(BOOST_EXAMPLES / "Camera" / "Camera.hpp"))
    assert err.startswith("1 unexplained step in 14 records")


def test_a_swapped_order_of_orthogonal_states_is_said_so(capsys, recordings, tmp_path):
    """queued.cpp's fourth record is Armed's two regions in Boost's order, Coil first."""
    path = edited(
        recordings,
        "queued",
        tmp_path,
        4,
        '["relay::Armed","relay::Coil"],["relay::Armed","relay::Lamp"]',
        '["relay::Armed","relay::Lamp"],["relay::Armed","relay::Coil"]',
    )
    code, out, _ = trace(capsys, "check", path, *sources("queued"))
    assert code == cli.EXIT_FINDINGS
    [finding] = [line for line in out.splitlines() if ": error: " in line]
    assert finding.startswith(f"{path}:4:1: error: after relay::EvArm, from {{relay::Idle}}, the model allows")
    assert "(the same states in another order of Boost's list of innermost states)" in finding


def test_an_event_taken_from_the_queue_edited_is_unexplained_once(capsys, recordings, tmp_path):
    """The events a call takes from the queue, each its record (translator<>): an edited
    one is reported, and the replay goes on from it without a cascade."""
    path = edited(recordings, "queued", tmp_path, 7, '"relay::EvSettle"', '"relay::EvReset"')
    code, out, _ = trace(capsys, "check", path, *sources("queued"))
    assert code == cli.EXIT_FINDINGS
    assert out.splitlines() == [
        f"{path}:7:1: error: after line 6 the model takes relay::EvSettle from the machine's queue,"
        " the run took relay::EvReset from it [SC601 unexplained-step]"
    ]


def test_sources_changed_after_the_recording_give_the_line_of_the_first_step_they_change(capsys, recordings, tmp_path):
    """StopWatch's Stopped, changed to leave for nowhere but itself on EvStartStop: the
    run's first 's' (line 3) went to Running."""
    changed = tmp_path / "StopWatch.cpp"
    text = (BOOST_EXAMPLES / "StopWatch" / "StopWatch.cpp").read_text()
    changed.write_text(text.replace("sc::transition< EvStartStop, Running >", "sc::transition< EvStartStop, Stopped >"))
    assert changed.read_text() != text
    code, out, _ = trace(capsys, "check", recordings["StopWatch"], str(changed))
    assert code == cli.EXIT_FINDINGS
    findings = [line for line in out.splitlines() if ": error: " in line]
    assert findings[0] == (
        f"{recordings['StopWatch']}:3:1: error: after EvStartStop, from {{Stopped}}, the model allows {{Stopped}},"
        " the run reached {Running} [SC601 unexplained-step]"
    )


def test_unexplained_steps_reach_code_scanning_as_sarif(capsys, recordings, tmp_path):
    """And a recording that could not be read is an error notification of a run that failed."""
    path = edited(recordings, "Camera", tmp_path, 3, '"Focused"', '"Storing"')
    code, out, _ = trace(capsys, "check", path, *sources("Camera"), "--format", "sarif")
    assert code == cli.EXIT_FINDINGS
    log = json.loads(out)
    VALIDATOR.validate(log)
    [result] = log["runs"][0]["results"]
    assert result["ruleId"] == "SC601" and result["level"] == "error"
    assert result["locations"][0]["physicalLocation"]["region"]["startLine"] == 3
    rules = log["runs"][0]["tool"]["driver"]["rules"]
    assert rules[result["ruleIndex"]]["name"] == "unexplained-step"
    assert log["runs"][0]["invocations"] == [{"executionSuccessful": True, "toolExecutionNotifications": []}]
    code, out, _ = trace(capsys, "check", path, recordings["StopWatch"], *sources("Camera"), "--format", "sarif")
    assert code == cli.EXIT_FAILURE
    log = json.loads(out)
    VALIDATOR.validate(log)
    assert len(log["runs"][0]["results"]) == 1
    assert log["runs"][0]["invocations"] == [
        {
            "executionSuccessful": False,
            "toolExecutionNotifications": [
                {
                    "level": "error",
                    "message": {
                        "text": f"{recordings['StopWatch']}:1: the recording is of machine 'StopWatch', which the"
                        " model does not have (its machines: Camera)"
                    },
                }
            ],
        }
    ]


def test_bad_recordings_are_one_sentence_each_and_the_others_are_still_checked(capsys, recordings, tmp_path):
    camera = recordings["Camera"]
    lines = open(camera).read().splitlines(keepends=True)
    truncated = tmp_path / "truncated.sctrace"
    truncated.write_text("".join(lines[:4]) + lines[4][:40])
    unknown_state = edited(recordings, "Camera", tmp_path, 5, '"Idle"', '"Asleep"')
    swapped = edited(recordings, "Camera", tmp_path, 3, '"Focused"', '"Storing"')
    other_machine = recordings["StopWatch"]
    code, out, err = trace(capsys, "check", str(truncated), other_machine, unknown_state, swapped, *sources("Camera"))
    assert code == cli.EXIT_FAILURE
    assert err.splitlines() == [
        f"sclint: error: {truncated}:5: the recording ends inside this record (truncated)",
        f"sclint: error: {other_machine}:1: the recording is of machine 'StopWatch', which the model does not have"
        " (its machines: Camera)",
        f"sclint: error: {unknown_state}:5: the run reached state 'Asleep', which machine 'Camera' of the model"
        " does not have",
        "1 unexplained step in 22 records of 4 recordings, 3 recording errors",
    ]
    assert out.startswith(f"{swapped}:3:1: error: ")


def test_coverage_of_a_known_run(capsys, recordings):
    """Camera's run: h f r c c h r f h f f r.  Focusing posts EvInFocus as it is entered,
    so its deferral of EvShutterFull is never taken; every state is entered."""
    code, out, err = trace(capsys, "coverage", recordings["Camera"], *sources("Camera"), "--format", "json")
    assert code == cli.EXIT_CLEAN, err
    [camera] = json.loads(out)["machines"]
    assert (camera["machine"], camera["records"]) == ("Camera", 14)
    assert {k: camera["states"][k] for k in ("covered", "total", "percent")} == {
        "covered": 7,
        "total": 7,
        "percent": 100.0,
    }
    assert {s["state"]: s["entered"] for s in camera["states"]["each"]} == {
        "NotShooting": 4,  # initiate, then each return from Shooting
        "Idle": 5,  # with NotShooting, and once from Configuring
        "Configuring": 1,
        "Shooting": 3,
        "Focusing": 3,
        "Focused": 3,
        "Storing": 2,
    }
    taken = {(r["state"], r["kind"], r["event"]): r["taken"] for r in camera["reactions"]["each"]}
    assert taken == {
        ("NotShooting", "custom", "EvShutterHalf"): 3,
        ("Idle", "custom", "EvConfig"): 1,
        ("Configuring", "transition", "EvConfig"): 1,
        ("Shooting", "transition", "EvShutterRelease"): 3,
        ("Focusing", "custom", "EvInFocus"): 3,
        ("Focusing", "deferral", "EvShutterFull"): 0,
        ("Focused", "custom", "EvShutterFull"): 2,  # the last f but one finds Storing, which takes none
    }
    code, out, _ = trace(capsys, "coverage", recordings["Camera"], *sources("Camera"))
    assert out.splitlines()[:2] == [
        "machine  states entered  reactions taken  records",
        "Camera   7/7 100.0%      6/7 85.7%        14",
    ]
    assert "  never taken: 'Focusing' defers 'EvShutterFull' (" in out
    code, _, err = trace(capsys, "coverage", recordings["Camera"], *sources("Camera"), "--fail-under", "90")
    assert code == cli.EXIT_FINDINGS
    assert err == "sclint: Camera: reactions taken 6/7 85.7%, under --fail-under 90%\n"
    code, _, _ = trace(capsys, "coverage", recordings["Camera"], *sources("Camera"), "--fail-under", "85")
    assert code == cli.EXIT_CLEAN


def test_cflags_finds_the_recorder(capsys, tmp_path):
    code, out, _ = run(capsys, "trace", "--cflags")
    assert code == cli.EXIT_CLEAN
    source = tmp_path / "uses.cpp"
    source.write_text("#include <sclint/trace.hpp>\n")
    subprocess.run(["g++", "-std=c++11", "-fsyntax-only", out.strip(), str(source)], check=True)
