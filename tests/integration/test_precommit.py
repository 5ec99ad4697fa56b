"""The hooks of .pre-commit-hooks.yaml, run by the real pre-commit on a real `git commit`.

pre-commit installs the hooks' repository into its own virtualenv (pip install from
PyPI: libclang-ng, networkx), which takes a minute the first time; its store is kept
under .pytest_cache/ so that later runs reuse that environment.  The repository the
hooks come from is a clone of this one whose last commit holds the working tree's
tracked files, committed with a fixed date: the same code gives the same rev, which
is what pre-commit caches environments by.  The repository's own hooks
(.pre-commit-config.yaml: ruff and mypy on sclint's code) run in such a clone too.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys

import pytest

from door import UNREACHABLE_IN_HEADER
from paths import FIXTURES, ROOT
from repository import GIT_IDENTITY, UPSTREAM, git, working_tree_repository

STORE = ROOT / ".pytest_cache" / "pre-commit"

pytestmark = pytest.mark.skipif(
    shutil.which("git") is None or shutil.which("cmake") is None, reason="needs git and cmake"
)


#: A second machine in an untracked file: in the diagram of src/, were it walked.
SCRATCH_MACHINE = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
namespace sc = boost::statechart;
struct Idea;
struct Sketch : sc::state_machine< Sketch, Idea > {};
struct Idea : sc::simple_state< Idea, Sketch > {};
"""


@pytest.mark.slow
def test_a_commit_adding_an_unreachable_state_is_refused(tmp_path):
    STORE.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, **GIT_IDENTITY, "PRE_COMMIT_HOME": str(STORE / "home")}
    repo = STORE / "sclint"
    rev = working_tree_repository(repo, env)
    # each code change is a new rev with its own environment: drop those no config on disk uses
    subprocess.run([sys.executable, "-m", "pre_commit", "gc"], env=env, check=True, capture_output=True)

    project = tmp_path / "door"
    shutil.copytree(FIXTURES / "projects" / "door", project)
    git("init", "-q", cwd=project)
    (project / ".gitignore").write_text("build/\n.sclint_cache/\n")
    # the README's configuration as written, with the repository of the test for GitHub's;
    # `pre-commit autoupdate` turns its `rev: main` into main's commit id, as no tag exists
    [config] = re.findall(r"^```yaml\n(repos:\n.*?)^```", (ROOT / "README.md").read_text(), re.M | re.S)
    (project / ".pre-commit-config.yaml").write_text(config.replace(UPSTREAM, str(repo)))
    pre_commit = [sys.executable, "-m", "pre_commit"]
    subprocess.run([*pre_commit, "autoupdate"], cwd=project, env=env, check=True, capture_output=True)
    assert f"    rev: {rev}  " in (project / ".pre-commit-config.yaml").read_text()
    subprocess.run(
        ["cmake", "-S", ".", "-B", "build", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"],
        cwd=project,
        check=True,
        capture_output=True,
    )
    sclint = [sys.executable, "-m", "sclint"]
    subprocess.run([*sclint, "diagram", "src/", "-o", "docs/machine.mmd"], cwd=project, check=True, capture_output=True)
    subprocess.run([*pre_commit, "install"], cwd=project, env=env, check=True, capture_output=True)

    git("add", ".", cwd=project)
    # a scratch file beside the code, never added: the hooks check what is committed
    (project / "src" / "scratch.cpp").write_text(SCRATCH_MACHINE)
    clean = git("commit", "-m", "door machine", cwd=project, env=env, check=False)
    shown = clean.stdout + clean.stderr  # git prints the hook's output on stderr
    assert clean.returncode == 0, shown
    assert [line.rsplit(".", 1)[-1] for line in shown.splitlines() if line.startswith("sclint")] == ["Passed", "Passed"]

    # a commit touching no C++ file still runs the diagram hook: a diagram it keeps that is
    # not (or no longer) there fails it, with the command that writes it
    git("rm", "-q", "docs/machine.mmd", cwd=project)
    deleted = git("commit", "-m", "no diagram", cwd=project, env=env, check=False)
    shown = deleted.stdout + deleted.stderr
    assert deleted.returncode != 0, shown
    assert "sclint: docs/machine.mmd is missing; to create it, run: sclint diagram src/ -o docs/machine.mmd" in shown
    git("reset", "-q", "HEAD", "docs/machine.mmd", cwd=project)
    git("checkout", "-q", "docs/machine.mmd", cwd=project)

    header = project / "include" / "door" / "closed.hpp"
    header.write_text(header.read_text().replace("#endif\n", UNREACHABLE_IN_HEADER + "\n#endif\n"))
    git("add", ".", cwd=project)
    refused = git("commit", "-m", "a jammed door", cwd=project, env=env, check=False)
    shown = refused.stdout + refused.stderr
    assert refused.returncode != 0, shown
    assert (
        "include/door/closed.hpp:36:10: warning: state 'door::Jammed' cannot be entered: "
        "no transition enters it [SC101 unreachable-state]" in shown
    )
    assert (
        "sclint: docs/machine.mmd differs from the code's diagram; "
        "to update it, run: sclint diagram src/ -o docs/machine.mmd" in shown
    )
    assert git("rev-list", "--count", "HEAD", cwd=project).stdout.strip() == "1"

    # once a release is tagged, the same step writes its tag
    git("tag", "v0.1.0", cwd=repo)
    subprocess.run([*pre_commit, "autoupdate"], cwd=project, env=env, check=True, capture_output=True)
    assert "    rev: v0.1.0  " in (project / ".pre-commit-config.yaml").read_text()


@pytest.mark.slow
def test_the_repository_s_own_hooks_pass_on_a_clean_clone(tmp_path):
    """.pre-commit-config.yaml's ruff and mypy, each in the environment pre-commit makes
    of PyPI's packages (no venv of make's), pass on the working tree's tracked files, and
    the mypy hook fails on a type error."""
    home = STORE / "own-hooks"
    env = {**os.environ, **GIT_IDENTITY, "PRE_COMMIT_HOME": str(home)}
    clone = tmp_path / "sclint"
    working_tree_repository(clone, env)
    pre_commit = [sys.executable, "-m", "pre_commit"]

    run = subprocess.run([*pre_commit, "run", "--all-files"], cwd=clone, env=env, capture_output=True, text=True)
    shown = run.stdout + run.stderr
    assert run.returncode == 0, shown
    verdicts = dict(re.findall(r"^(\w[\w ]*?)\.{3,}(Passed|Failed|Skipped)$", shown, re.M))
    assert verdicts == {"ruff check": "Passed", "ruff format": "Passed", "mypy": "Passed"}, shown
    # a hook environment no configuration on disk uses any more (older pins) goes
    subprocess.run([*pre_commit, "gc"], env=env, check=True, capture_output=True)

    module = clone / "sclint" / "__init__.py"
    module.write_text(module.read_text() + '\n\nWIDTH: int = "eighty"\n')
    wrong = subprocess.run(
        [*pre_commit, "run", "mypy", "--all-files"], cwd=clone, env=env, capture_output=True, text=True
    )
    shown = wrong.stdout + wrong.stderr
    assert wrong.returncode != 0, shown
    assert "sclint/__init__.py:" in shown and 'expression has type "str", variable has type "int"' in shown, shown
