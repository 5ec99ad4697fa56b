"""What ``sclint tests`` costs on a generated 200-state machine, against one parse of its TU.

    python bench/tests.py [--states 200] [--repeat 5]

Writes the machine bench/path.py measures (bench/generate.py's ``--big`` project) and
times, round robin in each repeat: ``clang++ -fsyntax-only`` of the TU (the baseline),
``sclint model --no-cache`` (the parse and the model: what every command pays) and
``sclint tests --no-cache --framework gtest`` (the parse, the tour, the C++ test).
Prints each run and the medians as ratios to clang; ``tests - model`` is what the tour
and the writing cost beyond the parse.  It also times the tour alone in process
(``sclint.tour.tour``) and says how many sequences, steps and reactions it has.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from generate import write_project  # noqa: E402  (bench/generate.py)
from path import SCLINT, timed  # noqa: E402  (bench/path.py)


def tour_alone(project: Path) -> tuple[str, float, float]:
    """(what the tour holds, its wall and CPU seconds in process, the analysis aside)."""
    from sclint.analyzer import Request, analyze
    from sclint.simulator import Simulator
    from sclint.tour import tour

    model = analyze(Request(paths=[str(project / "big.cpp")], extra_args=["-I", str(project)], cache_dir=None))
    machine = next(iter(model.machines.values()))
    start, cpu = time.perf_counter(), time.process_time()
    found = tour(Simulator(model, machine))
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    steps = sum(len(sequence) - 1 for sequence in found.sequences)
    said = (
        f"{len(found.sequences)} sequences, {steps} events, {found.taken} of {found.reactions} reactions taken"
        f"{', bounds: ' + '; '.join(found.bounds) if found.bounds else ''}"
    )
    return said, seconds, cpu


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="sclint-bench-tests-") as folder:
        project = Path(folder)
        write_project(project, [("big", args.states, 3, 2)])
        said, tour_s, tour_cpu = tour_alone(project)
        print(f"{args.states} states: {said}")
        print(f"tour alone (sclint.tour.tour, in process): {tour_s:.3f} s, {tour_cpu:.3f} s CPU")
        runs = {
            "clang++ -fsyntax-only": ["clang++", "-std=c++17", "-I.", "-fsyntax-only", "big.cpp"],
            "sclint model --no-cache": [*SCLINT, "model", "--no-cache", "-p", ".", "-o", "model.json"],
            "sclint tests --no-cache": [
                *SCLINT,
                *("tests", "--no-cache", "-p", ".", "--framework", "gtest", "-o", "tour_test.cpp"),
            ],
        }
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in runs}
        for repeat in range(args.repeat):
            for name, argv in runs.items():
                times[name].append(timed(argv, project))
            print(
                f"run {repeat + 1}: "
                + ", ".join(f"{name} {t[-1][0]:.2f} s / {t[-1][1]:.2f} s CPU" for name, t in times.items())
            )
        wall = {name: statistics.median(w for w, _ in t) for name, t in times.items()}
        cpu = {name: statistics.median(c for _, c in t) for name, t in times.items()}
        base_wall, base_cpu = wall["clang++ -fsyntax-only"], cpu["clang++ -fsyntax-only"]
        print(f"\n| {args.states} states (medians of {args.repeat}) | wall s | ratio | CPU s | ratio |")
        print("| --- | ---: | ---: | ---: | ---: |")
        for name in runs:
            print(
                f"| {name} | {wall[name]:.2f} | {wall[name] / base_wall:.3f} "
                f"| {cpu[name]:.2f} | {cpu[name] / base_cpu:.3f} |"
            )
        beyond_wall = wall["sclint tests --no-cache"] - wall["sclint model --no-cache"]
        beyond_cpu = cpu["sclint tests --no-cache"] - cpu["sclint model --no-cache"]
        print(
            f"| tests beyond model | {beyond_wall:.2f} | {beyond_wall / base_wall:.3f} | {beyond_cpu:.2f} "
            f"| {beyond_cpu / base_cpu:.3f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
