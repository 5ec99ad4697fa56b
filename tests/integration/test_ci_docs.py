"""The CI set-ups of docs/ci/ and README.md: the documented steps are there, and their
commands do what the documentation says when run on the CMake fixture project."""

from __future__ import annotations

import json
import re
import shlex
import subprocess
from pathlib import Path

import yaml

from documented import (
    README,
    github_workflow,
    gitlab_job,
    needs_cmake,
    option,
    path_with_sclint,
    readme_install_from_a_commit,
    run_documented,
    sh_lines,
    step,
    steps_of,
    yaml_blocks,
)
from paths import FIXTURES, ROOT
from repository import UPSTREAM

CODE_QUALITY_SEVERITIES = {"info", "minor", "major", "critical", "blocker"}


def test_github_workflow_has_the_code_scanning_steps():
    workflow = github_workflow()
    assert workflow["permissions"]["security-events"] == "write"
    steps = steps_of(workflow)
    checkout = step(steps, lambda s: s.get("uses", "").startswith("actions/checkout@"))
    python = step(steps, lambda s: s.get("uses", "").startswith("actions/setup-python@"))
    install = step(steps, lambda s: s.get("run") == readme_install_from_a_commit())
    configure = step(
        steps, lambda s: s.get("run", "").startswith("cmake ") and "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON" in s["run"]
    )
    check = step(steps, lambda s: s.get("run", "").startswith("sclint check"))
    upload = step(steps, lambda s: s.get("uses", "").startswith("github/codeql-action/upload-sarif@"))
    assert checkout < python < install < check < upload and configure < check
    command = steps[check]["run"]
    assert option(command, "--format") == "sarif" and "--exit-zero" in shlex.split(command)
    assert steps[upload]["with"] == {"sarif_file": option(command, "-o"), "category": "sclint"}
    assert option(command, "-p") == option(steps[configure]["run"], "-B")


@needs_cmake
def test_github_workflow_commands_write_sarif_for_code_scanning(jammed_project):
    steps = steps_of(github_workflow())
    commands = [s["run"] for s in steps if s.get("run", "").startswith(("cmake ", "sclint "))]
    run_documented(commands, jammed_project)  # --exit-zero: succeeds despite the finding
    sarif_file = steps[-1]["with"]["sarif_file"]
    [result] = json.loads((jammed_project / sarif_file).read_text())["runs"][0]["results"]
    assert result["ruleId"] == "SC101"
    assert result["locations"][0]["physicalLocation"]["artifactLocation"] == {
        "uri": "include/door/closed.hpp",
        "uriBaseId": "%SRCROOT%",
    }
    assert result["partialFingerprints"]["primaryLocationLineHash"]


def test_gitlab_job_reports_code_quality():
    job = gitlab_job()
    [command] = [c for c in job["script"] if c.startswith("sclint check")]
    assert option(command, "--format") == "gitlab" and "--exit-zero" in shlex.split(command)
    assert job["artifacts"]["reports"]["codequality"] == option(command, "-o")
    assert job["artifacts"]["when"] == "always"
    assert readme_install_from_a_commit() in job["before_script"]


@needs_cmake
def test_gitlab_job_commands_write_a_code_quality_report(jammed_project):
    job = gitlab_job()
    run_documented(job["script"], jammed_project)
    [issue] = json.loads((jammed_project / job["artifacts"]["reports"]["codequality"]).read_text())
    assert issue["check_name"] == "SC101 unreachable-state"
    assert issue["severity"] in CODE_QUALITY_SEVERITIES
    assert issue["location"] == {"path": "include/door/closed.hpp", "lines": {"begin": 36}}
    assert re.fullmatch(r"[0-9a-f]{32}", issue["fingerprint"])


def test_gitlab_fingerprints_are_unique_and_survive_moved_lines(tmp_path, monkeypatch):
    from sclint import cli

    source = (FIXTURES / "rules" / "unreachable-state" / "unreachable.cpp").read_text()
    monkeypatch.chdir(tmp_path)
    reports = []
    for text in (source, "\n\n" + source):
        Path("robot.cpp").write_text(text)
        cli.main(["check", "robot.cpp", "--format", "gitlab", "-o", "report.json", "--no-cache"])
        reports.append(json.loads(Path("report.json").read_text()))
    prints = [[issue["fingerprint"] for issue in report] for report in reports]
    assert len(set(prints[0])) == 3 and prints[0] == prints[1]
    before, after = ([i["location"]["lines"]["begin"] for i in report] for report in reports[:2])
    assert [line + 2 for line in before] == after


def test_readme_shows_the_documented_workflow_and_the_hooks():
    assert github_workflow(README) == github_workflow()
    hooks = {hook["id"] for hook in yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())}
    [config] = [block for block in yaml_blocks(README) if isinstance(block, dict) and "repos" in block]
    [repo] = config["repos"]
    assert {hook["id"] for hook in repo["hooks"]} == hooks == {"sclint", "sclint-diagram"}
    # no tag exists yet: `pre-commit autoupdate` turns main into a commit id (tests/integration/test_precommit.py)
    assert (repo["repo"], repo["rev"]) == (UPSTREAM, "main")
    assert readme_install_from_a_commit() == f'pip install "git+{UPSTREAM}@main"'


@needs_cmake
def test_readme_baseline_lines_run_as_written(jammed_project):
    """Recording exits 0 despite the finding (a `set -e` script goes on); using the
    baseline reports nothing, as nothing is new."""
    record, use = [line for line in sh_lines(README) if "baseline" in line]
    run_documented(["cmake -S . -B build -DCMAKE_EXPORT_COMPILE_COMMANDS=ON", record], jammed_project)
    [result] = json.loads((jammed_project / "sclint-baseline.sarif").read_text())["runs"][0]["results"]
    assert result["ruleId"] == "SC101"
    done = subprocess.run(shlex.split(use), cwd=jammed_project, capture_output=True, text=True, env=path_with_sclint())
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "no findings in 2 files\n")
