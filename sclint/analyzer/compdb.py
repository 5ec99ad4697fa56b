"""Compile databases: finding compile_commands.json and turning entries into parse flags."""

from __future__ import annotations

import json
import os
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from sclint import UserError

DATABASE = "compile_commands.json"
#: Build folders looked in, below the current directory and below each input's parents.
BUILD_DIRS = ("", "build", "out")
DEFAULT_FLAGS = ("-x", "c++", "-std=c++17")
HEADER_FLAGS = ("-x", "c++-header", "-std=c++17")
#: Flags whose value (next argument, or glued on) is a path relative to the entry's directory.
#: Longest first, so that a glued value is split at the right place.
PATH_FLAGS = ("-idirafter", "-isysroot", "--sysroot", "-isystem", "-imacros", "-include", "-iquote", "-I", "-F")
#: Flags that make no sense for parsing (outputs, dependency files), with their value.
DROPPED_WITH_VALUE = ("-o", "-MF", "-MT", "-MQ")
DROPPED = ("-c", "-MD", "-MMD", "-MP", "-M", "-MM")


class DatabaseError(UserError):
    """A compile database that cannot be used (missing, malformed, empty)."""


@dataclass(frozen=True)
class CompileCommand:
    """One translation unit to parse, with the flags libclang parses it with."""

    file: str  # absolute path of the translation unit
    directory: str
    args: tuple[str, ...]  # parse flags: no compiler, no -c/-o, no source file


def find_database(build_dir: str | None, inputs: list[str]) -> Path | None:
    """The database named by -p, or the first one found where clang-tidy users keep it:
    in a build folder of the working directory, of the inputs' folders and the folders
    above them, then of the folders above the working directory."""
    if build_dir is not None:
        path = Path(build_dir)
        if not path.exists():
            raise DatabaseError(f"-p {build_dir}: no such folder (-p names the build folder holding {DATABASE})")
        if path.is_dir():
            path = path / DATABASE
        if not path.is_file():
            raise DatabaseError(f"no {DATABASE} in '{build_dir}'")
        return path
    bases = [Path.cwd()]
    for item in inputs:
        parent = Path(os.path.realpath(item)).parent  # realpath: a symlink loop is a path, not an error
        bases += [parent, *parent.parents]
    bases += Path.cwd().parents  # `cd src && sclint check`: the build folder is above
    seen = set()
    for base in bases:
        if base in seen:
            continue
        seen.add(base)
        subdirs = list(BUILD_DIRS) + cmake_build_folders(base)
        for sub in subdirs:
            candidate = base / sub / DATABASE
            if candidate.is_file():
                return candidate
    return None


def cmake_build_folders(base: Path) -> list[str]:
    """The names of base's ``cmake-build-*`` folders (CLion's), sorted; none when base
    cannot be listed.  (A scandir: Path.glob costs more a folder, and the search looks
    in every folder above the inputs.)"""
    try:
        with os.scandir(base) as entries:
            return sorted(e.name for e in entries if e.name.startswith("cmake-build-") and e.is_dir())
    except OSError:
        return []


#: What an entry holds, as said to a person who wrote or generated a bad one.
ENTRY_SHAPE = 'an object with "directory", "file", and "command" or "arguments"'


def load_database(path: Path) -> list[CompileCommand]:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise DatabaseError(f"cannot read {path}: {getattr(err, 'strerror', None) or err}") from None
    if not text.strip():
        raise DatabaseError(f"{path} is empty: a compile database is a JSON list of entries, each {ENTRY_SHAPE}")
    try:
        entries = json.loads(text)
    except json.JSONDecodeError as err:
        raise DatabaseError(f"{path} is not valid JSON: {err.msg} at line {err.lineno}, column {err.colno}") from None
    if not isinstance(entries, list):
        raise DatabaseError(f"{path} must hold a JSON list of entries, each {ENTRY_SHAPE}")
    if not entries:
        raise DatabaseError(f"{path} has no entries")
    commands = []
    for number, entry in enumerate(entries, 1):
        try:
            commands.append(command_from_entry(entry))
        except EntryError as err:
            raise DatabaseError(f"{path}: entry {number} {err}") from None
    return commands


class EntryError(Exception):
    """What is wrong with one entry, as the end of a sentence starting "entry N"."""


def text_field(entry: dict, key: str) -> str:
    value = entry.get(key)
    if value is None:
        raise EntryError(f'has no "{key}" (each entry is {ENTRY_SHAPE})')
    if not isinstance(value, str):
        raise EntryError(f'has a "{key}" that is not a string: {json.dumps(value)[:60]}')
    return value


def command_from_entry(entry: dict) -> CompileCommand:
    if not isinstance(entry, dict):
        raise EntryError(f"is {json.dumps(entry)[:60]}, not {ENTRY_SHAPE}")
    directory = text_field(entry, "directory")
    file = os.path.normpath(os.path.join(directory, text_field(entry, "file")))
    argv = entry.get("arguments")
    if argv is None:
        if "command" not in entry:
            raise EntryError('has neither "command" nor "arguments": nothing says how the file is compiled')
        try:
            argv = shlex.split(text_field(entry, "command"))
        except ValueError as err:  # an unbalanced quote
            raise EntryError(f'has a "command" that cannot be split into arguments ({str(err).lower()})') from None
    if not isinstance(argv, list) or not argv or not all(isinstance(a, str) for a in argv):
        raise EntryError('has "arguments" that are not a non-empty list of strings')
    return CompileCommand(file, directory, tuple(parse_flags(argv[1:], directory, file)))


def parse_flags(argv: list[str], directory: str, source: str) -> list[str]:
    flags = []
    args = iter(argv)
    for arg in args:
        if arg in DROPPED:
            continue
        if arg in DROPPED_WITH_VALUE:
            next(args, None)
            continue
        if arg.startswith("-o") and len(arg) > 2 or arg.startswith(("-MF", "-MT", "-MQ")):
            continue
        if not arg.startswith("-") and os.path.normpath(os.path.join(directory, arg)) == source:
            continue
        flag = next((f for f in PATH_FLAGS if arg.startswith(f)), None)
        if flag is None:
            flags.append(arg)
        elif arg == flag:
            flags += [arg, absolute(next(args, ""), directory)]
        else:
            value = arg[len(flag) :]
            sep = "=" if value.startswith("=") else ""
            flags.append(flag + sep + absolute(value[len(sep) :], directory))
    return flags


def absolute(path: str, directory: str) -> str:
    return path if not path or os.path.isabs(path) else os.path.normpath(os.path.join(directory, path))


# -- flags for analysis ----------------------------------------------------------------
# A compile database carries the build's flags, many of them GCC's and some that make
# a build stricter than an analysis may be: sclint parses to read the code, not to
# judge it, so clang's error policy is its own.

#: Appended to every parse, last, so that it wins over any earlier one: clang stops
#: after 20 errors by default and everything after that point is lost.
ANALYSIS_FLAGS = ("-ferror-limit=0",)
#: Flags that only make clang stricter (or stop it early), never change what it reads.
ERROR_POLICY_DROPPED = ("-Werror", "-Wfatal-errors", "-ferror-limit", "-fmax-errors")
#: Flags that turn a warning into an error: the warning is kept, not the error.
ERROR_POLICY_RELAXED = {"-pedantic-errors": "-pedantic", "--pedantic-errors": "-pedantic"}
#: Code-generation flags that make clang read a file a parse never needs (and report
#: an error when the build's profile is not there).
PROFILE_USE = ("-fprofile-use", "-fprofile-instr-use", "-fprofile-sample-use", "-fauto-profile")


def without_error_policy(args: tuple[str, ...] | list[str]) -> list[str]:
    """``args`` less the build's error policy: no -Werror (``-Werror=x`` keeps the
    warning ``-Wx``), no -pedantic-errors (kept as -pedantic), no error limit, no
    -Wfatal-errors, and no profile to read."""
    kept = []
    for arg in args:
        name = arg.split("=", 1)[0]
        if arg.startswith("-Werror=") and len(arg) > len("-Werror="):
            kept.append("-W" + arg[len("-Werror=") :])
        elif arg in ERROR_POLICY_RELAXED:
            kept.append(ERROR_POLICY_RELAXED[arg])
        elif name not in ERROR_POLICY_DROPPED and name not in PROFILE_USE:
            kept.append(arg)
    return kept


#: What clang says of a flag it does not know (libclang 22's wording; the flag quoted).
#: An unknown warning option is a warning, the others are errors: clang ignores each
#: such flag, so dropping it changes nothing but the diagnostic.
UNKNOWN_FLAG_MESSAGES = re.compile(
    r"^(?:unknown argument:? '(?P<argument>[^']+)'"
    r"|unknown warning option '(?P<warning>[^']+)'"
    r"|unsupported option '(?P<unsupported>[^']+)' for target"
    r"|optimization flag '(?P<optimization>[^']+)' is not supported"
    r"|the clang compiler does not support '(?P<unsupported_by_clang>[^']+)')"
)


def unknown_flags(messages: list[str], args: list[str]) -> list[str]:
    """The arguments of ``args`` that clang's ``messages`` about the command line name
    as unknown or unsupported, in the order of ``args``.  clang names an unsupported
    ``-mabi=lp64`` as ``-mabi=``: a quoted name ending in ``=`` names each value."""
    named = set()
    for message in messages:
        found = UNKNOWN_FLAG_MESSAGES.match(message)
        if found:
            named.add(next(value for value in found.groups() if value))
    return [a for a in args if a in named or any(n.endswith("=") and a.startswith(n) for n in named)]


#: Flags clang surely knows (with their separate value, if any): a command made only
#: of these needs no asking whether clang knows them all (see ``surely_known``).
KNOWN_WITH_VALUE = ("-x", "-D", "-U", *PATH_FLAGS)
KNOWN_PREFIXES = ("-D", "-U", "-std=", "-ferror-limit=", *PATH_FLAGS)
#: CMake's build types and the commonest warning switches, as GCC and clang share them.
KNOWN_EXACT: tuple[str, ...] = ("-g", "-O0", "-O1", "-O2", "-O3", "-Os", "-Oz", "-Og", "-fPIC", "-fPIE", "-pthread")
KNOWN_EXACT += ("-Wall", "-Wextra", "-Wpedantic", "-pedantic")


def surely_known(args: list[str]) -> bool:
    """Whether every flag in ``args`` is one clang knows: defines, include folders,
    the language and its standard, CMake's build types (what sclint's defaults and
    most CMake databases hold); anything else is asked of clang itself."""
    values = iter(args)
    for arg in values:
        if arg in KNOWN_WITH_VALUE:
            next(values, None)
        elif arg not in KNOWN_EXACT and not arg.startswith(KNOWN_PREFIXES):
            return False
    return True
