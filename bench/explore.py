"""What the behaviour rules' exploration costs on the Boost differential's generated charts,
this checkout's simulator against another's, in one run and on one model.

    python bench/explore.py [--batch 6] [--repeat 3] [--against DIR] [--top 5]

Writes one batch of the charts the Boost differential draws (tests/integration/
test_boost_differential.py's ``drawn()``: batch 6 of the 12 of ``make test``, one TU of
25 charts), analyses it once with libclang, and explores each machine as the behaviour
rules do (sclint/rules/_behaviour.py: ``explore`` with at most 10,000 configurations),
CPU seconds of this process (``time.process_time``), the medians of ``--repeat`` rounds.
``--against DIR`` (another checkout, e.g. ``git -C REPO archive main sclint | tar -x -C
DIR``) also loads DIR's sclint/simulator.py on the same model, taken in turn with this
one in each round; the two explorations must be the same (edges, outcomes, bounds), or
the run stops.  The model is this checkout's: DIR's simulator must read the same model
classes.  Prints the machines that cost the most, with their configurations, edges and
stopped outcomes, then the totals.  Benchmarks are not tests: nothing here asserts a
time.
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

from charts import emit  # noqa: E402  (tests/support/charts.py)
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


def configuration_of(configuration) -> tuple | None:
    if configuration is None:
        return None
    c = configuration
    return (c.leaves, c.shallow, c.deep, sorted(c.deferring), c.deferred, c.timers)


def shape(found) -> list:
    """What two simulators must agree on, as plain values (two modules' dataclasses are
    never equal): every edge, its outcome whole, and the search's results."""
    edges = []
    for edge in found.edges:
        outcome = edge.outcome
        dispatches = [
            (d.event, d.origin, d.result, id(d.reaction), d.state, d.post, d.leaves, d.exited, d.entered, id(d.timer))
            for d in outcome.dispatches
        ]
        choices = [(c.location, c.result, c.transit) for c in outcome.choices]
        edge_of = (configuration_of(edge.source), edge.event, id(edge.timer))
        edges.append((edge_of, configuration_of(outcome.configuration), dispatches, choices, outcome.limit))
    at = {id(edge): number for number, edge in enumerate(found.edges)}
    first = [(configuration_of(c), at[id(e)]) for c, e in found.first.items()]
    return [edges, first, found.bounds, [at[id(edge)] for edge in found.stopped]]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=6, help=f"which of drawn({PROGRAMS})'s batches")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--against", type=Path, help="another checkout whose simulator to time on the same model")
    parser.add_argument("--top", type=int, default=5, help="machines listed, the costliest first")
    arguments = parser.parse_args()
    simulators = {"this": this}
    if arguments.against is not None:
        simulators["against"] = simulator_of(arguments.against)
    with tempfile.TemporaryDirectory() as folder:
        [unit] = emit(drawn(PROGRAMS)[arguments.batch], Path(folder))
        lines = len(unit.read_text().splitlines())
        model = analyze(Request(paths=[str(unit)], cache_dir=None))
    print(f"batch {arguments.batch} of drawn({PROGRAMS}): {lines:,} lines, {len(model.machines)} machines")
    seconds: dict[str, dict[str, list[float]]] = {name: {} for name in simulators}
    counts: dict[str, tuple[int, int, int]] = {}
    for round_ in range(arguments.repeat):
        for machine in model.machines.values():
            shapes = []
            for name, module in simulators.items():
                cost, found = explored(module, model, machine)
                seconds[name].setdefault(machine.name, []).append(cost)
                if round_ == 0:
                    shapes.append(shape(found))
                counts[machine.name] = (len(found.first), len(found.edges), len(found.stopped))
                del found
            if any(other != shapes[0] for other in shapes[1:]):
                sys.exit(f"{machine.name}: the simulators explore it differently")
        print(
            f"round {round_ + 1}: "
            + ", ".join(f"{n} {sum(s[-1] for s in t.values()):.2f} s" for n, t in seconds.items())
        )
    median = {name: {m: statistics.median(s) for m, s in by.items()} for name, by in seconds.items()}
    costliest = sorted(counts, key=lambda m: -median["this"][m])[: arguments.top]
    names = list(simulators)
    print(
        f"\n| machine (CPU s, medians of {arguments.repeat}) | configurations | edges | stopped | "
        + " | ".join(names)
        + " |"
    )
    print("| --- | ---: | ---: | ---: | " + " | ".join("---:" for _ in names) + " |")
    for machine in costliest:
        cells = " | ".join(f"{median[n][machine]:.2f}" for n in names)
        print(f"| {machine} | {counts[machine][0]:,} | {counts[machine][1]:,} | {counts[machine][2]:,} | {cells} |")
    totals = {n: sum(median[n].values()) for n in names}
    edges = sum(c[1] for c in counts.values())
    stopped = sum(c[2] for c in counts.values())
    cells = " | ".join(f"{totals[n]:.2f}" for n in names)
    print(f"| all {len(counts)} | {sum(c[0] for c in counts.values()):,} | {edges:,} | {stopped:,} | {cells} |")
    if "against" in totals:
        print(f"\nthis / against: {totals['this'] / totals['against']:.3f}")


if __name__ == "__main__":
    main()
