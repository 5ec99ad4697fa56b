"""`sclint model` and the command line's failure modes."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from paths import FACTS_CACHE, FIXTURES, ROOT
from sclint import __version__
from sclint.cli import main


def run(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "sclint", *args], cwd=cwd, capture_output=True, text=True)


def test_version():
    result = run("--version")
    assert (result.returncode, result.stdout.strip()) == (0, f"sclint {__version__}")


def test_model_json_has_the_public_shape():
    result = run("model", "fixtures/constructs/state_machine_sync.cpp")
    assert result.returncode == 0, result.stderr
    model = json.loads(result.stdout)
    assert model["schema"] == "sclint-model/3"
    (machine,) = model["machines"]
    assert machine["name"] == "door::Door"
    assert machine["location"]["file"] == "fixtures/constructs/state_machine_sync.cpp"
    closed = next(s for s in machine["states"] if s["name"] == "door::Closed")
    assert set(closed) >= {"name", "parent", "region", "initial", "history", "has_reactions_typedef", "location"}
    reaction = machine["reactions"][0]
    assert set(reaction) >= {"state", "kind", "event", "targets", "history", "action", "location"}
    assert {e["name"] for e in model["events"]} == {"door::EvOpen", "door::EvClose", "door::EvKick"}
    assert all(e["posted_at"] for e in model["events"])
    post = model["events"][0]["posts"][0]
    assert set(post) == {"location", "call", "context", "state", "react_event", "function", "always", "recovered"} | {
        "results",
        "transits",
    }
    assert (post["call"], post["context"], post["function"], post["always"]) == (
        "process_event",
        "function",
        "main",
        True,
    )
    assert model["diagnostics"] == []


@pytest.mark.parametrize(
    "args, message",
    [
        (["model", "no/such/file.cpp"], "no/such/file.cpp: no such file or directory"),
        (["model"], "no input"),
        (["model", "-p", "no/such/build"], "-p no/such/build: no such folder"),
        (["frobnicate"], "invalid choice"),
        ([], "missing command"),
    ],
)
def test_usage_and_input_errors_are_one_line_and_exit_2(tmp_path, args, message):
    result = run(*args, cwd=tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert "Traceback" not in result.stderr


def test_folder_without_cpp_input_exits_2(tmp_path):
    (tmp_path / "notes.txt").write_text("no C++ here")
    result = run("model", str(tmp_path), cwd=tmp_path)
    assert result.returncode == 2
    assert "no C++ input" in result.stderr


def test_missing_project_header_keeps_going(tmp_path, capsys, monkeypatch):
    """KeepGoing: a missing project header is a diagnostic, the machine is still seen."""
    source = tmp_path / "m.cpp"
    text = (FIXTURES / "constructs" / "state_machine_sync.cpp").read_text()
    source.write_text('#include "generated/not_there.hpp"\n' + text)
    monkeypatch.chdir(tmp_path)
    assert main(["model", "m.cpp"]) == 0
    model = json.loads(capsys.readouterr().out)
    assert [m["name"] for m in model["machines"]] == ["door::Door"]
    (missing,) = [d for d in model["diagnostics"] if "not_there.hpp" in d["message"]]
    assert (missing["file"], missing["line"], missing["severity"], missing["in_project"]) == ("m.cpp", 1, "error", True)


def test_flags_after_double_dash_reach_clang(tmp_path, capsys, monkeypatch):
    source = tmp_path / "m.cpp"
    # naming boost::statechart makes the pre-filter have it parsed
    source.write_text("// boost::statechart\n#ifndef WANTED\n#error WANTED not defined\n#endif\n")
    monkeypatch.chdir(tmp_path)
    main(["model", "m.cpp"])
    assert "WANTED not defined" in capsys.readouterr().out
    main(["model", "m.cpp", "--", "-DWANTED"])
    assert "WANTED not defined" not in capsys.readouterr().out


def test_a_reader_that_stops_early_gets_no_traceback():
    """`sclint model | head`: the pipe closes under us; exit as a SIGPIPE'd tool would.
    (The facts come from the cache the other tests share: the analysis is not the point.)"""
    process = subprocess.Popen(
        [sys.executable, "-m", "sclint", "model", "--cache-dir", str(FACTS_CACHE), "fixtures/document"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    process.stdout.read(10)
    process.stdout.close()
    stderr = process.stderr.read().decode()
    assert process.wait() == 141
    assert stderr == ""
