"""The documentation's CI set-ups read back: the shell lines, YAML blocks and workflow
steps of README.md and docs/ci/, and their commands run in a project."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from paths import ROOT

GITHUB = ROOT / "docs" / "ci" / "github-code-scanning.md"
GITLAB = ROOT / "docs" / "ci" / "gitlab-code-quality.md"
README = ROOT / "README.md"

needs_cmake = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")


def sh_lines(path: Path) -> list[str]:
    """The commands of the ```sh blocks, without their comments."""
    blocks = re.findall(r"^```sh\n(.*?)^```", path.read_text(), re.M | re.S)
    return [line.split("  #")[0].strip() for block in blocks for line in block.splitlines() if line.strip()]


def readme_install_from_a_commit() -> str:
    [line] = [line for line in sh_lines(README) if line.startswith('pip install "git+')]
    return line


def yaml_blocks(path: Path) -> list:
    return [yaml.safe_load(block) for block in re.findall(r"^```yaml\n(.*?)^```", path.read_text(), re.M | re.S)]


def github_workflow(path: Path = GITHUB) -> dict:
    [workflow] = [block for block in yaml_blocks(path) if isinstance(block, dict) and "jobs" in block]
    return workflow


def steps_of(workflow: dict) -> list[dict]:
    [job] = workflow["jobs"].values()
    return job["steps"]


def step(steps: list[dict], predicate) -> int:
    found = [index for index, s in enumerate(steps) if predicate(s)]
    assert len(found) == 1, f"{len(found)} matching steps in {steps}"
    return found[0]


def option(command: str, name: str) -> str:
    words = shlex.split(command)
    return words[words.index(name) + 1]


def path_with_sclint() -> dict:
    return {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}


def run_documented(commands: list[str], project: Path) -> None:
    """The build and sclint commands of a CI set-up, in a copy of the door project."""
    for command in commands:
        subprocess.run(command, shell=True, cwd=project, env=path_with_sclint(), check=True, capture_output=True)


def gitlab_job() -> dict:
    [pipeline] = yaml_blocks(GITLAB)
    [job] = pipeline.values()
    return job
