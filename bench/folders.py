"""The Boost.Statechart examples analysed one folder per invocation, as a user or a hook would.

    python bench/folders.py [--repeat 3] [--against DIR]

Each round, for each example folder in turn: ``clang++ -fsyntax-only`` on each of its
sources, ``sclint check FOLDER --jobs 1 --no-cache`` (cold) and ``sclint check FOLDER``
with that folder's cache filled (warm, nothing changed).  Totals over the folders are
compared (medians of the rounds; wall time and CPU time, user + system), the cold and
the warm runs to clang.  The sclint timed is this checkout installed anew as pip
installs it for a user (startup.installed), unless ``--sclint`` names another.
``--against DIR`` (a checkout of another commit, e.g. ``git worktree add /tmp/before
HEAD~3``) also times DIR's sclint, installed the same way in a venv of its own, in the
same rounds: this machine's speed drifts by more between two runs than a change of
start-up moves it.  Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import tempfile
from pathlib import Path

from startup import EXAMPLES, installed, scripts_timed, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--clang", default=shutil.which("clang++") or "clang++")
    parser.add_argument("--sclint", help="the sclint script to time (default: this checkout, installed anew)")
    parser.add_argument("--against", metavar="DIR", help="also time the sclint package of this checkout")
    args = parser.parse_args()

    scratch = Path(tempfile.mkdtemp(prefix="sclint-folders-"))
    scripts = scripts_timed(Path(args.sclint) if args.sclint else installed(scratch), args.against, scratch)
    folders = sorted(p for p in EXAMPLES.iterdir() if p.is_dir() and any(p.glob("*.cpp")))
    for (suffix, script), folder in ((item, folder) for item in scripts.items() for folder in folders):
        cache = scratch / f"{folder.name}{suffix}"
        fill = [str(script), "check", "--exit-zero", "--cache-dir", str(cache), str(folder)]
        subprocess.run(fill, capture_output=True, check=False)  # fill each folder's cache
    wall = {"clang": [], **{f"{kind}{suffix}": [] for suffix in scripts for kind in ("cold -j1", "warm")}}
    cpu = {name: [] for name in wall}
    for _ in range(args.repeat):
        totals = {name: [0.0, 0.0] for name in wall}
        for folder in folders:
            sources = sorted(folder.glob("*.cpp"))
            runs = {"clang": [[args.clang, "-fsyntax-only", "-std=c++17", str(c)] for c in sources]}
            for suffix, script in scripts.items():
                check = [str(script), "check", "--exit-zero"]
                runs[f"cold -j1{suffix}"] = [[*check, "--jobs", "1", "--no-cache", str(folder)]]
                runs[f"warm{suffix}"] = [[*check, "--cache-dir", str(scratch / f"{folder.name}{suffix}"), str(folder)]]
            for name, argvs in runs.items():
                for argv in argvs:
                    elapsed, used = seconds(argv)
                    totals[name][0] += elapsed
                    totals[name][1] += used
        for name, (elapsed, used) in totals.items():
            wall[name].append(elapsed)
            cpu[name].append(used)
    print(f"{len(folders)} folders of {EXAMPLES}, one invocation each; medians of {args.repeat} rounds")
    width = max(map(len, wall))
    print(f"{'':{width}} {'wall s':>8} {'ratio':>6} {'CPU s':>8} {'ratio':>6}   (wall of each round)")
    for name in wall:
        w, c = statistics.median(wall[name]), statistics.median(cpu[name])
        ratio_w, ratio_c = w / statistics.median(wall["clang"]), c / statistics.median(cpu["clang"])
        rounds = " ".join(f"{t:.2f}" for t in wall[name])
        print(f"{name:{width}} {w:8.2f} {ratio_w:6.3f} {c:8.2f} {ratio_c:6.3f}   ({rounds})")
    # each round's own ratios too: the machine's speed drifts from round to round, and a
    # round's runs share its speed
    print("medians of each round's ratio:", end="")
    for name in wall:
        if name != "clang":
            within = statistics.median(t / base for t, base in zip(wall[name], wall["clang"], strict=True))
            within_cpu = statistics.median(t / base for t, base in zip(cpu[name], cpu["clang"], strict=True))
            print(f"  {name} {within:.3f} wall, {within_cpu:.3f} CPU;", end="")
    print()
    for suffix in scripts:  # the warm target is a share of the cold run
        warm, cold = (statistics.median(wall[f"{kind}{suffix}"]) for kind in ("warm", "cold -j1"))
        warm_cpu, cold_cpu = (statistics.median(cpu[f"{kind}{suffix}"]) for kind in ("warm", "cold -j1"))
        print(f"warm{suffix} is {warm / cold:.1%} of cold{suffix} (wall), {warm_cpu / cold_cpu:.1%} (CPU)")
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
