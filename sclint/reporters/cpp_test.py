"""``sclint tests``' output: a C++ test that drives the real machines through their tours.

Each sequence of a machine's transition tour (``sclint.tour``) is one test case: a fresh
machine, ``initiate()``, then each event of the sequence, and after every step the
active states read with ``state_cast< const S * >()`` for every state S of the machine,
compared with what the model says (the innermost active states, as paths from the
machine).  A "may" step passes when the machine is in any of its outcomes; when it is in
another one than the tour assumed, the rest of that sequence is not checked (said, and
skipped where the framework can skip).  The file says at its top what no sequence takes,
and why, and how to build it.

Events and the machine are made default-constructed, each through its own function
behind a ``static_assert``: one that cannot be (the compiler decides, sclint does not
guess constructor arguments) stops the compile there, naming it, until the user writes
how to make one.
"""

from __future__ import annotations

import re

from sclint.model import Machine, Model
from sclint.reporters.names import Namer, distinct_ids
from sclint.reporters.path import spelled
from sclint.simulator import ANY_OTHER_EVENT, Configuration, Dispatch
from sclint.tour import Step, Tour

FRAMEWORKS = ("gtest", "boost", "plain")

#: How each framework's test links, after the project's own sources.
LINKING = {
    "gtest": " -lgtest -lgtest_main -pthread",
    "boost": "",  # Boost.Test's header-only variant
    "plain": "",
}

HEADS = {
    "gtest": "#include <gtest/gtest.h>\n",
    "boost": "#define BOOST_TEST_MODULE sclint_tour\n#include <boost/test/included/unit_test.hpp>\n",
    "plain": "",
}

#: How a step's check ends the test case: failed, or not checked further.
STEP_MACROS = {
    "gtest": """\
#define SCLINT_STEP( step, open, now, ... ) \\
  do \\
  { \\
    const ::sclint_tour::Check check = ::sclint_tour::check( step, open, now, { __VA_ARGS__ } ); \\
    if ( check.verdict == ::sclint_tour::not_followed ) GTEST_SKIP() << check.message; \\
    ASSERT_TRUE( check.verdict == ::sclint_tour::as_assumed ) << check.message; \\
  } while ( false )
""",
    "boost": """\
#define SCLINT_STEP( step, open, now, ... ) \\
  do \\
  { \\
    const ::sclint_tour::Check check = ::sclint_tour::check( step, open, now, { __VA_ARGS__ } ); \\
    if ( check.verdict == ::sclint_tour::not_followed ) \\
    { \\
      BOOST_TEST_MESSAGE( check.message ); \\
      return; \\
    } \\
    BOOST_REQUIRE_MESSAGE( check.verdict == ::sclint_tour::as_assumed, check.message ); \\
  } while ( false )
""",
    "plain": """\
#define SCLINT_STEP( step, open, now, ... ) \\
  do \\
  { \\
    const ::sclint_tour::Check check = ::sclint_tour::check( step, open, now, { __VA_ARGS__ } ); \\
    if ( check.verdict != ::sclint_tour::as_assumed ) \\
    { \\
      std::fprintf( stderr, "%s: %s\\n", check.verdict == ::sclint_tour::failed ? "FAILED" : "note", \\
                    check.message.c_str() ); \\
      return check.verdict != ::sclint_tour::failed; \\
    } \\
  } while ( false )
""",
}

SUPPORT = """\
namespace sclint_tour
{
  // What a step found: the outcome the tour assumed, one it cannot follow further
  // (another outcome of a "may" step, or one the model could not foresee), or a failure.
  enum Verdict { as_assumed, not_followed, failed };

  struct Check
  {
    Verdict verdict;
    std::string message;
  };

  inline Check check( const char * step, bool open, const std::string & now,
                      std::initializer_list< const char * > outcomes )
  {
    const std::string assumed = *outcomes.begin();
    if ( now == assumed ) return Check{ as_assumed, std::string() };
    std::string expected;
    for ( const char * outcome : outcomes )
    {
      if ( now == outcome )
      {
        return Check{ not_followed, std::string( step ) + ": the machine took another outcome of this \\"may\\" "
          "step (" + now + "); the tour assumed " + assumed + ", so the rest of this sequence is not checked" };
      }
      expected += ( expected.empty() ? "" : " or " ) + std::string( outcome );
    }
    if ( open )
    {
      return Check{ not_followed, std::string( step ) + ": the active states are " + now + "; the model cannot "
        "follow every outcome of this step, so the rest of this sequence is not checked" };
    }
    return Check{ failed, std::string( step ) + ": the active states are " + now + ", expected " + expected };
  }

  // A state of a machine as a test reads it: its path and its outer state's row.
  struct Row
  {
    const char * path;
    int outer;  // -1: the machine
  };

  // The innermost active states (those no active state is the outer state of), by path.
  inline std::string shown( const Row * rows, const bool * active, int count )
  {
    std::string states;
    for ( int row = 0; row < count; ++row )
    {
      if ( !active[ row ] ) continue;
      bool innermost = true;
      for ( int inner = 0; inner < count; ++inner )
      {
        if ( active[ inner ] && rows[ inner ].outer == row ) innermost = false;
      }
      if ( innermost ) states += ( states.empty() ? "" : ", " ) + std::string( rows[ row ].path );
    }
    return states.empty() ? "(no active state)" : states;
  }

  // Events and machines are made default-constructed; made( std::false_type ) is
  // never defined: the static_assert beside each use says what to write instead.
  template< class Made >
  Made made( std::true_type )
  {
    return Made();
  }

  template< class Made >
  Made made( std::false_type );

  // A machine is terminate()d before it is destroyed, also when a check ends its test
  // early: a state's destructor may use outermost_context(), which ~state_machine()
  // no longer has (the machine's own part is destroyed by then).
  template< class Machine >
  struct Terminated
  {
    Machine & machine;

    ~Terminated()
    {
      machine.terminate();
    }
  };

  // An event no reaction of the machine names: only its catch-alls take it.
  struct OtherEvent : boost::statechart::event< OtherEvent > {};
}
"""

#: A machine that needs more than its constructor before initiate() (a peer machine,
#: a callback) gets it from the user's header, named by -DSCLINT_TOUR_SET_UP: no edit of
#: the generated file, so that generating it again keeps it.
SET_UP = """\
namespace sclint_tour
{
  // The default set-up before initiate(): none.  Build with
  // -DSCLINT_TOUR_SET_UP='"your_set_up.hpp"' to give a machine more: in that header,
  // namespace sclint_tour { inline void set_up( YourMachine & machine ) { ... } }
  template< class Machine >
  void set_up( Machine & )
  {
  }
}
#ifdef SCLINT_TOUR_SET_UP
#include SCLINT_TOUR_SET_UP
#endif
"""

SOURCE_SUFFIXES = (".c", ".cc", ".cp", ".cpp", ".cxx", ".c++", ".C", ".CPP")

#: The name main() of an included source takes, so that it is not the program's.
RENAMED_MAIN = "sclint_included_main"


def is_source(path: str) -> bool:
    return path.endswith(SOURCE_SUFFIXES)


def files_to_include(model: Model, machines: list[Machine]) -> list[str]:
    """The files that define the machines, their states and the events they take, in
    that order, each once: what a test of them has to include."""
    files: list[str] = []
    for machine in machines:
        files.append(machine.location.file)
        files += [state.location.file for state in machine.states.values()]
        events = {r.event for r in machine.reactions()}
        files += [model.events[usr].location.file for usr in sorted(events) if usr in model.events]
    return list(dict.fromkeys(files))


def render(
    model: Model,
    tours: list[Tour],
    framework: str,
    includes: list[tuple[str, str]],
    skipped: list[tuple[Machine, str]],
) -> str:
    """The test file.  ``includes``: (file as the model names it, as the test includes
    it) for each of ``files_to_include``; ``skipped``: machines not driven, and why."""
    writer = Writer(model, framework)
    return writer.file(tours, includes, skipped)


def cpp_name(name: str) -> str:
    """A name as code outside its namespace can write it: fully qualified, anonymous
    namespaces left out (the test includes the file, so their names are visible)."""
    return "::" + name.replace("(anonymous namespace)::", "")


def literal(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def comment(text: str) -> str:
    return text.replace("*/", "* /")


def identifier(name: str) -> str:
    return re.sub(r"_+", "_", re.sub(r"[^A-Za-z0-9_]", "_", name)).strip("_") or "x"


class Writer:
    def __init__(self, model: Model, framework: str):
        self.model = model
        self.framework = framework

    # -- the file ----------------------------------------------------------------------

    def file(self, tours: list[Tour], includes: list[tuple[str, str]], skipped: list[tuple[Machine, str]]) -> str:
        sources = [model_file for model_file, _ in includes if is_source(model_file)]
        events = sorted({step.edge.event for t in tours for s in t.sequences for step in s if step.edge.event})
        machine_ids = distinct_ids(((t.machine.usr, t.machine.name) for t in tours), identifier)
        event_ids = distinct_ids(((usr, self.event_name(usr)) for usr in events), identifier)
        parts = [self.header(tours, sources, skipped)]
        parts.append(
            "#include <initializer_list>\n#include <string>\n#include <type_traits>\n#include <cstdio>\n\n"
            + HEADS[self.framework]
            + "#include <boost/statechart/event.hpp>\n#include <boost/statechart/state_machine.hpp>\n"
        )
        included = "".join(f"#include {literal(spelling)}\n" for _, spelling in includes)
        if sources:
            included = f"#define main {RENAMED_MAIN}\n{included}#undef main\n"
        parts.append(included)
        parts.append(SET_UP)
        parts.append(SUPPORT)
        parts.append(STEP_MACROS[self.framework])
        parts.append(self.makers(tours, events, machine_ids, event_ids))
        for t in tours:
            parts.append(self.machine_tests(t, machine_ids[t.machine.usr], event_ids))
        if self.framework == "plain":
            parts.append(self.plain_main(tours, machine_ids))
        return "\n".join(parts)

    def header(self, tours: list[Tour], sources: list[str], skipped: list[tuple[Machine, str]]) -> str:
        lines = [f"Generated by sclint tests ({self.framework}): a transition tour of each machine below."]
        lines.append("Each test case starts a machine, initiate()s it and sends it one sequence of events,")
        lines.append("checking the active states (state_cast< const S * >()) after every step.")
        lines.append("")
        lines.append("Build it with the project's flags and its sources, all but the one with main():")
        build = "  g++ -std=c++17 <the project's flags> THIS_FILE <the project's sources>" + LINKING[self.framework]
        lines.append(build)
        if sources:
            lines.append(f"It includes these sources, main() renamed ({RENAMED_MAIN}): leave them out of it.")
            lines += [f"  {source}" for source in sources]
        lines.append("A machine that needs more than its constructor before initiate() gets it from a header")
        lines.append("of yours: build with -DSCLINT_TOUR_SET_UP='\"set_up.hpp\"' (see sclint_tour::set_up below).")
        for t in tours:
            namer = Namer(self.model, t.machine)
            steps = sum(len(s) - 1 for s in t.sequences)
            lines.append("")
            lines.append(
                f"{t.machine.name}: {len(t.sequences)} sequence{'s' if len(t.sequences) != 1 else ''}, "
                f"{steps} event{'s' if steps != 1 else ''}; they take {t.taken} of its {t.reactions} reactions."
            )
            for bound in t.bounds:
                lines.append(f"  The search stopped at a bound ({bound}): more may be takeable beyond it.")
            if t.untaken:
                lines.append("  Reactions no sequence takes:")
                for untaken in t.untaken:
                    r = untaken.reaction
                    lines.append(
                        f"  - {r.location.file}:{r.location.line}: {spelled(namer, r)} of "
                        f"'{namer.path(r.state)}': {untaken.why}"
                    )
            may = [step for s in t.sequences for step in s if len(step.outcomes) > 1]
            if may:
                lines.append(
                    f"  {len(may)} step{'s' if len(may) != 1 else ''} may end more than one way (the model cannot "
                    "decide what the code does there): the"
                )
                lines.append("  check passes on any of them and follows only the one the tour assumed.")
        for machine, why in skipped:
            lines.append("")
            lines.append(f"{machine.name}: not tested: {why}")
        return "".join(f"// {comment(line)}".rstrip() + "\n" for line in lines)

    # -- making events and machines ----------------------------------------------------

    def event_name(self, usr: str) -> str:
        return "sclint_tour::OtherEvent" if usr == ANY_OTHER_EVENT else self.model.name(usr)

    def makers(self, tours: list[Tour], events: list[str], machine_ids: dict, event_ids: dict) -> str:
        lines = [
            "// How the tests make each machine and event: default-constructed.  sclint does not guess",
            "// constructor arguments: one that cannot be default-constructed stops the compile at its",
            "// static_assert; write how to make one in its function and delete the static_assert.",
            "namespace sclint_tour",
            "{",
        ]
        made = [(t.machine.name, f"machine_{machine_ids[t.machine.usr]}") for t in tours]
        made += [(self.event_name(usr), f"event_{event_ids[usr]}") for usr in events]
        for name, function in made:
            spelled_name = "::sclint_tour::OtherEvent" if name == "sclint_tour::OtherEvent" else cpp_name(name)
            shown = name.replace('"', "")
            lines += [
                f"  static_assert( std::is_default_constructible< {spelled_name} >::value,",
                f'                 "sclint tests: {shown} cannot be default-constructed: write how to make one in '
                f'sclint_tour::{function}()" );',
                f"  inline {spelled_name} {function}()",
                "  {",
                f"    return made< {spelled_name} >( std::is_default_constructible< {spelled_name} >() );",
                "  }",
                "",
            ]
        lines[-1] = "}"
        return "\n".join(lines) + "\n"

    # -- a machine's tests -------------------------------------------------------------

    def machine_tests(self, t: Tour, machine_id: str, event_ids: dict) -> str:
        machine = t.machine
        namer = Namer(self.model, machine)
        rows = sorted(machine.states, key=namer.path)
        index = {usr: n for n, usr in enumerate(rows)}
        lines = [f"// {comment(machine.name)}: the states a test reads, by path", "namespace sclint_tour", "{"]
        lines.append(f"  const Row rows_{machine_id}[] = {{")
        for usr in rows:
            outer = machine.states[usr].parent
            lines.append(f"    {{ {literal(namer.path(usr))}, {index.get(outer, -1)} }},")
        lines.append("  };")
        lines.append("")
        lines.append(f"  inline std::string now_{machine_id}( const {cpp_name(machine.name)} & machine )")
        lines.append("  {")
        lines.append("    const bool active[] = {")
        for usr in rows:
            lines.append(f"      machine.state_cast< const {cpp_name(self.model.name(usr))} * >() != 0,")
        lines.append("    };")
        lines.append(f"    return shown( rows_{machine_id}, active, {len(rows)} );")
        lines.append("  }")
        lines.append("}")
        lines.append("")
        for number, sequence in enumerate(t.sequences, 1):
            lines += self.sequence(t, namer, machine_id, number, sequence, event_ids)
        return "\n".join(lines) + "\n"

    def sequence(
        self, t: Tour, namer: Namer, machine_id: str, number: int, sequence: list[Step], event_ids: dict
    ) -> list[str]:
        name = f"{machine_id}_tour_{number}"
        opening = {
            "gtest": f"TEST( {machine_id}, tour_{number} )",
            "boost": f"BOOST_AUTO_TEST_CASE( {name} )",
            "plain": f"static bool {name}()",
        }[self.framework]
        lines = [opening, "{"]
        lines.append(f"  {cpp_name(t.machine.name)} machine = sclint_tour::machine_{machine_id}();")
        lines.append(f"  const sclint_tour::Terminated< {cpp_name(t.machine.name)} > terminated{{ machine }};")
        lines.append("  sclint_tour::set_up( machine );")
        for at, step in enumerate(sequence):
            event = step.edge.event
            if event is None:
                lines.append("  machine.initiate();")
            else:
                lines.append(f"  machine.process_event( sclint_tour::event_{event_ids[event]}() );")
            what = f"{t.machine.name} tour {number}, step {at}: {self.step_text(namer, step)}"
            outcomes = [self.expected(namer, step.edge.outcome.configuration)]
            outcomes += [self.expected(namer, o.configuration) for o in step.outcomes]
            listed = ", ".join(literal(o) for o in dict.fromkeys(outcomes))
            open_ = "true" if step.open else "false"
            lines.append(f"  SCLINT_STEP( {literal(what)}, {open_}, sclint_tour::now_{machine_id}( machine ),")
            lines.append(f"               {listed} );")
        if self.framework == "plain":
            lines.append("  return true;")
        lines += ["}", ""]
        return lines

    def step_text(self, namer: Namer, step: Step) -> str:
        """``EvGo (sc::transition< EvGo, Moving > of 'Idle', door.cpp:12)``."""
        event = step.edge.event
        if event is None:
            return "initiate()"
        first = step.edge.outcome.dispatches[0]
        shown = self.event_name(event) if event == ANY_OTHER_EVENT else namer.name(event)
        return f"{shown} ({self.dispatch_text(namer, first)})"

    def dispatch_text(self, namer: Namer, dispatch: Dispatch) -> str:
        if dispatch.reaction is None or dispatch.state is None:
            return "no state reacts: discarded"
        where = f"{dispatch.reaction.location.file}:{dispatch.reaction.location.line}"
        return f"{spelled(namer, dispatch.reaction)} of '{namer.path(dispatch.state)}', {where}"

    def expected(self, namer: Namer, configuration: Configuration) -> str:
        shown = sorted(namer.path(usr) for usr in configuration.leaves)
        return ", ".join(shown) if shown else "(no active state)"

    def plain_main(self, tours: list[Tour], machine_ids: dict) -> str:
        cases = [f"{machine_ids[t.machine.usr]}_tour_{n}" for t in tours for n in range(1, len(t.sequences) + 1)]
        lines = ["int main()", "{", "  int failed = 0;"]
        lines += [f"  if ( !{case}() ) ++failed;" for case in cases]
        lines.append(f'  std::printf( "%d of {len(cases)} sequences failed\\n", failed );')
        lines += ["  return failed == 0 ? 0 : 1;", "}"]
        return "\n".join(lines) + "\n"
