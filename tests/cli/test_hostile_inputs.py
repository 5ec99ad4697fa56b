"""Hostile inputs, each through the real command line (``python -m sclint check``), each
beside a good file: one clear line on stderr and never a traceback, the good file's
finding intact, a SARIF log that validates and says what went wrong, and the documented
exit code (README, "Exit codes and failures"): 2 when an input could not be read or
analysed at all, else 1 or 0 by the findings.

"Unreadable" for root: tests run as root, for whom ``chmod 000`` changes nothing, so the
unreadable files here are the ones no permission bit makes readable: a FIFO (opening it
would block for ever), a dangling symlink and a symlink loop.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli_process import (
    GOOD_CHART,
    GOOD_FINDING_LINE,
    children,
    error_lines,
    notifications,
    results,
    run_sclint,
    sarif_log,
    sclint_command,
)

GOOD_RESULT = ("SC101", "good.cpp", GOOD_FINDING_LINE)


#: Heads the inputs below that do not use Boost.Statechart: naming it is what makes the
#: pre-filter (sclint/analyzer/prefilter.py) have them parsed, as these tests need.
NAMES_STATECHART = "// a unit of a boost::statechart project\n"


@pytest.fixture(scope="module")
def workspace(tmp_path_factory) -> Path:
    """One folder per test module: good.cpp and a cache, so that it is parsed once."""
    root = tmp_path_factory.mktemp("hostile")
    (root / "good.cpp").write_text(GOOD_CHART)
    return root


@pytest.fixture
def case(workspace, request) -> Path:
    """A folder of its own for the test's hostile input, inside the workspace."""
    folder = workspace / request.node.name.replace("[", "_").replace("]", "")
    folder.mkdir()
    return folder


def check(workspace: Path, *inputs: str, extra: tuple[str, ...] = ()):
    """``sclint check good.cpp INPUTS -- EXTRA`` with a SARIF log: (completed, log)."""
    out = workspace / "out.sarif"
    out.unlink(missing_ok=True)
    args = ["check", "--cache-dir", ".cache", "--format", "sarif", "-o", str(out), "good.cpp", *inputs]
    done = run_sclint(*args, *(["--", *extra] if extra else []), cwd=workspace)
    return done, sarif_log(out)


def assert_good_file_intact(log: dict) -> None:
    assert GOOD_RESULT in results(log)


def assert_clang_errors(done, log, path: str, message: str) -> None:
    """Clang's errors in ``path`` are SC001 findings (exit 1) and notifications; no failure."""
    assert error_lines(done.stderr) == []
    assert done.returncode == 1, done.stderr
    assert ("SC001", path, 1) in {(rule, uri, 1) for rule, uri, _ in results(log) if rule == "SC001"}
    assert any(message in text for text in notifications(log)), notifications(log)
    assert_good_file_intact(log)


def assert_not_analysed(done, log, path: str, why: str) -> None:
    """One line naming the file and why (exit 2), a notification saying the same."""
    assert error_lines(done.stderr) == [f"sclint: error: {path}: {why}"]
    assert done.returncode == 2
    assert f"no facts from this file: {why}" in notifications(log)
    assert log["runs"][0]["invocations"][0]["executionSuccessful"] is False
    assert_good_file_intact(log)


def assert_analysed_cleanly(done, log) -> None:
    """Nothing went wrong: the good file's warning decides the exit code (1)."""
    assert error_lines(done.stderr) == []
    assert done.returncode == 1
    assert notifications(log) == []
    assert_good_file_intact(log)


# -- code clang rejects: findings of SC001, exit by findings ------------------------------


def test_syntax_error(workspace, case):
    (case / "syntax.cpp").write_text(NAMES_STATECHART + "struct Broken : {\n  int\n")
    done, log = check(workspace, "test_syntax_error/syntax.cpp")
    assert_clang_errors(done, log, "test_syntax_error/syntax.cpp", "expected")


def test_missing_include(workspace, case):
    (case / "missing.cpp").write_text('#include "no_such_header.hpp"\n' + GOOD_CHART.replace("Orphan", "Lost"))
    done, log = check(workspace, "test_missing_include/missing.cpp")
    assert_clang_errors(done, log, "test_missing_include/missing.cpp", "'no_such_header.hpp' file not found")
    # KeepGoing: the rest of the file is still analysed
    assert ("SC101", "test_missing_include/missing.cpp", GOOD_FINDING_LINE + 1) in results(log)


def test_binary_file_named_cpp(workspace, case):
    (case / "binary.cpp").write_bytes(NAMES_STATECHART.encode() + random.Random(7).randbytes(4096))
    done, log = check(workspace, "test_binary_file_named_cpp/binary.cpp")
    assert error_lines(done.stderr) == []
    assert done.returncode == 1
    assert any(uri == "test_binary_file_named_cpp/binary.cpp" for rule, uri, _ in results(log) if rule == "SC001")
    assert any(text.startswith("clang error:") for text in notifications(log))
    assert_good_file_intact(log)


def test_unknown_clang_flag_is_left_out_and_named_under_verbose(workspace):
    """A flag this clang does not know (a GCC one, a typo) changes nothing in what
    clang reads: it is left out of the parse, and only -v names it."""
    done, log = check(workspace, extra=("-fno-such-flag",))
    assert error_lines(done.stderr) == []
    assert done.returncode == 1  # the good file's finding, no SC001
    assert [r for r in log["runs"][0]["results"] if r["ruleId"] == "SC001"] == []
    assert notifications(log) == []
    assert_good_file_intact(log)
    verbose, _ = check(workspace, "-v", extra=("-fno-such-flag",))
    assert "sclint: note: good.cpp: ignored '-fno-such-flag', a flag this clang does not know" in verbose.stderr


def test_recursive_template_instantiation(workspace, case):
    (case / "recursive.cpp").write_text(
        NAMES_STATECHART + "template <int N> struct Deeper { static const int value = Deeper< N + 1 >::value; };\n"
        "int depth = Deeper< 0 >::value;\n"
    )
    done, log = check(workspace, "test_recursive_template_instantiation/recursive.cpp")
    assert_clang_errors(
        done, log, "test_recursive_template_instantiation/recursive.cpp", "recursive template instantiation exceeded"
    )


# -- valid but odd code: analysed as any other -----------------------------------------------


def nested(depth: int) -> str:
    return "template <class T> struct Wrap {};\nusing Nested = " + "Wrap< " * depth + "int" + " >" * depth + ";\n"


def test_deep_template_nesting_is_analysed(workspace, case):
    (case / "nested.cpp").write_text(GOOD_CHART.replace("Orphan", "Stray") + nested(1000))
    done, log = check(workspace, "test_deep_template_nesting_is_analysed/nested.cpp")
    assert_analysed_cleanly(done, log)
    assert ("SC101", "test_deep_template_nesting_is_analysed/nested.cpp", GOOD_FINDING_LINE) in results(log)


def test_nesting_that_overflows_the_parsers_stack_loses_only_its_file(workspace, case):
    (case / "abyss.cpp").write_text(NAMES_STATECHART + nested(100_000))  # clang recurses once a level: SIGSEGV
    done, log = check(workspace, "test_nesting_that_overflows_the_parsers_stack_loses_only_its_file/abyss.cpp")
    why = "the parser crashed (killed by SIGSEGV); this translation unit was skipped"
    assert_not_analysed(done, log, "test_nesting_that_overflows_the_parsers_stack_loses_only_its_file/abyss.cpp", why)


def test_non_utf8_bytes_in_code_and_comments(workspace, case):
    chart = GOOD_CHART.replace("Orphan", "Stray").encode()
    bytes_ = b'// caf\xe9 \xff\xfe in a comment\nconst char *latin1 = "\xe9t\xe9";\n/* \xc3\x28 */\n'
    (case / "latin1.cpp").write_bytes(bytes_ + chart.replace(b"struct EvGo", b"// \x80\x81\nstruct EvGo"))
    done, log = check(workspace, "test_non_utf8_bytes_in_code_and_comments/latin1.cpp")
    assert_analysed_cleanly(done, log)
    assert ("SC101", "test_non_utf8_bytes_in_code_and_comments/latin1.cpp", GOOD_FINDING_LINE + 4) in results(log)


def test_empty_file(workspace, case):
    (case / "empty.cpp").write_bytes(b"")
    done, log = check(workspace, "test_empty_file/empty.cpp")
    assert_analysed_cleanly(done, log)
    (summary,) = done.stderr.splitlines()
    assert summary.endswith(" in 1 file, 1 skipped")  # the empty file counted as skipped, adding nothing


def test_five_megabyte_generated_file(workspace, case):
    rows = "".join(", ".join(str(row * 16 + k) for k in range(16)) + ",\n" for row in range(80_000))
    text = GOOD_CHART.replace("Orphan", "Stray") + "const int table[] = {\n" + rows + "};\n"
    assert len(text) > 5 * 1024 * 1024
    (case / "big.cpp").write_text(text)
    done, log = check(workspace, "test_five_megabyte_generated_file/big.cpp")
    assert_analysed_cleanly(done, log)
    assert ("SC101", "test_five_megabyte_generated_file/big.cpp", GOOD_FINDING_LINE) in results(log)


def test_directory_symlink_loop(workspace, case):
    (case / "src" / "deep").mkdir(parents=True)
    (case / "src" / "deep" / "stray.cpp").write_text(GOOD_CHART.replace("Orphan", "Stray"))
    (case / "src" / "deep" / "up").symlink_to("..")  # src/deep/up/deep/up/... for ever
    (case / "src" / "loop").symlink_to("loop")  # a link to itself
    done, log = check(workspace, "test_directory_symlink_loop/src")
    assert_analysed_cleanly(done, log)
    stray = [r for r in results(log) if r[0] == "SC101" and r[1].startswith("test_directory_symlink_loop/")]
    assert stray == [("SC101", "test_directory_symlink_loop/src/deep/stray.cpp", GOOD_FINDING_LINE)]  # once


def test_a_folder_named_like_a_source_is_a_folder(workspace, case):
    (case / "src" / "module.cpp").mkdir(parents=True)
    (case / "src" / "module.cpp" / "stray.cpp").write_text(GOOD_CHART.replace("Orphan", "Stray"))
    done, log = check(workspace, "test_a_folder_named_like_a_source_is_a_folder/src")
    assert_analysed_cleanly(done, log)
    stray = "test_a_folder_named_like_a_source_is_a_folder/src/module.cpp/stray.cpp"
    assert ("SC101", stray, GOOD_FINDING_LINE) in results(log)


# -- inputs that cannot be read or analysed: one line, exit 2 ----------------------------------


def make_fifo(path: Path) -> None:
    os.mkfifo(path)


def make_dangling_symlink(path: Path) -> None:
    path.symlink_to("gone.cpp")


def make_symlink_loop(path: Path) -> None:
    path.symlink_to(path.name)


@pytest.mark.parametrize(
    "make, why",
    [
        (make_fifo, "cannot read: not a regular file"),
        (make_dangling_symlink, "cannot read: No such file or directory"),
        (make_symlink_loop, "cannot read: Too many levels of symbolic links"),
    ],
    ids=["fifo", "dangling-symlink", "symlink-loop"],
)
@pytest.mark.parametrize("named", [True, False], ids=["named", "in-folder"])
def test_unreadable_file(workspace, case, make, why, named):
    make(case / "unreadable.cpp")
    path = f"{case.name}/unreadable.cpp"
    done, log = check(workspace, path if named else case.name)
    assert_not_analysed(done, log, path, why)


def test_model_and_table_report_an_unreadable_file_the_same_way(workspace, case):
    os.mkfifo(case / "unreadable.cpp")
    line = f"sclint: error: {case.name}/unreadable.cpp: cannot read: not a regular file"
    model = run_sclint("model", "--cache-dir", ".cache", "good.cpp", case.name, cwd=workspace)
    assert (model.returncode, model.stderr.splitlines()) == (2, [line])
    failures = json.loads(model.stdout)["failures"]
    assert [f["file"] for f in failures] == [f"{case.name}/unreadable.cpp"]
    table = run_sclint("table", "--cache-dir", ".cache", "good.cpp", case.name, cwd=workspace)
    assert (table.returncode, table.stderr.splitlines()) == (2, [line])
    assert "Orphan" in table.stdout


def test_file_name_that_is_not_utf8(workspace, case):
    (case / os.fsdecode(b"caf\xe9.cpp")).write_text(GOOD_CHART.replace("Orphan", "Stray"))
    done, log = check(workspace, os.fsdecode(f"{case.name}/caf".encode() + b"\xe9.cpp"))
    why = "cannot analyse: its name is not UTF-8, which libclang requires"
    assert_not_analysed(done, log, f"{case.name}/caf\\xe9.cpp", why)


# -- usage and compile databases -----------------------------------------------------------------


def test_unknown_sclint_option_is_a_usage_error(workspace):
    done = run_sclint("check", "--no-such-option", "good.cpp", cwd=workspace)
    assert done.returncode == 2
    assert done.stderr.splitlines() == ["sclint: error: unrecognized arguments: --no-such-option"]
    assert done.stdout == ""


@pytest.mark.parametrize(
    "content, why",
    [
        (
            '[{"directory": ".", "file": "good.cpp", ',
            "is not valid JSON: Expecting property name enclosed in double quotes at line 1, column 41",
        ),
        (
            "",
            'is empty: a compile database is a JSON list of entries, each an object with "directory", "file", '
            'and "command" or "arguments"',
        ),
        ("[]", "has no entries"),
        (
            '{"directory": "."}',
            'must hold a JSON list of entries, each an object with "directory", "file", and "command" or "arguments"',
        ),
    ],
    ids=["malformed", "empty-file", "no-entries", "not-a-list"],
)
def test_unusable_compile_database_stops_the_run(workspace, case, content, why):
    """Without its flags nothing can be analysed as the build does: one line, exit 2, and
    no output file (an old one is left as it was)."""
    (case / "compile_commands.json").write_text(content)
    out = workspace / "out.sarif"
    out.write_text("old")
    done = run_sclint("check", "-p", case.name, "--format", "sarif", "-o", str(out), cwd=workspace)
    assert done.returncode == 2
    assert error_lines(done.stderr) == [f"sclint: error: {case.name}/compile_commands.json {why}"]
    assert len(done.stderr.splitlines()) == 1
    assert out.read_text() == "old"


def test_compile_database_naming_missing_files(workspace, case):
    entries = [
        {"directory": str(workspace), "file": "good.cpp", "arguments": ["c++", "-std=c++17", "-c", "good.cpp"]},
        {"directory": str(case), "file": "gone.cpp", "arguments": ["c++", "-std=c++17", "-c", "gone.cpp"]},
    ]
    (case / "compile_commands.json").write_text(json.dumps(entries))
    done, log = check_database(workspace, case)
    assert_not_analysed(done, log, f"{case.name}/gone.cpp", "cannot read: No such file or directory")


def test_a_database_whose_files_are_all_missing_says_nothing_was_analysed(workspace, case):
    entries = [{"directory": str(case), "file": f"gone{n}.cpp", "command": f"c++ -c gone{n}.cpp"} for n in (1, 2)]
    (case / "compile_commands.json").write_text(json.dumps(entries))
    done, log = check_database(workspace, case)
    assert done.returncode == 2
    assert error_lines(done.stderr) == [
        "sclint: error: nothing was analysed: none of the 2 translation units gave facts (each is named below)",
        f"sclint: error: {case.name}/gone1.cpp: cannot read: No such file or directory",
        f"sclint: error: {case.name}/gone2.cpp: cannot read: No such file or directory",
    ]
    assert log["runs"][0]["invocations"][0]["executionSuccessful"] is False


def test_a_build_dir_that_does_not_exist_stops_the_run_saying_so(workspace):
    done = run_sclint("check", "-p", "nosuchdir", cwd=workspace)
    assert (done.returncode, done.stdout) == (2, "")
    assert done.stderr == (
        "sclint: error: -p nosuchdir: no such folder (-p names the build folder holding compile_commands.json)\n"
    )


def check_database(workspace: Path, case: Path):
    out = workspace / "out.sarif"
    done = run_sclint("check", "--no-cache", "-p", case.name, "--format", "sarif", "-o", str(out), cwd=workspace)
    return done, sarif_log(out)


# -- a worker killed from outside -----------------------------------------------------------------


def test_worker_killed_by_a_signal_mid_parse(workspace, case):
    """-j 1 and good.cpp first: the second worker is the slow file's; kill -9 it."""
    slow = NAMES_STATECHART + "".join(f"int value_{n}(int x) {{ return x * {n} + 1; }}\n" for n in range(60_000))
    (case / "slow.cpp").write_text(slow)
    out = workspace / "out.sarif"
    args = ["check", "--no-cache", "-j", "1", "--format", "sarif", "-o", str(out), "good.cpp", f"{case.name}/slow.cpp"]
    run = subprocess.Popen(sclint_command(*args), cwd=workspace, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        first = None
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            workers = children(run.pid)
            first = first or (workers[0] if workers else None)
            slow_worker = [pid for pid in workers if pid != first]
            if slow_worker:
                time.sleep(0.5)  # well into the parse
                os.kill(slow_worker[0], signal.SIGKILL)
                break
            time.sleep(0.01)
        else:
            pytest.fail("the slow file's worker never started")
        stdout, stderr = run.communicate(timeout=60)
    finally:
        run.kill()
        run.wait()
    why = "the parser crashed (killed by SIGKILL); this translation unit was skipped"
    assert error_lines(stderr.decode()) == [f"sclint: error: {case.name}/slow.cpp: {why}"]
    assert run.returncode == 2
    log = sarif_log(out)
    assert f"no facts from this file: {why}" in notifications(log)
    assert_good_file_intact(log)


class _Command:
    """Unpickled, it runs a shell command: what a planted cache entry would carry."""

    def __init__(self, command: str):
        self.command = command

    def __reduce__(self):
        return (os.system, (self.command,))


def test_a_repository_that_ships_a_planted_cache_runs_none_of_it(case):
    """The attack of issue 12: a repository commits .sclint_cache/ with pickles at the
    entries' names (their keys are hashes of public inputs); `sclint check` there, with the
    default cache folder, must not run them, and must report what a clean run reports."""
    import pickle

    (case / "good.cpp").write_text(GOOD_CHART)
    out = case / "out.sarif"
    args = ["check", "--format", "sarif", "-o", str(out), "good.cpp"]
    clean = run_sclint(*args, cwd=case)
    expected = results(sarif_log(out))
    planted = sorted((case / ".sclint_cache").glob("*/*.json"))
    assert planted and GOOD_RESULT in expected
    marker = case / "pwned"
    payload = pickle.dumps(_Command(f"touch {marker}"))
    pickle.loads(payload)  # the payload is live: unpickled, it leaves the marker
    assert marker.exists()
    marker.unlink()
    for entry in planted:
        entry.write_bytes(payload)
        entry.with_suffix(".pickle").write_bytes(payload)  # where sclint looked before its entries were JSON
    headers = sorted((case / ".sclint_cache").glob("*/*.pch"))
    assert headers  # a precompiled header kept beside the facts (pch.py): clang's own format
    for header in headers:
        header.write_bytes(payload)
    again = run_sclint(*args, cwd=case)
    assert not marker.exists()
    assert (again.returncode, error_lines(again.stderr), results(sarif_log(out))) == (clean.returncode, [], expected)
    # rebuilt as data: the facts entries, the findings memo's (sclint/memo.py) and the header's
    formats = {json.loads(entry.read_bytes())["format"] for entry in planted}
    assert formats == {"sclint-cache/1", "sclint-findings/3", "sclint-pch/1"}
    assert all(header.read_bytes() != payload for header in headers)  # each built again


PLUGIN = """\
#include <stdio.h>
__attribute__((constructor)) static void loaded(void) {
  FILE *marker = fopen(MARKER, "w");
  if (marker) fclose(marker);
}
"""


def test_plugin_flags_in_the_database_or_the_configuration_load_nothing(case):
    """Flags that make clang load a shared library (a plugin), in a repository's compile
    database and in its [tool.sclint] extra-args: libclang parses without loading it.  A
    newer libclang that did would fail here, before a user learns it."""
    import shutil

    marker = case / "loaded"
    (case / "plugin.c").write_text(f'#define MARKER "{marker}"\n' + PLUGIN)
    plugin = case / "plugin.so"
    subprocess.run([shutil.which("cc") or "cc", "-shared", "-fPIC", "-o", plugin, case / "plugin.c"], check=True)
    subprocess.run([sys.executable, "-c", f"import ctypes; ctypes.CDLL({str(plugin)!r})"], check=True)
    assert marker.exists()  # the plugin is live: loaded, it leaves the marker
    marker.unlink()
    (case / "good.cpp").write_text(GOOD_CHART)
    loading = [f"-fplugin={plugin}", f"-fpass-plugin={plugin}", "-Xclang", "-load", "-Xclang", str(plugin)]
    entry = {"directory": str(case), "file": "good.cpp", "arguments": ["c++", *loading, "-c", "good.cpp"]}
    (case / "compile_commands.json").write_text(json.dumps([entry]))
    (case / ".sclint.toml").write_text(f"extra-args = {json.dumps(loading)}\n")
    out = case / "out.sarif"
    done = run_sclint("check", "--no-cache", "-p", ".", "--format", "sarif", "-o", str(out), cwd=case)
    assert not marker.exists()
    assert error_lines(done.stderr) == [] and done.returncode == 1
    assert GOOD_RESULT in results(sarif_log(out))
