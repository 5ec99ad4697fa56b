"""Partial builds: a fixtures/real/ file analysed without its project's own headers.

What a pre-commit hook without the build tree sees: the headers of the project are not
there, Boost is.  The model must stay the one tests/expected/real/ gives (read from the
code), clang's error limit must not end the parse whatever flags are given, and SC001
must stay readable: each missing header once, with what to pass, and the errors they
cause summed up per file (all of them under -v and in --format json).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from expected_models import comparable
from paths import FIXTURES, ROOT
from sclint import cli
from sclint.analyzer import Request, analyze
from sclint.analyzer.flags import boost_include_flags
from sclint.analyzer.prefilter import Prefilter
from sclint.analyzer.statechart import is_boost_header
from sclint.config import Config
from sclint.lint import lint

REAL = FIXTURES / "real"
EXPECTED = ROOT / "tests" / "expected" / "real"
#: A terminal's height: SC001's default output on a file with missing headers fits it.
SCREEN_LINES = 24


def partial_copy(fixture: str, tmp_path: Path) -> Path:
    """The fixture's sources, without any of its headers, in a folder of their own."""
    source = REAL / fixture
    copy = tmp_path / fixture
    for path in source.rglob("*.cpp"):
        target = copy / path.relative_to(source)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, target)
    return copy


def model_of(folder: Path, extra: tuple[str, ...] = ()):
    return analyze(Request(paths=[str(folder)], extra_args=list(extra), cache_dir=None))


def expected(fixture: str) -> dict:
    return json.loads((EXPECTED / f"{fixture}.json").read_text())


@pytest.mark.parametrize("fixture", ["error_limit", "missing_headers", "boost_folder", "gcc_build"])
def test_the_model_of_a_partial_build_is_the_full_one(fixture, tmp_path):
    model = model_of(partial_copy(fixture, tmp_path))
    assert any(d.missing_header for d in model.diagnostics)  # the partial build is one
    assert comparable(model.to_json()) == expected(fixture)


@pytest.mark.parametrize("limit", [(), ("-ferror-limit=20",), ("-ferror-limit=20", "-Wfatal-errors")])
def test_no_error_limit_ends_the_parse(limit, tmp_path):
    """oven.cpp gives 25 errors without recipe.hpp, the machine after them."""
    folder = partial_copy("error_limit", tmp_path)
    model = model_of(folder, limit)
    errors = [d for d in model.diagnostics if d.severity in ("error", "fatal")]
    assert len(errors) == 25
    assert not any("too many errors" in d.message for d in model.diagnostics)
    assert comparable(model.to_json()) == expected("error_limit")


def test_a_database_error_limit_does_not_win(tmp_path):
    folder = partial_copy("error_limit", tmp_path)
    oven = folder / "oven.cpp"
    entry = {"directory": str(folder), "file": str(oven), "arguments": ["g++", "-ferror-limit=20", "-c", str(oven)]}
    (folder / "compile_commands.json").write_text(json.dumps([entry]))
    model = analyze(Request(build_dir=str(folder), cache_dir=None))
    assert comparable(model.to_json()) == expected("error_limit")


def sc001(model) -> list[tuple[int, str]]:
    return [(f.location.line, f.message) for f in lint(model, Config()) if f.rule == "SC001"]


HINT = "pass -p BUILD_DIR (its compile_commands.json) or -I folders after -- (sclint check src -- -Iinclude)"


def test_each_missing_header_once_and_one_summary_for_what_follows(tmp_path):
    model = model_of(partial_copy("missing_headers", tmp_path))
    assert sc001(model) == [
        (16, f"clang: 'greenhouse/sensors.hpp' file not found; {HINT}"),
        (17, f"clang: 'greenhouse/vents.hpp' file not found; {HINT}"),
        (
            25,
            "clang: unknown type name 'Celsius'; and 15 more errors in this file, "
            "most likely caused by the missing headers (listed by -v)",
        ),
    ]


def test_an_error_of_the_code_itself_is_still_its_own_finding(tmp_path):
    folder = partial_copy("boost_folder", tmp_path)
    nest = next(folder.rglob("Nest.cpp"))
    text = nest.read_text()
    nest.write_text(text.replace('#include "clutch.hpp"', 'int broken = no_such_value;\n#include "clutch.hpp"'))
    messages = [message for _, message in sc001(model_of(folder))]
    assert messages == [
        "clang: use of undeclared identifier 'no_such_value'",  # before the missing header: the code's own
        f"clang: 'clutch.hpp' file not found; {HINT}",
        "clang: use of undeclared identifier 'eggs_per_clutch'; most likely caused by the missing headers",
    ]


@pytest.mark.parametrize("name", ["missing_react.cpp", "many_states.cpp"])
def test_clang_s_errors_in_boost_s_template_bodies_are_shown_whatever_the_chart_s_size(name):
    """Boost's custom_reaction calls a react() the state lacks: clang's error is in
    Boost's function template, instantiated from the chart.  A parse that skipped the
    preamble's function bodies (as sclint once did for charts of 20 states and more, to
    be faster) lost it without a word."""
    path = FIXTURES / "rules" / "custom-reaction-without-react" / name
    model = analyze(Request(paths=[str(path)], precompile=False, use_database=False))
    errors = [d for d in model.diagnostics if d.severity == "error"]
    assert [d.message for d in errors if d.message.startswith("no member named 'react'")], errors


def run(capsys, *argv) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_sc001_fits_on_one_screen_and_verbose_and_json_give_every_error(tmp_path, capsys, monkeypatch):
    folder = partial_copy("error_limit", tmp_path)
    monkeypatch.chdir(folder)
    code, out, err = run(capsys, "check", "--no-cache", ".")
    assert code == cli.EXIT_FINDINGS
    assert len(out.splitlines()) == 2 and len((out + err).splitlines()) <= SCREEN_LINES
    assert "and 23 more errors in this file" in out
    _, _, verbose = run(capsys, "check", "--no-cache", "-v", ".")
    listed = [line for line in verbose.splitlines() if line.startswith("sclint: clang: oven.cpp:")]
    assert len(listed) == 25
    assert "sclint: clang: oven.cpp:15:10: error: 'recipe.hpp' file not found" in listed
    run(capsys, "check", "--no-cache", "--format", "json", "-o", "out.json", ".")
    document = json.loads((folder / "out.json").read_text())
    assert len(document["findings"]) == 2
    assert len(document["diagnostics"]) == 25
    assert sum(d["after_missing_header"] for d in document["diagnostics"]) == 24


def test_boost_is_where_boost_statechart_is_not_any_folder_named_boost(tmp_path):
    """src/boost/StateChart/Nest.cpp is the project's (tests/expected/real/boost_folder
    has its machine); Boost's headers are below the folder that holds boost/statechart/."""
    assert not is_boost_header(str(REAL / "boost_folder" / "src" / "boost" / "StateChart" / "Nest.cpp"))
    assert is_boost_header("/usr/include/boost/statechart/event.hpp")
    assert is_boost_header("/usr/include/boost/mpl/list.hpp")
    assert not is_boost_header(str(tmp_path / "boost" / "statechart" / "mine.hpp"))  # no Boost there


@pytest.mark.parametrize("has_statechart", [False, True], ids=["a folder named boost", "Boost"])
def test_the_flags_the_extractor_and_the_prefilter_agree_on_what_is_boost(tmp_path, has_statechart):
    """One notion of Boost's include folder: the one holding Boost.Statechart."""
    statechart = tmp_path / "include" / "boost" / "statechart"
    statechart.mkdir(parents=True)
    (statechart / ("state_machine.hpp" if has_statechart else "state.hpp")).write_text("")
    header = str(statechart.parent / "config.hpp")
    flags = ("-isystem", str(tmp_path / "include"), f"--sysroot={tmp_path / 'bare'}")  # no system Boost
    prefilter = Prefilter()
    assert (boost_include_flags(flags) == ()) == has_statechart  # no bundled headers needed
    assert is_boost_header(header) == has_statechart
    assert (prefilter.classify(header, prefilter.search_path(flags)) == "boost") == has_statechart


def test_a_vendored_boost_found_with_dash_i_is_still_boost(tmp_path):
    """Boost copied into the project and found with -I (not as a system header): its
    headers stay Boost's, so its classes are no states and its errors no SC001."""
    vendored = tmp_path / "third_party"
    shutil.copytree("/usr/include/boost/statechart", vendored / "boost" / "statechart")
    broken = vendored / "boost" / "statechart" / "event.hpp"
    broken.write_text(broken.read_text() + "\nint vendor_bug = no_such_value;\n")
    model = analyze(Request(paths=[str(REAL / "gcc_build")], extra_args=["-I", str(vendored)], cache_dir=None))
    assert any(d.file.endswith("boost/statechart/event.hpp") and not d.in_project for d in model.diagnostics)
    assert sc001(model) == []
    assert comparable(model.to_json()) == expected("gcc_build")


def test_a_unit_that_names_boost_statechart_and_gives_nothing_is_said_under_verbose(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "events.cpp").write_text(
        "#include <boost/statechart/event.hpp>\nstruct EvAlone : boost::statechart::event< EvAlone > {};\n"
    )
    (tmp_path / "plain.cpp").write_text("int answer() { return 42; }\n")
    _, _, quiet = run(capsys, "check", "--no-cache", ".")
    assert "no state machine" not in quiet
    _, _, err = run(capsys, "check", "--no-cache", "-v", ".")
    notes = [line for line in err.splitlines() if "no state machine" in line]
    assert notes == [
        "sclint: note: events.cpp: it mentions Boost.Statechart, but sclint found no state machine and no state in it"
    ]


def test_a_state_whose_machine_no_file_declares_says_which_name_is_unknown(tmp_path, capsys, monkeypatch):
    """insula's state headers analysed without ../machine.hpp: the context 'machine' is
    declared nowhere, so which class it names cannot be known; -v says so, by name,
    and no rule speaks of the events the state reacts to."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "running.hpp").write_text(
        "#include <boost/statechart/simple_state.hpp>\n#include <boost/statechart/transition.hpp>\n"
        '#include "../machine.hpp"\n#include <boost/statechart/event.hpp>\n'
        "namespace game { namespace states {\n"
        "struct tick : boost::statechart::event< tick > {};\n"
        "struct running : boost::statechart::simple_state< running, machine > {\n"
        "  typedef boost::statechart::transition< tick, running > reactions;\n};\n} }\n"
    )
    code, out, err = run(capsys, "check", "--no-cache", "-v", "running.hpp")
    assert (
        "sclint: unresolved: running.hpp:7: state 'game::states::running' is in no machine: "
        "its context is unknown: 'machine' names no class sclint knows"
    ) in err.splitlines()
    assert "SC301" not in out + err and "SC302" not in out + err


PANEL = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/mpl/list.hpp>
#include "panel/events.hpp"
namespace sc = boost::statechart;
namespace mpl = boost::mpl;
struct Idle;
struct Busy;
struct Side;
struct Panel : sc::state_machine< Panel, Idle > {};
struct Idle : sc::simple_state< Idle, // the first state
  Panel, /* no inner state */ PANEL_HISTORY_MODE >
{
  typedef mpl::list<
    sc::transition< EvGo, Busy >,
#define PANEL_SPARE_REACTION \\
    sc::transition< EvSpare, Idle >,
#pragma message( "a pragma in a list" )
    sc::custom_reaction< EvPing >
  > reactions;
  sc::result react( const EvPing & ) { return discard_event(); }
};
struct Busy : sc::simple_state< Busy, Panel >
{
  typedef mpl::list<
    sc::transition< EvDone, Idle >,
#ifdef PANEL_FAST
    sc::transition< EvSkip, Idle >,
#else
    sc::custom_reaction< EvSkip >,
#endif
    sc::custom_reaction< EvPing >
  > reactions;
  void Echo( const EvPing & ) {}
  sc::result react( const EvPing & )
  {
#if PANEL_TO_SIDE
    return transit< Side >();
#endif
    return transit< Idle >( &Busy::Echo, EvPing() );
  }
  sc::result react( const EvSkip & ) { return discard_event(); }
};
struct Side : sc::simple_state< Side,
#ifdef PANEL_NESTED
  Busy,
#else
  Panel,
#endif
  PANEL_HISTORY_MODE > {};
"""


def test_tokens_are_read_as_the_compiler_reads_them(tmp_path):
    """Comments and directive lines (#define with its continuation, #pragma) are not
    code; what lies between #if and #endif may be, or not: said unresolved."""
    (tmp_path / "panel.cpp").write_text(PANEL)
    model = model_of(tmp_path)
    states = {s.name: s for s in model.states()}
    reactions = {name: [(r.kind, model.names[r.event]) for r in s.reactions] for name, s in states.items()}
    assert reactions["Idle"] == [("transition", "EvGo"), ("custom", "EvPing")]
    assert states["Idle"].parent == model.machines[states["Idle"].machine].usr
    assert not [u for u in states["Idle"].unresolved if "#if" in u]
    assert reactions["Busy"] == [
        ("transition", "EvDone"),
        ("transition", "EvSkip"),
        ("custom", "EvSkip"),
        ("custom", "EvPing"),
    ]
    ping = states["Busy"].reactions[-1]
    assert sorted(model.names[t] for t in ping.targets) == ["Idle", "Side"]
    assert [u for u in states["Busy"].unresolved if "#if" in u] == [
        "reactions is written with #if lines: which reactions the compiler reads depends on macros",
        "react() is written with #if lines: which results the compiler reads depends on macros",
    ]
    assert [u for u in states["Side"].unresolved if "#if" in u] == [
        "its base clause has #if lines: which of its arguments the compiler reads depends on macros"
    ]


def test_a_reactions_list_sclint_cannot_compute_is_said_so(tmp_path):
    """A list Boost computes in a way sclint does not follow, in a partial build: no
    reaction guessed, an unresolved line, as the full build gives; inherited too."""
    (tmp_path / "press.cpp").write_text(
        "#include <boost/statechart/state_machine.hpp>\n#include <boost/statechart/simple_state.hpp>\n"
        "#include <boost/statechart/transition.hpp>\n#include <boost/mpl/list.hpp>\n"
        '#include <boost/mpl/joint_view.hpp>\n#include "press/events.hpp"\n'
        "namespace sc = boost::statechart;\nnamespace mpl = boost::mpl;\n"
        "struct Up;\nstruct Down;\nstruct Press : sc::state_machine< Press, Up > {};\n"
        "template< class S > struct Stroke : sc::simple_state< S, Press > {\n"
        "  typedef mpl::joint_view< mpl::list< sc::transition< EvHalt, Up > >, typename S::own > reactions;\n};\n"
        "struct Up : sc::simple_state< Up, Press > {\n"
        "  typedef mpl::joint_view< mpl::list< sc::transition< EvPress, Down > >, mpl::list<> > reactions;\n};\n"
        "struct Down : Stroke< Down > { typedef mpl::list< sc::transition< EvLift, Up > > own; };\n"
    )
    states = {s.name: s for s in model_of(tmp_path).states()}
    assert [s.reactions for s in states.values()] == [[], []]
    assert (
        "reactions is 'mpl::joint_view< mpl::list< sc::transition< EvPress, Down > >, mpl::list< > >', "
        "which is no reaction list sclint can read"
    ) in states["Up"].unresolved
    assert any(u.startswith("reactions is 'mpl::joint_view<") for u in states["Down"].unresolved)


def test_errors_after_a_header_missed_in_a_system_header_are_the_code_s_own(tmp_path, capsys, monkeypatch):
    """The missing header is nobody's to fix here (not reported): no word of it."""
    (tmp_path / "sys").mkdir()
    (tmp_path / "sys" / "vendor.hpp").write_text('#include "vendor_config.h"\nint vendor_ok();\n')
    (tmp_path / "m.cpp").write_text("// a boost::statechart unit\n#include <vendor.hpp>\nint x = vendor_value;\n")
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(capsys, "check", "--no-cache", "m.cpp", "--", "-isystem", "sys")
    assert code == cli.EXIT_FINDINGS
    own = "m.cpp:3:9: error: clang: use of undeclared identifier 'vendor_value' [SC001 clang-diagnostic]"
    assert out.splitlines() == [own]


def test_a_header_the_database_s_flags_miss_is_not_told_to_pass_p(tmp_path, capsys, monkeypatch):
    (tmp_path / "m.cpp").write_text('// a boost::statechart unit\n#include "gen/ids.hpp"\n')
    entry = {"directory": str(tmp_path), "file": "m.cpp", "arguments": ["c++", "-c", "m.cpp"]}
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "compile_commands.json").write_text(json.dumps([entry]))
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(capsys, "check", "--no-cache", "-p", "build", "m.cpp")
    assert code == cli.EXIT_FINDINGS
    assert out.splitlines() == [
        "m.cpp:2:10: error: clang: 'gen/ids.hpp' file not found; build/compile_commands.json gives no include "
        "folder that holds it (a header the build generates exists once the build has run; else -I folders "
        "after --) [SC001 clang-diagnostic]"
    ]


@pytest.mark.parametrize("flag", ["-std=c++99", "-std=c99"])
def test_a_flag_clang_refuses_is_named(tmp_path, capsys, monkeypatch, flag):
    """libclang says only "Error parsing translation unit" of these."""
    (tmp_path / "m.cpp").write_text("// a boost::statechart unit\nint x;\n")
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "check", "--no-cache", "m.cpp", "--", flag)
    assert code == cli.EXIT_FAILURE
    assert f"sclint: error: m.cpp: clang refuses the flag {flag} (the parse succeeds without it)" in err.splitlines()
