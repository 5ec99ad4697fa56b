"""Graphviz: dot text in, SVG/PNG/PDF bytes out, through the ``dot`` program."""

from __future__ import annotations

import shutil
import subprocess

INSTALL_HINT = "apt-get install graphviz"


class GraphvizMissing(Exception):
    """The ``dot`` program is not on PATH."""


class DotError(Exception):
    """``dot`` rejected the text (a bug in the dot reporter: the text should always be valid)."""


def run_dot(dot_text: str, fmt: str) -> bytes:
    """The drawing as ``dot -T{fmt}`` writes it (``fmt``: svg, png or pdf)."""
    program = shutil.which("dot")
    if program is None:
        raise GraphvizMissing(f"Graphviz 'dot' not found on PATH (install it: {INSTALL_HINT})")
    done = subprocess.run([program, f"-T{fmt}"], input=dot_text.encode("utf-8"), capture_output=True, check=False)
    if done.returncode != 0:
        raise DotError(f"dot -T{fmt} failed: {done.stderr.decode('utf-8', 'replace').strip()}")
    return done.stdout
