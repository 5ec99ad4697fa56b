"""Folders named are walked for the sources git lists: what .gitignore ignores is left
out (as ruff leaves it out), with --tracked (the pre-commit hooks) what git does not
track too, and -v names what was left out."""

from __future__ import annotations

import subprocess

import pytest

from sclint import cli

BROKEN = "// a boost::statechart unit\nint broken(\n"
FINE = "// a boost::statechart unit\nint fine;\n"


@pytest.fixture
def tree(tmp_path, monkeypatch):
    """A work tree: src/ok.cpp tracked, src/scratch.cpp loose, a generated source under
    build/ ignored by .gitignore, and one ignored by a nested .gitignore's pattern."""
    (tmp_path / "src" / "vendor").mkdir(parents=True)
    (tmp_path / "build" / "gen").mkdir(parents=True)
    (tmp_path / ".gitignore").write_text("build/\n")
    (tmp_path / "src" / ".gitignore").write_text("vendor/*.cpp\n!vendor/kept.cpp\n")
    (tmp_path / "src" / "ok.cpp").write_text(FINE)
    (tmp_path / "src" / "scratch.cpp").write_text(BROKEN)
    (tmp_path / "src" / "vendor" / "dropped.cpp").write_text(BROKEN)
    (tmp_path / "src" / "vendor" / "kept.cpp").write_text(FINE)
    (tmp_path / "build" / "gen" / "made.cpp").write_text(BROKEN)
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    subprocess.run(["git", "add", ".gitignore", "src/.gitignore", "src/ok.cpp"], cwd=tmp_path, check=True)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run(capsys, *argv) -> tuple[int, str, str]:
    code = cli.main(["check", "--no-cache", "-v", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_what_git_ignores_is_left_out_and_named(tree, capsys):
    code, out, err = run(capsys, ".")
    assert code == cli.EXIT_FINDINGS
    assert {line.split(":", 1)[0] for line in out.splitlines()} == {"src/scratch.cpp"}
    assert (
        "sclint: left out 2 sources that git ignores or does not track: build/gen/made.cpp, src/vendor/dropped.cpp"
        in err
    )


def test_tracked_leaves_out_what_git_does_not_track(tree, capsys):
    code, out, err = run(capsys, "--tracked", "src")
    assert code == cli.EXIT_CLEAN, out
    loose = "src/scratch.cpp, src/vendor/dropped.cpp, src/vendor/kept.cpp"
    assert f"left out 3 sources that git ignores or does not track: {loose}" in err


def test_a_file_named_is_analysed_whatever_git_says(tree, capsys):
    code, out, _ = run(capsys, "--tracked", "build/gen/made.cpp")
    assert code == cli.EXIT_FINDINGS
    assert out.startswith("build/gen/made.cpp:")


def test_outside_a_work_tree_every_source_counts(tmp_path, capsys, monkeypatch):
    (tmp_path / "build").mkdir()
    (tmp_path / ".gitignore").write_text("build/\n")  # no repository: no rules of git's
    (tmp_path / "build" / "made.cpp").write_text(BROKEN)
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, ".")
    assert code == cli.EXIT_FINDINGS and out.startswith("build/made.cpp:")
    assert "left out" not in err


def test_a_repository_s_fsmonitor_program_is_not_run(tree, capsys):
    """.git/config is the analysed tree's: its core.fsmonitor would be a program git runs."""
    planted = tree / "planted.sh"
    planted.write_text(f"#!/bin/sh\ntouch {tree / 'ran'}\n")
    planted.chmod(0o755)
    subprocess.run(["git", "config", "core.fsmonitor", str(planted)], cwd=tree, check=True)
    run(capsys, "src")
    assert not (tree / "ran").exists()
