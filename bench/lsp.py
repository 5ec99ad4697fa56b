"""The language server's latency after a save and after an edit, and its memory over many edits.

    python bench/lsp.py [--saves 7] [--edits 200] [--body-edits 9] [--against DIR ...] [--rounds 1]

On a copy of the door project (fixtures/projects/door, two TUs, a compile database,
the system's Boost), with ``sclint lsp`` driven over stdio by pytest-lsp's client:

(a) save latency: each round writes src/closed.cpp with one more comment line, sends
    didChange and didSave, and times from the didSave until that file's diagnostics
    arrive; the other TU comes from the facts cache, warm after the first open.  In the
    same round, one libclang parse of that TU by the analyzer itself (``analyze_one``,
    parse and extraction, in this process) and ``clang++ -fsyntax-only`` with the
    database's flags.  Medians, and the ratio of the save latency to the analyzer's parse.
(b) memory: ``--edits`` didChange edits of src/closed.cpp, unsaved, each waited for
    (its diagnostics published) so that every edit is analysed; the server's RSS
    (VmRSS of the server process; the batch's parses run in forked workers that exit)
    before, at the largest, and after, and that of the worker keeping the open file's
    translation unit (sclint/analyzer/kept.py) at the largest.
(c) the first open and an edit in a function body: a server with a cold cache opens
    src/closed.cpp (first open: until its diagnostics; its CPU, that of the server and
    all its processes over that time, and the server's own without them), then
    ``--body-edits`` times a statement is added inside ``Closed::react``'s body, unsaved,
    each timed from didChange to that file's diagnostics; the first edit apart (it may wait
    for the kept unit's preamble), the median of the others against the median of one
    analyzer parse of the same text (``analyze_one`` with it unsaved, in this process).
    With ``--against DIR`` (a checkout of another commit; more than one may be given),
    (c) again with DIR's sclint as the server (its package put first on PYTHONPATH), in
    the same run; with ``--rounds N``, N rounds of (c), the servers taken in turn in
    each, and the medians of the rounds.

Benchmarks are not tests: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lsprotocol import types
from pytest_lsp import client_capabilities, make_test_lsp_client

from sclint.analyzer import Request, plan
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.unit import analyze_one

ROOT = Path(__file__).resolve().parents[1]
DOOR = ROOT / "fixtures" / "projects" / "door"
FLAGS = ["-x", "c++", "-std=c++17", "-Iinclude"]


def rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


def make_project(folder: Path) -> Path:
    project = folder / "door"
    shutil.copytree(DOOR, project)
    sources = [project / "src" / name for name in ("main.cpp", "closed.cpp")]
    entries = [{"directory": str(project), "file": str(p), "arguments": ["c++", *FLAGS, "-c", str(p)]} for p in sources]
    (project / "compile_commands.json").write_text(json.dumps(entries))
    return project


async def diagnostics_after(client, uri: str, send) -> float:
    """Seconds from ``send()`` until the server publishes ``uri``'s diagnostics."""
    waiting = asyncio.ensure_future(wait_for_uri(client, uri))
    await asyncio.sleep(0)
    started = time.perf_counter()
    send()
    await asyncio.wait_for(waiting, 300)
    return time.perf_counter() - started


async def wait_for_uri(client, uri: str) -> None:
    while True:
        params = await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        if params.uri == uri:
            return


def children_rss_mb(pid: int) -> float:
    """The RSS of ``pid``'s child processes (the kept units' workers)."""
    total = 0.0
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as children:
            total += sum(rss_mb(int(child)) for child in children.read().split())
    return total


async def start_server(project: Path, env: dict, debounce_ms: int):
    client = make_test_lsp_client()
    await client.start_io(sys.executable, "-m", "sclint", "lsp", env=env, cwd=project)
    await client.initialize_session(
        types.InitializeParams(
            capabilities=client_capabilities("visual-studio-code"),
            root_uri=project.as_uri(),
            initialization_options={"debounceMs": debounce_ms},
        )
    )
    return client


def opened(client, uri: str, text: str):
    return lambda: client.text_document_did_open(
        types.DidOpenTextDocumentParams(types.TextDocumentItem(uri, "cpp", 1, text))
    )


def changed(client, uri: str, version: int, text: str, save: bool):
    def send():
        identifier = types.VersionedTextDocumentIdentifier(version, uri)
        change = types.TextDocumentContentChangeWholeDocument(text)
        client.text_document_did_change(types.DidChangeTextDocumentParams(identifier, [change]))
        if save:
            client.text_document_did_save(types.DidSaveTextDocumentParams(types.TextDocumentIdentifier(uri)))

    return send


async def save_latency(project: Path, env: dict, saves: int) -> None:
    closed = project / "src" / "closed.cpp"
    uri, text = closed.as_uri(), closed.read_text()
    client = await start_server(project, env, 600_000)  # only the save starts an analysis
    cold = await diagnostics_after(client, uri, opened(client, uri, text))
    print(f"first open (both TUs parsed, cache cold): {cold:.2f} s", flush=True)
    [command] = [c for c in plan(Request(build_dir=str(project))) if c.file == str(closed)]  # as the server has it
    clang = ["clang++", "-fsyntax-only", *FLAGS, str(closed)]
    latencies, parses, syntax = [], [], []
    for round_ in range(saves):
        text += f"// round {round_}\n"
        closed.write_text(text)  # the editor writes the file, then says so
        latencies.append(await diagnostics_after(client, uri, changed(client, uri, round_ + 2, text, save=True)))
        started = time.perf_counter()
        facts = analyze_one(command)
        assert isinstance(facts, TUFacts) and facts.states, facts  # a real parse, not a failure
        parses.append(time.perf_counter() - started)
        started = time.perf_counter()
        subprocess.run(clang, cwd=project, check=True, capture_output=True)
        syntax.append(time.perf_counter() - started)
    await client.shutdown_session()
    await client.stop()
    save_s, parse_s, clang_s = (statistics.median(x) for x in (latencies, parses, syntax))
    print(
        f"(a) {saves} saves, medians: didSave -> diagnostics {save_s:.3f} s; one analyzer parse of the TU "
        f"{parse_s:.3f} s; clang++ -fsyntax-only {clang_s:.3f} s\n"
        f"    ratio to the analyzer's parse: {save_s / parse_s:.2f}x (target <= 1.3x); "
        f"to clang++ -fsyntax-only: {save_s / clang_s:.2f}x",
        flush=True,
    )


async def memory_over_edits(project: Path, env: dict, edits: int) -> None:
    closed = project / "src" / "closed.cpp"
    uri, text = closed.as_uri(), closed.read_text()
    client = await start_server(project, env, 0)  # every edit analysed
    pid = client._server.pid
    await diagnostics_after(client, uri, opened(client, uri, text))
    before = largest = rss_mb(pid)
    kept = 0.0
    started = time.perf_counter()
    for edit in range(edits):
        edited = text + f"// unsaved edit {edit}\n"
        await diagnostics_after(client, uri, changed(client, uri, edit + 2, edited, save=False))
        largest, kept = max(largest, rss_mb(pid)), max(kept, children_rss_mb(pid))
    after = rss_mb(pid)
    await client.shutdown_session()
    await client.stop()
    print(
        f"(b) {edits} unsaved edits, each analysed, in {time.perf_counter() - started:.0f} s; server RSS "
        f"{before:.0f} MB before, {largest:.0f} MB at most, {after:.0f} MB after (target < 300 MB); "
        f"the kept unit's worker {kept:.0f} MB at most"
    )


def own_cpu_s(pid: int) -> float:
    """The CPU seconds of ``pid`` itself (user + system), without its processes: the
    server's own work, the parses of the batch's workers and the kept units aside."""
    with open(f"/proc/{pid}/stat") as stat:
        fields = stat.read().rsplit(")", 1)[1].split()
    return sum(int(ticks) for ticks in fields[11:13]) / os.sysconf("SC_CLK_TCK")


def tree_cpu_s(pid: int) -> float:
    """The CPU seconds (user + system) of ``pid`` and all its processes, those it has
    waited for included."""
    with open(f"/proc/{pid}/stat") as stat:
        fields = stat.read().rsplit(")", 1)[1].split()
    total = sum(int(ticks) for ticks in fields[11:15]) / os.sysconf("SC_CLK_TCK")
    for task in os.listdir(f"/proc/{pid}/task"):
        with contextlib.suppress(FileNotFoundError), open(f"/proc/{pid}/task/{task}/children") as children:
            for child in children.read().split():
                with contextlib.suppress(FileNotFoundError, ProcessLookupError):
                    total += tree_cpu_s(int(child))
    return total


async def body_edits(project: Path, env: dict, edits: int) -> dict[str, float]:
    """(c) once: the first open's wall and CPU, the first edit's, the median of the next
    edits, and the median of one analyzer parse."""
    closed = project / "src" / "closed.cpp"
    uri, text = closed.as_uri(), closed.read_text()
    body = "    return transit< Locked >();"
    client = await start_server(project, env, 0)  # every edit analysed
    pid = client._server.pid
    before, own_before = tree_cpu_s(pid), own_cpu_s(pid)
    first = await diagnostics_after(client, uri, opened(client, uri, text))
    opened_cpu, opened_own = tree_cpu_s(pid), own_cpu_s(pid)
    [command] = [c for c in plan(Request(build_dir=str(project))) if c.file == str(closed)]
    latencies, parses, first_edit_cpu = [], [], 0.0
    for edit in range(edits):
        edited = text.replace(body, f"    int step{edit} = {edit}; (void)step{edit};\n{body}")
        latencies.append(await diagnostics_after(client, uri, changed(client, uri, edit + 2, edited, save=False)))
        first_edit_cpu = first_edit_cpu or tree_cpu_s(pid) - opened_cpu
        started = time.perf_counter()
        facts = analyze_one(command, unsaved={str(closed): edited})
        assert isinstance(facts, TUFacts) and facts.states, facts
        parses.append(time.perf_counter() - started)
    await client.shutdown_session()
    await client.stop()
    return {
        "open": first,
        "open_cpu": opened_cpu - before,
        "open_own": opened_own - own_before,
        "first_edit": latencies[0],
        "first_edit_cpu": first_edit_cpu,
        "edit": statistics.median(latencies[1:]),
        "parse": statistics.median(parses),
    }


def said(label: str, measures: dict[str, float], edits: int, of: str = "") -> str:
    return (
        f"(c) {label}{of}: first open {measures['open']:.2f} s ({measures['open_cpu']:.2f} s CPU, the server's own "
        f"{measures['open_own']:.2f} s); first edit in a "
        f"body {measures['first_edit']:.2f} s ({measures['first_edit_cpu']:.2f} s CPU); the next {edits - 1}, median "
        f"didChange -> diagnostics {measures['edit']:.3f} s; one analyzer parse {measures['parse']:.3f} s; ratio "
        f"{measures['edit'] / measures['parse']:.2f}x (target <= 0.35x)"
    )


def compiled(checkout: Path) -> None:
    """The checkout's sclint package compiled to bytecode beside its sources, as pip
    installs it for a user: a server started with PYTHONDONTWRITEBYTECODE (as this
    machine's shells have it) would otherwise compile every module it imports, on the
    way to its first diagnostics, and more for code that imports more."""
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(checkout / "sclint")], check=True)


async def run(args) -> None:
    for checkout in (ROOT, *map(Path, args.against)):
        compiled(checkout)
    with tempfile.TemporaryDirectory() as folder:
        project = make_project(Path(folder))
        env = {**os.environ, "SCLINT_CACHE_DIR": str(Path(folder) / "cache")}
        if args.saves:
            await save_latency(project, env, args.saves)
        if args.edits:
            await memory_over_edits(project, env, args.edits)
        servers = {"this checkout": env}
        for against in args.against:
            path = os.pathsep.join(filter(None, [str(Path(against).resolve()), env.get("PYTHONPATH")]))
            servers[against] = {**env, "PYTHONPATH": path}
        rounds: dict[str, list[dict[str, float]]] = {label: [] for label in servers}
        for round_ in range(args.rounds):
            for number, (label, server_env) in enumerate(servers.items()):
                where = Path(folder) / f"body-{round_}-{number}"
                cache = {"SCLINT_CACHE_DIR": str(where / "cache")}  # cold for each
                measures = await body_edits(make_project(where), {**server_env, **cache}, args.body_edits)
                rounds[label].append(measures)
                load = os.getloadavg()[0]
                print(said(label, measures, args.body_edits, f", round {round_ + 1} (load {load:.1f})"), flush=True)
        if args.rounds > 1:
            for label, measured in rounds.items():
                medians = {key: statistics.median(m[key] for m in measured) for key in measured[0]}
                print(said(label, medians, args.body_edits, f", medians of {args.rounds} rounds"), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--saves", type=int, default=7)
    parser.add_argument("--edits", type=int, default=200)
    parser.add_argument("--body-edits", type=int, default=9)
    parser.add_argument(
        "--against", metavar="DIR", action="append", default=[], help="also time (c) with the sclint of this checkout"
    )
    parser.add_argument("--rounds", type=int, default=1, help="rounds of (c), the servers in turn in each")
    asyncio.run(run(parser.parse_args()))


if __name__ == "__main__":
    main()
