"""Include lines and include folders, read from text and flags without a preprocessor.

The one home of what sclint knows of ``#include`` before clang runs: the directives of
a file (``include_lines``), the folders a TU's flags search in the preprocessor's order
(``search_path``), and their uses: the pre-filter's closure (prefilter.py), the
preambles precompiled headers stand for (preamble.py) and, without a compile database,
the sources that include a header (``includers``).
No preprocessing: every branch of every ``#if`` is followed, which only adds files.
"""

from __future__ import annotations

import glob
import os
import re
from collections import defaultdict
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import NamedTuple

from sclint.analyzer.cache import wheel_native_folders
from sclint.analyzer.statechart import holds_boost_statechart

#: Where clang looks for <...> headers after the flags' folders (under the sysroot, if any).
STANDARD_INCLUDE_DIRS = ("/usr/local/include", "/usr/include")
#: The flags naming include folders or a sysroot, each before its prefixes (flags are
#: case-sensitive: ``-isystem`` is not ``-I``).
FOLDER_FLAGS = ("-iquote", "-isystem", "-idirafter", "-I", "--sysroot", "-isysroot")

_DIRECTIVE = re.compile(rb"^[ \t]*(?:#|%:)[ \t]*(include_next|include|import)\b[ \t]*([^\r\n]*)", re.M)
_IDENTIFIER = re.compile(rb"[A-Za-z_][A-Za-z_0-9]*")


def flag_values(args: tuple[str, ...], flags: tuple[str, ...]) -> Iterator[tuple[str, str]]:
    """(flag, value) of each of ``flags`` in ``args``, given as ``-I dir``, ``-Idir`` or
    ``--sysroot=dir``; ``flags`` are tried in order, so put a flag before its prefixes."""
    values = iter(args)
    for arg in values:
        for flag in flags:
            if arg == flag:
                yield flag, next(values, "")
            elif arg.startswith(flag):
                yield flag, arg[len(flag) :].removeprefix("=")
            else:
                continue
            break


# -- include lines ---------------------------------------------------------------------


class Include(NamedTuple):
    """One ``#include`` (``#include_next``, ``#import``) of a file, as written."""

    directive: str  # "include", "include_next" or "import"
    name: str  # between the <> or the ""
    quoted: bool  # "..." rather than <...>
    offset: int  # where the directive starts in the spliced text


class IncludeLines(NamedTuple):
    """A file's include directives, read from its text."""

    includes: list[Include]
    #: (directive, offset) of the first include of a macro (``#include HEADER``), which
    #: only a preprocessor can follow; None: there is none.
    computed: tuple[str, int] | None
    text: bytes  # the file's text with continued lines joined


def include_lines(text: bytes) -> IncludeLines:
    """The include directives of a file's text (its continued lines joined first, as the
    preprocessor does); an operand that is neither ``<...>``, ``"..."`` nor a macro's
    name is no include clang could follow (``#include's`` in a comment)."""
    if b"\\\n" in text or b"\\\r\n" in text:
        text = text.replace(b"\\\r\n", b"").replace(b"\\\n", b"")
    includes, computed = [], None
    for match in _DIRECTIVE.finditer(text) if b"include" in text or b"import" in text else ():
        directive, operand = match[1].decode(), match[2].strip()
        if operand[:1] == b"<" and b">" in operand:
            name = operand[1 : operand.index(b">")].decode("utf-8", "replace")
            includes.append(Include(directive, name, False, match.start()))
        elif operand[:1] == b'"' and b'"' in operand[1:]:
            name = operand[1 : operand.index(b'"', 1)].decode("utf-8", "replace")
            includes.append(Include(directive, name, True, match.start()))
        elif computed is None and _IDENTIFIER.match(operand):
            computed = directive, match.start()
    return IncludeLines(includes, computed, text)


def line_at(text: bytes, offset: int) -> int:
    return text.count(b"\n", 0, offset) + 1


# -- include folders -------------------------------------------------------------------


@dataclass(frozen=True)
class SearchPath:
    """A TU's include folders in the preprocessor's order."""

    quote: tuple[str, ...]  # -iquote
    angle: tuple[str, ...]  # -I, CPATH, -isystem, CPLUS_INCLUDE_PATH, the built-in folders, -idirafter
    system: frozenset[str]  # the folders whose headers are system headers
    boost_roots: tuple[str, ...]  # folders holding Boost.Statechart (quote's and angle's)

    def folders(self, quoted: bool, here: str) -> list[str]:
        """Where an include is looked for, in order: for ``"..."``, the including file's
        folder (``here``) and the -iquote folders first."""
        return [here, *self.quote, *self.angle] if quoted else list(self.angle)


def search_path(
    args: tuple[str, ...],
    builtin: Callable[[str], list[str]],
    is_file: Callable[[str], bool] = os.path.isfile,
) -> SearchPath:
    """The include folders of a TU's flags and of the environment (CPATH,
    CPLUS_INCLUDE_PATH); ``builtin(sysroot)``: the compiler's own folders, searched after
    the -isystem ones; ``is_file``: lets a caller cache the stats."""
    values: dict[str, list[str]] = {flag: [] for flag in FOLDER_FLAGS}
    for flag, value in flag_values(args, FOLDER_FLAGS):
        values[flag].append(value)
    sysroot = ["", *values["--sysroot"], *values["-isysroot"]][-1]  # the last; -isysroot wins for headers
    env = {v: [f for f in os.environ.get(v, "").split(os.pathsep) if f] for v in ("CPATH", "CPLUS_INCLUDE_PATH")}

    def folders(*groups: Iterable[str]) -> tuple[str, ...]:
        return tuple(dict.fromkeys(os.path.normpath(f) for group in groups for f in group if f))

    system = folders(values["-isystem"], env["CPLUS_INCLUDE_PATH"], builtin(sysroot), values["-idirafter"])
    angle = folders(values["-I"], env["CPATH"], system)
    quote = folders(values["-iquote"])
    boost_roots = tuple(f for f in dict.fromkeys(quote + angle) if holds_boost_statechart(f, is_file))
    return SearchPath(quote, angle, frozenset(system), boost_roots)


def standard_folders(sysroot: str = "") -> list[str]:
    """The folders clang searches for ``<...>`` after the flags' (under the sysroot)."""
    return [sysroot + folder for folder in STANDARD_INCLUDE_DIRS]


def no_folders(sysroot: str = "") -> list[str]:
    """No built-in folders: the project's, the flags', alone."""
    return []


def compiler_folders(sysroot: str = "") -> list[str]:
    """Where clang may find ``<...>`` headers beyond the flags' folders: libstdc++ (newest
    GCC first), the resource headers of the libclang wheel and of installed compilers,
    /usr/local/include and /usr/include (also under the sysroot).  A superset: a folder
    clang does not search only makes the scanner follow a file clang would not read."""

    def newest_first(pattern: str) -> list[str]:
        found = glob.glob(pattern)
        return sorted(found, key=lambda p: [int(n) for n in re.findall(r"\d+", p)], reverse=True)

    folders: list[str] = []
    for root in dict.fromkeys([sysroot, ""]):
        for cxx in newest_first(f"{root}/usr/include/c++/*"):
            version = os.path.basename(cxx)
            folders += [cxx, *glob.glob(f"{root}/usr/include/*/c++/{version}"), f"{cxx}/backward"]
    folders += [os.path.join(folder, "resource", "include") for folder in wheel_native_folders()]
    folders += newest_first("/usr/lib/llvm-*/lib/clang/*/include") + newest_first("/usr/lib/gcc/*/*/include")
    for root in dict.fromkeys([sysroot, ""]):
        folders += [f"{root}/usr/local/include", *glob.glob(f"{root}/usr/include/*-linux-gnu*"), f"{root}/usr/include"]
    return [f for f in dict.fromkeys(folders) if os.path.isdir(f)]


# -- without a compile database: the sources that include a header ---------------------
# A header is rarely self-contained: it uses what the sources including it included
# first, and its ``react()`` bodies are often defined in a source beside it.  Parsed
# alone it gives clang errors and a model missing half the machine, so a header named
# without a database is analysed through the sources of its folder tree that include it,
# directly or through other headers.  The tree is the git work tree holding the header
# (else the header's folder); include names are resolved as clang would without flags
# (beside the including file), else by the path they end with, which also gives the
# ``-I`` folder the sources need (``#include "door/closed.hpp"`` -> ``-I include``).


def tree_of(header: str) -> str:
    """The git work tree holding ``header`` (a folder with ``.git``), else its folder."""
    from sclint.analyzer.gitfiles import work_tree_of

    folder = os.path.dirname(header)
    return work_tree_of(folder) or folder


def code_files(root: str, suffixes: tuple[str, ...]) -> list[str]:
    """The C and C++ files below ``root``, hidden folders left out (``.git``, caches)."""
    found = []
    for folder, dirs, files in os.walk(root):  # os.walk does not follow symlink loops
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        found += [os.path.join(folder, name) for name in sorted(files) if name.endswith(suffixes)]
    return found


def includers(header: str, sources: tuple[str, ...], headers: tuple[str, ...]) -> tuple[list[str], list[str]]:
    """(sources that include ``header``, ``-I`` folders their include names need), both
    sorted; no sources when none includes it.  ``sources``/``headers``: file suffixes."""
    files = code_files(tree_of(header), sources + headers)
    by_name = defaultdict(list)
    for path in files:
        by_name[os.path.basename(path)].append(path)
    included_by = defaultdict(list)  # header -> [(including file, -I folder or None)]
    for path in files:
        try:
            with open(path, "rb") as file:
                text = file.read()
        except OSError:
            continue
        for include in include_lines(text).includes:
            if include.directive != "include":
                continue
            name = os.path.normpath(include.name)
            target = resolve(name, path, by_name.get(os.path.basename(name), []))
            if target:
                included_by[target[0]].append((path, target[1]))
    reached, folders, pending = set(), set(), [header]
    while pending:
        for path, folder in included_by.get(pending.pop(), []):
            if folder:
                folders.add(folder)
            if path not in reached:
                reached.add(path)
                pending.append(path)
    return sorted(p for p in reached if p.endswith(sources)), sorted(folders)


def resolve(name: str, including: str, candidates: list[str]) -> tuple[str, str | None] | None:
    """(file, the -I folder it needs, or None) that ``#include name`` in ``including``
    means: beside the including file, else the candidate whose path ends with the name
    that shares most of its path with the including file."""
    beside = os.path.normpath(os.path.join(os.path.dirname(including), name))
    if os.path.isfile(beside):
        return beside, None
    tail = os.sep + name
    matching = [c for c in candidates if c.endswith(tail)]
    if not matching:
        return None
    best = max(matching, key=lambda c: (len(os.path.commonpath([c, including])), c))
    return best, best[: -len(tail)]
