"""The recorder, sclint/trace.hpp, on the real Boost: recorder/scenarios.cpp drives
synchronous and asynchronous machines through it; each build (g++ and clang++, every
C++ standard from 11 to 20, -Wall -Wextra -Werror, under AddressSanitizer and
UndefinedBehaviorSanitizer) must write exactly the records below, which the reader
(sclint.recording) reads back; ``make test`` runs two of those builds and compiles the
others for their warnings, ``make soak`` runs them all.  The same program switched off (SCLINT_TRACE_OFF, built
with -O2 for the optimizer's warnings) records nothing; under ThreadSanitizer, two
machines on two threads share one stream.  One program a build, each a test of its
own, so that pytest-xdist builds them side by side; bench/RESULTS.md gives what they
cost."""

from __future__ import annotations

import itertools
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from models import model_of
from paths import ROOT
from sclint.recording import INCLUDE_FOLDER, Record, read_records
from soak import SOAK

SCENARIOS = Path(__file__).parent / "recorder" / "scenarios.cpp"
COMPILERS = ("g++", "clang++")
STANDARDS = ("c++11", "c++14", "c++17", "c++20")
#: How often the first player returns the ball in the default run (the second once more).
RETURNS = 3
WARNINGS = ["-Wall", "-Wextra", "-Werror"]
#: Unoptimized, without debug information: the cheapest build (bench/RESULTS.md), and a sanitizer's report
#: still names the functions.
SANITIZERS = ["-O0", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]
BUILD = ["-pthread", f"-I{INCLUDE_FOLDER}"]
LINK = ["-lboost_thread"]

needs_compilers = pytest.mark.skipif(
    not all(map(shutil.which, COMPILERS)), reason="the recorder's tests need g++ and clang++ (Debian's g++, clang)"
)


def built(compiler: str, folder: Path, *flags: str) -> Path:
    program = folder / "scenarios"
    command = [compiler, *flags, *BUILD, str(SCENARIOS), "-o", str(program), *LINK]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode == 0, f"{' '.join(command)}:\n{done.stderr[-4000:]}"
    return program


def run(program: Path, folder: Path, returns: int = RETURNS) -> dict[str, list[Record]]:
    """Each scenario's records, by scenario name (recordings.sctrace in folder)."""
    out = folder / "recordings"
    out.mkdir()
    done = subprocess.run([str(program), str(out), str(returns)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-4000:]
    assert done.stderr == "", done.stderr[-4000:]  # a sanitizer's report, even a recovered one
    return {path.stem: list(read_records(path)) for path in sorted(out.glob("*.sctrace"))}


def steps(records: list[Record]) -> list[tuple]:
    """What a test asserts of each record: no time, no instance number."""
    return [(r.kind, r.event, r.result, r.exception, r.states) for r in records]


def chart(*leaves: str) -> tuple:
    return tuple(("rec::Chart::Active", f"rec::Chart::{leaf}") for leaf in leaves)


IDLE = (("rec::Chart::Idle",),)
#: The chart of scenarios.cpp, its queue folded into each call's record (Boost's translator).
FOLDED = [
    ("start", None, None, False, ()),
    ("event", "rec::EvStart", None, False, ()),
    ("initiate", None, None, False, IDLE),
    ("event", "rec::EvLater", None, False, IDLE),
    # Idle's exit released the deferred EvLater, which nobody takes in Active
    ("event", "rec::EvStart", None, False, chart("Left", "Right")),
    # LeftDone posted EvLater, which took the machine back to Left within the call; Left's
    # place in Boost's list went to Right, and the state entered after it was appended
    ("event", "rec::EvFlip", None, False, chart("Right", "Left")),
    ("event", "rec::EvStop", None, False, IDLE),
    ("terminate", None, None, False, ()),
    ("event", "rec::EvStop", None, False, ()),
    ("initiate", None, None, False, IDLE),
    ("event", "rec::EvStart", None, False, chart("Left", "Right")),
    ("event", "rec::EvFail", None, True, ()),
]
#: The same chart and calls with sclint::trace::translator: each event from the queue has
#: its own record, and every event its result.
QUEUED = [
    ("start", None, None, False, ()),
    ("event", "rec::EvStart", "unconsumed", False, ()),
    ("initiate", None, None, False, IDLE),
    ("event", "rec::EvLater", "deferred", False, IDLE),
    ("event", "rec::EvStart", "consumed", False, chart("Left", "Right")),
    ("queued", "rec::EvLater", "unconsumed", False, chart("Left", "Right")),
    ("event", "rec::EvFlip", "consumed", False, chart("Right", "LeftDone")),
    ("queued", "rec::EvLater", "consumed", False, chart("Right", "Left")),
    ("event", "rec::EvStop", "consumed", False, IDLE),
    ("terminate", None, None, False, ()),
    ("event", "rec::EvStop", "unconsumed", False, ()),
    ("initiate", None, None, False, IDLE),
    ("event", "rec::EvStart", "consumed", False, chart("Left", "Right")),
    ("event", "rec::EvFail", None, True, ()),
]
BOOT = (("rec::Ready", "rec::Boot"),)
#: A machine whose initial state posts an event, with Boost's exception_translator inside
#: sclint's: a first failure is handled by a transition, a second one is not.
POSTER = [
    ("start", None, None, False, ()),
    ("initiate", None, None, False, BOOT),
    ("queued", "rec::EvFlip", "unconsumed", False, BOOT),
    ("event", "rec::EvFail", "consumed", False, (("rec::Recovered",),)),
    ("event", "rec::EvFail", None, True, ()),
    ("initiate", None, None, False, BOOT),
    ("queued", "rec::EvFlip", "unconsumed", False, BOOT),
    ("event", "rec::EvStop", "consumed", False, ()),
]


def players(returns: int) -> list[list[tuple]]:
    """The two asynchronous players' records: the first returns the ball `returns` times
    and stops at the next ball, posting itself EvStop; the second gets EvStop from it."""
    waiting = (("rec::Waiting",),)
    done = (("rec::Done",),)
    begin = [("start", None, None, False, ()), ("initiate", None, None, False, waiting)]
    ball = ("event", "rec::EvBall", "consumed", False, waiting)
    first = [*begin, *[ball] * (returns + 1), ("queued", "rec::EvStop", "consumed", False, done)]
    second = [*begin, *[ball] * returns, ("event", "rec::EvStop", "consumed", False, done)]
    return [first, second]


def by_instance(records: list[Record]) -> list[list[Record]]:
    """One instance's records each, the longest first (the instances' numbers depend on
    which scheduler's thread created its machine first)."""
    instances = sorted({r.instance for r in records})
    return sorted(([r for r in records if r.instance == i] for i in instances), key=len, reverse=True)


EVERY_BUILD = list(itertools.product(COMPILERS, STANDARDS))
#: Built and run under the sanitizers in ``make test``: each compiler once, the oldest and
#: the newest standard; the other builds are compiled there for their warnings only
#: (-fsyntax-only, a fraction of a build), and ``make soak`` builds and runs them all.
RUN_BUILDS = EVERY_BUILD if SOAK else [("g++", "c++11"), ("clang++", "c++20")]
CHECKED_BUILDS = [build for build in EVERY_BUILD if build not in RUN_BUILDS]


@needs_compilers
@pytest.mark.parametrize("compiler, standard", RUN_BUILDS, ids=[f"{c}-{s}" for c, s in RUN_BUILDS])
def test_each_build_records_every_scenario_under_the_sanitizers(tmp_path, compiler, standard):
    program = built(compiler, tmp_path, f"-std={standard}", *WARNINGS, *SANITIZERS)
    recordings = run(program, tmp_path)
    assert steps(recordings["folded"]) == FOLDED
    assert steps(recordings["queued"]) == QUEUED
    assert steps(recordings["poster"]) == POSTER
    assert [steps(one) for one in by_instance(recordings["players"])] == players(RETURNS)
    assert {r.machine for r in recordings["folded"] + recordings["queued"]} == {"rec::Chart::Machine"}
    assert {r.queue for r in recordings["folded"]} == {"folded"}
    assert {r.machine for r in recordings["poster"]} == {"rec::Poster"}
    # instances are numbered as the recorders are created, one stamp after another
    assert [recordings[name][0].instance for name in ("folded", "queued", "poster")] == [1, 2, 3]
    stamps = [r.time_ns for r in recordings["folded"]]
    assert stamps == sorted(stamps) and stamps[0] > 1_500_000_000 * 10**9  # since 1970, in ns


@needs_compilers
@pytest.mark.skipif(not CHECKED_BUILDS, reason="make soak builds and runs every standard")
@pytest.mark.parametrize("compiler, standard", CHECKED_BUILDS, ids=[f"{c}-{s}" for c, s in CHECKED_BUILDS])
def test_every_other_standard_compiles_warning_free(compiler, standard):
    command = [compiler, f"-std={standard}", *WARNINGS, "-fsyntax-only", *BUILD, str(SCENARIOS)]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode == 0 and done.stderr == "", f"{' '.join(command)}:\n{done.stderr[-4000:]}"


@needs_compilers
@pytest.mark.parametrize("compiler, standard", [("g++", "c++11"), ("clang++", "c++20")] if SOAK else [("g++", "c++11")])
def test_switched_off_it_records_nothing_and_the_machines_run_as_before(tmp_path, compiler, standard):
    program = built(compiler, tmp_path, f"-std={standard}", "-DSCLINT_TRACE_OFF", "-O2", *WARNINGS)
    recordings = run(program, tmp_path)
    assert recordings == {"folded": [], "queued": [], "players": [], "poster": []}


@needs_compilers
def test_two_threads_write_whole_records_to_one_stream_under_the_thread_sanitizer(tmp_path):
    """Two players on two schedulers, each on its thread, 400 balls: ThreadSanitizer sees
    no race, every line is a whole record, and each instance's are all there, in order."""
    program = built("clang++", tmp_path, "-std=c++17", "-O1", "-fsanitize=thread", *WARNINGS)
    recordings = run(program, tmp_path, returns=200)
    assert [steps(one) for one in by_instance(recordings["players"])] == players(200)
    lines = [r.line for r in recordings["players"]]
    instances = [r.instance for r in recordings["players"]]
    assert lines == list(range(1, len(lines) + 1))
    assert any(a != b for a, b in itertools.pairwise(instances[2:-2])), "the threads never interleaved"


def test_every_name_recorded_is_a_name_of_the_model():
    """The names the scenarios assert are the model's: machines, states (the model lists
    the states in a class template's orthogonal regions as unplaced, by the same names),
    events; so a recording can be checked against `sclint model`'s output."""
    model = model_of(SCENARIOS, extra=(f"-I{INCLUDE_FOLDER}",))
    machines = model.machines.values()
    names = {m.name for m in machines} | {s.name for m in machines for s in m.states.values()}
    names |= {u.name for u in model.unplaced} | {e.name for e in model.events.values()}
    expected = [FOLDED, QUEUED, POSTER, *players(1)]
    recorded = {"rec::Chart::Machine", "rec::Poster", "rec::Player"}
    for _kind, event, _result, _exception, states in itertools.chain.from_iterable(expected):
        recorded |= {event} if event else set()
        recorded |= {name for path in states for name in path}
    assert recorded - names == set()


README_SECTION = re.search(r"^## What a run did\n(.*?)^## ", (ROOT / "README.md").read_text(), re.M | re.S).group(1)
#: A machine for the README's lines to record: Machine, its event EvStartStop.
README_MACHINE = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
#include <fstream>

namespace sc = boost::statechart;

struct EvStartStop : sc::event< EvStartStop > {};
struct Stopped;
struct Running;
struct Machine : sc::state_machine< Machine, Stopped > {};
struct Stopped : sc::simple_state< Stopped, Machine > { typedef sc::transition< EvStartStop, Running > reactions; };
struct Running : sc::simple_state< Running, Machine > { typedef sc::transition< EvStartStop, Stopped > reactions; };
"""


@needs_compilers
def test_the_readme_lines_record_a_run_and_check_it(tmp_path):
    """The README's C++ lines (its #include at the top, the others in main()) compiled by
    the README's command line, which finds the header through the installed package; then
    its `sclint trace` lines on the recording, and its example of an unexplained step:
    the source changed after the run."""
    [cpp] = re.findall(r"^```cpp\n(.*?)^```", README_SECTION, re.M | re.S)
    [compile_line, trace_lines] = re.findall(r"^```sh\n(.*?)\n```", README_SECTION, re.M | re.S)
    [example] = re.findall(r"^```text\n(.*?)\n```", README_SECTION, re.M | re.S)
    lines = cpp.splitlines()
    top = [line for line in lines if line.startswith("#")]
    body = [line for line in lines if not line.startswith("#")]
    program = "\n".join([README_MACHINE, *top, "int main()", "{", "  Machine machine;", *body, "}", ""])
    (tmp_path / "record.cpp").write_text(program)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(compile_line, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, f"{compile_line}:\n{done.stderr}"
    subprocess.run(["g++", "record.o", "-o", "record"], cwd=tmp_path, check=True)
    subprocess.run(["./record"], cwd=tmp_path, check=True)
    assert steps(list(read_records(tmp_path / "run.sctrace"))) == [
        ("start", None, None, False, ()),
        ("initiate", None, None, False, (("Stopped",),)),
        ("event", "EvStartStop", None, False, (("Running",),)),
    ]
    env["SCLINT_CACHE_DIR"] = str(tmp_path / "cache")
    for command in trace_lines.splitlines():
        done = subprocess.run(command, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True)
        assert done.returncode == 0, f"{command}:\n{done.stderr}"
    changed = program.replace("sc::transition< EvStartStop, Running >", "sc::transition< EvStartStop, Stopped >")
    (tmp_path / "record.cpp").write_text(changed)
    check = trace_lines.splitlines()[0]
    done = subprocess.run(check, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert (done.returncode, done.stdout) == (1, example + "\n"), done.stderr


@needs_compilers
def test_the_format_documents_example_is_a_recording_of_the_bundled_traffic_light(tmp_path):
    """docs/trace-format.md's example is what recording fixtures/document/traffic_light.cpp
    gives (its own main() renamed away), and reads back as written."""
    text = (ROOT / "docs" / "trace-format.md").read_text()
    [example] = re.findall(r"^```json\n(.*?)^```", text, re.M | re.S)
    (tmp_path / "example.sctrace").write_text(example)
    program = tmp_path / "light.cpp"
    program.write_text(
        "#define main traffic_light_main\n"
        f'#include "{ROOT / "fixtures" / "document" / "traffic_light.cpp"}"\n'
        "#undef main\n"
        "#include <sclint/trace.hpp>\n#include <fstream>\n"
        'int main()\n{\n  synchronous light;\n  std::ofstream out( "run.sctrace" );\n'
        "  sclint::trace::recorder< synchronous > rec( light, out );\n"
        "  rec.initiate();\n  rec.process_event( evStartStop() );\n}\n"
    )
    subprocess.run(["g++", "-std=c++11", *BUILD, str(program), "-o", str(tmp_path / "light")], check=True)
    subprocess.run([str(tmp_path / "light")], cwd=tmp_path, check=True, capture_output=True)
    recorded = list(read_records(tmp_path / "run.sctrace"))
    assert steps(list(read_records(tmp_path / "example.sctrace"))) == steps(recorded)
    assert [r.machine for r in recorded] == ["synchronous"] * 3


@needs_compilers
def test_an_asynchronous_machine_given_to_the_synchronous_recorder_is_refused_in_one_sentence(tmp_path):
    source = tmp_path / "misuse.cpp"
    source.write_text(
        "#define BOOST_BIND_GLOBAL_PLACEHOLDERS\n"
        "#include <sclint/trace.hpp>\n"
        "#include <boost/statechart/asynchronous_state_machine.hpp>\n"
        "#include <boost/statechart/simple_state.hpp>\n"
        "#include <iostream>\n"
        "namespace sc = boost::statechart;\n"
        "struct Idle;\n"
        "struct Player : sc::asynchronous_state_machine< Player, Idle > { Player( my_context c ) : my_base( c ) {} };\n"
        "struct Idle : sc::simple_state< Idle, Player > {};\n"
        "void record( Player & player ) { sclint::trace::recorder< Player > rec( player, std::cout ); }\n"
    )
    done = subprocess.run(["g++", "-std=c++11", "-fsyntax-only", *BUILD, str(source)], capture_output=True, text=True)
    assert done.returncode != 0
    [error] = [line for line in done.stderr.splitlines() if "error:" in line]
    assert error.endswith(
        "static assertion failed: sclint::trace::recorder records a state_machine; an asynchronous_state_machine"
        " is recorded by creating it as sclint::trace::recorded< Machine > (docs/trace-format.md)"
    )
