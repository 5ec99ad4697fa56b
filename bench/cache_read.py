"""Time the facts cache's reading alone, in one process: every entry of a filled cache.

    python bench/cache_read.py PROJECT CACHE [--repeat 20]

PROJECT holds a compile_commands.json whose TUs are all in CACHE (a ``sclint check -p
PROJECT --cache-dir CACHE`` filled it).  Each repeat builds a new FactsCache, as a run
does (so every file stamp is checked again), and reads every TU's entry; the figure is
the median of the CPU time.  A warm run's own figure swings by more than this part of
it costs, so a change to the entries' format is measured here too.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sclint.analyzer.cache import FactsCache  # noqa: E402
from sclint.analyzer.compdb import load_database  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("project", type=Path)
    parser.add_argument("cache", type=Path)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    commands = load_database(args.project / "compile_commands.json")
    times = []
    for _ in range(args.repeat):
        start = time.process_time()  # CPU time: this machine is shared, wall time mostly waits
        cache = FactsCache(args.cache)
        hits = sum(cache.get(command) is not None for command in commands)
        times.append(time.process_time() - start)
    if hits != len(commands):
        raise SystemExit(f"only {hits} of {len(commands)} TUs are in {args.cache}: fill it first")
    print(
        f"{len(commands)} entries read in {statistics.median(times) * 1000:.1f} ms of CPU "
        f"(median of {args.repeat}; min {min(times) * 1000:.1f}, max {max(times) * 1000:.1f})"
    )


if __name__ == "__main__":
    main()
