"""Every pattern of fixtures/real/ gives exactly the model its truth lines state, with
all its headers and in a partial build without the project's own (fixtures/real/README.md)."""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from models import model_of
from paths import FIXTURES

REAL = FIXTURES / "real"
#: Another way to state a fixture's model: the `sclint model` JSON of tests/expected/.
EXPECTED_JSON = FIXTURES.parent / "tests" / "expected" / "real"
TRUTH = re.compile(r"//\s*model:\s*(?P<kind>machine|state|reaction|event|unresolved|post)\s+(?P<rest>.*?)\s*$")
KEYWORDS = ("parent", "region", "initial", "history", "action", "->", "recovered")


@dataclass
class Truth:
    machines: dict = field(default_factory=dict)  # name -> initial
    states: dict = field(default_factory=dict)  # name -> dict of fields
    reactions: list = field(default_factory=list)  # dicts, in order
    events: set = field(default_factory=set)
    hidden_events: set = field(default_factory=set)  # declared through include/
    unresolved: list = field(default_factory=list)  # (owner, text)
    recovered: set = field(default_factory=set)  # ("state", name) or ("reaction", index)
    posts: list = field(default_factory=list)  # (event, context, state, always), sorted by the test


def fields_of(words: list[str]) -> dict[str, str]:
    """``parent M region 1 initial A, B`` -> {"parent": "M", "region": "1", "initial": "A, B"}."""
    found, key = {}, None
    for word in words:
        if word in KEYWORDS:
            key = word
            found[key] = ""
        elif key is not None:
            found[key] = f"{found[key]} {word}".strip()
    return found


def names(text: str) -> list[str]:
    return [n.strip() for n in text.split(",") if n.strip()]


def initial_list(text: str) -> tuple[list[str], list[str | None]]:
    """``shallow J, N`` -> ([J, N], ["shallow", None])."""
    states, history = [], []
    for item in names(text):
        mode, _, name = item.rpartition(" ")
        states.append(name)
        history.append(mode or None)
    return states, history


def read_truth(case: Path) -> Truth:
    truth = Truth()
    for source in sorted(case.glob("*.cpp")):
        for line in source.read_text(encoding="utf-8").splitlines():
            match = TRUTH.search(line)
            if not match:
                continue
            kind, words = match["kind"], match["rest"].split()
            if kind == "event":
                truth.events.add(words[0])
                if "hidden" in words[1:]:
                    truth.hidden_events.add(words[0])
            elif kind == "unresolved":
                truth.unresolved.append((words[0], " ".join(words[1:])))
            elif kind == "post":
                truth.posts.append((words[0], words[1], words[2], "sometimes" not in words[3:]))
            elif kind == "machine":
                truth.machines[words[0]] = names(fields_of(words[1:]).get("initial", ""))
            elif kind == "state":
                given = fields_of(words[1:])
                initial, history = initial_list(given.get("initial", ""))
                truth.states[words[0]] = {
                    "name": words[0],
                    "parent": given["parent"],
                    "region": int(given.get("region", 0)),
                    "initial": initial,
                    "initial_history": history,
                    "history": given.get("history", "none"),
                }
                if "recovered" in given:
                    truth.recovered.add(("state", words[0]))
            else:
                given = fields_of(words[3:])
                if "recovered" in given:
                    truth.recovered.add(("reaction", len(truth.reactions)))
                truth.reactions.append(
                    {
                        "state": words[0],
                        "kind": words[1],
                        "event": words[2],
                        "targets": sorted(names(given.get("->", ""))),
                        "history": given.get("history"),
                        "action": given.get("action"),
                    }
                )
    return truth


def machine_of(state: str, truth: Truth) -> str:
    seen = set()
    while state not in truth.machines and state in truth.states and state not in seen:
        seen.add(state)
        state = truth.states[state]["parent"]
    return state


def expected_machines(truth: Truth) -> list[dict]:
    machines = []
    for name in sorted(truth.machines):
        own = [s for s in truth.states.values() if machine_of(s["name"], truth) == name]
        states = sorted(own, key=lambda s: s["name"])
        order = {s["name"]: i for i, s in enumerate(states)}
        reactions = [r for r in truth.reactions if r["state"] in order]
        reactions.sort(key=lambda r: order[r["state"]])  # stable: list order within a state
        machines.append({"name": name, "initial": truth.machines[name], "states": states, "reactions": reactions})
    return machines


STATE_FIELDS = ("name", "parent", "region", "initial", "initial_history", "history")
REACTION_FIELDS = ("state", "kind", "event", "targets", "history", "action")


def actual_machines(model_json: dict) -> list[dict]:
    return [
        {
            "name": m["name"],
            "initial": m["initial"],
            "states": [{k: s[k] for k in STATE_FIELDS} for s in m["states"]],
            "reactions": [{k: r[k] for k in REACTION_FIELDS} for r in m["reactions"]],
        }
        for m in model_json["machines"]
    ]


def recovered_in(model_json: dict) -> set:
    found = set()
    for m in model_json["machines"]:
        found |= {("state", s["name"]) for s in m["states"] if s.get("recovered")}
    reactions = [r for m in model_json["machines"] for r in m["reactions"]]
    return found | {("reaction", r["state"], r["event"]) for r in reactions if r.get("recovered")}


def posts_in_states(model_json: dict) -> list[tuple[str, str, str, bool]]:
    """(event, context, state, always) of each post in a state's entry, exit or react()."""
    return sorted(
        (e["name"], p["context"], p["state"], p["always"])
        for e in model_json["events"]
        for p in e["posts"]
        if p["context"] != "function"
    )


def analysed(case: Path, partial: bool):
    flags_file = case / "flags"
    extra = flags_file.read_text(encoding="utf-8").split() if flags_file.exists() else []
    if not partial:
        extra = ["-I", str(case / "include"), *extra]
    return model_of(*sorted(case.glob("*.cpp")), extra=extra)


CASES = sorted(p for p in REAL.iterdir() if p.is_dir()) if REAL.is_dir() else []


@pytest.mark.parametrize("partial", [False, True], ids=["full", "partial"])
@pytest.mark.parametrize("case", CASES, ids=lambda p: p.name)
def test_real_pattern_gives_its_truth(case, partial):
    truth = read_truth(case)
    if not truth.machines and (EXPECTED_JSON / f"{case.name}.json").exists():
        pytest.skip(f"{case.name}: its model is tests/expected/real/{case.name}.json, checked by test_model")
    assert truth.machines, f"{case.name}: no '// model: machine' line (fixtures/real/README.md)"
    model = analysed(case, partial)
    model_json = model.to_json()
    assert actual_machines(model_json) == expected_machines(truth)
    expected_events = truth.events - truth.hidden_events if partial else truth.events
    assert sorted(e["name"] for e in model_json["events"]) == sorted(expected_events)
    unresolved = {u["name"]: [u["reason"]] for u in model_json["unplaced"]}
    unresolved.update({m["name"]: [] for m in model_json["machines"]})
    for m in model_json["machines"]:
        for s in m["states"]:
            unresolved[s["name"]] = s["unresolved"]
    for owner, text in truth.unresolved:
        assert any(text in entry for entry in unresolved.get(owner, [])), (owner, text, unresolved.get(owner))
    assert posts_in_states(model_json) == sorted(truth.posts)
    if not partial:
        errors = [d for d in model.diagnostics if d.severity in ("error", "fatal")]
        assert not errors, errors
        marked = {("state", name) for kind, name in truth.recovered if kind == "state"}
        marked |= {
            ("reaction", truth.reactions[i]["state"], truth.reactions[i]["event"])
            for kind, i in truth.recovered
            if kind == "reaction"
        }
        assert recovered_in(model_json) == marked


def test_truth_lines_read_history_entries_and_targets(tmp_path):
    (tmp_path / "a.cpp").write_text(
        "// model: machine M initial S\n"
        "// model: state S parent M initial shallow J, N history full\n"
        "// model: state J parent S\n// model: state N parent S region 1\n"
        "// model: reaction J transition E -> N, S history deep action M::f\n"
    )
    truth = read_truth(tmp_path)
    assert truth.states["S"]["initial"] == ["J", "N"] and truth.states["S"]["initial_history"] == ["shallow", None]
    assert truth.states["N"]["region"] == 1
    assert truth.reactions == [
        {"state": "J", "kind": "transition", "event": "E", "targets": ["N", "S"], "history": "deep", "action": "M::f"}
    ]
    assert [m["name"] for m in expected_machines(truth)] == ["M"]


def test_reactions_read_from_tokens_say_so():
    """A partial build's reactions come from tokens, and the model says so."""
    case = REAL / "events_from_missing_header"
    partial = analysed(case, partial=True).to_json()
    full = analysed(case, partial=False).to_json()
    assert all(r["recovered"] for m in partial["machines"] for r in m["reactions"])
    assert not any(r["recovered"] for m in full["machines"] for r in m["reactions"])


def test_verbose_check_lists_what_a_partial_build_left_unresolved(in_root, capsys, tmp_path):
    from sclint import cli

    orphan = tmp_path / "orphan.cpp"
    orphan.write_text(
        "#include <boost/statechart/state_machine.hpp>\n#include <boost/statechart/simple_state.hpp>\n"
        "namespace sc = boost::statechart;\n"
        "template< class M > struct Lost : sc::simple_state< Lost< M >, M > {};\n"
    )
    case = REAL / "class_template_machine" / "counter.cpp"
    cli.main(["check", "-v", "--no-cache", str(case.relative_to(in_root)), str(orphan)])
    err = capsys.readouterr().err
    assert "state 'tick::Zero': event 'tick::EvTick' is declared in no file sclint could read" in err
    assert "state 'Lost' is in no machine: its context is its template parameter 'M'" in err


GRAPH_RULES = ("SC101", "SC102")  # unreachable-state, dead-end-state


@pytest.mark.parametrize("case", [c for c in CASES if read_truth(c).machines], ids=lambda p: p.name)
def test_partial_build_rests_no_finding_on_recovered_facts(case):
    """What the partial build reads from tokens is a best reading: no finding that the
    full build would not give (clang's own errors, SC001, aside)."""
    from sclint.config import Config
    from sclint.lint import lint

    def findings(partial):
        found = lint(analysed(case, partial), Config())
        return {(f.rule, f.subject.name) for f in found if f.rule != "SC001"}

    assert findings(True) <= findings(False)


def test_graph_rules_say_nothing_about_a_machine_read_from_tokens():
    """A recovered machine whose only way into a state was lost: no SC101 guess."""
    import copy

    from sclint.config import Config
    from sclint.lint import lint

    model = copy.deepcopy(analysed(REAL / "variadic_state_wrapper", partial=True))  # the cached one stays whole
    assert all(s.recovered for s in model.states())
    for state in model.states():  # drop every way into Checking
        state.reactions = [r for r in state.reactions if "Checking" not in "".join(r.targets)]
    assert not [f for f in lint(model, Config()) if f.rule in GRAPH_RULES]
    for state in model.states():  # the same facts from clang's types: the finding is made
        state.recovered = False
        state.unresolved = []
        for reaction in state.reactions:
            reaction.recovered = False
    assert [f.subject.name for f in lint(model, Config()) if f.rule == "SC101"] == ["scrub::Checking"]


@pytest.mark.parametrize("partial", [False, True], ids=["full", "partial"])
def test_reporters_draw_history_as_inner_initial_state(partial):
    from sclint.reporters.dot import to_dot
    from sclint.reporters.mermaid import to_mermaid
    from sclint.reporters.table import statistics

    model = analysed(REAL / "history_as_initial_state", partial)
    dot = to_dot(model, [])
    # the region's bullet points at Open's H / H* pseudo-state, whose default is Dial / Lock
    assert '"c_3A.N.vault.S.Open.initial0" -> "c_3A.N.vault.S.Open.H"' in dot
    assert '"c_3A.N.vault.S.Open.initial1" -> "c_3A.N.vault.S.Open.Hstar"' in dot
    assert '"c_3A.N.vault.S.Open.H" -> "c_3A.N.vault.S.Dial"' in dot
    mermaid = to_mermaid(model, [])
    assert "[*] --> vault__Dial : (H)" in mermaid and "[*] --> vault__Lock : (H*)" in mermaid
    assert statistics(model, [])["machines"][0]["statistics"]["history_pseudo_states"] == 2


#: Each state's reactions as Boost's own type list holds them: a program that includes
#: the fixture (its main() renamed) prints every element of ``State::reactions``.
LISTING_DRIVER = """\
#define main fixture_main
#include "{source}"
#undef main
#include <boost/core/demangle.hpp>
#include <boost/mpl/for_each.hpp>
#include <boost/type_traits/add_pointer.hpp>
#include <iostream>
#include <typeinfo>
struct Print {
  const char * state;
  template< class R > void operator()( R * ) const
  { std::cout << state << "|" << boost::core::demangle( typeid( R ).name() ) << "\\n"; }
};
template< class S > void list( const char * name )
{
  typedef typename boost::statechart::detail::make_list< typename S::reactions >::type reactions;  // as react_impl
  boost::mpl::for_each< reactions, boost::add_pointer< boost::mpl::_1 > >( Print{ name } );
}
int main() { {calls} return 0; }
"""
BOOST_KINDS = {
    "transition": "transition",
    "custom_reaction": "custom",
    "deferral": "deferral",
    "in_state_reaction": "in_state",
    "termination": "termination",
}


def boost_arguments(spelling: str) -> tuple[str, list[str]]:
    """``ns::T<A, B<C>, &D>`` -> ("T", ["A", "B<C>", "&D"]), as the demangler spells it."""
    head, _, rest = spelling.partition("<")
    args, depth, current = [], 0, ""
    for char in rest[:-1]:
        depth += {"<": 1, "(": 1, ">": -1, ")": -1}.get(char, 0)
        if char == "," and depth == 0:
            args.append(current.strip())
            current = ""
        else:
            current += char
    return head.rsplit("::", 1)[-1], [*args, current.strip()] if current.strip() else args


def member_named(spelling: str) -> str:
    """``&ns::M::f`` or, for a member template, ``&(void ns::M::f<E>(E const&))`` -> ``ns::M::f``."""
    return re.split(r"[<(]", re.sub(r"^&(\(\w+ )?", "", spelling), maxsplit=1)[0]


def run_against_boost(case: Path, driver: str, tmp_path: Path) -> str:
    """What a driver program prints, built with g++ on the fixture and real Boost; the
    driver includes the fixture's one source, ``{source}``, and the folders it needs."""
    (source,) = sorted(case.glob("*.cpp"))
    (tmp_path / "driver.cpp").write_text(driver.replace("{source}", str(source)))
    program = tmp_path / "driver"
    flags = [f"-I{case}", f"-I{case / 'include'}"]
    subprocess.run(["g++", "-std=c++17", *flags, str(tmp_path / "driver.cpp"), "-o", str(program)], check=True)
    return subprocess.run([program], capture_output=True, text=True, check=True).stdout


def boost_reactions(case: Path, states: list[str], tmp_path: Path) -> dict[str, list[tuple]]:
    calls = " ".join(f'list< ::{name} >( "{name}" );' for name in states)
    listed: dict[str, list[tuple]] = {name: [] for name in states}
    for line in run_against_boost(case, LISTING_DRIVER.replace("{calls}", calls), tmp_path).splitlines():
        state, spelling = line.split("|")
        template, args = boost_arguments(spelling)
        kind = BOOST_KINDS[template]
        target = [args[1]] if kind == "transition" else []
        action = member_named(args[3]) if kind == "transition" and "no_context" not in args[2] else None
        listed[state].append((kind, args[0], target, action))
    return listed


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")
@pytest.mark.parametrize("partial", [False, True], ids=["full", "partial"])
@pytest.mark.parametrize(
    "name", ["comments_in_reactions_list", "metaprogrammed_reactions", "reaction_helper_templates"]
)
def test_reactions_are_those_of_boosts_own_lists(name, partial, tmp_path):
    """Differential: every state's reactions, in order, as a program compiled against
    Boost lists them (kind, event, transition target and action)."""
    case = REAL / name
    model = analysed(case, partial).to_json()
    (machine,) = model["machines"]
    ours = {s["name"]: [] for s in machine["states"]}
    for r in machine["reactions"]:
        targets = r["targets"] if r["kind"] == "transition" else []
        ours[r["state"]].append((r["kind"], r["event"], targets, r["action"] if r["kind"] == "transition" else None))
    assert ours == boost_reactions(case, sorted(ours), tmp_path)


#: The states a machine is in, as Boost has them: after initiate() and after each event,
#: every innermost state and the outer states around it, each with its outer state.
CONFIGURATION_DRIVER = """\
#define main fixture_main
#include "{source}"
#undef main
#include <boost/core/demangle.hpp>
#include <iostream>
#include <typeinfo>
template< class M > void show( const M & machine )
{
  for ( typename M::state_iterator leaf = machine.state_begin(); leaf != machine.state_end(); ++leaf )
  {
    for ( const typename M::state_base_type * state = &*leaf; state != 0; state = state->outer_state_ptr() )
    {
      const typename M::state_base_type * outer = state->outer_state_ptr();
      std::cout << boost::core::demangle( typeid( *state ).name() ) << "|"
                << ( outer ? boost::core::demangle( typeid( *outer ).name() ) : "" ) << "\\n";
    }
  }
  std::cout << "--\\n";
}
int main()
{
  {machine} machine;
  machine.initiate();
  show( machine );
  {events}
  return 0;
}
"""


def boost_configurations(case: Path, machine: str, events: list[str], tmp_path: Path) -> list[set[tuple[str, str]]]:
    """Each configuration as (state, outer state) pairs, the machine's own arguments
    left out of the names (``rig::Spare1<rig::Powered<rig::Rig<rig::Quiet> > >`` is
    ``rig::Spare1<rig::Powered>``), as sclint names the states of a class-template machine."""
    sent = " ".join(f"machine.process_event( {event}() ); show( machine );" for event in events)
    driver = CONFIGURATION_DRIVER.replace("{machine}", machine).replace("{events}", sent)
    printed = run_against_boost(case, driver, tmp_path)
    own = re.compile(r"<" + re.escape(machine.replace(" ", "")).replace(">", " ?>") + r" ?>")

    def named(spelling: str) -> str:
        return own.sub("", spelling.replace(" >", ">").replace("< ", "<").replace(", ", ","))

    return [
        {tuple(named(part) for part in line.split("|")) for line in block.splitlines()}
        for block in printed.split("--\n")
        if block.strip()
    ]


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")
@pytest.mark.parametrize("partial", [False, True], ids=["full", "partial"])
@pytest.mark.parametrize(
    ("name", "machine", "events"),
    [
        ("templated_states_through_wrappers", "rig::Rig<rig::Quiet>", ["rig::EvLift", "rig::EvStall"]),
        ("class_template_machine", "tick::Counter<tick::Loud>", ["tick::EvTick", "tick::EvTick"]),
    ],
)
def test_states_are_those_boost_enters(name, machine, events, partial, tmp_path):
    """Differential: the machine's initial configuration is the one Boost enters, and
    every state Boost is in after the events, with its outer state, is in the model."""
    model = analysed(REAL / name, partial).to_json()
    (ours,) = model["machines"]
    parent = {s["name"]: s["parent"] for s in ours["states"]}
    entered, pending = set(), list(ours["initial"])
    while pending:
        state = pending.pop()
        entered.add(state)
        pending += next(s["initial"] for s in ours["states"] if s["name"] == state)
    configurations = boost_configurations(REAL / name, machine, events, tmp_path)
    boost_parent = {state: outer or ours["name"] for state, outer in set().union(*configurations)}
    assert {state for state, _ in configurations[0]} == entered
    assert {state: parent.get(state) for state in boost_parent} == boost_parent


def test_a_template_of_states_named_without_its_arguments_is_said_unresolved(tmp_path):
    """A react()'s transit< Spare< Top > >() reaches sclint as the template alone: no
    guess among the states made of it, and no 'not a state' finding."""
    from sclint.config import Config
    from sclint.lint import lint

    (tmp_path / "spare.cpp").write_text(
        "#include <boost/statechart/state_machine.hpp>\n#include <boost/statechart/simple_state.hpp>\n"
        "#include <boost/statechart/custom_reaction.hpp>\n#include <boost/statechart/event.hpp>\n"
        "#include <boost/mpl/list.hpp>\nnamespace sc = boost::statechart;\n"
        "struct EvRestart : sc::event< EvRestart > {};\nstruct Top;\n"
        "struct Plain : sc::state_machine< Plain, Top > {};\n"
        "template< class Outer > struct Spare : sc::simple_state< Spare< Outer >, Outer > {};\n"
        "struct Top : sc::simple_state< Top, Plain, boost::mpl::list< Spare< Top > > > {\n"
        "  typedef sc::custom_reaction< EvRestart > reactions;\n"
        "  sc::result react( const EvRestart & ) { return transit< Spare< Top > >(); }\n};\n"
    )
    model = model_of(tmp_path / "spare.cpp")
    states = {s.name: s for s in model.states()}
    assert sorted(states) == ["Spare<Top>", "Top"]
    assert states["Spare<Top>"].parent == states["Top"].usr
    assert states["Top"].unresolved == [
        "react()'s transit<> names the class template 'Spare' alone: which of its states is unknown"
    ]
    assert not [f for f in lint(model, Config()) if f.rule == "SC404"]
