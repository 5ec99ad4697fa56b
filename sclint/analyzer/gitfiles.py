"""Which files of a folder git shows: a folder named is walked for the C++ files git
lists there, so that what ``.gitignore`` ignores is left out (as ruff leaves it out), and
under a pre-commit hook (``--tracked``) what git does not track is too: the hook checks
what is committed, not a scratch file beside it.

git is asked (``git ls-files``), not imitated: its ignore rules (nested ``.gitignore``
files, ``.git/info/exclude``, the user's excludes file, negations) are its own.  The
command runs git, never code of the analysed tree: the one setting of a repository's
configuration that would make ``ls-files`` start a program, ``core.fsmonitor``, is
turned off for the call.
"""

from __future__ import annotations

import os

#: git, as sclint runs it on a tree it analyses: without the program a repository's
#: configuration may name for ``core.fsmonitor``, which commands reading the index start.
GIT = ("git", "-c", "core.fsmonitor=false")


def listed_files(folder: str, tracked_only: bool) -> set[str] | None:
    """The absolute paths below ``folder`` that git lists: the tracked files, and unless
    ``tracked_only`` the untracked ones no ignore rule matches; a submodule is listed as
    its folder.  None when the folder is in no git work tree (or git is missing or
    fails): then every file of it counts."""
    if work_tree_of(folder) is None:  # no git to start, nor subprocess to import (a warm check's start)
        return None
    import subprocess

    command = [*GIT, "-C", folder, "ls-files", "-z", "--cached"]
    if not tracked_only:
        command += ["--others", "--exclude-standard"]
    try:
        done = subprocess.run(command, capture_output=True, timeout=60, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    if done.returncode != 0:
        return None
    base = os.path.abspath(folder)
    return {os.path.join(base, os.fsdecode(name)) for name in done.stdout.split(b"\0") if name}


def work_tree_of(folder: str) -> str | None:
    """The folder at or above ``folder`` that holds ``.git`` (a folder, or a worktree's
    file); None outside any work tree."""
    candidate = os.path.abspath(folder)
    while not os.path.exists(os.path.join(candidate, ".git")):
        parent = os.path.dirname(candidate)
        if parent == candidate:
            return None
        candidate = parent
    return candidate


def shown(path: str, listed: set[str]) -> bool:
    """Whether a file found walking is one git lists, or lies in a submodule it lists."""
    if path in listed:
        return True
    parent = os.path.dirname(path)
    while parent not in listed and os.path.dirname(parent) != parent:
        parent = os.path.dirname(parent)
    return parent in listed and os.path.isdir(parent)
