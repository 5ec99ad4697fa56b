"""A start imports only what its command needs (issue 14, fast start).

pre-commit and editors start sclint again and again: ``--version``, ``--help``,
``rules`` and ``rule`` must not load networkx (a slow import), libclang or the
reporters (``--version`` and ``--help`` no module of sclint's but the command line),
and a check whose findings are reused (tests/cli/test_findings_memo.py) must not load
networkx, libclang, the facts' classes nor the merge either.  Each case runs in a fresh interpreter, where
``sys.modules`` shows what the command imported.  (How long a start takes is measured
in bench/startup.py, never asserted here.)
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import signal
import subprocess
import sys
from functools import partial

import pytest

from paths import ROOT
from sclint import cli

#: Modules whose import a command that parses nothing, or builds no graph, must not pay.
HEAVY = ("networkx", "clang", "sclint.analyzer.libclang", "sclint.reporters")

CHART = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
namespace sc = boost::statechart;
struct A;
struct M : sc::state_machine< M, A > {};
struct A : sc::simple_state< A, M > {};
"""

PROBE = """
import contextlib, io, json, sys
from sclint.cli import main
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        code = main(json.loads(sys.argv[1]))
    except SystemExit as exit:
        code = exit.code
print(json.dumps({"code": code, "modules": sorted(sys.modules)}))
"""


def modules_after(argv: list[str], cwd=None) -> tuple[int, list[str]]:
    """(exit code, every module imported) of ``sclint ARGV`` run in a fresh interpreter."""
    done = subprocess.run(
        [sys.executable, "-c", PROBE, json.dumps(argv)], capture_output=True, text=True, check=True, cwd=cwd
    )
    result = json.loads(done.stdout)
    return result["code"], result["modules"]


def heavy(modules: list[str], kinds=HEAVY) -> list[str]:
    return [m for m in modules if any(m == kind or m.startswith(kind + ".") for kind in kinds)]


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["check", "--help"], ["rules"], ["rule", "SC101"]])
def test_commands_that_analyse_nothing_import_no_graph_library_parser_or_reporter(argv):
    code, modules = modules_after(argv)
    assert code == 0
    assert heavy(modules) == []


def test_a_run_that_analyses_imports_what_it_needs(tmp_path):
    """The other side: the probe does see the imports a real analysis makes."""
    source = tmp_path / "chart.cpp"
    source.write_text(CHART)
    code, modules = modules_after(["check", "--exit-zero", "--no-cache", str(source)])
    assert code == 0
    assert {"networkx", "clang.cindex", "sclint.reporters.text"} <= set(modules)


def test_a_check_whose_findings_are_reused_imports_no_graph_library_parser_or_rule(tmp_path):
    source = tmp_path / "chart.cpp"
    source.write_text(CHART)
    argv = ["check", "--exit-zero", "--cache-dir", str(tmp_path / "cache"), str(source)]
    assert heavy(modules_after(argv)[1]) != []  # the first run analyses
    code, modules = modules_after(argv)
    assert code == 0
    unused = ("networkx", "clang", "sclint.analyzer.libclang", "sclint.analyzer.facts", "sclint.analyzer.merge")
    assert heavy(modules, (*unused, "sclint.rules", "sclint.lint")) == []
    # without --baseline no fingerprints, and no OpenSSL: the memo's key is BLAKE2's own
    assert heavy(modules, ("sclint.baseline", "sclint.fingerprint", "hashlib", "_hashlib")) == []


def test_the_memo_s_blake2_is_hashlib_s_without_openssl():
    """The memo imports the interpreter's own BLAKE2 module, which is what hashlib's
    blake2b is: the keys are hashlib's, only the start is cheaper."""
    import hashlib

    from sclint import memo

    assert memo.blake2b is hashlib.blake2b


def test_the_version_and_the_help_import_no_module_of_sclint_but_the_command_line():
    for argv in (["--version"], ["--help"], []):
        modules = modules_after(argv)[1]
        assert [m for m in modules if m.startswith("sclint")] == ["sclint", "sclint.cli"], argv


def test_the_parser_of_no_command_lists_every_command_and_adds_no_command_options(capsys):
    """``sclint --help`` and ``--version`` build no command's options (all of them
    cost a start more than the rest of it), but list each command with its help line."""
    parser = cli.build_parser()
    (commands,) = [action for action in parser._actions if action.dest == "command"]
    assert list(commands.choices) == list(cli.COMMANDS)
    assert all(len(sub._actions) == 1 for sub in commands.choices.values())  # -h only
    with pytest.raises(SystemExit):
        parser.parse_args(["--help"])
    listed = " ".join(capsys.readouterr().out.split())
    for name, info in cli.COMMANDS.items():
        assert f"{name} {info.summary}" in listed


@pytest.mark.parametrize("command", sorted(cli.COMMANDS))
def test_a_command_line_is_read_with_the_options_of_the_command_it_names(command, capsys):
    required = {
        "rule": ["rule", "SC101"],
        "diff": ["diff", "--base", "HEAD"],
        "report": ["report", "-o", "r.html"],
        "path": ["path", "--to", "Idle"],
        "tests": ["tests", "--framework", "gtest", "-o", "t.cpp"],
    }
    argv = required.get(command, [command])
    args = cli.parse_arguments(argv)
    assert args.command == command
    parser = cli.build_parser(command)
    (commands,) = [action for action in parser._actions if action.dest == "command"]
    assert list(commands.choices) == [command]
    options = {action.dest for action in commands.choices[command]._actions} - {"help"}
    assert options and options <= set(vars(args))
    with pytest.raises(SystemExit):
        cli.parse_arguments([command, "--help"])
    assert capsys.readouterr().out.startswith(f"usage: sclint {command} ")


@pytest.mark.parametrize("columns", ["50", "200", "", "junk"])
def test_the_help_is_as_wide_as_argparse_makes_it(columns, monkeypatch, capsys):
    """The formatter that spares a start shutil's import wraps the help where argparse's
    own would ($COLUMNS, else the terminal, which tests have not: 80)."""
    monkeypatch.setenv("COLUMNS", columns)
    helps = []
    for formatter in (cli.HelpFormatter, argparse.HelpFormatter):
        monkeypatch.setattr(cli, "HelpFormatter", formatter)
        with pytest.raises(SystemExit):
            cli.parse_arguments(["check", "--help"])
        helps.append(capsys.readouterr().out)
    assert helps[0] == helps[1]
    wrapped = helps[0].splitlines()[1:]  # the usage line is sclint's own
    assert max(map(len, wrapped)) <= (int(columns) - 2 if columns.isdigit() else 78) < len(" ".join(wrapped))


def test_a_start_imports_no_shutil_for_the_width_of_its_help():
    assert "shutil" not in modules_after(["--version"])[1]


#: The environment with stdout buffered as Python buffers a pipe (PYTHONUNBUFFERED unset).
BUFFERED = {name: value for name, value in os.environ.items() if name != "PYTHONUNBUFFERED"}


class Exited(Exception):
    """os._exit(code), made to return to the test instead of ending it."""


def ends_with(code):
    """A stand-in for main() that returns ``code``, or for SystemExit(N) raises it, as
    argparse does after --help or --version (0) and a usage error (2)."""

    def main():
        if isinstance(code, SystemExit):
            raise code
        return code

    return main


@pytest.mark.parametrize(
    "code", [cli.EXIT_CLEAN, cli.EXIT_FINDINGS, cli.EXIT_FAILURE, 130, SystemExit(0), SystemExit(2)], ids=repr
)
def test_the_script_ends_a_completed_run_at_once_and_any_other_as_python_does(code, monkeypatch):
    """Exit 0 or 1 (argparse's after --help and --version too): main() completed, so the
    process ends without the interpreter's shutdown (os._exit, after the output's
    flush); an error, a usage error or an interrupt keeps
    Python's exit, with its clean-up.  Either way with main()'s code, and the collector
    set to run less often for the whole run."""

    def hard_exit(status):
        raise Exited(status)

    monkeypatch.setattr(cli, "main", ends_with(code))
    status = code.code if isinstance(code, SystemExit) else code
    monkeypatch.setattr(cli.os, "_exit", hard_exit)
    before = gc.get_threshold()
    try:
        with pytest.raises((Exited, SystemExit)) as ended:
            cli.entry_point()
        assert gc.get_threshold()[0] == cli.START_COLLECTION_THRESHOLD
    finally:
        gc.set_threshold(*before)
    assert ended.type is (Exited if status in (cli.EXIT_CLEAN, cli.EXIT_FINDINGS) else SystemExit)
    assert ended.value.args == (status,)


def test_the_script_writes_all_its_output_before_it_ends():
    """The end without shutdown flushes what stdout buffers: all of a long output, as
    main() in a process that exits as Python does writes it.  (The rules reference is
    long and needs no analysis.)"""
    argv = ["rules", "--markdown"]
    run = partial(subprocess.run, cwd=ROOT, capture_output=True, check=True, env=BUFFERED)
    script = run([sys.executable, "-m", "sclint", *argv])
    through_main = "import sys; from sclint.cli import main; sys.exit(main(sys.argv[1:]))"
    shut_down = run([sys.executable, "-c", through_main, *argv])
    assert len(script.stdout) > 8192  # more than one buffer's worth
    assert script.stdout == shut_down.stdout
    assert run([sys.executable, "-m", "sclint", "--version"]).stdout == f"sclint {cli.__version__}\n".encode()


def test_a_reader_gone_before_the_output_s_flush_gets_a_sigpipe_exit_and_no_traceback():
    """`sclint rule SC101 | true`: the whole output waits in stdout's buffer until the
    end, when the reader is long gone.  (Python's own exit said "Exception ignored in:
    <_io.TextIOWrapper...> BrokenPipeError" and exited 120.)"""
    argv = [sys.executable, "-m", "sclint", "rule", "SC101"]
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=BUFFERED)
    process.stdout.close()
    stderr = process.stderr.read().decode()
    assert process.wait() == 128 + signal.SIGPIPE
    assert stderr == ""
