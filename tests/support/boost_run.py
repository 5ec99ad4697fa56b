"""Generated charts run by the real Boost.Statechart and by sclint's simulator, compared.

``build(batches, folder)`` writes each batch of tests/charts.py's charts (one file, its
events posted here and there) as a program: the charts, then a driver that runs each
machine on ``SEQUENCES`` event sequences of ``STEPS`` events.  One precompiled header
holds Boost and the charts' support code; the programs compile at -O0, in parallel.
``run(program)`` runs one and reads what it printed; ``compare(model, chart, runs)``
replays every sequence on the simulator and lists the differences.

Each sequence runs in a process of its own (fork()), so that a machine that posts
events without end, or crashes, ends only its own sequence.  The program decides
everything from a seed and prints it, one line each:

    M <chart> <sequence>          a sequence begins
    E <event>                     the next event sent (an event name of the chart, or Other)
    C <what> <line> <k>           support::choose() chose alternative k (<what>: "post",
                                  or "<state> <event>" for a react()'s result)
    S <state<outer<...> ...       after initiate() and after each event: Boost's list of
                                  active innermost states in order, each with its outer
                                  states (state_begin()/state_end(), outer_state_ptr())
    O                             more than MAX_POSTS events posted for one event: stopped
    X <why>                       the sequence's process did not end normally
"""

from __future__ import annotations

import os
import subprocess
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from charts import CATCH_ALL, PRELUDE_HEADER, Batch, Chart, emit
from sclint.model import Machine, Model
from sclint.simulator import Choice, Configuration, Simulator

SEQUENCES = 6  # event sequences per chart
STEPS = 10  # events per sequence
#: Posts for one event beyond which a sequence stops, in the program and the simulator.
MAX_POSTS = 24
#: The event no chart names (only catch-all reactions take it).
OTHER_EVENT = "harness::Other"
#: g++'s garbage collector, which these template-heavy programs keep busy, runs less
#: often with a larger heap: a tenth less compile time.
FLAGS = ["-std=c++17", "-O0", "-w", "--param", "ggc-min-expand=400", "--param", "ggc-min-heapsize=1048576"]

DRIVER_HEAD = r"""
#include <cxxabi.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <typeinfo>
#include <vector>

namespace harness
{
  struct Other : sc::event< Other > {};

  // choose() from a seeded generator, every choice and event printed; posts counted.
  struct Recorder : support::Harness
  {
    explicit Recorder( unsigned long long seed ) : state( seed * 2654435761ULL + 88172645463325252ULL ) {}

    unsigned next()
    {
      state ^= state << 13;
      state ^= state >> 7;
      state ^= state << 17;
      return static_cast< unsigned >( state >> 11 );
    }

    int choose( int alternatives, const char * what, int line )
    {
      const int chosen = static_cast< int >( next() % static_cast< unsigned >( alternatives ) );
      std::printf( "C %s %d %d\n", what, line, chosen );
      return chosen;
    }

    void posted()
    {
      if ( ++posts > MAX_POSTS )
      {
        std::printf( "O\n" );
        std::fflush( stdout );
        _exit( 0 );
      }
    }

    unsigned long long state;
    int posts = 0;
  };

  inline void print_name( const std::type_info & type )
  {
    int status = 0;
    char * name = abi::__cxa_demangle( type.name(), 0, 0, &status );
    std::printf( "%s", status == 0 ? name : type.name() );
    std::free( name );
  }

  template< class Machine >
  void print_states( const Machine & machine )
  {
    std::printf( "S" );
    for ( typename Machine::state_iterator leaf = machine.state_begin(); leaf != machine.state_end(); ++leaf )
    {
      std::printf( " " );
      for ( const typename Machine::state_base_type * state = &*leaf; state; state = state->outer_state_ptr() )
      {
        print_name( typeid( *state ) );
        if ( state->outer_state_ptr() ) std::printf( "<" );
      }
    }
    std::printf( "\n" );
  }

  // Each sequence in a child process: the machine initiated, then STEPS events.
  template< class Machine >
  void run( int chart, const std::vector< std::pair< const char *, void ( * )( Machine & ) > > & events )
  {
    for ( int sequence = 0; sequence < SEQUENCES; ++sequence )
    {
      std::fflush( stdout );
      const pid_t child = fork();
      if ( child == 0 )
      {
        Recorder recorder( chart * 1000003ULL + sequence );
        support::harness() = &recorder;
        std::printf( "M %d %d\n", chart, sequence );
        Machine * machine = new Machine;  // never destroyed: its destructors would post
        machine->initiate();
        print_states( *machine );
        for ( int step = 0; step < STEPS; ++step )
        {
          const auto & event = events[ recorder.next() % events.size() ];
          std::printf( "E %s\n", event.first );
          recorder.posts = 0;
          event.second( *machine );
          print_states( *machine );
        }
        std::fflush( stdout );
        _exit( 0 );
      }
      int status = 0;
      waitpid( child, &status, 0 );
      if ( !WIFEXITED( status ) || WEXITSTATUS( status ) != 0 )
      {
        std::printf( "X status %d\n", status );
      }
    }
  }
}
"""


def driver_source(batch: Batch) -> str:
    """The program's own part: a run of each chart, after the charts' file."""
    lines = [
        f'#include "{PRELUDE_HEADER}"',
        f"#define SEQUENCES {SEQUENCES}",
        f"#define STEPS {STEPS}",
        f"#define MAX_POSTS {MAX_POSTS}",
        DRIVER_HEAD,
        '#include "chart.cpp"',
        "",
        "int main()",
        "{",
        "  std::setvbuf( stdout, 0, _IOFBF, 1 << 16 );",
    ]
    for number, chart in enumerate(batch.charts):
        machine = chart.qual(chart.machine)
        events = [*(chart.qual(e) for e in chart.events), OTHER_EVENT]
        senders = ", ".join(f'{{ "{e}", []( {machine} & m ) {{ m.process_event( {e}() ); }} }}' for e in events)
        lines.append(f"  harness::run< {machine} >( {number}, {{ {senders} }} );")
    lines += ["  std::fflush( stdout );", "  return 0;", "}", ""]
    return "\n".join(lines)


@dataclass
class Program:
    """One batch's program: its folder, the charts, and the executable once built."""

    folder: Path
    batch: Batch
    executable: Path | None = None
    errors: str = ""  # g++'s, when it did not build


def build(batches: list[Batch], root: Path, jobs: int | None = None) -> list[Program]:
    """Each batch as a program under ``root``: the precompiled header first, then every
    program, ``jobs`` at a time (default: the number of CPUs)."""
    programs = []
    for number, batch in enumerate(batches):
        folder = root / f"batch{number}"
        folder.mkdir(parents=True)
        emit(batch, folder, prelude_apart=True)
        (folder / "driver.cpp").write_text(driver_source(batch))
        programs.append(Program(folder, batch))
    # One precompiled prelude, shared: g++ takes prelude.hpp.gch wherever prelude.hpp is.
    header = root / PRELUDE_HEADER
    header.write_text((programs[0].folder / PRELUDE_HEADER).read_text())
    subprocess.run(["g++", *FLAGS, "-x", "c++-header", str(header), "-o", f"{header}.gch"], check=True)
    for program in programs:
        (program.folder / PRELUDE_HEADER).unlink()

    def compile_one(program: Program) -> Program:
        executable = program.folder / "driver"
        done = subprocess.run(
            ["g++", *FLAGS, "-I", str(root), "driver.cpp", "-o", str(executable)],
            cwd=program.folder,
            capture_output=True,
            text=True,
        )
        if done.returncode == 0:
            program.executable = executable
        else:
            program.errors = done.stderr[-4000:]
        return program

    with ThreadPoolExecutor(jobs or os.cpu_count() or 1) as pool:
        return list(pool.map(compile_one, programs))


# -- what the program printed -----------------------------------------------------------


@dataclass
class Moment:
    """After initiate() (event None) or after one event: what the program did and showed."""

    event: str | None
    choices: list[tuple] = field(default_factory=list)  # ("post", line, posted) or ("result", what, line, k)
    states: list[list[str]] | None = None  # each innermost state with its outer states; None: stopped
    stopped: str | None = None  # "posts" (more than MAX_POSTS) or the X line's reason


@dataclass
class Sequence:
    chart: int
    number: int
    moments: list[Moment] = field(default_factory=list)


def run(program: Program) -> list[Sequence]:
    """The program's output, by sequence."""
    done = subprocess.run([str(program.executable)], capture_output=True, text=True, timeout=600, check=True)
    sequences: list[Sequence] = []
    for line in done.stdout.splitlines():
        kind, _, rest = line.partition(" ")
        if kind == "M":
            chart, number = map(int, rest.split())
            sequences.append(Sequence(chart, number, [Moment(None)]))
            continue
        moment = sequences[-1].moments[-1]
        if kind == "E":
            sequences[-1].moments.append(Moment(rest))
        elif kind == "C":
            words = rest.split()
            if words[0] == "post":
                moment.choices.append(("post", int(words[1]), words[2] == "1"))
            else:
                moment.choices.append(("result", " ".join(words[:-2]), int(words[-2]), int(words[-1])))
        elif kind == "S":
            moment.states = [chain.split("<") for chain in rest.split()]
        elif kind == "O":
            moment.stopped = "posts"
        elif kind == "X":
            moment.stopped = rest
    return sequences


# -- the comparison ---------------------------------------------------------------------


class Replay:
    """One chart's machine in the simulator, driven by what a program printed."""

    def __init__(self, model: Model, chart: Chart):
        self.model = model
        self.chart = chart
        self.machine: Machine = next(m for m in model.machines.values() if m.name == chart.qual(chart.machine))
        self.simulator = Simulator(model, self.machine, max_posts=MAX_POSTS)
        self.by_name = {e.name: e.usr for e in model.events.values()}
        self.reactions = {(r.location, r.state): r for r in self.machine.reactions()}
        #: "<state> <event>" (a react()'s name for its choice) -> its reaction and results
        self.results = {}
        for spec in chart.states:
            for reaction in spec.reactions:
                if reaction.kind == "custom":
                    event = reaction.event if reaction.event != CATCH_ALL else "event_base"
                    self.results[f"{chart.qual(spec.name)} {event}"] = (spec, reaction)

    def expected_choices(self, printed: list[tuple]) -> list[tuple]:
        """The program's choices as the simulator names them; a react() whose
        alternatives are one and the same to the model makes no choice there."""
        said = []
        for choice in printed:
            if choice[0] == "post":
                said.append(choice)
                continue
            _, what, _, chosen = choice
            spec, reaction = self.results[what]
            alternatives = {self._alternative(spec, r) for r in reaction.results}
            if len(alternatives) > 1:
                said.append(("result", self._alternative(spec, reaction.results[chosen])))
        return said

    def _alternative(self, spec, result) -> tuple:
        """A react()'s result as the model tells results apart: kind, target, history, action."""
        if result.kind != "transit":
            return (self.chart.qual(spec.name), result.kind, None, None, False)
        return (
            self.chart.qual(spec.name),
            "transit",
            self.chart.qual(result.target),
            result.history,
            result.with_action,
        )

    def simulated_choices(self, choices: tuple[Choice, ...]) -> list[tuple]:
        said = []
        for choice in choices:
            if choice.result in ("posted", "not posted"):
                said.append(("post", choice.location.line, choice.result == "posted"))
                continue
            state = next(r.state for (where, _), r in self.reactions.items() if where == choice.location)
            if choice.transit is None:
                said.append(("result", (self.model.name(state), choice.result, None, None, False)))
            else:
                transit = choice.transit
                target = self.model.name(transit.target)
                said.append(
                    ("result", (self.model.name(state), "transit", target, transit.history, bool(transit.action)))
                )
        return said

    def states_of(self, configuration: Configuration) -> list[list[str]]:
        chains = []
        for leaf in configuration.leaves:
            chain = [leaf, *self.machine.ancestors(leaf)]
            chains.append([self.model.name(u) for u in chain])
        return chains

    def differences(self, sequence: Sequence) -> list[str]:
        """Where the simulator and the program part ways in one sequence (at most the first)."""
        configuration = None
        for step, moment in enumerate(sequence.moments):
            said = f"chart {sequence.chart} ({self.machine.name}), sequence {sequence.number}, step {step}"
            if moment.stopped not in (None, "posts"):
                return [f"{said}: the program's process ended with {moment.stopped}"]
            wanted = self.expected_choices(moment.choices)

            def keep(choices, wanted=wanted) -> bool:  # the way Boost went, of the simulator's
                return self.simulated_choices(choices) == wanted[: len(choices)]

            if moment.event is None:
                outcomes = self.simulator.initiate(keep)
            else:
                # harness::Other is the driver's, not in the charts' model: no reaction names it
                outcomes = self.simulator.step(configuration, self.by_name.get(moment.event, moment.event), keep)
            matching = [o for o in outcomes if self.simulated_choices(o.choices) == wanted]
            if len(matching) != 1:
                offered = [self.simulated_choices(o.choices) for o in outcomes]
                return [f"{said} ({moment.event}): Boost chose {wanted}, the simulator offers {offered}"]
            [outcome] = matching
            if moment.stopped == "posts":
                if outcome.limit is None or "events posted" not in outcome.limit:
                    return [f"{said} ({moment.event}): Boost posted more than {MAX_POSTS} events, the simulator not"]
                return []
            if outcome.limit is not None:
                return [f"{said} ({moment.event}): the simulator stopped ({outcome.limit}), Boost did not"]
            simulated = self.states_of(outcome.configuration)
            if simulated != moment.states:
                return [f"{said} ({moment.event}): Boost {moment.states}, simulator {simulated}"]
            configuration = outcome.configuration
        return []
