"""docs/ci/matrix-shards.md: the GitHub matrix and the GitLab parallel job have the
steps the shards need (one file per shard, carried as artifacts, all fetched by the last
job), their sclint command lines are the real parser's, and run as the CI systems would
run them on the CMake door project they give what the single-job set-ups give."""

from __future__ import annotations

import fnmatch
import json
import re
import shlex
import subprocess

from documented import (
    README,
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
from documented import github_workflow as code_scanning_workflow
from paths import ROOT
from sclint import cli
from sclint.analyzer.cache import DEFAULT_DIR

DOC = ROOT / "docs" / "ci" / "matrix-shards.md"
MATRIX = "${{ matrix.shard }}"


def github_workflow() -> dict:
    [workflow] = [block for block in yaml_blocks(DOC) if isinstance(block, dict) and "jobs" in block]
    return workflow


def gitlab_pipeline() -> dict:
    [pipeline] = [block for block in yaml_blocks(DOC) if isinstance(block, dict) and "sclint-facts" in block]
    return pipeline


def parsed(command: str, **values: str):
    """The command line as sclint's own parser reads it, its shell variables given."""
    words = shlex.split(command)
    assert words[0] == "sclint"
    args = cli.parse_arguments([re.sub(r"\$(\w+)", lambda m: values[m[1]], w) for w in words[1:]])
    return args


def shard_count(command: str) -> int:
    """N of the facts command's --shard K/N."""
    return int(option(command, "--shard").rpartition("/")[2])


def test_the_example_lines_are_sclint_commands():
    facts, check = (parsed(line) for line in sh_lines(DOC))
    assert (facts.command, facts.shard) == ("facts", (2, 3))
    assert (check.command, check.facts) == ("check", ["sclint-facts-*.json"])
    facts, check = (parsed(line) for line in sh_lines(README) if "facts" in line)
    assert (facts.shard, facts.output) == ((1, 3), "facts-1.json")
    assert check.facts == [f"facts-{k}.json" for k in (1, 2, 3)] and check.format == "sarif"


def test_github_matrix_writes_one_file_a_shard_and_the_last_job_merges_them_all():
    workflow = github_workflow()
    facts_job, check_job = workflow["jobs"]["facts"], workflow["jobs"]["check"]
    facts_steps, check_steps = facts_job["steps"], check_job["steps"]
    shards = facts_job["strategy"]["matrix"]["shard"]
    facts = step(facts_steps, lambda s: s.get("run", "").startswith("sclint facts"))
    cache = step(facts_steps, lambda s: s.get("uses", "").startswith("actions/cache@"))
    upload = step(facts_steps, lambda s: s.get("uses", "").startswith("actions/upload-artifact@"))
    install = step(facts_steps, lambda s: s.get("run") == readme_install_from_a_commit())
    assert install < cache < facts < upload
    command = facts_steps[facts]["run"]
    assert facts_steps[facts]["env"] == {"SHARD": MATRIX}
    assert shards == list(range(1, shard_count(command) + 1))
    for shard in shards:
        args = parsed(command, SHARD=str(shard))
        assert args.command == "facts" and args.shard == (shard, len(shards)) and args.build_dir == "build"
    # each shard's cache is its own, where sclint keeps it by default
    assert facts_steps[cache]["with"]["path"] == DEFAULT_DIR and MATRIX in facts_steps[cache]["with"]["key"]
    output = option(command, "-o")
    uploaded = facts_steps[upload]["with"]
    assert uploaded["path"] == output.replace("$SHARD", MATRIX) and MATRIX in uploaded["name"]
    assert uploaded["if-no-files-found"] == "error"

    assert check_job["needs"] == "facts" and check_job["permissions"]["security-events"] == "write"
    download = step(check_steps, lambda s: s.get("uses", "").startswith("actions/download-artifact@"))
    check = step(check_steps, lambda s: s.get("run", "").startswith("sclint check"))
    sarif = step(check_steps, lambda s: s.get("uses", "").startswith("github/codeql-action/upload-sarif@"))
    assert download < check < sarif
    fetched = check_steps[download]["with"]
    names = [uploaded["name"].replace(MATRIX, str(shard)) for shard in shards]
    assert fetched["merge-multiple"] is True and all(fnmatch.fnmatch(n, fetched["pattern"]) for n in names)
    merge = check_steps[check]["run"]
    args = parsed(merge)
    [pattern] = args.facts
    files = [output.replace("$SHARD", str(shard)) for shard in shards]
    assert all(fnmatch.fnmatch(file, pattern) for file in files)
    assert args.format == "sarif" and args.exit_zero
    assert check_steps[sarif]["with"] == {"sarif_file": args.output, "category": "sclint"}
    # the merge may parse (a skipped TU naming another shard's class): it gets the build too
    for setup in ("sudo apt-get", "cmake "):
        assert step(check_steps, lambda s, setup=setup: s.get("run", "").startswith(setup)) < check


@needs_cmake
def test_github_matrix_gives_the_sarif_of_the_single_job(jammed_project):
    single = steps_of(code_scanning_workflow())
    run_documented([s["run"] for s in single if s.get("run", "").startswith(("cmake ", "sclint "))], jammed_project)
    one = (jammed_project / "sclint.sarif").read_text()
    (jammed_project / "sclint.sarif").unlink()
    workflow = github_workflow()
    facts_steps = workflow["jobs"]["facts"]["steps"]
    for shard in workflow["jobs"]["facts"]["strategy"]["matrix"]["shard"]:
        for command in (s["run"] for s in facts_steps if s.get("run", "").startswith(("cmake ", "sclint "))):
            run_in(command, jammed_project, SHARD=str(shard))
    [merge] = [s["run"] for s in workflow["jobs"]["check"]["steps"] if s.get("run", "").startswith("sclint ")]
    run_in(merge, jammed_project)
    assert (jammed_project / "sclint.sarif").read_text() == one
    assert [r["ruleId"] for r in json.loads(one)["runs"][0]["results"]] == ["SC101"]


def run_in(command: str, project, **variables: str) -> None:
    """A step's shell command, as the runner runs it: its variables in the environment."""
    env = {**path_with_sclint(), **variables}
    done = subprocess.run(command, shell=True, cwd=project, env=env, capture_output=True, text=True)
    assert done.returncode == 0, (command, done.stderr)


def test_gitlab_parallel_job_writes_one_file_a_node_and_the_last_job_needs_them_all():
    pipeline = gitlab_pipeline()
    facts_job, check_job = pipeline["sclint-facts"], pipeline["sclint"]
    [command] = [c for c in facts_job["script"] if c.startswith("sclint facts")]
    assert option(command, "--shard") == "$CI_NODE_INDEX/$CI_NODE_TOTAL"
    total = facts_job["parallel"]
    for node in range(1, total + 1):
        args = parsed(command, CI_NODE_INDEX=str(node), CI_NODE_TOTAL=str(total))
        assert args.shard == (node, total) and args.build_dir == "build"
    output = option(command, "-o")
    assert facts_job["artifacts"]["paths"] == [output]
    assert facts_job["cache"] == {"key": "sclint-facts-$CI_NODE_INDEX", "paths": [DEFAULT_DIR]}
    assert check_job["needs"] == ["sclint-facts"]
    assert facts_job["before_script"] == check_job["before_script"]
    assert readme_install_from_a_commit() in check_job["before_script"]
    [merge] = [c for c in check_job["script"] if c.startswith("sclint check")]
    args = parsed(merge)
    [pattern] = args.facts
    assert all(fnmatch.fnmatch(output.replace("$CI_NODE_INDEX", str(n)), pattern) for n in range(1, total + 1))
    assert args.format == "gitlab" and args.exit_zero
    assert check_job["artifacts"] == {"when": "always", "reports": {"codequality": args.output}}


@needs_cmake
def test_gitlab_parallel_job_gives_the_report_of_the_single_job(jammed_project):
    single = gitlab_job()
    run_documented(single["script"], jammed_project)
    report = jammed_project / single["artifacts"]["reports"]["codequality"]
    one = report.read_text()
    report.unlink()
    pipeline = gitlab_pipeline()
    total = pipeline["sclint-facts"]["parallel"]
    for node in range(1, total + 1):
        for command in pipeline["sclint-facts"]["script"]:
            run_in(command, jammed_project, CI_NODE_INDEX=str(node), CI_NODE_TOTAL=str(total))
    for command in pipeline["sclint"]["script"]:
        run_in(command, jammed_project)
    assert report.read_text() == one and len(json.loads(one)) == 1
