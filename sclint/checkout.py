"""A git revision's tree in a temporary folder, and the inputs of a run mapped onto it.

``sclint diff`` analyses the base revision from git's objects (a temporary index checked
out into a temporary folder), never by touching the working tree, its index or its
worktree list.  The compile database stays the
working tree's (build folders are not in git): each entry's paths below the repository's
top folder are moved below the temporary checkout's, and entries whose file the revision
does not have are left out (that revision has no such TU).

subprocess, tempfile and shutil are imported where git runs: a warm ``sclint check``
should not pay for what only ``sclint diff`` uses.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator
from pathlib import Path

from sclint import UserError
from sclint.analyzer.cache import relocate_text
from sclint.analyzer.compdb import find_database, load_database

#: The folder in a temporary checkout holding its mapped compile_commands.json.
MAPPED_BUILD = ".sclint-diff-build"


class CheckoutError(UserError):
    """Not a git repository, an unknown revision, a tree git cannot give: one line, exit 2."""


def git(args: list[str], cwd: str) -> str:
    import subprocess  # see the module docstring

    from sclint.analyzer.gitfiles import GIT

    try:
        done = subprocess.run([*GIT, *args], cwd=cwd, capture_output=True, text=True)
    except OSError as err:
        raise CheckoutError(f"cannot run git: {err.strerror or err}") from None
    if done.returncode:
        raise CheckoutError(done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "git failed")
    return done.stdout.strip()


def toplevel(cwd: str = ".") -> str:
    try:
        return os.path.realpath(git(["rev-parse", "--show-toplevel"], cwd))
    except CheckoutError:
        raise CheckoutError(f"{os.path.abspath(cwd)} is not in a git repository") from None


def resolve(revision: str, top: str) -> str:
    """The commit a revision names."""
    try:
        return git(["rev-parse", "--verify", "--quiet", "--end-of-options", f"{revision}^{{commit}}"], top)
    except CheckoutError:
        raise CheckoutError(f"unknown revision '{revision}'") from None


@contextlib.contextmanager
def checked_out(commit: str, top: str) -> Iterator[str]:
    """The tree of ``commit`` in a temporary folder, removed afterwards.

    Through an index of its own (``read-tree``, ``checkout-index``): the files as a
    checkout has them, ``export-ignore`` ones too (``git archive`` would leave those
    out), and nothing recorded in the repository (``git worktree`` would be)."""
    import shutil  # these three: see the module docstring
    import subprocess
    import tempfile

    from sclint.analyzer.gitfiles import GIT

    scratch = tempfile.mkdtemp(prefix="sclint-diff-")
    tree = os.path.join(scratch, "tree")
    env = {**os.environ, "GIT_INDEX_FILE": os.path.join(scratch, "index")}
    try:
        for args in (["read-tree", commit], ["checkout-index", "--all", "--force", f"--prefix={tree}{os.sep}"]):
            done = subprocess.run([*GIT, *args], cwd=top, env=env, capture_output=True, text=True)
            if done.returncode:
                raise CheckoutError(f"git could not give the tree of {commit[:12]}: {done.stderr.strip()}")
        os.makedirs(tree, exist_ok=True)  # a commit without files
        yield os.path.realpath(tree)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def moved(path: str, top: str, root: str) -> str:
    """``path`` (absolute or relative to the current folder) below ``root`` instead of ``top``."""
    absolute = os.path.realpath(path)
    relative = os.path.relpath(absolute, top)
    return absolute if relative.split(os.sep)[0] == os.pardir else os.path.normpath(os.path.join(root, relative))


def mapped_paths(paths: list[str], top: str, root: str) -> list[str]:
    """The paths given, in the checkout; those it does not have are left out."""
    return [path for path in (moved(p, top, root) for p in paths) if os.path.lexists(path)]


def mapped_database(build_dir: str | None, paths: list[str], top: str, root: str) -> str | None:
    """The build folder of a compile database for the checkout, written below ``root``
    (None: the run has no database; "": none of its TUs exists at that revision)."""
    found = find_database(build_dir, paths)
    if found is None:
        return None
    entries = []
    for command in load_database(found):
        file = moved(command.file, top, root)
        if not os.path.exists(file):
            continue
        args = [relocate_text(arg, top, root) for arg in command.args]
        entries.append({"directory": moved(command.directory, top, root), "file": file, "arguments": ["c++", *args]})
    if not entries:
        return ""
    folder = Path(root) / MAPPED_BUILD
    folder.mkdir()
    (folder / "compile_commands.json").write_text(json.dumps(entries), encoding="utf-8")
    return str(folder)
