"""A real git repository of sclint made in a test: what a user clones, pip-installs or
points pre-commit at.  Its last commit holds the working tree's tracked files, committed
with a fixed identity and date, so that the same code gives the same commit id (which
is what pre-commit caches environments by), on a branch named main as on GitHub."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from paths import ROOT

GIT_IDENTITY = {
    "GIT_AUTHOR_NAME": "sclint tests",
    "GIT_AUTHOR_EMAIL": "tests@sclint.invalid",
    "GIT_COMMITTER_NAME": "sclint tests",
    "GIT_COMMITTER_EMAIL": "tests@sclint.invalid",
    "GIT_AUTHOR_DATE": "2000-01-01T00:00:00+0000",
    "GIT_COMMITTER_DATE": "2000-01-01T00:00:00+0000",
}
#: Where the README and the CI files say sclint comes from; tests put their repository there.
UPSTREAM = "https://github.com/sclint/sclint"


def git(*args, cwd, env=None, check=True):
    return subprocess.run(["git", *args], cwd=cwd, env=env, check=check, capture_output=True, text=True)


def working_tree_repository(clone: Path, env: dict) -> str:
    """A clone of this repository at ``clone`` (no tags: a tag of ours would be what
    ``pre-commit autoupdate`` picks) holding the working tree, on main; its commit id."""
    shutil.rmtree(clone, ignore_errors=True)
    clone.parent.mkdir(parents=True, exist_ok=True)
    git("clone", "-q", "--no-tags", str(ROOT), str(clone), cwd=clone.parent)
    for path in git("ls-files", "-z", cwd=ROOT).stdout.split("\0"):
        if path and (ROOT / path).is_file():
            shutil.copy2(ROOT / path, clone / path)
    git("add", "-A", cwd=clone)
    git("commit", "-q", "-m", "the working tree", cwd=clone, env=env, check=False)  # nothing to commit: HEAD is it
    git("checkout", "-q", "-B", "main", cwd=clone)
    return git("rev-parse", "HEAD", cwd=clone).stdout.strip()
