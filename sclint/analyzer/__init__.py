"""Everything that touches libclang: flags, compile databases, parsing, facts, merging.

``analyze()`` is the one entry point: inputs and flags in, a Model out.  No libclang
object leaves this package.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from sclint.analyzer.compdb import (
    DEFAULT_FLAGS,
    HEADER_FLAGS,
    CompileCommand,
    DatabaseError,
    find_database,
    load_database,
)
from sclint.analyzer.merge import Merger
from sclint.model import Failure, Model

SOURCE_SUFFIXES = (".cpp", ".cc", ".cxx", ".c++", ".C", ".cp")
HEADER_SUFFIXES = (".hpp", ".h", ".hh", ".hxx", ".h++", ".ipp", ".inl")

__all__ = ["AnalysisError", "DatabaseError", "Request", "analyze", "plan"]


class AnalysisError(Exception):
    """Inputs that cannot be analysed at all (missing paths, no C++ input)."""


@dataclass
class Request:
    paths: list[str] = field(default_factory=list)
    build_dir: str | None = None  # -p
    extra_args: list[str] = field(default_factory=list)  # after --
    use_database: bool = True


def collect_sources(paths: list[str]) -> list[str]:
    """Files named, and the C++ sources below folders named (sorted, each once)."""
    found: dict[str, None] = {}
    for item in paths:
        path = Path(item)
        if path.is_dir():
            for root, dirs, files in os.walk(path):  # os.walk does not follow symlink loops
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for name in sorted(files):
                    if name.endswith(SOURCE_SUFFIXES):
                        found[os.path.abspath(os.path.join(root, name))] = None
        elif path.exists():
            found[os.path.abspath(path)] = None
        else:
            raise AnalysisError(f"{item}: no such file or directory")
    return list(found)


def plan(request: Request) -> list[CompileCommand]:
    """The translation units to parse, with their flags."""
    commands: list[CompileCommand] = []
    database = find_database(request.build_dir, request.paths) if request.use_database else None
    entries = load_database(database) if database else []
    if database and not request.paths:
        commands = entries
    else:
        if not request.paths:
            raise AnalysisError("no input: name C++ files or folders, or a build folder with -p")
        by_file = {entry.file: entry for entry in entries}
        for path in collect_sources(request.paths):
            entry = by_file.get(path)
            if entry is None:
                flags = HEADER_FLAGS if path.endswith(HEADER_SUFFIXES) else DEFAULT_FLAGS
                entry = CompileCommand(path, os.path.dirname(path), tuple(flags))
            commands.append(entry)
    if not commands:
        raise AnalysisError("no C++ input found")
    extra = tuple(request.extra_args)
    return [CompileCommand(c.file, c.directory, c.args + extra) for c in commands]


def analyze_one(command: CompileCommand):
    """Facts of one translation unit, or a Failure; never raises."""
    from sclint.analyzer import libclang
    from sclint.analyzer.extract import Extractor

    try:
        with open(command.file, "rb"):
            pass
    except OSError as err:
        return Failure(command.file, f"cannot read: {err.strerror or err}")
    try:
        tu = libclang.parse(command.file, list(command.args))
    except Exception as err:  # libclang reports a failed parse as a bare error
        return Failure(command.file, f"clang could not parse it ({err})")
    try:
        return Extractor(tu).run()
    finally:
        del tu


def analyze(request: Request) -> Model:
    commands = plan(request)
    merger = Merger()
    failures = []
    for command in commands:
        result = analyze_one(command)
        if isinstance(result, Failure):
            failures.append(result)
        else:
            merger.add(result)
    return merger.build(failures)
