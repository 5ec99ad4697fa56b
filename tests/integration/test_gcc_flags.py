"""A GCC build's compile database: its flags never make an error of sclint's parse.

fixtures/real/gcc_build/kettle.cpp compiles with g++ and clang++ but warns under the
flags of strict builds; gcc_flag_sets.json holds the flag sets of real GCC builds.
Each set goes through a real compile_commands.json and ``sclint check -p``: no SC001,
the same machine, and ``-v`` names the flags this clang does not know.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from paths import FIXTURES
from sclint import cli
from sclint.analyzer.compdb import (
    ANALYSIS_FLAGS,
    CompileCommand,
    surely_known,
    unknown_flags,
    without_error_policy,
)
from sclint.analyzer.unit import analyze_one

GCC_BUILD = FIXTURES / "real" / "gcc_build"
KETTLE = GCC_BUILD / "kettle.cpp"
FLAG_SETS = json.loads((GCC_BUILD / "gcc_flag_sets.json").read_text())["sets"]
KETTLE_REACTIONS = [
    ("kitchen::Boiling", "kitchen::EvBoiled", ["kitchen::Idle"]),
    ("kitchen::Idle", "kitchen::EvSwitchOn", ["kitchen::Boiling"]),
]


def test_the_build_error_policy_is_left_out_and_its_warnings_kept():
    build = [
        "-Werror",
        "-Werror=format-security",
        "-pedantic-errors",
        "-Wfatal-errors",
        "-ferror-limit=20",
        "-fmax-errors=5",
        "-fprofile-use=/build/prof",
        "-Wall",
        "-Wno-error=unused",
        "-DX=1",
    ]
    assert without_error_policy(build) == ["-Wformat-security", "-pedantic", "-Wall", "-Wno-error=unused", "-DX=1"]


def test_unknown_flags_are_read_from_clang_messages():
    args = ["-O2", "-fipa-pta", "-Wformat-overflow=2", "-mabi=lp64", "-fgcse-after-reload", "-flto-partition=none"]
    messages = [
        "unknown argument: '-fipa-pta'",
        "unknown warning option '-Wformat-overflow=2'; did you mean '-Wformat-overflow'?",
        "unsupported option '-mabi=' for target 'x86_64-unknown-linux-gnu'",
        "optimization flag '-fgcse-after-reload' is not supported",
        "unknown argument '-flto-partition=none'; did you mean '-flto-partitions=none'?",
        "argument unused during compilation: '-O2'",  # known, only unused: kept
    ]
    assert unknown_flags(messages, args) == args[1:]


def test_only_flags_clang_surely_knows_skip_asking_it():
    assert surely_known(["-x", "c++", "-std=c++17", "-I", "/inc", "-isystem/sys", "-DA=1", "-UB", *ANALYSIS_FLAGS])
    assert surely_known([*FLAG_SETS["cmake-relwithdebinfo"]["flags"], "-fPIC", "-Wall", "-Wextra"])
    assert not surely_known(["-x", "c++", "-O2", "-ffile-prefix-map=/build=."])
    assert not surely_known(["-Wall", "-Wlogical-op"])


def test_a_flag_clang_does_not_know_is_dropped_and_noted():
    flags = ("-x", "c++", "-std=c++17", "-fipa-pta", "-Wformat-overflow=2", "-Werror")
    facts = analyze_one(CompileCommand(str(KETTLE), str(GCC_BUILD), flags))
    assert [d for d in facts.diagnostics if d.severity in ("error", "fatal")] == []
    notes = sorted(d.message for d in facts.diagnostics if d.severity == "note")
    assert notes == [
        "ignored '-Wformat-overflow=2', a flag this clang does not know",
        "ignored '-fipa-pta', a flag this clang does not know",
    ]
    assert sorted(s.name for s in facts.states) == ["kitchen::Boiling", "kitchen::Idle"]


def write_database(folder, flags: list[str]) -> None:
    entry = {
        "directory": str(folder),
        "arguments": ["/usr/bin/g++", *flags, "-c", str(KETTLE), "-o", "kettle.o"],
        "file": str(KETTLE),
    }
    (folder / "compile_commands.json").write_text(json.dumps([entry]))


@pytest.mark.parametrize("name", sorted(FLAG_SETS))
def test_a_real_gcc_build_database_gives_no_error_and_the_whole_machine(name, tmp_path, capsys):
    flags = FLAG_SETS[name]["flags"]
    write_database(tmp_path, flags)
    args = ["-p", str(tmp_path), "--cache-dir", str(tmp_path / "cache")]
    code = cli.main(["check", *args, "--format", "json", "-v", "-o", str(tmp_path / "out.json")])
    err = capsys.readouterr().err
    findings = json.loads((tmp_path / "out.json").read_text())["findings"]
    assert [f for f in findings if f["rule"] == "SC001"] == [], f"{name}: {findings}"
    assert code == cli.EXIT_CLEAN, err
    cli.main(["model", *args])
    model = json.loads(capsys.readouterr().out)
    (machine,) = model["machines"]
    reactions = [(r["state"], r["event"], r["targets"]) for r in machine["reactions"]]
    assert (machine["name"], reactions) == ("kitchen::Kettle", KETTLE_REACTIONS)
    # every flag this clang does not know is named under -v, once
    ignored = sorted(line for line in err.splitlines() if "a flag this clang does not know" in line)
    named = [line.split("'")[1] for line in ignored]
    assert len(named) == len(set(named)) and set(named) <= set(flags)
    if name == "strict-project-warnings":
        assert {"-Wformat-overflow=2", "-Wlogical-op", "-fconcepts-diagnostics-depth=2"} <= set(named)
    if name == "gcc-only-code-generation":
        assert {"-fipa-pta", "-fno-gnu-unique", "-flto-partition=none"} <= set(named)


def test_without_verbose_nothing_is_said_of_ignored_flags(tmp_path, capsys):
    write_database(tmp_path, FLAG_SETS["strict-project-warnings"]["flags"])
    code = cli.main(["check", "-p", str(tmp_path), "--no-cache"])
    out, err = capsys.readouterr()
    assert (code, out, err) == (cli.EXIT_CLEAN, "", "no findings in 1 file\n")


def test_clang_prints_nothing_of_the_flags_it_was_asked_about(tmp_path):
    """libclang prints its warnings on unknown warning options to stderr itself: the
    question about the flags keeps that from the user's terminal."""
    write_database(tmp_path, ["-std=c++17", "-Wformat-overflow=2", "-Wduplicated-cond"])
    done = subprocess.run(
        [sys.executable, "-m", "sclint", "check", "-p", str(tmp_path), "--no-cache"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert (done.returncode, done.stderr) == (0, "no findings in 1 file\n")
