"""Precompiled headers (sclint/analyzer/pch.py): issue 31's targets, with and without
them, against ``clang++ -fsyntax-only``, in one run.

    python bench/pch.py [--repeat 3] [--lsp-edits 9] [--against DIR] [--per-tu] [--only PART ...]

Round robin, each figure the median of --repeat rounds (wall and CPU seconds: user +
system of each process and the children it waited for), the sclint timed being this
checkout installed as pip installs it for a user (startup.installed):

(1) Boost's 13 example TUs in one compile database: clang on each TU, one after the
    other; ``sclint check -p DB --no-cache --jobs 1`` with ``--no-pch`` and without.
(2) the same examples one folder per invocation (7 calls): clang on each source;
    ``sclint check FOLDER --no-cache --jobs 1`` with ``--no-pch`` and without.
    With ``--against DIR`` (a checkout before this work, e.g. ``git archive main | tar
    -x -C DIR``), (1) and (2) also time DIR's sclint with headers, in the same rounds.
(3) the mixed project (bench/generate.py --tus 2 --plain 120) and the 2,000-TU one
    (--tus 20 --plain 1980): clang on the statechart TUs; ``sclint check -p --no-cache
    --jobs 1`` with ``--no-pch`` and without (the 2,000 one round only); peak RSS of any
    process of a cold ``--jobs 2`` run with headers.
(4) the language server: ``bench/lsp.py`` (c), an edit inside a function body, and its
    first open; with ``--against DIR`` DIR's server too, in the same run; and (b) over 30 edits,
    the kept unit's worker's memory.

(5) one TU (Keyboard.cpp): ``clang++ -fsyntax-only`` and the bundled libclang's parse
    in a new process (as a worker makes it, less the extraction), with ``-std=c++17``
    and with each one's default standard, and that process without the parse.
(6) one TU a run, with a cache, as a pre-commit hook or ``sclint check FILE`` runs it,
    for some of fixtures/ and of Boost's examples (each in a copy of its folder): ``sclint
    check --cache-dir CACHE FILE`` cold (an empty cache), then again after a comment is
    appended to FILE (its facts miss; its preamble, so its header, is the same), both
    with the run's own rule for a header and with ``--no-pch``; and ``--no-cache``.
    What it says of the header (``-v``) is printed for each, so that a row is known to
    be what it claims.  Then pairs of files of one folder that begin alike: the second
    checked with the cache the first's cold run left, against its cold run with
    ``--no-pch`` (another file of a pre-commit hook's next run).

``--per-tu`` adds, for each example TU in this process, once, what a header of its own saves
and costs: its parse as sclint makes it without one (``full``), the build of a header
of its preamble (parse and save) with the function bodies and with them skipped, its
parse with each, and the header's size.  Benchmarks are not tests: nothing here asserts
a time.
"""

from __future__ import annotations

import argparse
import fnmatch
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

from run import CPU, database_for_sources, timed  # noqa: E402
from sclint.analyzer.compdb import load_database  # noqa: E402
from startup import EXAMPLES, installed  # noqa: E402

SCLINT_CASES = {"no pch": ["--no-pch"], "pch": []}
#: What ``--only`` chooses among: (1), (2), (3)'s two projects, (4), (5), (6).
PARTS = ["examples", "folders", "mixed", "p2000", "lsp", "parse", "lone"]
#: (6): TUs analysed one a run, small and large, of fixtures/ and of Boost's examples.
LONE = [
    *(ROOT / "fixtures" / "constructs" / name for name in ("deferral.cpp", "history_deep.cpp", "async_machine.cpp")),
    *(EXAMPLES / name for name in ("StopWatch/StopWatch.cpp", "Camera/Shooting.cpp", "PingPong/PingPong.cpp")),
    EXAMPLES / "BitMachine" / "BitMachine.cpp",
]
#: (6): (a file, another of its folder that begins alike, checked after it).
LONE_PAIRS = [
    (ROOT / "fixtures" / "constructs" / "deferral.cpp", "history_deep.cpp"),
    (ROOT / "fixtures" / "constructs" / "history_deep.cpp", "orthogonal_regions.cpp"),
    (EXAMPLES / "StopWatch" / "StopWatch.cpp", "StopWatch2.cpp"),
]
#: (6)'s runs of one TU, in the order of a round: (its name, the cache it uses: "" none,
#: "a" or "b", emptied before the run when it is cold, the flags).
LONE_RUNS = [
    ("cold, cache, headers as the run decides", "a", True, []),
    ("edited, cache, headers as the run decides", "a", False, []),
    ("cold, cache, --no-pch", "b", True, ["--no-pch"]),
    ("edited, cache, --no-pch", "b", False, ["--no-pch"]),
    ("--no-cache", "", True, ["--no-cache"]),
]
#: (5): one TU parsed by the bindings in a new process with sclint's options
#: (libclang.parse), and that process without the parse.
LOAD_ONLY = "import os, sys; from sclint.analyzer import libclang\n"
PARSE_ONE = LOAD_ONLY + "libclang.parse(sys.argv[1], sys.argv[2:])\nos._exit(0)"
LOAD_ONLY += "os._exit(0)"


def clang_argvs(project: Path, clang: str, baseline: str) -> list[tuple[list[str], Path]]:
    return [
        ([clang, "-fsyntax-only", *c.args, c.file], Path(c.directory))
        for c in load_database(project / "compile_commands.json")
        if fnmatch.fnmatch(os.path.basename(c.file), baseline)
    ]


def rounds(runs: dict[str, list[tuple[list[str], Path]]], repeat: int) -> dict[str, tuple[list[float], list[float]]]:
    """Each named run (a list of commands, timed as one) once a round, round robin:
    {name: (wall seconds of each round, CPU seconds of each round)}."""
    times = {name: ([], []) for name in runs}
    for _ in range(repeat):
        for name, argvs in runs.items():
            CPU.clear()
            times[name][0].append(sum(timed(argv, cwd)[0] for argv, cwd in argvs))
            times[name][1].append(sum(CPU))
    return times


def table(title: str, times: dict[str, tuple[list[float], list[float]]]) -> None:
    print(f"\n{title}")
    print("| run | wall s | ratio | CPU s | ratio | wall of each round |")
    print("| --- | ---: | ---: | ---: | ---: | --- |")
    base_wall, base_cpu = (statistics.median(x) for x in times["clang"])
    for name, (wall, cpu) in times.items():
        w, c = statistics.median(wall), statistics.median(cpu)
        each = " / ".join(f"{t:.2f}" for t in wall)
        print(f"| {name} | {w:.2f} | {w / base_wall:.3f} | {c:.2f} | {c / base_cpu:.3f} | {each} |", flush=True)


def cases(before: Path | None) -> list[tuple[str, list[str], str]]:
    """(the row's name, the flags, which sclint: "" this checkout's, " (before)" the
    --against one's, headers on)."""
    rows = [(name, more, "") for name, more in SCLINT_CASES.items()]
    return rows + ([("pch", [], " (before)")] if before else [])


def database_runs(scripts: dict[str, Path], project: Path, clang: str, baseline: str) -> dict:
    runs = {"clang": clang_argvs(project, clang, baseline)}
    for name, more, which in cases(scripts.get(" (before)")):
        check = [str(scripts[which]), "check", "-p", str(project), "--exit-zero", "--no-cache", "--jobs", "1"]
        runs[f"sclint check -p --jobs 1, {name}{which}"] = [([*check, *more], project)]
    return runs


def folder_runs(scripts: dict[str, Path], clang: str) -> dict:
    folders = sorted(p for p in EXAMPLES.iterdir() if p.is_dir() and any(p.glob("*.cpp")))
    runs = {
        "clang": [
            ([clang, "-fsyntax-only", "-std=c++17", str(c)], c.parent) for f in folders for c in sorted(f.glob("*.cpp"))
        ]
    }
    for name, more, which in cases(scripts.get(" (before)")):
        check = [str(scripts[which]), "check", "--exit-zero", "--no-cache", "--jobs", "1", *more]
        runs[f"sclint check FOLDER --jobs 1, {name}{which} (7 calls)"] = [([*check, str(f)], f) for f in folders]
    return runs


def parse_runs(python: Path, clang: str) -> dict:
    """(5): clang++ and the bundled libclang on one TU, at the standard the bench's
    databases give (-std=c++17) and at each one's default (none given)."""
    source = str(EXAMPLES / "Keyboard" / "Keyboard.cpp")
    here = EXAMPLES / "Keyboard"
    runs = {"clang": [([clang, "-fsyntax-only", "-std=c++17", source], here)]}
    runs["clang, no -std (its default)"] = [([clang, "-fsyntax-only", source], here)]
    parse = [str(python), "-c", PARSE_ONE, source]
    runs["libclang -std=c++17, in a new process"] = [([*parse, "-std=c++17", "-ferror-limit=0"], here)]
    runs["libclang, no -std (its default)"] = [([*parse, "-ferror-limit=0"], here)]
    runs["libclang -std=gnu++14"] = [([*parse, "-std=gnu++14", "-ferror-limit=0"], here)]
    runs["the process alone, libclang loaded"] = [([str(python), "-c", LOAD_ONLY], here)]
    return runs


def lone(sclint: Path, scratch: Path, repeat: int) -> None:
    """(6): each TU of LONE analysed alone, LONE_RUNS round robin."""
    os.environ["XDG_CACHE_HOME"] = str(scratch / "xdg")  # the headers' key, not the user's
    copies = []
    for source in LONE:
        folder = scratch / "lone" / source.parent.name
        if not folder.exists():
            shutil.copytree(source.parent, folder)
        copies.append(folder / source.name)
    times = {(copy, name): ([], []) for copy in copies for name, *_ in LONE_RUNS}
    edits = 0
    for _ in range(repeat):
        for copy in copies:
            for name, cache, cold, flags in LONE_RUNS:
                folder = scratch / "lone-cache" / cache
                if cold:
                    shutil.rmtree(folder, ignore_errors=True)
                else:
                    edits += 1
                    with open(copy, "a") as f:
                        f.write(f"// edit {edits}\n")
                where = ["--cache-dir", str(folder)] if cache else []
                CPU.clear()
                wall, _ = timed([str(sclint), "check", "--exit-zero", *where, *flags, str(copy)], copy.parent)
                times[copy, name][0].append(wall)
                times[copy, name][1].append(sum(CPU))
    print(f"\n(6) one TU a run, with a cache and without (medians of {repeat}; wall s / CPU s)")
    print("| TU | " + " | ".join(name for name, *_ in LONE_RUNS) + " |")
    print("| --- |" + " ---: |" * len(LONE_RUNS))
    for copy in copies:
        cells = [
            f"{statistics.median(times[copy, n][0]):.2f} / {statistics.median(times[copy, n][1]):.2f}"
            for n, *_ in LONE_RUNS
        ]
        print(f"| {copy.parent.name}/{copy.name} | " + " | ".join(cells) + " |", flush=True)
    pairs = {(first.name, second): ([], []) for first, second in LONE_PAIRS}
    for _ in range(repeat):
        for first, second in LONE_PAIRS:
            folder, cwd = scratch / "lone-cache" / "pair", scratch / "lone" / first.parent.name
            for cache, flags in ((folder, []), (scratch / "lone-cache" / "b", ["--no-pch"])):
                shutil.rmtree(cache, ignore_errors=True)
                check = [str(sclint), "check", "--exit-zero", "--cache-dir", str(cache), *flags]
                timed([*check, first.name], cwd)
                CPU.clear()
                wall, _ = timed([*check, second], cwd)
                pairs[first.name, second][0 if not flags else 1].append((wall, sum(CPU)))
    print("\nAnother file of the folder, next run: with the cache the first's cold run left, and with --no-pch")
    print("| first, then | with the cache's header (wall / CPU s) | --no-pch (wall / CPU s) |")
    print("| --- | ---: | ---: |")
    for (first, second), runs in pairs.items():
        cells = [f"{statistics.median(w for w, _ in r):.2f} / {statistics.median(c for _, c in r):.2f}" for r in runs]
        print(f"| {first}, then {second} | " + " | ".join(cells) + " |", flush=True)
    print("\nWhat -v says of each TU's header, cold with a cache, then edited:")
    for copy in copies:
        folder = scratch / "lone-cache" / "a"
        shutil.rmtree(folder, ignore_errors=True)
        for _ in range(2):
            with open(copy, "a") as f:
                f.write("// said\n")
            argv = [str(sclint), "check", "--exit-zero", "-v", "--cache-dir", str(folder), str(copy)]
            said = subprocess.run(argv, cwd=copy.parent, capture_output=True, text=True).stderr.splitlines()
            print(f"- {copy.name}: " + "; ".join(line for line in said if "precompiled header" in line))
    for first, second in LONE_PAIRS:
        folder, cwd = scratch / "lone-cache" / "pair", scratch / "lone" / first.parent.name
        shutil.rmtree(folder, ignore_errors=True)
        for name in (first.name, second):
            argv = [str(sclint), "check", "--exit-zero", "-v", "--cache-dir", str(folder), name]
            said = subprocess.run(argv, cwd=cwd, capture_output=True, text=True).stderr.splitlines()
            print(f"- {name} ({first.name}'s cache): " + "; ".join(line for line in said if "precompiled" in line))


def generated(scratch: Path, name: str, tus: int, plain: int) -> Path:
    project = scratch / name
    subprocess.run(
        [sys.executable, str(ROOT / "bench" / "generate.py"), str(project), "--tus", str(tus), "--plain", str(plain)],
        check=True,
        capture_output=True,
    )
    return project


def per_tu(repeat: int) -> None:
    from sclint.analyzer import Request, libclang, pch, plan
    from sclint.analyzer.extract import Extractor
    from sclint.analyzer.flags import parse_arguments
    from sclint.analyzer.prefilter import Prefilter
    from sclint.analyzer.unit import analyze_one

    def median_seconds(work, *args) -> float:
        times = []
        for _ in range(repeat):
            started = time.perf_counter()
            work(*args)
            times.append(time.perf_counter() - started)
        return statistics.median(times)

    def build(header: pch.Header, skip_bodies: bool) -> None:
        options = libclang.PRECOMPILE_OPTIONS | (0x40 if skip_bodies else 0)  # CXTranslationUnit_SkipFunctionBodies
        sources = [(header.file, header.source)]
        libclang.index().parse(header.file, list(header.args), unsaved_files=sources, options=options).save(
            header.output
        )

    def with_header(command, use: pch.Use) -> None:
        args = [*parse_arguments(command), "-include-pch", use.header.path]
        Extractor(libclang.parse(command.file, args, unsaved=dict(use.texts))).run()

    commands = plan(Request(paths=[str(EXAMPLES)]))
    folder, prefilter = tempfile.mkdtemp(prefix="sclint-bench-pch-"), Prefilter()
    print(f"\nEach example TU with a header of its own, in this process ({repeat} run each)")
    print("| TU | full | build, bodies | with it | build, no bodies | with it | header MB |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for number, command in enumerate(commands):
        name = os.path.relpath(command.file, EXAMPLES)
        planned = pch.plan_headers(commands, [number], prefilter, folder)
        if number not in planned.uses:
            print(f"| {name} | no header: {planned.none[number]} |")
            continue
        header = planned.headers[planned.uses[number]]
        use = pch.Use(pch.Precompiled(header.output, header.label, frozenset()), planned.texts[number])
        row = [median_seconds(analyze_one, command, "auto", False)]
        size = 0.0
        for skip in (False, True):
            row.append(median_seconds(build, header, skip))
            size = size or os.path.getsize(header.output) / 1e6
            row.append(median_seconds(with_header, command, use))
        print(f"| {name} | " + " | ".join(f"{value:.2f}" for value in row) + f" | {size:.1f} |", flush=True)
    shutil.rmtree(folder, ignore_errors=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--lsp-edits", type=int, default=9, help="edits in a function body, for (4)")
    parser.add_argument(
        "--against", metavar="DIR", help="also time this checkout: its headers in (1) and (2), its server in (4)"
    )
    parser.add_argument("--clang", default=shutil.which("clang++") or "clang++")
    parser.add_argument("--per-tu", action="store_true", help="also what a header saves and costs each example TU")
    parser.add_argument("--only", nargs="+", choices=PARTS, default=PARTS, help="of (1) to (5), these alone")
    args = parser.parse_args()
    scratch = Path(tempfile.mkdtemp(prefix="sclint-bench-pch-"))
    try:
        sclint = installed(scratch)
        scripts = {"": sclint}
        if args.against and {"examples", "folders"} & set(args.only):
            (scratch / "before").mkdir()
            scripts[" (before)"] = installed(scratch / "before", Path(args.against))
        examples = database_for_sources(EXAMPLES, scratch / "examples")
        print(f"load average at the start: {os.getloadavg()[0]:.1f}")
        if "examples" in args.only:
            table(
                f"(1) Boost's 13 example TUs, one database (medians of {args.repeat})",
                rounds(database_runs(scripts, examples, args.clang, "*"), args.repeat),
            )
        if "folders" in args.only:
            table(
                f"(2) the examples one folder per invocation (medians of {args.repeat})",
                rounds(folder_runs(scripts, args.clang), args.repeat),
            )
        for name, tus, plain, repeat in (("mixed", 2, 120, args.repeat), ("p2000", 20, 1980, 1)):
            if name not in args.only:
                continue
            project = generated(scratch, name, tus, plain)
            table(
                f"(3) {tus + plain} TUs, clang on the {tus} statechart ones (medians of {repeat})",
                rounds(database_runs({"": sclint}, project, args.clang, "unit_*.cpp"), repeat),
            )
            _, peak = timed(
                [str(sclint), "check", "-p", str(project), "--exit-zero", "--no-cache", "--jobs", "2"], project
            )
            print(f"peak RSS of a cold --jobs 2 run with headers: {peak / 1024:.0f} MiB")
        if "lsp" in args.only:
            print("\n(4) the language server (bench/lsp.py)", flush=True)
            lsp = [sys.executable, str(ROOT / "bench" / "lsp.py"), "--saves", "0", "--edits", "30"]
            lsp += ["--body-edits", str(args.lsp_edits), *(["--against", args.against] if args.against else [])]
            subprocess.run(lsp, check=True)
        if "parse" in args.only:
            table(
                f"(5) Keyboard.cpp parsed once, clang++ and the bundled libclang (medians of {args.repeat})",
                rounds(parse_runs(sclint.parent / "python", args.clang), args.repeat),
            )
        if "lone" in args.only:
            lone(sclint, scratch, args.repeat)
        if args.per_tu:
            per_tu(1)
        print(f"load average at the end: {os.getloadavg()[0]:.1f}")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
