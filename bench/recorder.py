"""The recorder's cost per event, against a bare ``process_event()``, in one run.

    python bench/recorder.py [--repeat 7] [--events 200000] [--compiler g++] [--instructions]

Builds bench/recorder_cost.cpp twice with -O2, recording and switched off
(-DSCLINT_TRACE_OFF), and times each variant on both machines in a process of its own,
all of them one after the other in each of --repeat rounds.  Figures are medians of
the rounds, in nanoseconds per event, and ratios to the same build's bare
``process_event()``:

    bare             machine.process_event( e ), no recorder
    recorder-null    through sclint::trace::recorder, into a stream that drops the bytes
                     (the recorder's own work: reading the states, formatting, the lock)
    recorder-file    the same into a std::ofstream (the stream's buffering and writes)
    translator-bare  a machine with sclint::trace::translator<>, no recorder
    translator-null  that machine through the recorder (each reaction seen)
    unitbuf-file     into a std::ofstream set to std::unitbuf: a write system call a
                     record (a tenth of the events)

Switched off, every variant is the bare call: its ratios should read 1.00.
--instructions also counts the instructions an event takes, under valgrind's callgrind
(the difference between runs of 4,000 and 2,000 events, over 2,000): exact, and blind
to how loaded the machine is, unlike the times; it leaves out the system calls'
kernel side (unitbuf-file is not counted).  Benchmarks are not tests: nothing here
asserts a time.
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sclint.recording import INCLUDE_FOLDER  # noqa: E402

SOURCE = Path(__file__).with_name("recorder_cost.cpp")
BUILDS = {"recording": [], "switched off": ["-DSCLINT_TRACE_OFF"]}
MACHINES = ("Watch", "Deep")
VARIANTS = ("bare", "recorder-null", "recorder-file", "translator-bare", "translator-null", "unitbuf-file")


def build(compiler: str, folder: Path, name: str, flags: list[str]) -> Path:
    program = folder / name.replace(" ", "-")
    command = [compiler, "-std=c++17", "-O2", "-DNDEBUG", f"-I{INCLUDE_FOLDER}", *flags, str(SOURCE)]
    subprocess.run([*command, "-o", str(program)], check=True)
    return program


def nanoseconds(program: Path, machine: str, variant: str, events: int, out: Path) -> float:
    if variant == "unitbuf-file":
        events //= 10
    command = [str(program), machine, variant, str(events), str(out)]
    return float(subprocess.run(command, check=True, capture_output=True, text=True).stdout)


def instructions(program: Path, machine: str, variant: str, out: Path) -> int:
    """Instructions an event takes: callgrind's totals for 4,000 and 2,000 events, apart."""
    totals = []
    for events in (2000, 4000):
        log = out.with_suffix(".callgrind")
        command = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={log}", str(program), machine, variant]
        subprocess.run([*command, str(events), str(out)], check=True, capture_output=True)
        summary = re.search(r"^summary: (\d+)", log.read_text(), re.M)
        totals.append(int(summary.group(1)))
    return (totals[1] - totals[0]) // 2000


def table(figures: dict[tuple[str, str, str], float], unit: str, digits: int) -> None:
    print(f"| build | machine | variant | {unit}/event | ratio to bare |")
    print("| --- | --- | --- | ---: | ---: |")
    for (name, machine, variant), figure in figures.items():
        bare = figures[(name, machine, "bare")]
        print(f"| {name} | {machine} | {variant} | {figure:.{digits}f} | {figure / bare:.2f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=7, help="rounds (default: 7)")
    parser.add_argument("--events", type=int, default=200_000, help="events a variant processes in a round")
    parser.add_argument("--compiler", default="g++", help="the C++ compiler (default: g++)")
    parser.add_argument("--instructions", action="store_true", help="count instructions too (valgrind)")
    args = parser.parse_args()
    if args.instructions and shutil.which("valgrind") is None:
        parser.error("--instructions needs valgrind (Debian: apt-get install valgrind)")
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        out = folder / "out.sctrace"
        programs = {name: build(args.compiler, folder, name, flags) for name, flags in BUILDS.items()}
        cases = [(name, machine, variant) for name in programs for machine in MACHINES for variant in VARIANTS]
        times: dict[tuple[str, str, str], list[float]] = defaultdict(list)
        for _ in range(args.repeat):
            for name, machine, variant in cases:
                times[(name, machine, variant)].append(nanoseconds(programs[name], machine, variant, args.events, out))
        counted = {
            case: instructions(programs[case[0]], case[1], case[2], out)
            for case in cases
            if args.instructions and case[2] != "unitbuf-file"
        }
    print(f"{args.compiler} -O2, {args.events} events a variant and round, medians of {args.repeat} rounds")
    print()
    table({case: statistics.median(runs) for case, runs in times.items()}, "ns", 1)
    if counted:
        print()
        table(counted, "instructions", 0)
    print()
    print("every round, ns/event:")
    for case, runs in times.items():
        print(" ".join(case), " ".join(f"{t:.1f}" for t in runs))


if __name__ == "__main__":
    main()
