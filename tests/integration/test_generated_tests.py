"""``sclint tests``: the C++ tests it writes compile with g++ against the real Boost (and
GoogleTest, Boost.Test or nothing), link with the project's other sources, and pass on
the machines they were made from; on a copy whose code changed one transition's target
they fail, naming the step.

Each case generates and compiles one test (the cases spread over pytest's workers); the
GoogleTest ones read Boost.Statechart and GoogleTest from one precompiled header.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from in_process import run
from paths import BOOST_EXAMPLES, FACTS_CACHE, FIXTURES, ROOT
from renderers import shared_between_workers
from sclint.cli import EXIT_CLEAN

pytestmark = pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")

FLAGS = ["-std=c++17", "-O0", "-w"]
LINK = {"gtest": ["-lgtest", "-lgtest_main", "-pthread"], "boost": [], "plain": []}
#: What the GoogleTest tests read precompiled: what every generated test includes first.
PREFIX = [
    "initializer_list",
    "string",
    "type_traits",
    "cstdio",
    "gtest/gtest.h",
    *(f"boost/statechart/{name}.hpp" for name in ("event", "state_machine", "simple_state", "state", "transition")),
    "boost/statechart/custom_reaction.hpp",
    "boost/mpl/list.hpp",
    "iostream",
]
#: two_machines' machines each need their peer before initiate(), as its main() gives them.
PEERS = """\
namespace sclint_tour
{
  inline void set_up( ::first::MyStateMachine & machine )
  {
    static ::second::MyStateMachine2 peer;
    machine.peer = &peer;
  }

  inline void set_up( ::second::MyStateMachine2 & machine )
  {
    static ::first::MyStateMachine peer;
    machine.peer = &peer;
  }
}
"""


@dataclass
class Case:
    sources: list[Path]  # what sclint reads
    framework: str
    linked: list[Path] = field(default_factory=list)  # the project's sources the test links with
    set_up: str | None = None  # a set-up header's text (-DSCLINT_TOUR_SET_UP)


CAMERA = BOOST_EXAMPLES / "Camera"
CASES = {
    "Camera": Case(
        [CAMERA / name for name in ("Camera.cpp", "Configuring.cpp", "Main.cpp", "Shooting.cpp")],
        "gtest",
        # Shooting.cpp defines states: the test includes it, so it is not linked again
        linked=[CAMERA / "Camera.cpp", CAMERA / "Configuring.cpp"],
    ),
    "StopWatch": Case([BOOST_EXAMPLES / "StopWatch" / "StopWatch.cpp"], "boost"),
    "Keyboard": Case([BOOST_EXAMPLES / "Keyboard" / "Keyboard.cpp"], "plain"),
    **{
        f"document/{name}": Case([FIXTURES / "document" / f"{name}.cpp"], "gtest")
        # traffic_light: the README's example (test_the_readme_example_runs_as_written)
        for name in ("competition", "keyboard", "line_follower", "motion_new", "motion_old")
    },
    "document/two_machines": Case([FIXTURES / "document" / "two_machines.cpp"], "gtest", set_up=PEERS),
}


@pytest.fixture(scope="session")
def prefix(tmp_path_factory) -> Path:
    """PREFIX's include lines, precompiled once a run beside them."""
    with shared_between_workers(tmp_path_factory, "generated-tests-prefix") as (folder, made):
        header = folder / "prefix.hpp"
        if not made:
            header.write_text("".join(f"#include <{name}>\n" for name in PREFIX))
            command = ["g++", *FLAGS, "-x", "c++-header", str(header), "-o", f"{header}.gch"]
            subprocess.run(command, check=True, capture_output=True)
    return header


def generate(capsys, case: Case, output: Path) -> str:
    argv = ["tests", *map(str, case.sources), "--framework", case.framework, "-o", str(output)]
    code, _, err = run(capsys, *argv, "--cache-dir", str(FACTS_CACHE))
    assert code == EXIT_CLEAN, err
    return output.read_text()


def build_and_run(case: Case, test: Path, prefix: Path) -> subprocess.CompletedProcess:
    command = ["g++", *FLAGS]
    if case.framework == "gtest":  # the project's sources linked read it too: it holds nothing of theirs
        command += ["-include", str(prefix)]
    if case.set_up is not None:
        header = test.parent / "set_up.hpp"
        header.write_text(case.set_up)
        command.append(f'-DSCLINT_TOUR_SET_UP="{header}"')
    program = test.with_suffix("")
    command += [str(test), *map(str, case.linked), *LINK[case.framework], "-o", str(program)]
    built = subprocess.run(command, capture_output=True, text=True)
    assert built.returncode == 0, built.stderr[-4000:]
    return subprocess.run([str(program)], capture_output=True, text=True, timeout=60)


#: Boost.Test's header-only variant, and Camera's two linked sources: the longest compiles.
SLOW = {"StopWatch", "Camera"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=[pytest.mark.slow] if n in SLOW else []) for n in CASES])
def test_the_generated_test_passes(name, capsys, tmp_path, prefix, in_root):
    case = CASES[name]
    if not all(source.exists() for source in case.sources):
        pytest.skip("libboost1.74-doc is not installed")
    text = generate(capsys, case, tmp_path / "tour_test.cpp")
    assert "state_cast< const" in text
    ran = build_and_run(case, tmp_path / "tour_test.cpp", prefix)
    assert ran.returncode == 0, ran.stdout[-3000:] + ran.stderr[-3000:]
    if case.framework == "gtest":
        assert re.search(r"\[  PASSED  \] \d+ tests?\.", ran.stdout), ran.stdout
        assert "SKIPPED" not in ran.stdout  # no "may" step of these goes where the tour did not assume
    elif case.framework == "plain":
        assert re.search(r"^0 of \d+ sequences failed$", ran.stdout, re.M), ran.stdout


def test_a_changed_target_fails_naming_the_step(capsys, tmp_path, prefix):
    """The tour is made from the keyboard as it is; then CapsLockOff's transition is made
    to go back to CapsLockOff: the step that sends EvCapsLockPressed there fails."""
    source = tmp_path / "keyboard.cpp"
    shutil.copy(FIXTURES / "document" / "keyboard.cpp", source)
    case = Case([source], "gtest")
    test = tmp_path / "tour_test.cpp"
    generate(capsys, case, test)
    code = source.read_text()
    planted = "sc::transition< EvCapsLockPressed, CapsLockOn >"
    assert code.count(planted) == 1
    source.write_text(code.replace(planted, "sc::transition< EvCapsLockPressed, CapsLockOff >"))
    ran = build_and_run(case, test, prefix)
    assert ran.returncode != 0
    assert re.search(
        r"Keyboard tour 1, step \d+: EvCapsLockPressed \(sc::transition< EvCapsLockPressed, CapsLockOn > of "
        r"'Active/CapsLockOff', .*keyboard\.cpp:\d+\): the active states are Active/CapsLockOff, .*expected "
        r"Active/CapsLockOn",
        ran.stdout,
    ), ran.stdout


#: A machine whose event needs an argument: sclint does not guess it.
KEYED = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
struct EvKey : sc::event< EvKey >
{
  explicit EvKey( char pressed ) : pressed( pressed ) {}
  char pressed;
};
struct Waiting;
struct Typing;
struct Pad : sc::state_machine< Pad, Waiting > {};
struct Waiting : sc::simple_state< Waiting, Pad >
{
  typedef sc::transition< EvKey, Typing > reactions;
};
struct Typing : sc::simple_state< Typing, Pad > {};
int main()
{
  Pad pad;
  pad.initiate();
  pad.process_event( EvKey( 'a' ) );
}
"""


def test_an_event_that_cannot_be_default_constructed_stops_the_compile_until_it_is_made(capsys, tmp_path, prefix):
    source = tmp_path / "pad.cpp"
    source.write_text(KEYED)
    test = tmp_path / "tour_test.cpp"
    text = generate(capsys, Case([source], "gtest"), test)
    check = ["g++", *FLAGS, "-include", str(prefix), "-fsyntax-only", str(test)]
    stopped = subprocess.run(check, capture_output=True, text=True)
    assert stopped.returncode != 0
    errors = [line for line in stopped.stderr.splitlines() if "error" in line]
    assert len(errors) == 1, stopped.stderr  # the static_assert alone, naming the event and where to make it
    assert (
        "sclint tests: EvKey cannot be default-constructed: write how to make one in sclint_tour::event_EvKey()"
        in (errors[0])
    )
    # filled in as the comment says: the static_assert deleted, the event made
    placeholder = re.search(r"  static_assert\( std::is_default_constructible< ::EvKey >.*?\);\n", text, re.S)
    assert placeholder is not None
    filled = text.replace(placeholder.group(0), "").replace(
        "return made< ::EvKey >( std::is_default_constructible< ::EvKey >() );", "return ::EvKey( 'a' );"
    )
    test.write_text(filled)
    made = subprocess.run(check, capture_output=True, text=True)
    assert made.returncode == 0, made.stderr[-3000:]


def test_the_readme_example_runs_as_written(tmp_path, prefix):
    """The README's commands, run in a copy of the repository's fixtures."""
    section = (ROOT / "README.md").read_text().split("## Tests that take every transition\n", 1)[1]
    block = section.split("```sh\n", 1)[1].split("```", 1)[0]
    commands = [line for line in block.splitlines() if line.strip()]
    shutil.copytree(FIXTURES / "document", tmp_path / "fixtures" / "document")
    venv_bin = Path(ROOT / ".venv" / "bin")
    for command in commands:
        words = command.split()
        if words[0] == "sclint":
            words[0] = str(venv_bin / "sclint")
            words += ["--cache-dir", str(FACTS_CACHE)]
        done = subprocess.run(words, cwd=tmp_path, capture_output=True, text=True)
        assert done.returncode == 0, f"{command}: {done.stdout[-2000:]}{done.stderr[-2000:]}"
    assert "[  PASSED  ]" in done.stdout
