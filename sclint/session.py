"""One set-up for every command and the language server: what to analyse, how, and
which findings to report.

``prepare()`` takes what a command line or an editor asks and gives a ``Session``:

- the configuration: its defaults, then the configuration file found above the inputs
  (``sclint.config``), then what was asked (``--select``, ``--ignore``);
- the analysis request: the inputs; the build folder asked for, else the file's
  ``compile-commands``; the file's ``extra-args`` followed by the flags asked for (so
  that those win); the file's ``exclude``; the cache, the jobs and the time-out;
- the report scope: the paths given, when the model is built from more than them.

Every command gets all three the same way, so that a project's configuration means the
same to ``check``, ``table``, ``diagram``, ``report``, both sides of ``diff`` and the
editor.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from sclint import UserError
from sclint.analyzer import Request, in_scope, plan, report_scope
from sclint.config import Config, check_selectors, find_config, load_config

if TYPE_CHECKING:
    from sclint.analyzer.kept import KeptUnits
    from sclint.model import Model


class NothingToAnalyse(UserError):
    """Every input is excluded by the configuration: one line, exit 2, from every command."""


@dataclass
class Session:
    """A command's configuration, what it analyses, and the paths it reports on."""

    config: Config
    request: Request
    #: The absolute paths (files or folders) whose findings alone are reported; None:
    #: every finding (see ``analyzer.report_scope``).
    scope: list[str] | None = None

    def in_scope(self, path: str) -> bool:
        return in_scope(path, self.scope)

    def widen_to_included_headers(self, model: Model) -> list[str]:
        """Add to the scope the project headers that the named sources (or the sources of
        the named folders) include: naming ``src/lamp.cpp`` reports on ``lamp.h`` too,
        as it does without a database, where the source is the whole model.  The
        headers added (display paths), for the note that says so."""
        if self.scope is None:
            return []
        added = sorted(
            {
                header
                for unit, headers in model.project_includes.items()
                if self.in_scope(unit)
                for header in headers
                if not self.in_scope(header)
            }
        )
        self.scope = [*self.scope, *(os.path.abspath(header) for header in added)]
        return added

    def at_checkout(self, top: str, root: str) -> Session | None:
        """The same session for the tree of another revision, checked out at ``root``
        (``sclint diff``): the paths and the compile database moved from the working
        tree ``top`` onto it, the working tree's configuration kept (one set of rules
        for both sides); None when no translation unit of the run exists there."""
        from sclint.checkout import mapped_database, mapped_paths, moved

        request, config = self.request, self.config
        build_dir, paths = request.build_dir, request.paths
        if root != top:
            build_dir = mapped_database(build_dir, paths, top, root)
            paths = mapped_paths(paths, top, root)
            if build_dir == "" or (build_dir is None and not paths):
                return None
        moved_request = replace(request, paths=paths, build_dir=build_dir, root=root)
        if config.exclude:
            moved_request.exclude = lambda file: config.excluded(moved(file, root, top))
        return Session(config, moved_request, report_scope(moved_request))


def file_config(paths: list[str]) -> Config:
    """The configuration file's settings for these inputs (the defaults without one)."""
    found = find_config(paths)
    return load_config(found) if found else Config()


def prepare(
    paths: list[str],
    *,
    build_dir: str | None = None,
    extra_args: list[str] | tuple[str, ...] = (),
    select: list[str] | None = None,
    ignore: list[str] | None = None,
    jobs: int | None = None,
    tu_timeout: float | None = 300.0,
    tracked_only: bool = False,
    cache: bool = True,
    cache_dir: str | None = None,
    facts: list[str] | tuple[str, ...] = (),
    unsaved: dict[str, str] | None = None,
    precompile: bool = True,
    kept: KeptUnits | None = None,
) -> Session:
    """The session of a command on ``paths``.  ``cache``: read and write the facts
    cache (in ``cache_dir``, else ``$SCLINT_CACHE_DIR``, else ``.sclint_cache``);
    ``facts``: the files of ``sclint facts`` to merge instead of analysing;
    ``unsaved``: an editor's text of files that differ from the disk's;
    ``tracked_only``: folders give the files git tracks only;
    ``precompile``: parse with precompiled headers unless the file's ``pch`` is false;
    ``kept``: the editor's kept translation units (``Request.kept``).

    Raises a ``UserError`` for a configuration sclint cannot use, and
    ``NothingToAnalyse`` when the configuration excludes every input."""
    from sclint.analyzer.cache import default_dir as default_cache_dir

    config = file_config(list(paths))
    if select is not None:
        config.select = check_selectors(select, "--select")
    if ignore is not None:
        config.ignore = check_selectors(ignore, "--ignore")
    if not precompile:  # in the configuration, so that the findings memo's key has it (-v differs)
        config.pch = False
    request = Request(
        paths=list(paths),
        build_dir=build_dir or config.compile_commands,
        extra_args=[*config.extra_args, *extra_args],
        jobs=jobs,
        tu_timeout=tu_timeout,
        tracked_only=tracked_only,
        cache_dir=(Path(cache_dir) if cache_dir else default_cache_dir()) if cache else None,
        facts=list(facts),
        unsaved=dict(unsaved or {}),
        precompile=config.pch,
        kept=kept,
    )
    if config.exclude and not request.facts:  # the shards' files are of the TUs left
        request.exclude = config.excluded
        if not plan(request):
            raise NothingToAnalyse(f"every input is excluded by {config.path}")
    return Session(config, request, report_scope(request))
