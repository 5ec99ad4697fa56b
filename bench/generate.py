"""Generate synthetic Boost.Statechart projects for the benchmarks.

    python bench/generate.py OUT --tus 50 --states 20 --depth 3 --regions 2
    python bench/generate.py OUT --big 1000
    python bench/generate.py OUT --tus 2 --plain 120

A project has one machine per translation unit, in its own namespace: the machine,
its events and the outer half of its states in ``unit_N.hpp``, the inner half of the
states and the react() bodies in ``unit_N.cpp``.  States nest up to ``--depth``
levels; the first composite has ``--regions`` orthogonal regions; every third state
has a custom reaction whose react() transits conditionally to one of two states.
``--big N`` writes one TU with an N-state machine instead.  ``--plain N`` adds N
ordinary TUs (STL code, no Boost) to make a "mixed" project, where every TU, machine
or not, includes the shared ``shared/util.hpp``.  A compile_commands.json lists every TU.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass, field
from pathlib import Path

#: The project header that every TU of a mixed project includes (STL only).
SHARED_HEADER = """\
#ifndef BENCH_SHARED_UTIL_HPP
#define BENCH_SHARED_UTIL_HPP
#include <algorithm>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>
namespace shared {
inline std::string joined( const std::vector< std::string > & parts, const std::string & glue ) {
  std::ostringstream out;
  for ( std::size_t i = 0; i < parts.size(); ++i ) out << ( i ? glue : "" ) << parts[ i ];
  return out.str();
}
} // namespace shared
#endif
"""

PRELUDE = """\
#include "shared/util.hpp"
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/statechart/event.hpp>
#include <boost/mpl/list.hpp>
"""


@dataclass
class State:
    name: str
    context: str  # the machine, an outer state, or Outer::orthogonal< N >
    inner: list[str] = field(default_factory=list)  # inner initial states, one per region
    reactions: list[str] = field(default_factory=list)
    react_events: list[tuple[str, str, str]] = field(default_factory=list)  # (event, target, other)


def build_states(count: int, depth: int, regions: int) -> list[State]:
    """States in a tree: the first ones composite down to ``depth``, the rest leaves."""
    states: list[State] = []
    frontier = [("Machine", 0)]  # (context, level)
    index = 0
    while index < count:
        context, level = frontier.pop(0) if frontier else ("Machine", 0)
        width = regions if context == "S0" else 1  # the first composite is orthogonal
        for region in range(width):
            siblings = max(2, min(4, count - index))
            for _ in range(siblings):
                if index >= count:
                    break
                name = f"S{index}"
                ctx = f"{context}::orthogonal< {region} >" if width > 1 else context
                states.append(State(name, ctx))
                if level + 1 < depth:
                    frontier.append((name, level + 1))
                index += 1
    by_name = {s.name: s for s in states}
    for state in states:  # the first child in each region is the inner initial state
        owner, _, region = state.context.partition("::orthogonal< ")
        parent = by_name.get(owner)
        if parent is not None and len(parent.inner) <= int(region.rstrip(" >") or 0):
            parent.inner.append(state.name)
    return states


def machine_source(ns: str, count: int, depth: int, regions: int) -> tuple[str, str]:
    """(header, source) of one machine."""
    states = build_states(count, depth, regions)
    names = [s.name for s in states]
    events = [f"Ev{i}" for i in range(max(4, count // 2))]
    outermost = [s for s in states if s.context == "Machine"]
    siblings: dict[str, list[str]] = {}
    for state in states:
        siblings.setdefault(state.context, []).append(state.name)
    for i, state in enumerate(states):
        # Targets stay in the state's own region (a sibling) or leave to an outermost
        # state: Boost rejects a transition from one orthogonal region into another.
        row = siblings[state.context]
        target = row[(row.index(state.name) + 1) % len(row)]
        other = outermost[i % len(outermost)].name
        event = events[i % len(events)]
        if i % 3 == 2:
            state.reactions.append(f"sc::custom_reaction< {event} >")
            state.react_events.append((event, target, other))
        else:
            state.reactions.append(f"sc::transition< {event}, {target} >")
    header_states = states[: len(states) // 2]
    source_states = states[len(states) // 2 :]

    def declare(state: State) -> str:
        inner = ""
        if state.inner:
            inner = ", " + (state.inner[0] if len(state.inner) == 1 else f"mpl::list< {', '.join(state.inner)} >")
        lines = [f"struct {state.name} : sc::simple_state< {state.name}, {state.context}{inner} > {{"]
        lines.append(f"  typedef mpl::list< {', '.join(state.reactions)} > reactions;")
        lines += [f"  sc::result react( const {e} & );" for e, _, _ in state.react_events]
        lines.append("};")
        return "\n".join(lines)

    def define_reacts(state: State) -> str:
        return "\n".join(
            f"sc::result {state.name}::react( const {e} & ) {{\n"
            f"  if ( ++counter % 2 ) return transit< {t} >();\n"
            f"  return transit< {o} >();\n}}"
            for e, t, o in state.react_events
        )

    guard = f"BENCH_{ns.upper()}_HPP"
    header = [
        f"#ifndef {guard}",
        f"#define {guard}",
        PRELUDE,
        f"namespace {ns} {{",
        "namespace sc = boost::statechart;",
        "namespace mpl = boost::mpl;",
    ]
    header += [f"struct {e} : sc::event< {e} > {{}};" for e in events]
    header += [f"struct {n};" for n in names]
    header.append(f"struct Machine : sc::state_machine< Machine, {outermost[0].name} > {{}};")
    header += [declare(s) for s in header_states]
    header += ["extern int counter;", f"}} // namespace {ns}", "#endif", ""]
    source = [f'#include "{ns}.hpp"', f"namespace {ns} {{", "int counter = 0;"]
    source += [declare(s) for s in source_states]
    source += [define_reacts(s) for s in states if s.react_events]
    source.append("void drive() {\n  Machine m;\n  m.initiate();")
    source += [f"  m.process_event( {e}() );" for e in events]
    source += ["}", f"}} // namespace {ns}", ""]
    return "\n".join(header), "\n".join(source)


def plain_source(ns: str) -> tuple[str, str]:
    """(header, source) of an ordinary TU: a small inventory class over the STL."""
    guard = f"BENCH_{ns.upper()}_HPP"
    header = f"""#ifndef {guard}
#define {guard}
#include "shared/util.hpp"
#include <functional>
#include <set>
namespace {ns} {{
struct Item {{ std::string name; int count = 0; std::vector< double > prices; }};
class Inventory {{
public:
  void add( const Item & item );
  std::vector< std::string > names_sorted() const;
  double total() const;
private:
  std::map< std::string, Item > items_;
  std::set< std::string > seen_;
}};
}} // namespace {ns}
#endif
"""
    source = f"""#include "{ns}.hpp"
#include <numeric>
namespace {ns} {{
void Inventory::add( const Item & item ) {{
  seen_.insert( item.name );
  auto & slot = items_[ item.name ];
  slot.name = item.name;
  slot.count += item.count;
  slot.prices.insert( slot.prices.end(), item.prices.begin(), item.prices.end() );
}}
std::vector< std::string > Inventory::names_sorted() const {{
  std::vector< std::string > names;
  for ( const auto & entry : items_ ) names.push_back( entry.first );
  std::sort( names.begin(), names.end(), std::greater< std::string >() );
  return names;
}}
double Inventory::total() const {{
  double sum = 0;
  for ( const auto & entry : items_ )
    sum += entry.second.count * std::accumulate( entry.second.prices.begin(), entry.second.prices.end(), 0.0 );
  return sum;
}}
std::string report( const Inventory & inventory ) {{
  return shared::joined( inventory.names_sorted(), ", " ) + ": " + std::to_string( inventory.total() );
}}
}} // namespace {ns}
"""
    return header, source


def write_project(out: Path, units: list[tuple[str, int, int, int]], plain: int = 0) -> None:
    """The machines' TUs, then ``plain`` ordinary ones (a mixed project)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "shared").mkdir(exist_ok=True)
    (out / "shared" / "util.hpp").write_text(SHARED_HEADER)
    sources = [(ns, machine_source(ns, count, depth, regions)) for ns, count, depth, regions in units]
    sources += [(f"plain_{i}", plain_source(f"plain_{i}")) for i in range(plain)]
    entries = []
    for ns, (header, source) in sources:
        (out / f"{ns}.hpp").write_text(header)
        (out / f"{ns}.cpp").write_text(source)
        entries.append(
            {
                "directory": str(out.resolve()),
                "file": f"{ns}.cpp",
                "arguments": ["c++", "-std=c++17", "-I.", "-c", f"{ns}.cpp", "-o", f"{ns}.o"],
            }
        )
    (out / "compile_commands.json").write_text(json.dumps(entries, indent=1) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--tus", type=int, default=50)
    parser.add_argument("--states", type=int, default=20, help="states per machine")
    parser.add_argument("--depth", type=int, default=3)
    parser.add_argument("--regions", type=int, default=2)
    parser.add_argument("--big", type=int, metavar="N", help="one TU with an N-state machine instead")
    parser.add_argument("--plain", type=int, default=0, metavar="N", help="also N ordinary TUs (a mixed project)")
    args = parser.parse_args()
    if args.big:
        units = [("big", args.big, args.depth, args.regions)]
    else:
        units = [(f"unit_{i}", args.states, args.depth, args.regions) for i in range(args.tus)]
    write_project(args.out, units, args.plain)


if __name__ == "__main__":
    main()
