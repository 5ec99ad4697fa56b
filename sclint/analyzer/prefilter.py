"""Which translation units can yield facts, decided from their ``#include`` lines alone.

Most TUs of a large compile database hold no state machine; parsing them costs as much
as parsing the ones that do.  Before parsing, sclint follows each TU's ``#include``
lines through its own folders, as the preprocessor would find them but without
preprocessing (every branch of every ``#if`` is followed, which only adds files), and
parses the TU unless the whole closure provably yields no facts.

A TU yields machines, states, events and react() bodies only when it declares Boost.
Statechart's templates, which takes the name ``statechart`` in some file it includes
(``boost/statechart/...``, or a copy of the declarations in ``namespace statechart``):
a TU none of whose files holds that word is parsed only if it names a machine, state or
event of the TUs that do (it may post that event, or define a react() for that class,
with a forward declaration alone: ``Screening.also_to_parse``).  Anything the scanner cannot follow
is doubt, and a TU in doubt is parsed:

- an ``#include`` of a macro, an unreadable file, a C++20 ``import``;
- a header that a project file includes and that is in none of the folders (clang
  would report it; it may be generated);
- includes nested deeper than clang allows;
- flags that change where headers come from in ways not followed here (a PCH,
  modules, response files, ``-Xclang``), and a Boost configuration macro (``BOOST_...``)
  set to a header name, which would make Boost's own headers include a project one.

Boost's headers outside ``boost/statechart/`` are not followed: no Boost library
includes Statechart (tests/test_prefilter.py checks it on the installed Boost), and
they are full of computed includes.  A file is Boost's when it lies under ``boost/``
of an include folder that holds Boost.Statechart (``holds_boost_statechart``, the one
test of it) -- the folder, never a folder name.  The system's other headers
(libstdc++, glibc, other installed libraries) are followed like project ones, except
that one they include from none of the folders is not doubt: glibc and libstdc++
include platform headers that do not exist under ``#if``s, and clang could not read
such a file either.
"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Iterable
from dataclasses import dataclass

from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.flags import boost_include_flags
from sclint.analyzer.includes import (
    Include,
    SearchPath,
    compiler_folders,
    flag_values,
    include_lines,
    line_at,
    search_path,
)
from sclint.analyzer.request import display_path, unsaved_bytes
from sclint.model import Failure

#: The word every way of declaring Boost.Statechart's templates writes somewhere.
STATECHART = b"statechart"
#: clang's limit on nested #includes ("#include nested too deeply").
MAX_DEPTH = 200

_MODULE_IMPORT = re.compile(rb"^[ \t]*(?:export[ \t]+)?import[ \t]+[\w.:<\"]", re.M)
_BOOST_HOOK = re.compile(rb"^[ \t]*#[ \t]*define[ \t]+BOOST_\w+[ \t]+[<\"]", re.M)
_IDENTIFIER = re.compile(rb"[A-Za-z_][A-Za-z_0-9]*")

#: Flags (prefixes) whose effect on what a TU includes is not followed here: the TU is parsed.
DOUBTFUL_FLAGS = (
    "-include-pch",
    "-isystem-after",
    "-iprefix",
    "-iwithprefix",
    "-iwithsysroot",
    "-iframework",
    "-imsvc",
    "-cxx-isystem",
    "-I-",
    "-F",
    "-fmodule",
    "-fprebuilt-module-path",
    "-fimplicit-module-maps",
    "--include",
    "--system-header-prefix",
    "-Xclang",
    "@",
)


@dataclass(frozen=True)
class Verdict:
    """Whether to parse a TU, and why in words (for ``-v``)."""

    parse: bool
    reason: str
    #: Parsed although no Boost.Statechart was found: something could not be followed.
    doubt: bool = False


@dataclass
class Scanned:
    """What the scanner reads from one file (once a run, however many TUs include it)."""

    includes: list[Include]
    statechart: bool  # holds the word
    doubt: str | None  # why the file cannot be followed (a computed include, ...)
    text: bytes  # with continued lines joined


class Prefilter:
    """Verdicts for many TUs, each file read and each header looked up once a run."""

    def __init__(self, compiler: list[str] | None = None, unsaved: dict[str, str] | None = None):
        """``compiler``: the compiler's own folders (default: ``compiler_folders()``);
        ``unsaved``: an editor's text of files (``Request.unsaved``), read instead of the
        file on disk, as clang will."""
        self._unsaved = unsaved or {}
        #: The compiler's folders by sysroot.
        self._compilers: dict[str, list[str]] = {} if compiler is None else {"": compiler}
        self._scanned: dict[str, Scanned | None] = {}  # None: not a readable regular file
        self._is_file: dict[str, bool] = {}
        self._found: dict[tuple, tuple[str, bool] | None] = {}  # (path, is a system header)
        self._paths: dict[tuple[str, ...], SearchPath | str] = {}
        self._interned: dict[SearchPath, SearchPath] = {}
        self._identifiers: dict[str, frozenset[bytes]] = {}
        #: (system header, id of a SearchPath) -> what _walk found in its closure.
        self._system_closures: dict[tuple[str, int], tuple[Verdict | None, list[str]]] = {}
        #: Per TU that reaches no Statechart: its files that are not system headers.
        self._project_files: dict[str, list[str]] = {}

    # -- folders -------------------------------------------------------------------

    def search_path(self, args: tuple[str, ...]) -> SearchPath | str:
        """The TU's folders, or why its flags are doubt."""
        known = self._paths.get(args)
        if known is None:
            known = self._paths[args] = self._search_path(args)
        return known

    def _search_path(self, args: tuple[str, ...]) -> SearchPath | str:
        for arg in args:
            if arg.startswith(DOUBTFUL_FLAGS):
                return f"its flags include {arg}, which changes what it includes in a way sclint does not follow"
            if STATECHART.decode() in arg:
                return "its flags name Boost.Statechart"
            if re.match(r"-DBOOST_\w+=[<\"]", arg):
                return f"{arg} makes Boost include a header of the project"
        search = search_path(args, self.compiler_folders, self.is_file)
        return self._interned.setdefault(search, search)  # one object per distinct path: keys use its id

    def compiler_folders(self, sysroot: str) -> list[str]:
        known = self._compilers.get(sysroot)
        if known is None:
            known = self._compilers[sysroot] = compiler_folders(sysroot)
        return known

    def is_file(self, path: str) -> bool:
        known = self._is_file.get(path)
        if known is None:
            known = self._is_file[path] = os.path.isfile(path)
        return known

    def find(self, name: str, folders: Iterable[str]) -> tuple[str, str] | None:
        """(path, folder) of the first of ``folders`` holding ``name``."""
        for folder in folders:
            path = os.path.normpath(os.path.join(folder, name))
            if self.is_file(path):
                return path, folder
        return None

    # -- files ---------------------------------------------------------------------

    def files_read(self) -> list[str]:
        """Every file read so far: what the verdicts rest on, besides which files exist."""
        return [path for path, scanned in self._scanned.items() if scanned is not None]

    def scan(self, path: str) -> Scanned | None:
        if path in self._scanned:
            return self._scanned[path]
        scanned = None
        try:
            text = unsaved_bytes(self._unsaved, path)
            if text is not None:
                scanned = self._read(text)
            # only regular files: opening a FIFO would block
            elif stat.S_ISREG(os.stat(path).st_mode):
                with open(path, "rb") as f:
                    scanned = self._read(f.read())
        except OSError:
            pass
        self._scanned[path] = scanned
        return scanned

    @staticmethod
    def _read(text: bytes) -> Scanned:
        includes, computed, spliced = include_lines(text)
        doubt = None
        if computed:
            directive, offset = computed
            doubt = f"line {line_at(spliced, offset)}: #{directive} of a macro, which sclint does not expand"
        if doubt is None and b"import" in spliced and _MODULE_IMPORT.search(spliced):
            doubt = "a C++20 import, which sclint does not follow"
        if doubt is None and b"BOOST_" in spliced and (hook := _BOOST_HOOK.search(spliced)):
            line = line_at(spliced, hook.start())
            doubt = f"line {line}: a Boost configuration macro set to a header, which makes Boost include it"
        return Scanned(includes, STATECHART in text, doubt, spliced)

    def classify(self, path: str, search: SearchPath) -> str:
        """ "statechart" under a folder's boost/statechart/, "boost" elsewhere under its
        boost/, else "other"."""
        for root in search.boost_roots:
            boost = os.path.join(root, "boost") + os.sep
            if path.startswith(boost):
                return "statechart" if path.startswith(os.path.join(boost, "statechart") + os.sep) else "boost"
        return "other"

    # -- verdicts ------------------------------------------------------------------

    def verdict(self, command: CompileCommand, extra_args: tuple[str, ...] = ()) -> Verdict:
        """Parse or not, from the TU's include closure.  ``extra_args``: flags sclint
        adds itself (the bundled Boost headers' folder)."""
        search = self.search_path(command.args + extra_args)
        if isinstance(search, str):
            return Verdict(True, search, doubt=True)
        try:
            os.fsencode(command.file).decode("utf-8")
        except UnicodeDecodeError:
            return Verdict(True, "its name is not UTF-8", doubt=True)
        main = os.path.normpath(command.file)
        # (path, depth, is a system header); the forced includes first, as clang reads them
        roots = [(main, 0, False)] + [(os.path.normpath(f), 1, False) for _, f in reversed(_forced(command.args))]
        found, project = self._walk(roots, search, top=True)
        if found:
            return found
        self._project_files[command.file] = project
        return Verdict(False, "no file it includes names Boost.Statechart")

    def _walk(self, roots, search: SearchPath, top: bool) -> tuple[Verdict | None, list[str]]:
        """(why to parse, or None; the files that are not system headers) of the
        closure of ``roots``.  Each system header a project file includes is walked on
        its own once (``top``) and its result kept for every later TU with the same
        folders: its closure does not depend on who includes it."""
        pending = list(roots)
        seen = {path for path, _, _ in pending}
        project: list[str] = []
        # The system headers a project file includes wait until no project file is
        # left: the project's own files usually reach Boost.Statechart first, and
        # <iostream>'s closure alone is some 300 files.
        system_headers: list[tuple[str, int]] = []
        while pending or system_headers:
            if not pending:
                found, depth = system_headers.pop()
                key = (found, id(search))
                walked = self._system_closures.get(key)
                if walked is None:
                    walked = self._system_closures[key] = self._walk([(found, depth, True)], search, top=False)
                if walked[0]:
                    return walked[0], project
                project += walked[1]
                continue
            path, depth, system = pending.pop()
            scanned = self.scan(path)
            if scanned is None:
                return Verdict(True, f"{shown(path)} cannot be read", doubt=True), project
            if scanned.statechart:
                return Verdict(True, f"{shown(path)} names Boost.Statechart"), project
            if scanned.doubt:
                return Verdict(True, f"{shown(path)}, {scanned.doubt}", doubt=True), project
            if not system:
                project.append(path)
            if depth >= MAX_DEPTH:
                return Verdict(True, f"its #includes nest more than {MAX_DEPTH} deep", doubt=True), project
            for include in scanned.includes:
                for found, in_system in self.resolve(path, include, search, system):
                    if found is None:
                        if system:
                            continue  # see the module's doc: clang could not read it either
                        at = f"{shown(path)}:{line_at(scanned.text, include.offset)}"
                        why = f"{at}: '{include.name}' is in none of its include folders"
                        return Verdict(True, why, doubt=True), project
                    kind = self.classify(found, search)
                    if kind == "statechart":
                        at = f"{shown(path)}:{line_at(scanned.text, include.offset)}"
                        return Verdict(True, f"{at} includes a Boost.Statechart header"), project
                    if kind == "boost" or found in seen:
                        continue
                    seen.add(found)
                    if in_system and top:
                        system_headers.append((found, depth + 1))
                    else:
                        pending.append((found, depth + 1, in_system))
        return None, project

    def resolve(self, includer: str, include: Include, search: SearchPath, system: bool):
        """(path or None, is a system header) of what an include names: the first folder
        holding it, as the preprocessor looks; for ``#include_next``, every folder but
        the includer's own (more files, never fewer)."""
        name, quoted = include.name, include.quoted
        here = os.path.dirname(includer)
        if include.directive == "include_next":
            folders = [*search.quote, *search.angle] if quoted else list(search.angle)
            found = []
            for folder in folders:
                path = os.path.normpath(os.path.join(folder, name))
                if path != includer and self.is_file(path):
                    found.append((path, system or folder in search.system))
            return found or [(None, system)]
        key = (here if quoted else "", name, id(search))
        try:
            hit = self._found[key]
        except KeyError:
            located = self.find(name, search.folders(quoted, here))
            hit = self._found[key] = located and (located[0], located[1] in search.system)
        if not hit:
            return [(None, system)]
        path, in_system = hit
        # a "..." include found beside a system header is a system header too
        return [(path, in_system or (system and quoted and os.path.dirname(path) == here))]

    def mentions(self, command: CompileCommand, names: set[bytes]) -> str | None:
        """For a TU that reaches no Boost.Statechart: the first of ``names`` (classes of
        other TUs' machines) that a project file of its closure holds as a word, or a
        ``##`` there (a pasted name); None when there is neither."""
        for path in self._project_files.get(command.file, ()):
            words = self._identifiers.get(path)
            scanned = self.scan(path)  # read already, unless the verdict was a shard's
            if scanned is None:
                return f"{shown(path)} cannot be read"
            if words is None:
                words = self._identifiers[path] = frozenset(_IDENTIFIER.findall(scanned.text))
            common = words & names
            if common:
                return f"{shown(path)} names '{min(common).decode()}', as a machine of the other units does"
            if b"##" in scanned.text:
                return f"{shown(path)} pastes names with ##, which may name a class of the other units' machines"
        return None


def shown(path: str) -> str:
    return display_path(path, os.getcwd())


def _forced(args: tuple[str, ...]):
    return [(flag, value) for flag, value in flag_values(args, ("-include", "-imacros"))]


class Screening:
    """The pre-filter's decisions over one run's TUs still to analyse (by plan number):
    ``to_parse`` first; then, once their facts are known, ``also_to_parse`` the TUs
    that name one of their classes; the rest are ``skipped``."""

    def __init__(
        self,
        commands: list[CompileCommand],
        numbers: list[int],
        prefilter: Prefilter | None = None,
        unsaved: dict[str, str] | None = None,
    ):
        """``prefilter``: one that has read the files already (a shard's, which screened
        every TU to share them out); ``unsaved``: as for Prefilter."""
        self.commands = commands
        self.prefilter = prefilter or Prefilter(unsaved=unsaved)
        verdicts = {n: self.prefilter.verdict(commands[n], boost_include_flags(commands[n].args)) for n in numbers}
        self.to_parse = [n for n, v in verdicts.items() if v.parse]
        self.skipped = [n for n, v in verdicts.items() if not v.parse]
        self.doubts = {n: v.reason for n, v in verdicts.items() if v.doubt}

    @classmethod
    def restored(cls, commands: list[CompileCommand], skipped: dict[int, list[str]]) -> Screening:
        """The screening of TUs that shards skipped (by plan number, with the files of
        each that are not system headers, as ``project_files`` gave them), so that
        ``also_to_parse`` decides with the classes that all the shards found."""
        screening = cls(commands, [])
        screening.skipped = list(skipped)
        screening.prefilter._project_files.update((commands[n].file, files) for n, files in skipped.items())
        return screening

    def project_files(self, number: int) -> list[str]:
        """The files, not system headers, of a skipped TU: those ``also_to_parse`` reads."""
        return self.prefilter._project_files[self.commands[number].file]

    def also_to_parse(self, results: Iterable[TUFacts | Failure]) -> list[int]:
        """The skipped TUs that name a machine, state or event of ``results``: they may
        post that event, or define a react() for that class, without Boost.Statechart
        (a forward declaration is enough).  They move from ``skipped`` to ``doubts``."""
        names = {
            fact.name.split("<")[0].rsplit("::", 1)[-1].encode()
            for facts in results
            if isinstance(facts, TUFacts)
            for fact in facts.classes()
        }
        if not names:
            return []
        again = {}
        for number in self.skipped:
            why = self.prefilter.mentions(self.commands[number], names)
            if why:
                again[number] = why
        self.doubts.update(again)
        self.skipped = [n for n in self.skipped if n not in again]
        return list(again)
