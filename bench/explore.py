"""What the behaviour rules' exploration costs on the Boost differential's generated charts,
this checkout's simulator against another's, in one run and on one model.

    python bench/explore.py [--batch 6 | --posts K] [--repeat 3] [--against DIR] [--top 5]

Writes one batch of the charts the Boost differential draws (tests/integration/
test_boost_differential.py's ``drawn()``: batch 6 of the 12 of ``make test``, one TU of
25 charts), analyses it once with libclang, and explores each machine as the behaviour
rules do (sclint/rules/_behaviour.py: ``explore`` with at most 10,000 configurations),
CPU seconds of this process (``time.process_time``), the medians of ``--repeat`` rounds.
``--against DIR`` (another checkout, e.g. ``git -C REPO archive main sclint | tar -x -C
DIR``) also loads DIR's sclint/simulator.py on the same model, taken in turn with this
one in each round; the two explorations must be the same to every reader (see
``shape``), or the run stops.  The model is this checkout's: DIR's simulator must read
the same model classes.  Prints the machines that cost the most, with their
configurations, edges and stopped edges by each simulator, then the totals.
``--posts K`` explores instead a chart of two states whose second one's constructor makes
K posts that each run only sometimes (tests/support/charts.py's model of it, no parse):
2**K ways for one step.
Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import gc
import importlib.util
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPOSITORY / "tests" / "support"), str(REPOSITORY / "tests" / "integration")]

from test_boost_differential import PROGRAMS, drawn  # noqa: E402

from charts import Chart, PostSpec, ReactionSpec, StateSpec, emit, expected_model  # noqa: E402  (tests/support)
from sclint import simulator as this  # noqa: E402
from sclint.analyzer import Request, analyze  # noqa: E402
from sclint.rules._behaviour import CONFIGURATIONS  # noqa: E402


def simulator_of(checkout: Path):
    """DIR's sclint/simulator.py as a module of its own."""
    spec = importlib.util.spec_from_file_location("against_simulator", checkout / "sclint" / "simulator.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def explored(module, model, machine):
    """(CPU seconds, the exploration) of one machine, the garbage of the last collected."""
    gc.collect()
    start = time.process_time()
    found = module.explore(module.Simulator(model, machine), max_configurations=CONFIGURATIONS)
    return time.process_time() - start, found


def posting(posts: int):
    """The model of Idle, then on Ev0 Busy, whose constructor makes ``posts`` posts
    (of Ev1 and Ev2 in turn, Busy reacting to Ev1) that each run only sometimes."""
    conditional = tuple(PostSpec(f"Ev{1 + n % 2}", always=False) for n in range(posts))
    idle = StateSpec("Idle", None, 0, 0, reactions=[ReactionSpec("transition", "Ev0", target="Busy")])
    busy = StateSpec(
        "Busy", None, 0, 0, base="state", entry_posts=conditional, reactions=[ReactionSpec("in_state", "Ev1")]
    )
    return expected_model([Chart("t", "Machine", "Idle", ["Ev0", "Ev1", "Ev2"], [idle, busy], {})])


def configuration_of(configuration) -> tuple | None:
    if configuration is None:
        return None
    c = configuration
    return (c.leaves, c.shallow, c.deep, tuple(sorted(c.deferring)), c.deferred, c.timers)


def shape(found) -> list:
    """What the rules and the commands read of an exploration, as plain values (two
    modules' dataclasses are never equal): every edge in order, its outcome whole, but
    a stopped edge whose step, event and dispatches an earlier stopped edge has (a later
    way of a step past its bound, which only its choices tell apart); the
    configurations, the edge that first reached each, and the bounds."""
    edges, said = [], set()
    for edge in found.edges:
        outcome = edge.outcome
        dispatches = tuple(
            (d.event, d.origin, d.result, id(d.reaction), d.state, d.post, d.leaves, d.exited, d.entered, id(d.timer))
            for d in outcome.dispatches
        )
        edge_of = (configuration_of(edge.source), edge.event, id(edge.timer))
        if outcome.limit is not None:
            if (edge_of, dispatches) in said:
                continue
            said.add((edge_of, dispatches))
        choices = [(c.location, c.result, c.transit) for c in outcome.choices]
        edges.append((edge_of, configuration_of(outcome.configuration), dispatches, choices, outcome.limit))
    first = [(configuration_of(c), configuration_of(e.source), e.event) for c, e in found.first.items()]
    return [edges, first, found.bounds]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=6, help=f"which of drawn({PROGRAMS})'s batches")
    parser.add_argument("--posts", type=int, help="a chart whose constructor makes this many posts that may not run")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--against", type=Path, help="another checkout whose simulator to time on the same model")
    parser.add_argument("--top", type=int, default=5, help="machines listed, the costliest first")
    arguments = parser.parse_args()
    simulators = {"this": this}
    if arguments.against is not None:
        simulators["against"] = simulator_of(arguments.against)
    if arguments.posts is not None:
        model = posting(arguments.posts)
        print(f"one step of {arguments.posts} posts that may not run")
    else:
        with tempfile.TemporaryDirectory() as folder:
            [unit] = emit(drawn(PROGRAMS)[arguments.batch], Path(folder))
            lines = len(unit.read_text().splitlines())
            model = analyze(Request(paths=[str(unit)], cache_dir=None))
        print(f"batch {arguments.batch} of drawn({PROGRAMS}): {lines:,} lines, {len(model.machines)} machines")
    names = list(simulators)
    seconds: dict[str, dict[str, list[float]]] = {name: {} for name in names}
    #: by simulator and machine: (configurations, edges, stopped edges)
    counts: dict[str, dict[str, tuple[int, int, int]]] = {name: {} for name in names}
    for round_ in range(arguments.repeat):
        for machine in model.machines.values():
            shapes = []
            for name, module in simulators.items():
                cost, found = explored(module, model, machine)
                seconds[name].setdefault(machine.name, []).append(cost)
                if round_ == 0:
                    shapes.append(shape(found))
                counts[name][machine.name] = (len(found.first), len(found.edges), len(found.stopped))
                del found
            if any(other != shapes[0] for other in shapes[1:]):
                sys.exit(f"{machine.name}: the simulators explore it differently")
        print(
            f"round {round_ + 1}: "
            + ", ".join(f"{n} {sum(s[-1] for s in t.values()):.2f} s" for n, t in seconds.items())
        )
    median = {name: {m: statistics.median(s) for m, s in by.items()} for name, by in seconds.items()}
    machines = sorted(median["this"], key=lambda m: -median["this"][m])
    print(
        f"\n| machine (CPU s, medians of {arguments.repeat}) | configurations | "
        + " | ".join(f"edges, stopped ({n}) | {n}" for n in names)
        + " |"
    )
    print("| --- | ---: | " + " | ".join("---: | ---:" for _ in names) + " |")
    rows = [(m, {n: counts[n][m] for n in names}, {n: median[n][m] for n in names}) for m in machines[: arguments.top]]
    total = {n: tuple(map(sum, zip(*counts[n].values(), strict=True))) for n in names}
    rows.append((f"all {len(machines)}", total, {n: sum(median[n].values()) for n in names}))
    for label, counted, cost in rows:
        cells = " | ".join(f"{counted[n][1]:,}, {counted[n][2]:,} | {cost[n]:.3f}" for n in names)
        print(f"| {label} | {counted['this'][0]:,} | {cells} |")
    if "against" in names:
        print(f"\nthis / against: {rows[-1][2]['this'] / rows[-1][2]['against']:.3f}")


if __name__ == "__main__":
    main()
