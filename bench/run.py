"""Time sclint against ``clang++ -fsyntax-only`` on the same files and flags, in one run.

    python bench/run.py PROJECT [--repeat 3] [--baseline 'unit_*.cpp']

PROJECT holds a compile_commands.json (bench/generate.py writes one; for the Boost
examples, pass --sources FOLDER to write one into a scratch folder).  Each figure is
the median of --repeat runs; ratios are to clang's sequential total over all TUs
(with --baseline GLOB, over the TUs whose file name matches: the statechart TUs of a
mixed project, which is all that sclint needs to parse):

    clang        clang++ -fsyntax-only, one TU after the other
    cold -j1     sclint check --jobs 1 --no-cache
    cold -j2     sclint check --jobs 2 --no-cache
    warm         sclint check with a filled cache, nothing changed
    touched      sclint check after appending a comment to one source file
                 (and how many TUs that run parsed: cache entries it added)
    peak RSS     the largest resident set of any process of a cold -j2 run

--warm-only times the warm run alone (one cold run fills the cache, or give a filled
one with --cache), in wall and CPU time: what a change to the cache's reading costs,
without the minutes of cold runs of a large project.

The baseline needs a clang++ (``--clang``; Debian: ``apt-get install clang``), which
sclint itself does not.  Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sclint.analyzer.compdb import load_database  # noqa: E402
from startup import installed  # noqa: E402

#: CPU seconds (user + system) of every timed process and the children it waited for:
#: a machine loaded by other work inflates them less than the wall time.
CPU: list[float] = []


def timed(argv: list[str], cwd: Path) -> tuple[float, int]:
    """(seconds, peak RSS in KiB of the process tree's largest process); its CPU
    seconds are appended to CPU."""
    start = time.perf_counter()
    process = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):
        raise SystemExit(f"{' '.join(argv)} exited {code}")
    CPU.append(usage.ru_utime + usage.ru_stime)
    return elapsed, usage.ru_maxrss


def median_time(argv: list[str], cwd: Path, repeat: int, before=None) -> float:
    times = []
    for _ in range(repeat):
        if before:
            before()
        times.append(timed(argv, cwd)[0])
    return statistics.median(times)


def clang_total(project: Path, clang: str, baseline: str) -> float:
    total = 0.0
    for command in load_database(project / "compile_commands.json"):
        if fnmatch.fnmatch(os.path.basename(command.file), baseline):
            total += timed([clang, "-fsyntax-only", *command.args, command.file], Path(command.directory))[0]
    return total


def database_for_sources(sources: Path, scratch: Path) -> Path:
    """A compile_commands.json over every .cpp below ``sources`` (the Boost examples)."""
    scratch.mkdir(parents=True, exist_ok=True)
    entries = [
        {"directory": str(cpp.parent), "file": str(cpp), "arguments": ["c++", "-std=c++17", "-c", str(cpp)]}
        for cpp in sorted(sources.rglob("*.cpp"))
    ]
    (scratch / "compile_commands.json").write_text(json.dumps(entries, indent=1))
    return scratch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("project", type=Path, nargs="?")
    parser.add_argument("--sources", type=Path, help="make a database over these sources instead")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--baseline", default="*", metavar="GLOB", help="time clang on these TUs only (file names)")
    parser.add_argument("--clang", default=shutil.which("clang++") or "clang++")
    parser.add_argument("--sclint", help="the sclint script to time (default: this checkout, installed anew)")
    parser.add_argument("--warm-only", action="store_true", help="time the warm run alone")
    parser.add_argument("--cache", type=Path, help="with --warm-only: a cache already filled for PROJECT")
    args = parser.parse_args()

    scratch = Path(tempfile.mkdtemp(prefix="sclint-bench-"))
    sclint = args.sclint or str(installed(scratch))  # as a user's: from a wheel, byte-compiled
    project = database_for_sources(args.sources, scratch / "db") if args.sources else args.project.resolve()
    commands = load_database(project / "compile_commands.json")
    check = [sclint, "check", "-p", str(project), "--exit-zero"]
    cache = args.cache or scratch / "cache"
    rows = []

    # Round robin: this machine's speed drifts by more than the gaps to measure, so
    # each repeat times clang and both cold runs back to back, and the medians are taken.
    cold = {"clang": [], "cold -j1": [], "cold -j2": []}
    warm = check + ["--jobs", "2", "--cache-dir", str(cache)]
    if args.warm_only:
        if not args.cache:
            timed(warm, project)  # fill the cache
        CPU.clear()
        times, cpu = [timed(warm, project)[0] for _ in range(args.repeat)], list(CPU)
        print(f"{len(commands)} translation units in {project}; warm runs only")
        print(f"warm       each run: {' '.join(f'{t:.3f}' for t in times)}")
        # CPU time too: on a machine shared with other work, wall time is mostly waiting
        print(f"warm       median {statistics.median(times):.3f} s, CPU (user + system) {statistics.median(cpu):.3f} s")
        shutil.rmtree(scratch, ignore_errors=True)
        return
    cpu = {name: [] for name in cold}
    for _ in range(args.repeat):
        CPU.clear()
        cold["clang"].append(clang_total(project, args.clang, args.baseline))
        cpu["clang"].append(sum(CPU))
        for jobs in (1, 2):
            CPU.clear()
            cold[f"cold -j{jobs}"].append(timed(check + ["--jobs", str(jobs), "--no-cache"], project)[0])
            cpu[f"cold -j{jobs}"].append(sum(CPU))
    base = statistics.median(cold["clang"])
    rows += [(name, statistics.median(times)) for name, times in cold.items()]
    _, peak = timed(check + ["--jobs", "2", "--no-cache"], project)

    timed(warm, project)  # fill the cache
    rows.append(("warm", median_time(warm, project, args.repeat)))

    victim = Path(commands[0].file)
    original = victim.read_bytes()
    entries_before = len(list(cache.glob("*/*")))
    touches = iter(range(10**6))

    def touch():
        victim.write_bytes(original + f"\n// bench touch {next(touches)}\n".encode())

    try:
        rows.append(("touched", median_time(warm, project, args.repeat, before=touch)))
    finally:
        victim.write_bytes(original)
    reparsed = (len(list(cache.glob("*/*"))) - entries_before) / args.repeat

    baseline = sum(fnmatch.fnmatch(os.path.basename(c.file), args.baseline) for c in commands)
    print(f"{len(commands)} translation units in {project}, clang on {baseline}; medians of {args.repeat} runs")
    for name, times in cold.items():
        print(f"{name:10} each run: {' '.join(f'{t:.2f}' for t in times)}")
    for name, times in cpu.items():
        ratio = statistics.median(times) / statistics.median(cpu["clang"])
        print(f"{name:10} CPU s:    {' '.join(f'{t:.2f}' for t in times)}  (median ratio {ratio:.3f})")
    print(f"{'':10} {'seconds':>9} {'ratio':>7}")
    for name, seconds in rows:
        print(f"{name:10} {seconds:9.2f} {seconds / base:7.3f}")
    print(f"touched run parsed {reparsed:g} translation unit(s)")
    print(f"peak RSS {peak / 1024:.0f} MiB (cold -j2, largest process)")
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
