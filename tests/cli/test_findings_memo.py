"""The findings memo (sclint/memo.py): a warm check in which no input changed shows the
previous run's findings, exactly as the full pipeline shows them, and any change of an
input makes a full run again.

Whether a run reused the memo is read from ``-v``, which says so first.  Each case runs
``sclint check`` in a project of its own, with a cache of its own.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import pytest

from cli_process import GOOD_CHART
from paths import FIXTURES
from sclint import cli
from sclint.cli import check as check_command
from sclint.memo import FORMAT

#: cli_process's machine split in two: Orphan, which nothing enters (SC101), in the
#: source; the rest in the header it includes.
CHART_HEADER, _, ORPHAN = GOOD_CHART.partition("struct Orphan : ")
CHART = f'#include "chart.hpp"\n\nstruct Orphan : {ORPHAN}'
#: A TU without Boost.Statechart, which the pre-filter skips (``-v`` says so).
PLAIN = '#include "util.hpp"\nint twice(int x) { return helper(x) * 2; }\n'
UTIL = "inline int helper(int x) { return x; }\n"
CONFIG = 'select = ["SC"]\n'


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A project with one machine, a header and a skipped TU, run from its folder."""
    root = tmp_path / "project"
    root.mkdir()
    for name, text in {
        "chart.hpp": CHART_HEADER,
        "chart.cpp": CHART,
        "plain.cpp": PLAIN,
        "util.hpp": UTIL,
        ".sclint.toml": CONFIG,
    }.items():
        (root / name).write_text(text)
    monkeypatch.chdir(root)
    return root


def check(capsys, *argv: str, cache: str = "../cache") -> tuple[int, str, list[str]]:
    code = cli.main(["check", "--cache-dir", cache, *argv])
    out, err = capsys.readouterr()
    return code, out, err.splitlines()


def reused(err: list[str]) -> bool:
    return check_command.REUSED in err


def memo_entries(cache: Path) -> list[Path]:
    """The cache's findings entries (the others hold facts)."""
    return [path for path in cache.glob("*/*.json") if json.loads(path.read_bytes()).get("format") == FORMAT]


def test_a_warm_run_with_nothing_changed_reuses_the_findings(project, capsys):
    first = check(capsys, "-v", ".")
    assert not reused(first[2])
    second = check(capsys, "-v", ".")
    assert reused(second[2])
    assert second == (first[0], first[1], [check_command.REUSED, *first[2]])
    assert first[0] == cli.EXIT_FINDINGS and "[SC101 unreachable-state]" in first[1]
    assert any(line.startswith("sclint: skipped 1 of 2 translation units") for line in first[2])


@pytest.mark.parametrize("output_format", check_command.FORMATS)
def test_reused_findings_show_as_the_full_pipeline_shows_them(output_format, tmp_path, monkeypatch, capsys):
    """Findings with notes (SC201), a clang error in a Boost header shown at the project
    line that instantiated it, a skipped TU: every format, the exit code and stderr."""
    for fixture in ("rules/duplicate-reaction/duplicate.cpp", "rules/custom-reaction-without-react/missing_react.cpp"):
        shutil.copy(FIXTURES / fixture, tmp_path)
    (tmp_path / "plain.cpp").write_text(PLAIN)
    (tmp_path / "util.hpp").write_text(UTIL)
    monkeypatch.chdir(tmp_path)
    full = check(capsys, "--format", output_format, "-v", ".", cache="cache")
    again = check(capsys, "--format", output_format, "-v", ".", cache="cache")
    assert reused(again[2]) and not reused(full[2])
    assert again == (full[0], full[1], [check_command.REUSED, *full[2]])
    if output_format == "text":
        assert "instantiated from here" in full[1] and full[1].count("note:") == 2


def test_the_exit_code_follows_the_options_that_do_not_change_the_findings(project, capsys):
    assert check(capsys, ".")[0] == cli.EXIT_FINDINGS
    assert check(capsys, "--exit-zero", "-v", ".")[0::2] == (cli.EXIT_CLEAN, check(capsys, "-v", ".")[2])
    code, _, err = check(capsys, "--fail-on", "error", "-v", ".")
    assert code == cli.EXIT_CLEAN and reused(err)


def edit(path: str, text: str) -> None:
    """Rewrite a file, and make sure its mtime moves even on a coarse clock."""
    before = os.stat(path).st_mtime_ns if os.path.exists(path) else 0
    Path(path).write_text(text)
    if os.stat(path).st_mtime_ns == before:
        os.utime(path, ns=(before + 1_000_000, before + 1_000_000))


#: (what changes, how, the check's options and clang flags afterwards): each must make a full run.
CHANGES = {
    "a source": (lambda: edit("chart.cpp", CHART + "// edited\n"), (), ()),
    "a header": (lambda: edit("chart.hpp", CHART_HEADER + "struct Spare {};\n"), (), ()),
    "the skipped TU's header": (lambda: edit("util.hpp", UTIL + "inline int other() { return 0; }\n"), (), ()),
    "a new source": (lambda: edit("more.cpp", "int more() { return 1; }\n"), (), ()),
    "the configuration": (lambda: edit(".sclint.toml", 'select = ["SC"]\nignore = ["SC201"]\n'), (), ()),
    "--select": (None, ("--select", "SC101"), ()),
    "--ignore": (None, ("--ignore", "SC101"), ()),
    "a clang flag": (None, (), ("--", "-DSPARE")),
}


@pytest.mark.parametrize("change", CHANGES)
def test_any_changed_input_makes_a_full_run(change, project, capsys):
    make, options, flags = CHANGES[change]
    check(capsys, ".")
    assert reused(check(capsys, "-v", ".")[2])
    if make:
        make()
    after = check(capsys, "-v", *options, ".", *flags)
    assert not reused(after[2]), change
    assert reused(check(capsys, "-v", *options, ".", *flags)[2])  # remembered again


def test_a_changed_baseline_makes_a_full_run(project, capsys):
    check(capsys, "--write-baseline", "../old.sarif", ".")
    assert reused(check(capsys, "-v", "--baseline", "../old.sarif", ".")[2]) is False  # another baseline
    code, out, err = check(capsys, "-v", "--baseline", "../old.sarif", ".")
    assert reused(err) and (code, out) == (cli.EXIT_CLEAN, "")
    log = json.loads(Path("../old.sarif").read_text())
    log["runs"][0]["results"] = []
    Path("../old.sarif").write_text(json.dumps(log))
    code, out, err = check(capsys, "-v", "--baseline", "../old.sarif", ".")
    assert not reused(err) and code == cli.EXIT_FINDINGS and "[SC101 unreachable-state]" in out


def garble(entry: Path) -> None:
    entry.write_bytes(b'{"format": "sclint-findings/3", "report": ')


def truncate(entry: Path) -> None:
    entry.write_bytes(entry.read_bytes()[:-100])


def drop_a_finding_file(entry: Path) -> None:
    """The entry names a file it no longer stamps: a planted finding's file is not trusted."""
    data = json.loads(entry.read_bytes())
    finding_file = data["report"]["findings"][0][4][0]  # the first finding's location's file
    at = data["inputs"]["path"].index(finding_file)
    for column in data["inputs"].values():
        del column[at]
    entry.write_text(json.dumps(data))


def make_a_finding_pickle(entry: Path) -> None:
    entry.write_bytes(b"\x80\x04\x95\x00\x00\x00\x00\x00\x00\x00\x00.")


def wrong_kind(entry: Path) -> None:
    data = json.loads(entry.read_bytes())
    data["report"]["findings"][0][2] = "fatal"  # no finding severity
    entry.write_text(json.dumps(data))


def symlinked(entry: Path) -> None:
    target = entry.with_suffix(".elsewhere")
    entry.rename(target)
    entry.symlink_to(target)


@pytest.mark.parametrize("spoil", [garble, truncate, drop_a_finding_file, make_a_finding_pickle, wrong_kind, symlinked])
def test_a_spoiled_entry_is_a_miss_and_is_written_again(spoil, project, capsys):
    first = check(capsys, "-v", ".")
    (entry,) = memo_entries(project.parent / "cache")
    spoil(entry)
    again = check(capsys, "-v", ".")
    assert again == first  # a full run, with the same findings
    assert reused(check(capsys, "-v", ".")[2])


def test_a_run_in_which_a_unit_gave_no_facts_is_not_remembered(project, capsys):
    os.mkfifo("pipe.cpp")  # no regular file: that TU fails, the others are analysed
    code, out, err = check(capsys, "-v", ".")
    assert code == cli.EXIT_FAILURE and "[SC101 unreachable-state]" in out
    assert memo_entries(project.parent / "cache") == []
    assert not reused(check(capsys, "-v", ".")[2])


def test_a_run_during_which_an_input_changed_is_not_remembered(project, capsys):
    later = time.time_ns() + 60 * 10**9  # as if the header had been saved while the run went on
    os.utime("chart.hpp", ns=(later, later))
    check(capsys, ".")
    assert memo_entries(project.parent / "cache") == []


def test_other_sclint_code_is_another_run(project, capsys, monkeypatch):
    """A rule edited in a development checkout, or a patched install, under the same
    version number: the key holds the stamps of the package's Python files."""
    from sclint import memo

    check(capsys, "-v", ".")
    assert reused(check(capsys, "-v", ".")[2])
    stamps = memo.code_stamps()
    listed = {path for path, _, _ in stamps}
    assert {"memo.py", os.path.join("rules", "unreachable_state.py"), os.path.join("analyzer", "extract.py")} <= listed
    assert all(size == os.path.getsize(Path(memo.__file__).parent / path) for path, size, _ in stamps)
    edited = [[path, size + path.endswith("unreachable_state.py"), mtime] for path, size, mtime in stamps]
    monkeypatch.setattr(memo, "code_stamps", lambda: edited)
    assert not reused(check(capsys, "-v", ".")[2])
