"""sclint installed as the README says, on the oldest and the newest Python it supports.

Each test makes a venv with that interpreter, runs the README's install line in it
(from a commit for the oldest, from a clone for the newest: both ways get tested),
with a real git repository of the working tree standing for GitHub's, and runs the
demo's check (`make demo`'s first line) with it: the output must be the development
venv's, byte for byte; and the demo's HTML report, whose assets must have been
installed.  pip's cache makes the install a few seconds once the wheels are in it.
The interpreters are looked for on PATH and under pyenv; a machine without
one skips its test, saying which to install."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

from documented import README, sh_lines
from paths import FACTS_CACHE, ROOT
from repository import GIT_IDENTITY, UPSTREAM, working_tree_repository
from sclint.reporters.report import asset

#: The demo's check, as the Makefile runs it (fixtures/document holds the example machines);
#: the installed sclint parses every file, into a cache of its own (the shared one would
#: give it this venv's facts), which its report then reads.
DEMO_CHECK = ["check", "--exit-zero", "fixtures/document"]
PYENV_VERSIONS = Path(os.environ.get("PYENV_ROOT", Path.home() / ".pyenv")) / "versions"


def minimum_python() -> tuple[int, int]:
    requires = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"]
    major, minor = re.fullmatch(r">=(\d+)\.(\d+)", requires).groups()
    return int(major), int(minor)


def interpreters() -> dict[tuple[int, int], str]:
    """Python 3.X interpreters on this machine from the supported minimum up, by version:
    pyenv's, else python3.X on PATH; each tried, as a pyenv shim may lead nowhere."""
    found = {}
    for minor in range(minimum_python()[1], 30):
        candidates = [*sorted(PYENV_VERSIONS.glob(f"3.{minor}.*/bin/python3")), shutil.which(f"python3.{minor}")]
        for candidate in filter(None, candidates):
            probe = [str(candidate), "-c", f"import sys, venv; assert sys.version_info[:2] == (3, {minor})"]
            if subprocess.run(probe, capture_output=True).returncode == 0:
                found[(3, minor)] = str(candidate)
                break
    return found


FOUND = interpreters()
OLDEST = minimum_python()
NEWEST = max(FOUND, default=OLDEST)


def readme_install(way: str, repo: Path) -> list[str]:
    """The README's install lines of one way, with the test's repository for GitHub's."""
    lines = [line for line in sh_lines(README) if line.startswith(("pip install", "git clone"))]
    chosen = [lines[0]] if way == "commit" else lines[1:3]
    assert chosen[0].startswith('pip install "git+' if way == "commit" else "git clone"), lines
    return [line.replace(UPSTREAM, repo.as_uri()) for line in chosen]


def demo_output(sclint: list[str], cwd: Path, cache: list[str], env=None) -> tuple[int, str, str]:
    done = subprocess.run([*sclint, *DEMO_CHECK, *cache], cwd=cwd, env=env, capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr


def case_id(value) -> str:
    return ".".join(map(str, value)) if isinstance(value, tuple) else value


@pytest.mark.slow
@pytest.mark.parametrize("version, way", sorted({(OLDEST, "commit"), (NEWEST, "clone")}), ids=case_id)
def test_installs_as_the_readme_says_and_runs_the_demo_check(tmp_path, version, way):
    if version not in FOUND:
        pytest.skip(f"no Python {'.'.join(map(str, version))} on PATH or under pyenv: install it to test it")
    env = {**os.environ, **GIT_IDENTITY, "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    repo = tmp_path / "upstream" / "sclint"
    working_tree_repository(repo, env)
    work = tmp_path / "work"
    work.mkdir()
    venv = tmp_path / "venv"
    subprocess.run([FOUND[version], "-m", "venv", str(venv)], check=True, capture_output=True)
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env['PATH']}"
    env.pop("PYTHONPATH", None)
    for line in readme_install(way, repo):
        done = subprocess.run(shlex.split(line), cwd=work, env=env, capture_output=True, text=True)
        assert done.returncode == 0, f"{line}:\n{done.stdout}{done.stderr}"
        assert "Warning" not in done.stderr, f"{line}: the build warns:\n{done.stderr}"  # e.g. setuptools' banners
    own_cache = ["--cache-dir", str(tmp_path / "cache")]
    installed = demo_output([str(venv / "bin" / "sclint")], repo, own_cache, env)
    assert installed == demo_output([sys.executable, "-m", "sclint"], ROOT, ["--cache-dir", str(FACTS_CACHE)])
    assert installed[0] == 0 and " warning" in installed[2]
    # the report's style sheet and script are package data: in the installed package too
    report = tmp_path / "report.html"
    command = [str(venv / "bin" / "sclint"), "report", *own_cache, "fixtures/document", "-o", str(report)]
    done = subprocess.run(command, cwd=repo, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert asset("report.css") in report.read_text() and asset("report.js") in report.read_text()
    # so is the recorder's header (docs/trace-format.md), where the installed package says it is
    where = [str(venv / "bin" / "python"), "-c", "import sclint.recording as r; print(r.INCLUDE_FOLDER)"]
    folder = Path(subprocess.run(where, cwd=work, env=env, capture_output=True, text=True, check=True).stdout.strip())
    assert folder.is_relative_to(venv)
    assert (folder / "sclint" / "trace.hpp").read_bytes() == (
        ROOT / "sclint" / "include" / "sclint" / "trace.hpp"
    ).read_bytes()


def test_the_makefile_s_editable_install_prints_no_banner(tmp_path):
    """``make demo`` and ``make test`` install sclint editable: the build backend then
    prints nothing (setuptools' license and editable-finder banners said it three times)."""
    [line] = [line for line in (ROOT / "Makefile").read_text().splitlines() if "pip install" in line and " -e " in line]
    words = shlex.split(line.strip().replace("$(BIN)/", ""))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    env = {**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    command = [str(venv / "bin" / words[0]), *words[1:], "--no-deps"]  # sclint itself: its build is the point
    done = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stderr == "", done.stderr
