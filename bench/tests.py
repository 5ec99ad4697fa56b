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
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from generate import write_project  # noqa: E402  (bench/generate.py)
from path import SCLINT, beyond_model  # noqa: E402  (bench/path.py)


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
        beyond_model(runs, project, args.repeat, args.states, "sclint tests --no-cache", "tests")
    return 0


if __name__ == "__main__":
    sys.exit(main())
