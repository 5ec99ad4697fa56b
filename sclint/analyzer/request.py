"""What a run is asked to analyse: the request, the file names it takes, and how paths
and an editor's text are given to clang and shown to a person."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from sclint import UserError

if TYPE_CHECKING:
    from sclint.analyzer.kept import KeptUnits

SOURCE_SUFFIXES = (".cpp", ".cc", ".cxx", ".c++", ".C", ".cp")
HEADER_SUFFIXES = (".hpp", ".h", ".hh", ".hxx", ".h++", ".ipp", ".inl", ".tpp", ".txx")
#: Further names of C and C++ files (those pre-commit's `types_or: [c++, c]` passes):
#: accepted when named, parsed as C++ like any source, but not looked for in folders.
OTHER_CODE_SUFFIXES = (".c", ".cppm", ".ccm", ".cxxm", ".c++m", ".ixx", ".ino", ".mm")


class AnalysisError(UserError):
    """Inputs that cannot be analysed at all (missing paths, no C++ input)."""


@dataclass
class Request:
    """What to analyse and how: the inputs, the flags, the cache and the parallelism."""

    paths: list[str] = field(default_factory=list)
    build_dir: str | None = None  # -p
    extra_args: list[str] = field(default_factory=list)  # after --
    use_database: bool = True
    jobs: int | None = None  # translation units parsed at once (None: the number of CPUs)
    tu_timeout: float | None = 300.0  # seconds a TU may take before it is given up
    cache_dir: Path | None = None  # None: no cache
    #: Translation units not to parse (the configuration's ``exclude``); None: parse all.
    exclude: Callable[[str], bool] | None = None
    #: Walk folders for the files git tracks only (``--tracked``, the pre-commit hooks).
    tracked_only: bool = False
    #: Leave out the TUs whose #includes provably reach no Boost.Statechart (prefilter.py).
    prefilter: bool = True
    #: Parse TUs with precompiled headers of the Boost and system headers they begin with (pch.py).
    precompile: bool = True
    #: The checkout the inputs are in, for a cache shared by checkouts (``sclint diff``).
    root: str | None = None
    #: database_of's answer, with the fields it was found from: looking for a database
    #: lists every folder above the inputs, and a run asks five times.
    _database: tuple[tuple, Path | None] | None = field(default=None, init=False, repr=False, compare=False)
    #: Files ``sclint facts`` wrote (shards.py): read back instead of analysing the inputs.
    facts: list[str] = field(default_factory=list)
    #: Unsaved files: an editor's text of files (by absolute path) that differs from the
    #: file on disk (``sclint lsp``).  A TU that is one of them or includes one is parsed
    #: with their text, neither read from nor written to the cache.
    unsaved: dict[str, str] = field(default_factory=dict)
    #: The caller's work to do while the first translation units parse: this process
    #: only waits for its workers then (the CLI imports the rules and networkx that its
    #: findings need, a good share of a start).  Called once, and only when something is parsed.
    while_parsing: Callable[[], object] | None = field(default=None, repr=False, compare=False)
    #: The editor's kept translation units (kept.py): the TUs of the paths (the files it has
    #: open) are parsed there, and reparsed on the next edit; None: every TU in a worker.
    kept: KeptUnits | None = field(default=None, repr=False, compare=False)


def display_path(path: str, root: str) -> str:
    """Relative to the current directory when below it, as editors and SARIF want."""
    if not path:
        return path
    rel = os.path.relpath(path, root)
    return path if rel.startswith("..") else rel


def unsaved_bytes(unsaved: dict[str, str] | None, path: str) -> bytes | None:
    """The editor's text of ``path`` (``Request.unsaved``) as the bytes clang parses, or
    None when the editor holds none.  (surrogateescape: a buffer that is no valid UTF-8
    still gives bytes, not an exception.)"""
    text = unsaved.get(path) if unsaved else None
    return None if text is None else text.encode("utf-8", "surrogateescape")
