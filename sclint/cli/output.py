"""Outputs written whole or not at all, for every command."""

from __future__ import annotations

import contextlib
import os
import sys

from sclint import UserError


class OutputError(UserError):
    """An output file that cannot be written (a full disk, a folder in the way): one line, exit 2."""


def write_output(path: str, text: str | bytes) -> None:
    """Write a whole file or none: a temporary file beside it, renamed over it at the end,
    so an interrupted run leaves the old file (or no file), never half of one.
    ``-`` writes to stdout."""
    if path == "-":
        if isinstance(text, bytes):
            sys.stdout.buffer.write(text)
        else:
            sys.stdout.write(text)
        return
    folder = os.path.dirname(os.path.abspath(path))
    make_folder(path, folder)
    # named before it exists (not mkstemp), so that an interrupt at any point knows what to remove
    tmp = os.path.join(folder, f".{os.path.basename(path)}.{os.urandom(6).hex()}.tmp")
    try:
        try:
            out = open(tmp, "xb")
        except OSError as err:  # /proc, a read-only folder: say where, not only errno's words
            raise OutputError(
                f"cannot write {path}: cannot create a file in {folder} ({err.strerror or err})"
            ) from None
        with out:
            out.write(text.encode("utf-8") if isinstance(text, str) else text)
        os.chmod(tmp, existing_mode(path))  # a replaced file keeps its mode
        os.replace(tmp, path)
    except BaseException as err:  # a full disk, or SIGINT/SIGTERM (after the rename, nothing to remove)
        with contextlib.suppress(OSError):  # not there: renamed already, or never made
            os.unlink(tmp)
        if isinstance(err, OSError):
            raise OutputError(f"cannot write {path}: {err.strerror or err}") from None
        raise


def make_folder(path: str, folder: str) -> None:
    """The output's folder, made when missing; an OutputError naming the file in the way
    when part of it is a file (errno says only "File exists" or "Not a directory")."""
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as err:
        blocking = next((p for p in (folder, *parents(folder)) if os.path.lexists(p) and not os.path.isdir(p)), None)
        if blocking is not None:
            shown = os.path.relpath(blocking)
            shown = blocking if shown.startswith(os.pardir) else shown
            raise OutputError(f"cannot write {path}: {shown} is a file, not a folder") from None
        raise OutputError(f"cannot write {path}: cannot make the folder {folder} ({err.strerror or err})") from None


def parents(path: str) -> list[str]:
    found = []
    while os.path.dirname(path) != path:
        path = os.path.dirname(path)
        found.append(path)
    return found


def existing_mode(path: str) -> int:
    try:
        return os.stat(path).st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def read_bytes(path: str) -> bytes | None:
    """A file's bytes, or None when it cannot be read (``diagram --check`` compares them)."""
    try:
        with open(path, "rb") as file:
            return file.read()
    except OSError:
        return None


def links_from(output: str) -> str:
    """The folder an output's links to source files are relative to: the output file's,
    or the current folder for stdout."""
    return "." if output == "-" else os.path.relpath(os.path.dirname(os.path.abspath(output)))
