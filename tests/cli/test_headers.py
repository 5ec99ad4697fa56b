"""Header files: parsed as headers when passed alone without a database, and their
findings reported once however many translation units include them."""

from __future__ import annotations

import pytest

from models import model_of
from paths import FACTS_CACHE, FIXTURES
from sclint import cli
from sclint.analyzer import HEADER_SUFFIXES, Request, plan

OUT_OF_LINE = FIXTURES / "constructs" / "custom_reaction_out_of_line"  # machine.hpp, included by a.cpp and b.cpp
#: A machine with an unreachable state and a clang error, in a header two sources include.
HEADER = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
struct EvGo : sc::event< EvGo > {};
struct Idle;
struct Lamp : sc::state_machine< Lamp, Idle > {};
struct Idle : sc::simple_state< Idle, Lamp > { typedef sc::transition< EvGo, Idle > reactions; };
struct Lost : sc::simple_state< Lost, Lamp > { typedef sc::transition< EvGo, Idle > reactions; };
static_assert( sizeof( Lamp ) == 0, "seen by every unit" );
"""
SOURCE = '#include "lamp.hpp"\nvoid {name}() {{ Lamp lamp; lamp.initiate(); lamp.process_event( EvGo() ); }}\n'


@pytest.mark.parametrize("suffix", HEADER_SUFFIXES)
def test_without_a_database_a_header_is_parsed_as_a_header(tmp_path, suffix):
    header = tmp_path / f"lamp{suffix}"
    header.write_text("")
    [command] = plan(Request(paths=[str(header)]))
    assert command.args[:2] == ("-x", "c++-header")


def test_a_header_alone_gives_its_machine_through_the_sources_that_include_it(in_root):
    model = model_of(OUT_OF_LINE / "machine.hpp")
    assert [m.name for m in model.machines.values()] == ["ool::Link"]
    assert model.files == [f"fixtures/constructs/custom_reaction_out_of_line/{name}.cpp" for name in "ab"]


def test_findings_in_a_header_are_reported_once_for_all_including_units(tmp_path, monkeypatch, capsys):
    (tmp_path / "lamp.hpp").write_text(HEADER)
    (tmp_path / "a.cpp").write_text(SOURCE.format(name="a"))
    (tmp_path / "b.cpp").write_text(SOURCE.format(name="b"))
    monkeypatch.chdir(tmp_path)
    code = cli.main(["check", "--cache-dir", str(FACTS_CACHE), "a.cpp", "b.cpp"])
    out, err = capsys.readouterr()
    assert code == cli.EXIT_FINDINGS
    assert [line.split(": ", 1)[0] + " " + line.rsplit("[", 1)[1] for line in out.splitlines()] == [
        "lamp.hpp:10:8 SC101 unreachable-state]",
        "lamp.hpp:11:16 SC001 clang-diagnostic]",
    ]
    assert err == "1 error, 1 warning in 2 files\n"


#: A header that is not self-contained (std::cout, which only its source includes), with a
#: duplicate reaction; the react() it declares is defined in the source beside it.
LAMP_HEADER = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/mpl/list.hpp>
namespace sc = boost::statechart;
namespace mpl = boost::mpl;
struct EvFlip : sc::event< EvFlip > {};
struct EvCheck : sc::event< EvCheck > {};
struct Off;
struct Lamp : sc::state_machine< Lamp, Off > {};
struct Off : sc::simple_state< Off, Lamp > {
  typedef mpl::list< sc::transition< EvFlip, Off >, sc::transition< EvFlip, Off >,
                     sc::custom_reaction< EvCheck > > reactions;
  sc::result react( const EvCheck & );
  void log() const { std::cout << "off\\n"; }
};
"""
LAMP_SOURCE = """\
#include <iostream>
#include "lamp/lamp.hpp"
sc::result Off::react( const EvCheck & ) { return discard_event(); }
int main() { Lamp lamp; lamp.initiate(); lamp.process_event( EvFlip() ); lamp.process_event( EvCheck() ); }
"""


@pytest.mark.parametrize("git", [True, False], ids=["in a git work tree", "in a plain folder"])
def test_without_a_database_a_header_is_analysed_through_the_sources_including_it(tmp_path, monkeypatch, capsys, git):
    """Parsed alone, the header gave a clang error (std::cout), notes that its events are
    never posted and no word of the duplicate, as its react() was in no analysed file."""
    (tmp_path / "include" / "lamp").mkdir(parents=True)
    (tmp_path / "include" / "lamp" / "lamp.hpp").write_text(LAMP_HEADER)
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "lamp.cpp").write_text(LAMP_SOURCE)
    (tmp_path / "src" / "other.cpp").write_text("int other() { return 0; }\n")  # includes nothing: not parsed
    if git:
        (tmp_path / ".git").mkdir()
    root = tmp_path if git else tmp_path / "include" / "lamp"
    monkeypatch.chdir(tmp_path)
    code = cli.main(["check", "--cache-dir", str(FACTS_CACHE), "include/lamp/lamp.hpp"])
    out, err = capsys.readouterr()
    if not git:  # the tree is the header's folder, where no source is: parsed alone as before
        assert "no compile database" not in err and "SC001" in out
        return
    assert root == tmp_path
    assert code == cli.EXIT_FINDINGS
    assert [line.split(": ", 1)[0] + " " + line.rsplit("[", 1)[1] for line in out.splitlines() if "[" in line] == [
        "include/lamp/lamp.hpp:14:57 SC201 duplicate-reaction]",
    ]
    assert err.splitlines() == [
        "sclint: note: include/lamp/lamp.hpp: no compile database, so analysed through the sources "
        "that include it with -I include: src/lamp.cpp",
        "1 warning in 1 file",
    ]
