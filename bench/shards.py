"""Time N shards (``sclint facts --shard K/N``) and their merge against one whole run.

    python bench/shards.py PROJECT [--shards 3] [--repeat 3] [--baseline 'unit_*.cpp']

PROJECT holds a compile_commands.json (bench/generate.py writes one).  Each repeat
times, one after the other (round robin, as bench/run.py does): clang++ -fsyntax-only
on the --baseline TUs, one cold ``sclint check --jobs 1``, each cold shard with
``--jobs 1`` (in CI each is a machine of its own: the matrix's time is the slowest
shard's, plus the merge) and ``sclint check --facts`` of the N files.  Figures are
medians, wall and CPU seconds, with ratios to clang.  It also checks that the merge's
JSON report is the whole run's.  Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from run import CPU, clang_total, timed  # noqa: E402
from startup import installed  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("project", type=Path)
    parser.add_argument("--shards", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--baseline", default="*", metavar="GLOB", help="time clang on these TUs only (file names)")
    parser.add_argument("--clang", default=shutil.which("clang++") or "clang++")
    parser.add_argument("--sclint", help="the sclint script to time (default: this checkout, installed anew)")
    args = parser.parse_args()
    project, count = args.project.resolve(), args.shards
    scratch = Path(tempfile.mkdtemp(prefix="sclint-shards-"))
    sclint = args.sclint or str(installed(scratch))
    files = [str(scratch / f"facts-{k}.json") for k in range(1, count + 1)]
    rows: dict[str, list[tuple[float, float]]] = {}

    def measure(name: str, run) -> None:
        CPU.clear()
        wall = run()
        rows.setdefault(name, []).append((wall, sum(CPU)))

    whole = [sclint, "check", "-p", str(project), "--exit-zero", "--jobs", "1", "--no-cache", "--format", "json"]
    for _ in range(args.repeat):
        measure("clang", lambda: clang_total(project, args.clang, args.baseline))
        measure("whole", lambda: timed(whole + ["-o", str(scratch / "whole.json")], project)[0])
        for k in range(1, count + 1):
            shard = [sclint, "facts", "-p", str(project), "--jobs", "1", "--no-cache", f"--shard={k}/{count}"]
            measure(f"shard {k}", lambda shard=shard, k=k: timed(shard + ["-o", files[k - 1]], project)[0])
        merge = [sclint, "check", "--facts", *files, "--exit-zero", "--no-cache", "--format", "json"]
        measure("merge", lambda merge=merge: timed(merge + ["-o", str(scratch / "merged.json")], project)[0])
        if (scratch / "whole.json").read_bytes() != (scratch / "merged.json").read_bytes():
            raise SystemExit("the merge's report differs from the whole run's")

    median = {
        name: (statistics.median(w for w, _ in runs), statistics.median(c for _, c in runs))
        for name, runs in rows.items()
    }
    slowest = max((median[f"shard {k}"] for k in range(1, count + 1)), key=lambda m: m[0])
    median["matrix (slowest shard + merge)"] = (slowest[0] + median["merge"][0], slowest[1] + median["merge"][1])
    clang_wall, clang_cpu = median["clang"]
    print(f"{project}: {count} shards, medians of {args.repeat}; ratios to clang on '{args.baseline}'")
    print(f"{'':32} {'wall s':>8} {'ratio':>7} {'CPU s':>8} {'ratio':>7}")
    for name, (wall, cpu) in median.items():
        print(f"{name:32} {wall:8.2f} {wall / clang_wall:7.3f} {cpu:8.2f} {cpu / clang_cpu:7.3f}")
    for name, runs in rows.items():
        print(f"{name}: wall {' '.join(f'{w:.2f}' for w, _ in runs)}; CPU {' '.join(f'{c:.2f}' for _, c in runs)}")
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
