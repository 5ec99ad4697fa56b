"""``sclint path``: the shortest event sequence to a state, its exit codes and its names.

The door's Panel has two regions; Boost's list of innermost states holds Closed before
Quiet, so EvBeep goes to Closed's in-state reaction until Closed is exited (Open takes
its place at the end of the list): Loud needs EvOpen first.  Closed's react() may
return either of two transits, so the way to Locked assumes one of them."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from in_process import run
from models import model_of
from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, EXIT_FINDINGS
from sclint.reporters.path import how_to_get_here
from sclint.simulator import Simulator, route

ROOT = Path(__file__).resolve().parents[2]

DOOR = """\
#include <boost/statechart/custom_reaction.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/in_state_reaction.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/mpl/list.hpp>
namespace sc = boost::statechart;
namespace mpl = boost::mpl;
namespace door {
struct EvOpen : sc::event< EvOpen > {};
struct EvLock : sc::event< EvLock > {};
struct EvBeep : sc::event< EvBeep > {};
struct Panel; struct Closed; struct Open; struct Locked; struct Jammed; struct Quiet; struct Loud;
struct Door : sc::state_machine< Door, Panel > {};
struct Panel : sc::simple_state< Panel, Door, mpl::list< Closed, Quiet > > {};
struct Closed : sc::simple_state< Closed, Panel::orthogonal< 0 > > {
  typedef mpl::list<
    sc::transition< EvOpen, Open >,
    sc::custom_reaction< EvLock >,
    sc::in_state_reaction< EvBeep > > reactions;
  sc::result react( const EvLock & );
};
struct Open : sc::simple_state< Open, Panel::orthogonal< 0 > > {
  typedef sc::transition< EvOpen, Closed > reactions;
};
struct Locked : sc::simple_state< Locked, Panel::orthogonal< 0 > > {};
struct Jammed : sc::simple_state< Jammed, Panel::orthogonal< 0 > > {};
struct Quiet : sc::simple_state< Quiet, Panel::orthogonal< 1 > > {
  typedef sc::transition< EvBeep, Loud > reactions;
};
struct Loud : sc::simple_state< Loud, Panel::orthogonal< 1 > > {};
bool stuck();
sc::result Closed::react( const EvLock & ) {
  if ( stuck() ) return transit< Open >();
  return transit< Locked >();
}
}
"""

#: Right2 is entered by a reaction Boost never gives the event to: Left comes first in
#: its list and takes Ev0, and nothing ever exits Left.
SHADOWED = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/in_state_reaction.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/mpl/list.hpp>
namespace sc = boost::statechart;
namespace mpl = boost::mpl;
struct Ev0 : sc::event< Ev0 > {};
struct Outer; struct Left; struct Right; struct Right2;
struct Pair : sc::state_machine< Pair, Outer > {};
struct Outer : sc::simple_state< Outer, Pair, mpl::list< Left, Right > > {};
struct Left : sc::simple_state< Left, Outer::orthogonal< 0 > > {
  typedef sc::in_state_reaction< Ev0 > reactions;
};
struct Right : sc::simple_state< Right, Outer::orthogonal< 1 > > {
  typedef sc::transition< Ev0, Right2 > reactions;
};
struct Right2 : sc::simple_state< Right2, Outer::orthogonal< 1 > > {};
"""


#: A steady_timer whose duration is the machine's setting, no constant: Brewing's timer
#: sends EvBrewed, which nothing else sends, so Done is reached only by waiting.
BREWER = """\
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/state.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
#include <chrono>
namespace sc = boost::statechart;
namespace brew {
struct EvStart : sc::event< EvStart > {};
struct EvBrewed : sc::event< EvBrewed > {};
struct Idle; struct Brewing; struct Done;
struct Brewer : sc::state_machine< Brewer, Idle > {
  explicit Brewer( boost::asio::io_context & io ) : timer( io ) {}
  boost::asio::steady_timer timer;
  std::chrono::milliseconds strength{ 3000 };
};
struct Idle : sc::simple_state< Idle, Brewer > {
  typedef sc::transition< EvStart, Brewing > reactions;
};
struct Brewing : sc::state< Brewing, Brewer > {
  typedef sc::transition< EvBrewed, Done > reactions;
  Brewing( my_context ctx ) : my_base( ctx ) {
    Brewer & brewer = outermost_context();
    brewer.timer.expires_after( brewer.strength );
    brewer.timer.async_wait( [ &brewer ]( const boost::system::error_code & ec ) {
      if ( !ec ) brewer.process_event( EvBrewed() );
    } );
  }
  ~Brewing() { outermost_context().timer.cancel(); }
};
struct Done : sc::simple_state< Done, Brewer > {};
}
"""


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    folder = tmp_path_factory.mktemp("path")
    (folder / "door.cpp").write_text(DOOR)
    (folder / "pair.cpp").write_text(SHADOWED)
    (folder / "brewer.cpp").write_text(BREWER)
    return folder


def path_of(capsys, *argv):
    code, out, err = run(capsys, "path", "--no-cache", *map(str, argv))
    return code, out, err


def test_the_shortest_sequence_follows_boosts_order_of_regions(sources, capsys):
    code, out, _ = path_of(capsys, sources / "door.cpp", "--to", "Loud", "--format", "json")
    assert code == EXIT_CLEAN
    answer = json.loads(out)
    assert (answer["schema"], answer["machine"], answer["to"]) == ("sclint-path/1", "door::Door", "door::Loud")
    # EvBeep alone goes to Closed: first an event that exits Closed (EvLock, to Locked
    # or Open, comes before EvOpen in the model's order of events)
    assert answer["events"] == ["door::EvLock", "door::EvBeep"]
    assert answer["start"] == ["Panel/Closed", "Panel/Quiet"]
    first, second = answer["steps"]
    assert first["configuration"][0] == "Panel/Quiet"  # the state entered took the end of the list
    assert [d["state"] for d in second["dispatches"]] == ["door::Quiet"]
    assert (
        second["dispatches"][0]["reaction"]["line"]
        == DOOR.splitlines().index("  typedef sc::transition< EvBeep, Loud > reactions;") + 1
    )
    assert second["configuration"][-1] == "Panel/Loud"  # Quiet's place went to the last one
    assert len(first["may"]) == 1 and second["may"] == []


def test_a_step_the_model_cannot_decide_says_what_it_assumed(sources, capsys):
    code, out, _ = path_of(capsys, sources / "door.cpp", "--to", "door::Locked")
    assert code == EXIT_CLEAN
    lines = out.splitlines()
    assert lines[0] == "door::Door: 1 event from initiate() to 'Panel/Locked': EvLock"
    assert re.fullmatch(
        r"     may: the react\(\) of the reaction at .*door\.cpp:20 returns transit< door::Locked >\(\)", lines[3]
    ), lines[3]
    assert lines[4] == "     now: Panel/Quiet, Panel/Locked"  # Boost's order: Locked entered last


def test_from_starts_where_that_state_is_first_active(sources, capsys):
    code, out, _ = path_of(capsys, sources / "door.cpp", "--from", "Open", "--to", "Closed", "--format", "json")
    assert code == EXIT_CLEAN
    answer = json.loads(out)
    assert (answer["from"], len(answer["lead"]), answer["events"]) == ("door::Open", 1, ["door::EvOpen"])
    assert answer["start"] == ["Panel/Quiet", "Panel/Open"]


def test_a_state_nothing_enters_exits_1_with_unreachable_states_reason(sources, capsys):
    code, out, _ = path_of(capsys, sources / "door.cpp", "--to", "Jammed")
    assert code == EXIT_FINDINGS
    assert (
        out
        == "door::Door: no path to 'Panel/Jammed': state 'door::Jammed' cannot be entered: no transition enters it\n"
    )


def test_a_state_only_a_shadowed_reaction_enters_exits_1_saying_what_was_searched(sources, capsys):
    code, out, _ = path_of(capsys, sources / "pair.cpp", "--to", "Right2", "--format", "json")
    assert code == EXIT_FINDINGS
    answer = json.loads(out)
    assert (answer["found"], answer["complete"], answer["events"], answer["steps"]) == (False, True, None, [])
    assert answer["reason"] == (
        "no sequence of the machine's events makes 'Right2' active from initiate() (1 configuration, all there are)"
    )


def test_unknown_and_ambiguous_names_are_usage_errors_naming_the_candidates(sources, capsys):
    code, _, err = path_of(capsys, sources / "door.cpp", "--to", "Lockd")
    assert code == EXIT_FAILURE
    assert (
        err.strip()
        == "sclint: error: no state named 'Lockd' in machine 'door::Door' (did you mean: door::Locked, door::Loud)"
    )
    code, _, err = path_of(capsys, ROOT / "fixtures/document/two_machines.cpp", "--to", "globalState")
    assert code == EXIT_FAILURE
    assert err.strip() == (
        "sclint: error: state 'globalState' is ambiguous in the machines: "
        "'first::globalState' (first::MyStateMachine), 'second::globalState' (second::MyStateMachine2); "
        "name one of them in full or use --machine"
    )
    code, _, _ = path_of(capsys, ROOT / "fixtures/document/two_machines.cpp", "--to", "first::globalState")
    assert code == EXIT_CLEAN


def test_the_readme_example_runs_as_written(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    section = (ROOT / "README.md").read_text().split("## Paths to a state\n", 1)[1].split("\n## ", 1)[0]
    block = section.split("```\n$ ", 1)[1].split("```", 1)[0]
    command, expected = block.split("\n", 1)
    code, out, _ = run(capsys, *command.split()[1:], "--no-cache")
    assert code == EXIT_CLEAN
    assert out == expected


def test_a_timer_step_waits_for_its_expiry(capsys):
    """The clean dial's EvTimeout comes only from its states' timers: Idle after Online
    is a wait for Online's idle limit, said with its duration."""
    code, out, _ = path_of(
        capsys,
        ROOT / "fixtures/rules/stale-timeout/clean.cpp",
        "--machine",
        "dial::Modem",
        "--from",
        "Online",
        "--to",
        "Idle",
    )
    assert code == EXIT_CLEAN
    lines = out.splitlines()
    assert lines[0] == (
        "dial::Modem: 1 step from 'Online' (first active after initiate(), then EvDial, EvConnected) "
        "to 'Idle': wait 1 s"
    )
    assert lines[2].startswith(
        "  1. wait 1 s (the timer 'dial::Modem::idle' armed in 'Online' delivers EvTimeout): "
        "sc::transition< EvTimeout, Idle > of 'Online' ("
    ), lines[2]
    assert lines[3] == "     now: Idle"


def test_a_timer_without_a_constant_duration_is_a_wait_for_timeout(sources, capsys):
    code, out, _ = path_of(capsys, sources / "brewer.cpp", "--to", "Done", "--format", "json")
    assert code == EXIT_CLEAN
    answer = json.loads(out)
    assert answer["events"] == ["brew::EvStart", "brew::EvBrewed"]
    start, wait = answer["steps"]
    assert start["wait"] is None
    assert {k: v for k, v in wait["wait"].items() if k != "armed_at"} == {
        "shown": "wait for timeout",
        "timer": "brew::Brewer::timer",
        "state": "brew::Brewing",
        "duration_ns": None,
    }
    assert (
        wait["wait"]["armed_at"]["line"]
        == BREWER.splitlines().index(
            "    brewer.timer.async_wait( [ &brewer ]( const boost::system::error_code & ec ) {"
        )
        + 1
    )
    assert [(d["event"], d["origin"], d["state"]) for d in wait["dispatches"]] == [
        ("brew::EvBrewed", "timer", "brew::Brewing")
    ]


def test_the_one_line_way_says_the_wait_too(sources):
    """What a hover and the report say of the way to a state (reporters.path's one line)."""
    model = model_of(sources / "brewer.cpp")
    [machine] = model.machines.values()
    done = next(usr for usr, state in machine.states.items() if state.name == "brew::Done")
    found = route(Simulator(model, machine), done)
    assert how_to_get_here(model, machine, found) == "initiate(), then EvStart, wait for timeout"
