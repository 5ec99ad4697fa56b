"""What ``sclint path`` costs on a generated 200-state machine, against one parse of its TU.

    python bench/path.py [--states 200] [--repeat 5]

Writes bench/generate.py's ``--big`` project (one TU, one machine: states nested 3
deep, the first composite with 2 orthogonal regions, every third reaction a custom one
whose react() may return either of two transits) and times, round robin in each
repeat: ``clang++ -fsyntax-only`` of the TU (the baseline), ``sclint model --no-cache``
(the parse and the model: what every command pays), and ``sclint path --no-cache --to``
the state that takes the longest sequence to reach (found once, in process, beforehand).
Prints each run and the medians as ratios to clang; ``path - model`` is what the
search costs beyond the parse.  It also times the search alone in process
(``sclint.simulator.route``), and says how many configurations it visited.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from generate import write_project  # noqa: E402  (bench/generate.py)

SCLINT = [sys.executable, "-m", "sclint"]


def timed(argv: list[str], cwd: Path) -> tuple[float, float]:
    """(wall, CPU) seconds of one run, the CPU of the children it waited for."""
    before, start = os.times(), time.perf_counter()
    subprocess.run(argv, cwd=cwd, check=True, stdout=subprocess.DEVNULL)
    wall, after = time.perf_counter() - start, os.times()
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def beyond_model(runs: dict[str, list[str]], project: Path, repeat: int, states: int, command: str, label: str) -> None:
    """Times ``runs`` round robin, ``repeat`` times, in ``project``; prints each round, then
    the medians as ratios to ``clang++ -fsyntax-only`` and what ``command`` costs beyond
    ``sclint model --no-cache`` (the parse and the model every command pays)."""
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in runs}
    for round_ in range(repeat):
        for name, argv in runs.items():
            times[name].append(timed(argv, project))
        print(
            f"run {round_ + 1}: "
            + ", ".join(f"{name} {t[-1][0]:.2f} s / {t[-1][1]:.2f} s CPU" for name, t in times.items())
        )
    wall = {name: statistics.median(w for w, _ in t) for name, t in times.items()}
    cpu = {name: statistics.median(c for _, c in t) for name, t in times.items()}
    base_wall, base_cpu = wall["clang++ -fsyntax-only"], cpu["clang++ -fsyntax-only"]
    print(f"\n| {states} states (medians of {repeat}) | wall s | ratio | CPU s | ratio |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name in runs:
        print(
            f"| {name} | {wall[name]:.2f} | {wall[name] / base_wall:.3f} "
            f"| {cpu[name]:.2f} | {cpu[name] / base_cpu:.3f} |"
        )
    beyond_wall = wall[command] - wall["sclint model --no-cache"]
    beyond_cpu = cpu[command] - cpu["sclint model --no-cache"]
    print(
        f"| {label} beyond model | {beyond_wall:.2f} | {beyond_wall / base_wall:.3f} | {beyond_cpu:.2f} "
        f"| {beyond_cpu / base_cpu:.3f} |"
    )


def farthest_state(project: Path) -> tuple[str, int, int, float]:
    """(the state whose shortest sequence is longest, its length, configurations, search seconds)."""
    from sclint.analyzer import Request, analyze
    from sclint.simulator import Simulator, explore, route

    model = analyze(Request(paths=[str(project / "big.cpp")], extra_args=["-I", str(project)], cache_dir=None))
    machine = next(iter(model.machines.values()))
    simulator = Simulator(model, machine)
    run = explore(simulator)
    depth: dict[str, int] = {}
    for configuration in run.first:
        length = len(run.path(configuration))
        for usr in simulator.active(configuration):
            depth[usr] = min(depth.get(usr, length), length)
    usr = max(depth, key=lambda u: (depth[u], u))
    start = time.perf_counter()
    found = route(simulator, usr)
    seconds = time.perf_counter() - start
    assert found.edges is not None and found.complete
    return model.name(usr), len(found.edges) - 1, found.searched, seconds


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="sclint-bench-path-") as folder:
        project = Path(folder)
        write_project(project, [("big", args.states, 3, 2)])
        target, events, searched, search_s = farthest_state(project)
        print(f"{args.states} states: farthest state {target}, {events} events, {searched:,} configurations searched")
        print(f"search alone (sclint.simulator.route, in process): {search_s:.3f} s")
        runs = {
            "clang++ -fsyntax-only": ["clang++", "-std=c++17", "-I.", "-fsyntax-only", "big.cpp"],
            "sclint model --no-cache": [*SCLINT, "model", "--no-cache", "-p", ".", "-o", "model.json"],
            "sclint path --no-cache": [*SCLINT, "path", "--no-cache", "-p", ".", "--to", target],
        }
        beyond_model(runs, project, args.repeat, args.states, "sclint path --no-cache", "path")
    return 0


if __name__ == "__main__":
    sys.exit(main())
