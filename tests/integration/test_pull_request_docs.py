"""docs/ci/pull-request-diff.md: the documented steps are there, the commands write the
comment on a real git repository of the CMake door project, and the GitLab note script
updates one note against a local stand-in of GitLab's notes API."""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qs

from documented import needs_cmake, option, run_documented, step, steps_of, yaml_blocks
from door import UNREACHABLE_IN_HEADER
from paths import FIXTURES, ROOT
from renderers import assert_mermaid_draws, mermaid_blocks
from sclint.reporters.diff import MARKDOWN_MARKER

DOC = ROOT / "docs" / "ci" / "pull-request-diff.md"


def github_workflow() -> dict:
    [workflow] = [block for block in yaml_blocks(DOC) if isinstance(block, dict) and "jobs" in block]
    return workflow


def gitlab_job() -> dict:
    [pipeline] = [block for block in yaml_blocks(DOC) if isinstance(block, dict) and "sclint-diff" in block]
    return pipeline["sclint-diff"]


def note_script() -> str:
    [script] = re.findall(r"^```python\n(.*?)^```", DOC.read_text(), re.M | re.S)
    return script


def test_github_workflow_comments_once_per_pull_request():
    workflow = github_workflow()
    assert workflow[True] == {"pull_request": None}  # YAML 1.1 reads the key `on` as true
    assert workflow["permissions"]["pull-requests"] == "write"
    steps = steps_of(workflow)
    checkout = step(steps, lambda s: s.get("uses", "").startswith("actions/checkout@"))
    assert steps[checkout]["with"]["fetch-depth"] == 0  # the base commit is needed
    configure = step(steps, lambda s: s.get("run", "").startswith("cmake "))
    diff = step(steps, lambda s: s.get("run", "").startswith("sclint diff"))
    comment = step(steps, lambda s: s.get("uses", "").startswith("actions/github-script@"))
    assert checkout < configure < diff < comment
    command = steps[diff]["run"]
    assert option(command, "--format") == "markdown"
    assert option(command, "--base") == "origin/$GITHUB_BASE_REF"
    assert option(command, "-p") == option(steps[configure]["run"], "-B")
    script = steps[comment]["with"]["script"]
    assert f'readFileSync("{option(command, "-o")}"' in script
    assert f'"{MARKDOWN_MARKER}"' in script and "startsWith(marker)" in script
    # one comment: the earlier one updated, a new one only when there is none
    assert script.index("updateComment") < script.index("createComment")
    assert "paginate(github.rest.issues.listComments" in script


def test_gitlab_job_writes_the_note_from_the_diff():
    job = gitlab_job()
    assert job["rules"] == [{"if": '$CI_PIPELINE_SOURCE == "merge_request_event"'}]
    assert job["variables"]["GIT_DEPTH"] == 0
    fetch, configure, diff, note = job["script"]
    assert fetch == 'git fetch origin "$CI_MERGE_REQUEST_TARGET_BRANCH_NAME"'
    assert option(diff, "--base") == "origin/$CI_MERGE_REQUEST_TARGET_BRANCH_NAME"
    assert option(diff, "--format") == "markdown" and option(diff, "-p") == option(configure, "-B")
    assert shlex.split(note)[-1] == option(diff, "-o")


@needs_cmake
def test_the_documented_diff_writes_the_comment_on_a_pull_request(tmp_path, monkeypatch):
    """The door project in git, a change adding an unreachable state in a header, and the
    workflow's cmake and sclint commands run as GitHub would run them."""
    project = tmp_path / "door"
    shutil.copytree(FIXTURES / "projects" / "door", project)
    (project / ".gitignore").write_text("build/\n")
    for args in (["init", "-q"], ["add", "-A"], ["-c", "user.email=a@b", "-c", "user.name=A", "commit", "-qm", "door"]):
        subprocess.run(["git", *args], cwd=project, check=True)
    subprocess.run(["git", "update-ref", "refs/remotes/origin/main", "HEAD"], cwd=project, check=True)
    header = project / "include" / "door" / "closed.hpp"
    header.write_text(header.read_text().replace("#endif\n", UNREACHABLE_IN_HEADER + "\n#endif\n"))
    steps = steps_of(github_workflow())
    commands = [s["run"] for s in steps if s.get("run", "").startswith(("cmake ", "sclint "))]
    monkeypatch.setenv("GITHUB_BASE_REF", "main")
    run_documented(commands, project)
    comment = (project / "sclint-diff.md").read_text()
    assert comment.startswith(MARKDOWN_MARKER + "\n")
    assert "| `door::Door` | changed | +1 -0 ~0 | +1 -0 ~0 | 1 new, 0 fixed |" in comment
    assert "    class door__Jammed added" in comment
    assert "**SC101** state 'door::Jammed' cannot be entered" in comment
    assert_mermaid_draws(mermaid_blocks(comment), tmp_path / "pictures")


class NotesApi(BaseHTTPRequestHandler):
    """GitLab's merge-request notes, as far as the note script uses them."""

    notes: list[dict] = []
    calls: list[tuple[str, str]] = []

    def reply(self, data) -> None:
        body = json.dumps(data).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def form(self) -> str:
        length = int(self.headers["Content-Length"])
        return parse_qs(self.rfile.read(length).decode())["body"][0]

    def do_GET(self):  # noqa: N802 (http.server's names)
        assert self.headers["PRIVATE-TOKEN"] == "secret"
        self.calls.append(("GET", self.path))
        self.reply(self.notes)

    def do_POST(self):  # noqa: N802
        self.calls.append(("POST", self.path))
        note = {"id": len(self.notes) + 7, "body": self.form()}
        self.notes.append(note)
        self.reply(note)

    def do_PUT(self):  # noqa: N802
        self.calls.append(("PUT", self.path))
        note_id = int(self.path.rsplit("/", 1)[1])
        [note] = [n for n in self.notes if n["id"] == note_id]
        note["body"] = self.form()
        self.reply(note)

    def log_message(self, *args):
        pass


def test_gitlab_note_script_updates_its_one_note(tmp_path):
    NotesApi.notes = [{"id": 3, "body": "Looks good to me"}]
    NotesApi.calls = []
    server = ThreadingHTTPServer(("127.0.0.1", 0), NotesApi)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    script = tmp_path / "sclint_note.py"
    script.write_text(note_script())
    env = {
        **os.environ,
        "CI_API_V4_URL": f"http://127.0.0.1:{server.server_address[1]}/api/v4",
        "CI_PROJECT_ID": "42",
        "CI_MERGE_REQUEST_IID": "5",
        "SCLINT_NOTE_TOKEN": "secret",
    }
    notes = "/api/v4/projects/42/merge_requests/5/notes"
    try:
        for push in ("first", "second"):
            (tmp_path / "sclint-diff.md").write_text(f"{MARKDOWN_MARKER}\n{push} push\n")
            subprocess.run([sys.executable, str(script), "sclint-diff.md"], cwd=tmp_path, env=env, check=True)
    finally:
        server.shutdown()
    assert NotesApi.calls == [
        ("GET", f"{notes}?per_page=100"),
        ("POST", notes),
        ("GET", f"{notes}?per_page=100"),
        ("PUT", f"{notes}/8"),
    ]
    assert [n["body"] for n in NotesApi.notes] == ["Looks good to me", f"{MARKDOWN_MARKER}\nsecond push\n"]


def test_readme_section_on_reviewing_state_machine_changes():
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Reviewing state machine changes\n", 1)[1].split("\n## ", 1)[0]
    assert "docs/ci/pull-request-diff.md" in section
    commands = re.findall(r"^\$ (sclint diff .*)$", section, re.M)
    assert commands and all(c.startswith("sclint diff --base ") for c in commands)
