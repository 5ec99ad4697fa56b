"""Shards for CI matrices: three `sclint facts --shard K/3`, run as separate processes
with caches of their own (one of them in another checkout of the project), merged by
`--facts`, report what one whole run reports; bad, foreign, missing and doubled shard
files are one sentence and exit 2."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from cli_process import error_lines, run_sclint, sarif_log, sclint_command
from paths import FIXTURES, ROOT
from sclint import cli
from sclint.analyzer.compdb import load_database
from sclint.analyzer.shards import share_out

sys.path.insert(0, str(ROOT / "bench"))
from generate import write_project  # noqa: E402

#: Names EvGo, an event of robot.cpp's machine, with a forward declaration alone: the
#: pre-filter skips it, then parses it once it knows robot.cpp's classes.
SENDER = '#include "api.hpp"\nvoid press( const EvGo & e ) { send( e ); }\n'
SHARDS = 3


def write_mixed_project(out: Path, failing: bool = False) -> None:
    """Generated machines and ordinary TUs, a machine with findings (SC101), one clang
    cannot compile (SC001), two TUs the pre-filter skips at first but that name robot's
    event, and, when ``failing``, one that gives no facts at all (it does not exist)."""
    write_project(out, [("unit_0", 4, 2, 1), ("unit_1", 5, 2, 1), ("unit_2", 3, 1, 1)], plain=3)
    shutil.copy(FIXTURES / "rules" / "unreachable-state" / "unreachable.cpp", out / "robot.cpp")
    shutil.copy(FIXTURES / "rules" / "clang-diagnostic" / "undeclared.cpp", out / "broken.cpp")
    (out / "api.hpp").write_text("struct EvGo;\nvoid send( const EvGo & );\n")
    for name in ("sender.cpp", "remote.cpp"):
        (out / name).write_text(SENDER)
    database = json.loads((out / "compile_commands.json").read_text())
    for name in ("robot.cpp", "broken.cpp", "sender.cpp", "remote.cpp") + (("missing.cpp",) if failing else ()):
        arguments = ["c++", "-std=c++17", "-I.", "-c", name]
        database.append({"directory": str(out.resolve()), "file": name, "arguments": arguments})
    (out / "compile_commands.json").write_text(json.dumps(database, indent=1))


def shard_files(project: Path, cache: Path, elsewhere: Path | None = None) -> list[Path]:
    """The three shards, at once, each a process with its own cache; the second in
    ``elsewhere`` (another checkout of the project) when given."""
    runs = []
    for k in range(1, SHARDS + 1):
        cwd = elsewhere if elsewhere and k == 2 else project
        args = ["facts", "-p", ".", "--shard", f"{k}/{SHARDS}", "-j", "1", "--cache-dir", str(cache / f"shard-{k}")]
        output = project / f"facts-{k}.json"
        runs.append(
            subprocess.Popen(
                sclint_command(*args, "-o", str(output)),
                cwd=cwd,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
            )
        )
    for k, run in enumerate(runs, start=1):
        out, err = run.communicate(timeout=600)
        assert (run.returncode, out) == (0, ""), err
        assert err.startswith(f"sclint: shard {k}/{SHARDS}: "), err
    return [project / f"facts-{k}.json" for k in range(1, SHARDS + 1)]


#: (command and options, the file it writes or None for stdout), each run on the whole
#: project and on the shards' files.
COMMANDS = [
    (["check", "--format", "json", "-v"], None),
    (["check", "--format", "sarif", "-o", "{out}.sarif"], "{out}.sarif"),
    (["check", "--format", "gitlab", "-o", "{out}.gitlab.json"], "{out}.gitlab.json"),
    (["table"], None),
    (["model"], None),
    (["diagram"], None),
]


def outputs(project: Path, inputs: list[str], out: str, cache: Path) -> list[tuple[int, str, str]]:
    """(exit code, output, stderr) of each of COMMANDS on ``inputs``."""
    found = []
    for words, written in COMMANDS:
        args = [word.format(out=out) for word in words] + inputs + ["--cache-dir", str(cache)]
        done = run_sclint(*args, cwd=project, timeout=600)
        text = (project / written.format(out=out)).read_text() if written else done.stdout
        found.append((done.returncode, text, done.stderr))
    return found


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    """The project, checked out twice; shards 1 and 3 run in the first checkout, 2 in
    the second; the whole run and the merge in the first."""
    top = tmp_path_factory.mktemp("shards")
    here, there = top / "here" / "mixed", top / "there" / "mixed"
    for checkout in (here, there):
        write_mixed_project(checkout)
    files = shard_files(here, top, elsewhere=there)
    return here, files, top


def test_three_shards_report_what_one_run_reports(mixed):
    project, files, top = mixed
    whole = outputs(project, ["-p", "."], "whole", top / "whole-cache")
    merged = outputs(project, ["--facts", *map(str, files)], "merged", top / "merge-cache")
    for (words, _), one, shards in zip(COMMANDS, whole, merged, strict=True):
        assert shards == one, words
    codes = [code for code, _, _ in whole]
    assert codes == [1, 1, 1, 0, 0, 0]  # the findings make check fail; table, model and diagram inform
    report = json.loads(whole[0][1])
    assert {f["rule"] for f in report["findings"]} >= {"SC001", "SC101"}
    assert {r["ruleId"] for r in sarif_log(project / "merged.sarif")["runs"][0]["results"]} >= {"SC001", "SC101"}
    stderr = whole[0][2]
    assert "sclint: skipped 3 of 10 translation units" in stderr
    assert "sclint: parsed sender.cpp, though it may not use Boost.Statechart: sender.cpp names 'EvGo'" in stderr


def units_of(path: Path) -> dict[str, str]:
    """The shard file's TUs, by name: what it holds of each (facts, failure, skipped)."""
    data = json.loads(path.read_text())
    return {
        Path(unit["file"]).name: next(part for part in ("facts", "failure", "skipped") if unit[part] is not None)
        for unit in data["units"]
    }


def test_the_shards_share_the_units_out_once_each_and_the_merge_parses_what_they_could_not(mixed):
    project, files, _ = mixed
    shares = [units_of(path) for path in files]
    names = [name for share in shares for name in share]
    database = json.loads((project / "compile_commands.json").read_text())
    assert sorted(names) == sorted(entry["file"] for entry in database)
    assert all(share for share in shares) and len(names) == len(set(names))
    # robot.cpp's shard parses sender or remote itself (it names robot's event); the other
    # is skipped by its own shard, which does not know EvGo, and parsed by the merge
    [robot] = [share for share in shares if "robot.cpp" in share]
    [local] = [name for name in ("sender.cpp", "remote.cpp") if name in robot]
    [other] = {"sender.cpp", "remote.cpp"} - {local}
    assert robot[local] == "facts"
    assert [share[other] for share in shares if other in share] == ["skipped"]
    # paths below the checkout are stored relative to it: the second checkout's file too
    assert str(project.parent.parent) not in "".join(path.read_text() for path in files)


def test_the_share_out_is_balanced_and_the_same_wherever_the_checkout_is(tmp_path, monkeypatch):
    shares = []
    for place in ("a", "b"):
        project = tmp_path / place / "mixed"
        write_mixed_project(project)
        monkeypatch.chdir(project)
        commands = load_database(project / "compile_commands.json")
        parsed = {n for n, c in enumerate(commands) if "plain" not in c.file and "sender" not in c.file}
        shares.append(share_out(commands, parsed, SHARDS))
    assert shares[0] == shares[1]
    assert sorted(n for share in shares[0] for n in share) == list(range(len(commands)))
    loads = [sum(os.path.getsize(commands[n].file) for n in share if n in parsed) for share in shares[0]]
    largest = max(os.path.getsize(commands[n].file) for n in parsed)
    assert max(loads) - min(loads) <= largest  # greedy onto the lightest: within one TU of even


def test_a_unit_that_gives_no_facts_fails_the_merge_as_it_fails_one_run(tmp_path):
    project = tmp_path / "mixed"
    write_mixed_project(project, failing=True)
    files = shard_files(project, tmp_path)
    args = ["check", "--format", "json", "--cache-dir", str(tmp_path / "whole")]
    one = run_sclint(*args, "-p", ".", cwd=project, timeout=600)
    shards = run_sclint(*args, "--facts", *map(str, files), cwd=project, timeout=600)
    assert (shards.returncode, shards.stdout, shards.stderr) == (one.returncode, one.stdout, one.stderr)
    assert one.returncode == 2 and "sclint: error: missing.cpp: cannot read: No such file or directory" in one.stderr
    assert [json.loads(f.read_text())["shard"] for f in files] == [[1, 3], [2, 3], [3, 3]]


@pytest.mark.parametrize("shard", ["0/3", "4/3", "3", "1/0", "a/b", "2/1", "1/3/3", "1/" + "9" * 5000])
def test_a_shard_that_is_not_k_of_n_is_a_usage_error(shard, tmp_path, capsys):
    assert cli.main(["facts", str(tmp_path), "--shard", shard, "-o", str(tmp_path / "f.json")]) == 2
    assert capsys.readouterr().err == (
        f"sclint: error: argument --shard: '{shard}' is not K/N with 1 <= K <= N, e.g. 2/3\n"
    )
    assert not (tmp_path / "f.json").exists()


def test_more_shards_than_a_matrix_runs_is_a_usage_error(tmp_path, capsys):
    assert cli.main(["facts", str(tmp_path), "--shard", "1/1001"]) == 2
    assert capsys.readouterr().err == (
        "sclint: error: argument --shard: 1001 shards are more than the 1,000 sclint shares out\n"
    )


def merge_error(project: Path, *files: str) -> str:
    """The one error line of a check of ``files``, which writes nothing and exits 2."""
    done = run_sclint("check", "--facts", *files, "--format", "sarif", "-o", "out.sarif", cwd=project)
    assert done.returncode == 2, done.stderr
    assert not (project / "out.sarif").exists()
    [line] = error_lines(done.stderr)
    return line


def test_bad_missing_and_doubled_shard_files_are_refused(mixed, tmp_path):
    project, files, _ = mixed
    first, second, third = map(str, files)
    data = json.loads(files[0].read_text())
    bad = {
        "truncated.json": files[0].read_bytes()[:5000],
        "empty.json": b"",
        "foreign.json": json.dumps({"schema": "other/1", "units": []}).encode(),
        "list.json": b"[]",
        "model.json": run_sclint("model", "--facts", first, second, third, cwd=project).stdout.encode(),
        "relative.json": json.dumps({**data, "units": [{**data["units"][0], "file": "robot.cpp"}]}).encode(),
        "index.json": json.dumps({**data, "units": [{**data["units"][0], "index": 99}]}).encode(),
        "typed.json": json.dumps({**data, "shard": ["1", "3"]}).encode(),
        "older.json": json.dumps({**data, "sclint": "0.1 000000000000"}).encode(),
        "other_plan.json": json.dumps({**data, "plan": "0" * 64}).encode(),
        "of_two.json": json.dumps({**data, "shard": [1, 2]}).encode(),
    }
    for name, content in bad.items():
        (tmp_path / name).write_bytes(content)
    said = {name: merge_error(project, str(tmp_path / name), second, third) for name in bad}
    for name in ("truncated", "empty", "foreign", "list", "model", "relative", "index", "typed"):
        assert said[f"{name}.json"].startswith(f"sclint: error: {tmp_path / name}.json is not a whole file of "), name
    assert "(not valid JSON (unterminated string starting at))" in said["truncated.json"]
    assert "(not valid JSON (expecting value))" in said["empty.json"]
    assert "(not sclint-shard/1 data ('other/1'))" in said["foreign.json"]
    assert "(not sclint-shard/1 data ('sclint-model/3'))" in said["model.json"]
    assert "(not sclint-shard/1 data (no schema))" in said["list.json"]
    assert "units[0].file: a file name that is not an absolute, normalized path: 'robot.cpp'" in said["relative.json"]
    assert "units[0].index: index 99 is not one of the 10 planned" in said["index.json"]
    assert "shard[0]: expected an integer, found a string" in said["typed.json"]
    assert "was written by another sclint ('0.1 000000000000', this is" in said["older.json"]
    assert "were written for different translation units" in said["other_plan.json"]
    assert said["of_two.json"].endswith(f"is shard 2/3, {tmp_path / 'of_two.json'} one of 2: give one matrix's files")
    assert merge_error(project, first, third) == (
        f"sclint: error: shard 2/{SHARDS} is missing: the facts of all {SHARDS} shards are needed for a whole result"
    )
    assert merge_error(project, first) == (
        "sclint: error: shards 2/3, 3/3 are missing: the facts of all 3 shards are needed for a whole result"
    )
    assert merge_error(project, first, second, second, third) == (
        f"sclint: error: shard 2/3 is given twice: {second} and {second}"
    )
    assert merge_error(project, first, second, str(tmp_path / "nowhere.json")) == (
        f"sclint: error: cannot read {tmp_path / 'nowhere.json'}: No such file or directory"
    )


def test_flags_after_the_facts_belong_to_the_shards(mixed, capsys):
    _, files, _ = mixed
    assert cli.main(["check", "--facts", *map(str, files), "--", "-DNDEBUG"]) == 2
    assert capsys.readouterr().err == (
        "sclint: error: --facts reads what 'sclint facts' found: give the flags after -- to it\n"
    )
