"""Header files: parsed as headers when passed alone without a database, and their
findings reported once however many translation units include them."""

from __future__ import annotations

import json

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


def database_project(tmp_path):
    """lamp.hpp with its source in the compile database, and two headers it never reaches:
    a copy with a broken include (in no file's includes) and one a loose tool includes."""
    (tmp_path / "lamp.hpp").write_text(HEADER.replace("static_assert", "// static_assert"))
    (tmp_path / "a.cpp").write_text(SOURCE.format(name="a"))
    (tmp_path / "extra").mkdir()
    (tmp_path / "extra" / "lamp2.hpp").write_text('#include "no_such_timer.hpp"\n' + HEADER)
    (tmp_path / "tools").mkdir()
    (tmp_path / "tools" / "probe.hpp").write_text(HEADER.replace("Lamp", "Probe"))
    (tmp_path / "tools" / "probe.cpp").write_text('#include "probe.hpp"\nint main() { Probe probe; }\n')
    entry = {"directory": str(tmp_path), "file": "a.cpp", "arguments": ["c++", "-c", "a.cpp"]}
    (tmp_path / "compile_commands.json").write_text(json.dumps([entry]))
    (tmp_path / ".git").mkdir()  # the tree whose sources may include a header


def test_a_named_header_no_database_unit_includes_is_analysed_and_said_so(tmp_path, monkeypatch, capsys):
    """It was skipped: `no findings`, exit 0, the clang error of a broken copy lost."""
    database_project(tmp_path)
    monkeypatch.chdir(tmp_path)
    code = cli.main(["check", "--no-cache", "extra/lamp2.hpp", "tools/probe.hpp", "lamp.hpp"])
    out, err = capsys.readouterr()
    assert code == cli.EXIT_FINDINGS
    found = [line.split(": ", 1)[0] + " " + line.rsplit("[", 1)[1] for line in out.splitlines() if "[" in line]
    assert "extra/lamp2.hpp:1:10 SC001 clang-diagnostic]" in found
    assert "tools/probe.hpp:10:8 SC101 unreachable-state]" in found
    assert "lamp.hpp:10:8 SC101 unreachable-state]" in found
    assert err.splitlines()[:2] == [
        "sclint: note: extra/lamp2.hpp: no translation unit of the compile database includes it, so analysed alone",
        "sclint: note: tools/probe.hpp: no translation unit of the compile database includes it, "
        "so analysed through the sources that include it: tools/probe.cpp",
    ]
    assert "no_such_timer.hpp' file not found; pass -p BUILD_DIR" in out  # its flags were not the database's


def test_a_header_the_database_reaches_gives_no_note(tmp_path, monkeypatch, capsys):
    database_project(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert cli.main(["check", "--no-cache", "lamp.hpp"]) == cli.EXIT_FINDINGS
    assert "note" not in capsys.readouterr().err


def test_a_warm_check_whose_findings_are_reused_says_the_same(tmp_path, monkeypatch, capsys):
    """The findings memo keeps the notes and the skipped units that the summary counts."""
    database_project(tmp_path)
    (tmp_path / "plain.cpp").write_text("int plain() { return 0; }\n")  # the pre-filter skips it
    entries = json.loads((tmp_path / "compile_commands.json").read_text())
    entries.append({**entries[0], "file": "plain.cpp", "arguments": ["c++", "-c", "plain.cpp"]})
    (tmp_path / "compile_commands.json").write_text(json.dumps(entries))
    monkeypatch.chdir(tmp_path)
    runs = []
    for _ in range(2):
        code = cli.main(["check", "--cache-dir", str(tmp_path / "cache"), "extra/lamp2.hpp"])
        runs.append((code, *capsys.readouterr()))
    assert runs[0] == runs[1]
    assert runs[0][2].splitlines()[0].startswith("sclint: note: extra/lamp2.hpp: no translation unit")
    assert runs[0][2].splitlines()[-1].endswith("in 2 files, 1 skipped")


def test_naming_a_source_reports_on_the_project_headers_it_includes(tmp_path, monkeypatch, capsys):
    """With a database it reported nothing (the scope was the source alone); without one,
    the header's findings: now both say the same, and which headers were added."""
    database_project(tmp_path)
    monkeypatch.chdir(tmp_path)
    code = cli.main(["check", "--no-cache", "a.cpp"])
    out, err = capsys.readouterr()
    assert code == cli.EXIT_FINDINGS
    assert [line.split(": ", 1)[0] for line in out.splitlines() if "[SC" in line] == ["lamp.hpp:10:8"]
    assert (
        err.splitlines()[0] == "sclint: note: also reporting on the project headers the named sources include: lamp.hpp"
    )
    (tmp_path / "compile_commands.json").unlink()
    assert cli.main(["check", "--no-cache", "a.cpp"]) == cli.EXIT_FINDINGS
    assert [line.split(": ", 1)[0] for line in capsys.readouterr().out.splitlines() if "[SC" in line] == [
        "lamp.hpp:10:8"
    ]
