"""Time sclint's start against a bare ``python -c pass``, round robin, in one run.

    python bench/startup.py [--repeat 20] [--example StopWatch]

Each round runs, one after the other:

    python       python -c pass (the interpreter sclint runs on)
    version      sclint --version
    warm check   sclint check of one Boost.Statechart example folder with a filled
                 cache, nothing changed since

and the medians are compared (ratios to ``python``), of the wall time and of the CPU
time (user + system), which a machine loaded by other work inflates less.  Round
robin because this machine's speed drifts more than the gaps.  With ``--hyperfine`` (Debian: apt-get
install hyperfine) the same three commands are also handed to hyperfine, whose
summary is printed as it gives it.  Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import compileall
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = Path("/usr/share/doc/libboost1.74-doc/examples/libs/statechart/example")


def seconds(argv: list[str], env: dict[str, str] | None = None) -> tuple[float, float]:
    """(wall seconds, CPU seconds: user + system of the process and its children)."""
    start = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _, _, usage = os.wait4(process.pid, 0)
    return time.perf_counter() - start, usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--example", default="StopWatch", help="folder of the Boost examples to check warm")
    parser.add_argument("--sclint", default=str(Path(sys.executable).with_name("sclint")))
    parser.add_argument("--hyperfine", action="store_true", help="also run the commands through hyperfine")
    args = parser.parse_args()

    compileall.compile_dir(ROOT / "sclint", quiet=1)  # as pip leaves an installed sclint
    cache = Path(tempfile.mkdtemp(prefix="sclint-startup-"))
    warm = [args.sclint, "check", "--exit-zero", "--cache-dir", str(cache), str(EXAMPLES / args.example)]
    subprocess.run(warm, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)  # fill the cache
    commands = {
        "python": [sys.executable, "-c", "pass"],
        "version": [args.sclint, "--version"],
        "warm check": warm,
    }
    wall: dict[str, list[float]] = {name: [] for name in commands}
    cpu: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(args.repeat):
        for name, argv in commands.items():
            elapsed, used = seconds(argv)
            wall[name].append(elapsed)
            cpu[name].append(used)
    print(f"medians of {args.repeat} rounds; warm check of {EXAMPLES / args.example}")
    print(f"{'':11} {'wall ms':>8} {'ratio':>6} {'CPU ms':>8} {'ratio':>6}   (wall min .. max ms)")
    wall_base, cpu_base = statistics.median(wall["python"]), statistics.median(cpu["python"])
    for name in commands:
        w, c = statistics.median(wall[name]), statistics.median(cpu[name])
        span = f"{min(wall[name]) * 1000:.1f} .. {max(wall[name]) * 1000:.1f}"
        print(f"{name:11} {w * 1000:8.1f} {w / wall_base:6.2f} {c * 1000:8.1f} {c / cpu_base:6.2f}   ({span})")
    if args.hyperfine and shutil.which("hyperfine"):
        quoted = [" ".join(argv) for argv in commands.values()]
        subprocess.run(["hyperfine", "--warmup", "3", "--runs", str(args.repeat), "-N", *quoted], check=False)
    shutil.rmtree(cache, ignore_errors=True)


if __name__ == "__main__":
    main()
