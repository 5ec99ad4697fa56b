"""Time sclint's start against a bare ``python -c pass``, round robin, in one run.

    python bench/startup.py [--repeat 20] [--example StopWatch] [--against DIR]

Each round runs, one after the other:

    python       python -c pass (the interpreter sclint runs on, in sclint's venv)
    version      sclint --version
    warm check   sclint check of one Boost.Statechart example folder with a filled
                 cache, nothing changed since

(with ``--against DIR``, the last two again with the sclint of the checkout in DIR,
installed in a venv of its own as bench/folders.py does), and the medians are
compared (ratios to ``python``), of the wall time and of the CPU time (user +
system), which a machine loaded by other work inflates less.  Round robin because this machine's speed drifts
more than the gaps.  With ``--hyperfine`` (Debian: apt-get install hyperfine) the same
three commands are also handed to hyperfine, whose summary is printed as it gives it.

The sclint timed is this checkout installed as pip installs it for a user or a
pre-commit hook (``installed()``), not ``make``'s editable install, unless ``--sclint``
names another.  Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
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


def installed(scratch: Path, checkout: Path = ROOT) -> Path:
    """The sclint script of a new venv in ``scratch`` that holds ``checkout`` as pip
    installs it for a user or a pre-commit hook: from a wheel, its .pyc files compiled,
    with the script its pyproject.toml names.  Not ``make``'s editable install: every
    start of that venv's Python imports the editable finder (pathlib, re,
    importlib.util...), 13 ms of a 25 ms bare start on this machine, which no user's
    sclint pays, and which inflates the bare start the ratios divide by more than
    sclint's own start."""
    venv = scratch / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    pip = [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    subprocess.run([*pip, str(checkout)], check=True)  # the pinned dependencies, from pip's cache when it has them
    return venv / "bin" / "sclint"


def scripts_timed(sclint: Path, against: str | None, scratch: Path) -> dict[str, Path]:
    """Each sclint script timed, by the suffix of its rows' names: ``sclint``, and with
    ``--against DIR`` DIR installed in a venv of its own as ``installed()`` installs this
    checkout, so that each runs through the script and the entry point of its own
    pyproject.toml."""
    scripts = {"": sclint}
    if against:
        (scratch / "against").mkdir()
        scripts[f" ({against})"] = installed(scratch / "against", Path(against))
    return scripts


def seconds(argv: list[str]) -> tuple[float, float]:
    """(wall seconds, CPU seconds: user + system of the process and its children)."""
    start = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, _, usage = os.wait4(process.pid, 0)
    return time.perf_counter() - start, usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--example", default="StopWatch", help="folder of the Boost examples to check warm")
    parser.add_argument("--sclint", help="the sclint script to time (default: this checkout, installed anew)")
    parser.add_argument("--against", metavar="DIR", help="also time the sclint package of this checkout")
    parser.add_argument("--hyperfine", action="store_true", help="also run the commands through hyperfine")
    args = parser.parse_args()

    scratch = Path(tempfile.mkdtemp(prefix="sclint-startup-"))
    sclint = Path(args.sclint) if args.sclint else installed(scratch)
    commands = {"python": [str(sclint.with_name("python")), "-c", "pass"]}
    for suffix, script in scripts_timed(sclint, args.against, scratch).items():
        cache = scratch / f"cache{suffix}"
        warm = [str(script), "check", "--exit-zero", "--cache-dir", str(cache), str(EXAMPLES / args.example)]
        subprocess.run(warm, capture_output=True, check=False)  # fill the cache
        commands[f"version{suffix}"] = [str(script), "--version"]
        commands[f"warm check{suffix}"] = warm
    wall: dict[str, list[float]] = {name: [] for name in commands}
    cpu: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(args.repeat):
        for name, argv in commands.items():
            elapsed, used = seconds(argv)
            wall[name].append(elapsed)
            cpu[name].append(used)
    print(f"medians of {args.repeat} rounds; warm check of {EXAMPLES / args.example}")
    width = max(map(len, commands))
    print(f"{'':{width}} {'wall ms':>8} {'ratio':>6} {'CPU ms':>8} {'ratio':>6}   (wall min .. max ms)")
    wall_base, cpu_base = statistics.median(wall["python"]), statistics.median(cpu["python"])
    for name in commands:
        w, c = statistics.median(wall[name]), statistics.median(cpu[name])
        span = f"{min(wall[name]) * 1000:.1f} .. {max(wall[name]) * 1000:.1f}"
        print(f"{name:{width}} {w * 1000:8.1f} {w / wall_base:6.2f} {c * 1000:8.1f} {c / cpu_base:6.2f}   ({span})")
    if args.hyperfine and shutil.which("hyperfine"):
        quoted = [" ".join(argv) for argv in commands.values()]
        subprocess.run(["hyperfine", "--warmup", "3", "--runs", str(args.repeat), "-N", *quoted], check=False)
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
