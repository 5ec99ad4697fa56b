"""The plan of a run: which translation units to parse with which flags, and which
paths' findings are reported."""

from __future__ import annotations

import os
from pathlib import Path

from sclint.analyzer.compdb import DEFAULT_FLAGS, HEADER_FLAGS, CompileCommand, find_database, load_database
from sclint.analyzer.request import (
    HEADER_SUFFIXES,
    OTHER_CODE_SUFFIXES,
    SOURCE_SUFFIXES,
    AnalysisError,
    Request,
)


def collect_sources(
    paths: list[str],
    language_given: bool = False,
    unsaved: dict[str, str] | None = None,
    tracked_only: bool = False,
    left_out: list[str] | None = None,
) -> list[str]:
    """Files named, and the C++ sources below folders named (sorted, each once).  A named
    file must have a C or C++ suffix, unless the language is given (``-x`` after ``--``):
    a CMakeLists.txt parsed as C++ would give only clang errors.  A file of ``unsaved``
    (an editor's buffer) need not be on disk: it may not be saved yet.  In a git work
    tree, a folder gives the sources git lists (``gitfiles``): not those it ignores,
    nor with ``tracked_only`` those it does not track; they are added to ``left_out``."""
    found: dict[str, None] = {}
    for item in paths:
        path = Path(item)
        if path.is_dir():
            from sclint.analyzer.gitfiles import listed_files, shown

            listed = listed_files(item, tracked_only)
            for root, dirs, files in os.walk(path):  # os.walk does not follow symlink loops
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for name in sorted(files):
                    if name.endswith(SOURCE_SUFFIXES):
                        source = os.path.abspath(os.path.join(root, name))
                        if listed is None or shown(source, listed):
                            found[source] = None
                        elif left_out is not None:
                            left_out.append(source)
        # a dangling symlink too: that file's failure, not the run's
        elif os.path.lexists(path) or os.path.abspath(path) in (unsaved or {}):
            if not language_given and not item.endswith(SOURCE_SUFFIXES + HEADER_SUFFIXES + OTHER_CODE_SUFFIXES):
                raise AnalysisError(
                    f"{item}: not a C or C++ file (its name does not end in .cpp, .hpp, ...); "
                    "to parse it anyway, give its language after --, e.g. -- -x c++"
                )
            found[os.path.abspath(path)] = None
        else:
            raise AnalysisError(f"{item}: no such file or directory")
    return list(found)


def plan(request: Request, left_out: list[str] | None = None) -> list[CompileCommand]:
    """The translation units to parse, with their flags.

    With a compile database, every one of its translation units is parsed even when
    paths are given: whole-model rules (unreachable states, unused events) need the
    whole program, and pre-commit passes only the changed files, perhaps split over
    several calls.  The paths then choose which findings are reported
    (``report_scope``); a header among them is covered by the units that include it
    (one that none includes, after the run: ``outside_database``), and a source the
    database does not know is parsed with the default flags.
    Without a database, the paths are parsed themselves, except a header that sources
    of its tree include (``headers_through_includers``): those sources are parsed
    instead, and the paths choose the findings.  A header no source includes is parsed
    as a header.  ``left_out``: gets the sources of folders named that git ignores or,
    with ``request.tracked_only``, does not track.
    """
    database = database_of(request)
    entries = load_database(database) if database else []
    if not database and not request.paths:
        raise AnalysisError("no input: name C++ files or folders, or a build folder with -p")
    known = {entry.file for entry in entries}
    commands = {entry.file: entry for entry in entries}
    through = {} if database else headers_through_includers(request)
    language_given = any(a.startswith("-x") for a in request.extra_args)
    for path in collect_sources(request.paths, language_given, request.unsaved, request.tracked_only, left_out):
        if path in known or (database and path.endswith(HEADER_SUFFIXES)) or path in through:
            continue
        flags = HEADER_FLAGS if path.endswith(HEADER_SUFFIXES) else DEFAULT_FLAGS
        commands[path] = CompileCommand(path, os.path.dirname(path), tuple(flags))
    for sources, folders in through.values():
        include = tuple(arg for folder in folders for arg in ("-I", folder))
        for source in sources:  # also when named: it needs the -I folders too
            commands[source] = CompileCommand(source, os.path.dirname(source), DEFAULT_FLAGS + include)
    planned = list(commands.values())
    if not planned:
        raise AnalysisError("no C++ input found")
    extra = tuple(request.extra_args)
    return [
        CompileCommand(c.file, c.directory, c.args + extra)
        for c in planned
        if request.exclude is None or not request.exclude(c.file)
    ]


def named_headers(request: Request) -> list[str]:
    """The headers named on the command line (absolute paths), in their order."""
    return [os.path.abspath(p) for p in request.paths if os.path.isfile(p) and p.endswith(HEADER_SUFFIXES)]


def outside_database(request: Request, reached: set[str]) -> dict[str, list[CompileCommand]]:
    """With a compile database: each named header that none of its translation units
    reached (a copy, a file left out of the build), with the commands that analyse it
    as without a database: the sources of its tree that include it and that the
    database does not list (with the ``-I`` folders they need), else the header alone.
    Without this, such a header's findings, clang's errors among them, were lost."""
    database = database_of(request)
    if database is None:
        return {}
    excluded = request.exclude or (lambda file: False)
    missed = [h for h in named_headers(request) if h not in reached and not excluded(h)]
    if not missed:
        return {}
    from sclint.analyzer.includes import includers  # a scan of the tree's text: only for such a header

    listed = {entry.file for entry in load_database(database)}
    extra = tuple(request.extra_args)
    found = {}
    for header in missed:
        sources, folders = includers(header, SOURCE_SUFFIXES, HEADER_SUFFIXES)
        include = tuple(arg for folder in folders for arg in ("-I", folder))
        commands = [
            CompileCommand(source, os.path.dirname(source), DEFAULT_FLAGS + include + extra)
            for source in sources
            if source not in listed
        ]
        found[header] = commands or [CompileCommand(header, os.path.dirname(header), HEADER_FLAGS + extra)]
    return found


def database_of(request: Request) -> Path | None:
    asked = (request.build_dir, tuple(request.paths), request.use_database)
    if request._database is None or request._database[0] != asked:
        request._database = (asked, find_database(request.build_dir, request.paths) if request.use_database else None)
    return request._database[1]


def headers_through_includers(request: Request) -> dict[str, tuple[list[str], list[str]]]:
    """Without a compile database: each named header that sources of its tree include,
    with (those sources, the -I folders they need); see ``includers``.  Empty with a
    database, which says how each unit is compiled."""
    if not request.paths or database_of(request) is not None:
        return {}
    named = named_headers(request)
    if not named:
        return {}
    from sclint.analyzer.includes import includers  # a scan of the tree's text: only for a named header

    found = {header: includers(header, SOURCE_SUFFIXES, HEADER_SUFFIXES) for header in named}
    return {header: found[header] for header in named if found[header][0]}


def report_scope(request: Request) -> list[str] | None:
    """The absolute paths (files or folders) whose findings alone are reported: the
    paths given when the model is built from more than them (the whole compile
    database, or the sources that include a named header); None when every finding is
    reported (no paths, or the paths are the model)."""
    if not request.paths or (database_of(request) is None and not headers_through_includers(request)):
        return None
    return [os.path.abspath(path) for path in request.paths]


def in_scope(path: str, scope: list[str] | None) -> bool:
    """True when ``path`` is one of the ``scope`` paths or lies below one of them."""
    if scope is None:
        return True
    absolute = os.path.abspath(path)
    return any(absolute == item or absolute.startswith(item.rstrip(os.sep) + os.sep) for item in scope)
