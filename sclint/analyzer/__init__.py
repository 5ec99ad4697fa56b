"""Everything that touches libclang: flags, compile databases, parsing, facts, merging.

``analyze()`` is the one entry point: inputs and flags in, a Model out.  No libclang
object leaves this package.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

from sclint import UserError
from sclint.analyzer.compdb import (
    ANALYSIS_FLAGS,
    DEFAULT_FLAGS,
    HEADER_FLAGS,
    CompileCommand,
    DatabaseError,
    find_database,
    load_database,
    surely_known,
    unknown_flags,
    without_error_policy,
)
from sclint.analyzer.includers import includers
from sclint.analyzer.statechart import holds_boost_statechart
from sclint.model import Diagnostic, Failure, Model

if TYPE_CHECKING:  # the facts' classes load with the parse: a run whose findings are reused needs none
    from sclint.analyzer.facts import TUFacts

SOURCE_SUFFIXES = (".cpp", ".cc", ".cxx", ".c++", ".C", ".cp")
HEADER_SUFFIXES = (".hpp", ".h", ".hh", ".hxx", ".h++", ".ipp", ".inl", ".tpp", ".txx")
#: Further names of C and C++ files (those pre-commit's `types_or: [c++, c]` passes):
#: accepted when named, parsed as C++ like any source, but not looked for in folders.
OTHER_CODE_SUFFIXES = (".c", ".cppm", ".ccm", ".cxxm", ".c++m", ".ixx", ".ino", ".mm")

__all__ = [
    "Analysis",
    "AnalysisError",
    "DatabaseError",
    "Request",
    "analyze",
    "plan",
    "report_scope",
    "in_scope",
    "headers_through_includers",
]


def display_path(path: str, root: str) -> str:
    """Relative to the current directory when below it, as editors and SARIF want."""
    if not path:
        return path
    rel = os.path.relpath(path, root)
    return path if rel.startswith("..") else rel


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
    #: Leave out the TUs whose #includes provably reach no Boost.Statechart (prefilter.py).
    prefilter: bool = True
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
    #: findings need, 0.15 s of a start).  Called once, and only when something is parsed.
    while_parsing: Callable[[], object] | None = field(default=None, repr=False, compare=False)


def collect_sources(paths: list[str], language_given: bool = False, unsaved: dict[str, str] | None = None) -> list[str]:
    """Files named, and the C++ sources below folders named (sorted, each once).  A named
    file must have a C or C++ suffix, unless the language is given (``-x`` after ``--``):
    a CMakeLists.txt parsed as C++ would give only clang errors.  A file of ``unsaved``
    (an editor's buffer) need not be on disk: it may not be saved yet."""
    found: dict[str, None] = {}
    for item in paths:
        path = Path(item)
        if path.is_dir():
            for root, dirs, files in os.walk(path):  # os.walk does not follow symlink loops
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for name in sorted(files):
                    if name.endswith(SOURCE_SUFFIXES):
                        found[os.path.abspath(os.path.join(root, name))] = None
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


def plan(request: Request) -> list[CompileCommand]:
    """The translation units to parse, with their flags.

    With a compile database, every one of its translation units is parsed even when
    paths are given: whole-model rules (unreachable states, unused events) need the
    whole program, and pre-commit passes only the changed files, perhaps split over
    several calls.  The paths then choose which findings are reported
    (``report_scope``); a header among them is covered by the units that include it,
    and a source the database does not know is parsed with the default flags.
    Without a database, the paths are parsed themselves, except a header that sources
    of its tree include (``headers_through_includers``): those sources are parsed
    instead, and the paths choose the findings.  A header no source includes is parsed
    as a header.
    """
    database = database_of(request)
    entries = load_database(database) if database else []
    if not database and not request.paths:
        raise AnalysisError("no input: name C++ files or folders, or a build folder with -p")
    known = {entry.file for entry in entries}
    commands = {entry.file: entry for entry in entries}
    through = {} if database else headers_through_includers(request)
    language_given = any(a.startswith("-x") for a in request.extra_args)
    for path in collect_sources(request.paths, language_given, request.unsaved):
        if path in known or (database and path.endswith(HEADER_SUFFIXES)) or path in through:
            continue
        flags = HEADER_FLAGS if path.endswith(HEADER_SUFFIXES) else DEFAULT_FLAGS
        commands[path] = CompileCommand(path, os.path.dirname(path), tuple(flags))
    for sources, folders in through.values():
        include = tuple(arg for folder in folders for arg in ("-I", folder))
        for source in sources:  # also when named: it needs the -I folders too
            commands[source] = CompileCommand(source, os.path.dirname(source), DEFAULT_FLAGS + include)
    commands = list(commands.values())
    if not commands:
        raise AnalysisError("no C++ input found")
    extra = tuple(request.extra_args)
    return [
        CompileCommand(c.file, c.directory, c.args + extra)
        for c in commands
        if request.exclude is None or not request.exclude(c.file)
    ]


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
    named = [os.path.abspath(p) for p in request.paths if os.path.isfile(p) and p.endswith(HEADER_SUFFIXES)]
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


#: Declaration-only Boost.Statechart headers (boost_decls/README.md), parsed instead of
#: Boost's when the machine has none: the same model, and no template instantiation.
BUNDLED_BOOST = os.path.join(os.path.dirname(os.path.abspath(__file__)), "boost_decls")
#: Where clang looks for <...> headers after the flags' folders (under the sysroot, if any).
STANDARD_INCLUDE_DIRS = ("/usr/local/include", "/usr/include")
#: Flags naming a folder searched for <...> includes (-iquote serves only "..." ones).
ANGLE_INCLUDE_FLAGS = ("-isystem", "-idirafter", "-I")
SYSROOT_FLAGS = ("--sysroot", "-isysroot")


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


def boost_include_flags(args: tuple[str, ...], boost_headers: str = "auto") -> tuple[str, ...]:
    """The flags to add so that the bundled Boost.Statechart headers are parsed:
    always with ``"bundled"`` (tests compare it with real Boost), never with
    ``"system"``, and with ``"auto"`` only when ``<boost/statechart/state_machine.hpp>``
    is in none of the folders clang would search for it: the flags' -I, -isystem and
    -idirafter folders, those of CPATH and CPLUS_INCLUDE_PATH, and the standard ones.
    A few stat() calls a translation unit, so it is done in each worker, with its flags."""
    if boost_headers == "system":
        return ()
    bundled = ("-isystem", BUNDLED_BOOST)
    if boost_headers == "bundled":
        return bundled
    folders, sysroot = [], ""
    for flag, value in flag_values(args, ANGLE_INCLUDE_FLAGS + SYSROOT_FLAGS):
        if flag in SYSROOT_FLAGS:
            sysroot = value
        else:
            folders.append(value)
    for variable in ("CPATH", "CPLUS_INCLUDE_PATH"):
        folders += [f for f in os.environ.get(variable, "").split(os.pathsep) if f]
    folders += [sysroot + folder for folder in STANDARD_INCLUDE_DIRS]
    if any(holds_boost_statechart(folder) for folder in folders):
        return ()
    return bundled


_QUOTED_INCLUDE = re.compile(rb'^\s*#\s*include\s*"([^"]+)"', re.M)
#: A ``)`` then a ``{`` with no ``;`` between: a function body, give or take a false
#: alarm (which only costs the speed-up; the extractor still finds real misses).
_BODY = re.compile(rb"\)[^;{}()]*\{")
#: What makes clang instantiate Boost's function templates: a state class, a transit<>,
#: an explicit instantiation, starting a machine or feeding it an event.
_INSTANTIATES = re.compile(
    rb"\b(?:simple_state|state|transit)\s*<|\btemplate\s+(?:struct|class)\b|\b(?:process_event|initiate|post_event)\s*\("
)
#: Skipping the preamble's bodies spares their parse and every instantiation of them,
#: but builds and then reads back a precompiled preamble, which costs about as much
#: as a TU of a few states saves.  Measured (bench/RESULTS.md), parse and extraction
#: in full against skipping: StopWatch (6 of these marks) 0.58 against 0.90 s,
#: Keyboard (20) 0.92 against 0.89 s, Performance (38) 1.10 against 0.75 s, a
#: synthetic unit of 20 states (43) 0.99 against 0.77 s.
SKIPPING_PAYS_FROM = 20


def wheel_native_folders() -> list[str]:
    """The libclang wheel's ``native/`` folders (libclang.so, clang's resource headers),
    found without importing the bindings, which a start that parses nothing need not load."""
    from importlib.util import find_spec

    spec = find_spec("clang")
    return [os.path.join(p, "native") for p in spec.submodule_search_locations or []] if spec else []


def unsaved_bytes(unsaved: dict[str, str] | None, path: str) -> bytes | None:
    """The editor's text of ``path`` (``Request.unsaved``) as the bytes clang parses, or
    None when the editor holds none.  (surrogateescape: a buffer that is no valid UTF-8
    still gives bytes, not an exception.)"""
    text = unsaved.get(path) if unsaved else None
    return None if text is None else text.encode("utf-8", "surrogateescape")


def project_sources(
    command: CompileCommand, unsaved: dict[str, str] | None = None, limit: int = 200
) -> Iterator[tuple[str, bytes]]:
    """(path, text) of the TU's main file and of the headers it includes with ``"..."``,
    followed through the headers they so include (each once, at most ``limit``); the
    text of a file of ``unsaved`` is the editor's."""
    folders = [os.path.dirname(command.file)]
    folders += [value for _, value in flag_values(command.args, ("-I", "-iquote"))]
    pending, seen = [command.file], {command.file}
    while pending:
        path = pending.pop()
        try:
            text = unsaved_bytes(unsaved, path)
            if text is None:
                with open(path, "rb") as f:
                    text = f.read()
        except OSError:
            continue
        yield path, text
        for name in _QUOTED_INCLUDE.findall(text):
            name = os.fsdecode(name)
            for folder in [os.path.dirname(path), *folders]:
                candidate = os.path.normpath(os.path.join(folder, name))
                if os.path.isfile(candidate) or candidate in (unsaved or {}):
                    if candidate not in seen and len(seen) < limit:
                        seen.add(candidate)
                        pending.append(candidate)
                    break


def skipping_preamble_bodies_pays(command: CompileCommand, unsaved: dict[str, str] | None = None) -> bool:
    """Whether to parse first without the preamble's function bodies: when no header
    the TU includes with ``"..."`` holds a function body (a project body would be
    skipped, and the TU parsed twice) and the project's code gives clang enough to
    instantiate.  Only a prediction of speed: the extractor's check after the parse is
    what keeps the facts whole."""
    instantiations = 0
    for path, text in project_sources(command, unsaved):
        if path != command.file and _BODY.search(text):
            return False
        instantiations += len(_INSTANTIATES.findall(text))
    return instantiations >= SKIPPING_PAYS_FROM


#: Said under ``check -v`` of a unit that names Boost.Statechart and gave nothing: a
#: machine lost to a parse that went wrong must not go unnoticed.
NOTHING_FOUND = "it mentions Boost.Statechart, but sclint found no state machine and no state in it"
STATECHART_FOLDER = os.path.join("boost", "statechart", "")


def mentions_statechart(facts: TUFacts) -> bool:
    """Whether the unit includes a Boost.Statechart header, or names one in its text
    (an include clang could not find)."""
    if any(STATECHART_FOLDER in path for path in facts.includes):
        return True
    try:
        with open(facts.file, "rb") as f:
            return b"statechart" in f.read()
    except OSError:
        return False


def ignored_flag_note(file: str, flag: str) -> Diagnostic:
    """What ``sclint check -v`` says of a flag left out of the parse of ``file``."""
    return Diagnostic(file, 0, 0, "note", f"ignored '{flag}', a flag this clang does not know", True)


def analyze_one(
    command: CompileCommand,
    boost_headers: str = "auto",
    skip_preamble_bodies: bool | None = None,
    unsaved: dict[str, str] | None = None,
):
    """Facts of one translation unit, or a Failure; never raises.  ``boost_headers``:
    see ``boost_include_flags``; ``skip_preamble_bodies``: whether to try skipping the
    preamble's bodies first (None: when ``skipping_preamble_bodies_pays``; tests
    compare both ways); ``unsaved``: see ``Request.unsaved``, whose text the prediction
    and the extractor's check of a skipped body read instead of the file on disk."""
    import stat

    from sclint.analyzer import libclang
    from sclint.analyzer.extract import Extractor

    try:
        os.fsencode(command.file).decode("utf-8")
    except UnicodeDecodeError:  # the bindings take and give names as UTF-8 only
        shown = os.fsencode(command.file).decode("utf-8", "backslashreplace")  # text every output can hold
        return Failure(shown, "cannot analyse: its name is not UTF-8, which libclang requires")
    try:
        if not unsaved or command.file not in unsaved:  # else clang reads the editor's text: not saved yet, perhaps
            # opening a FIFO or a device would block or never end: only regular files are read
            if not stat.S_ISREG(os.stat(command.file).st_mode):
                return Failure(command.file, "cannot read: not a regular file")
            with open(command.file, "rb"):
                pass
    except OSError as err:
        return Failure(command.file, f"cannot read: {err.strerror or err}")
    args = [*without_error_policy(command.args), *boost_include_flags(command.args, boost_headers), *ANALYSIS_FLAGS]
    try:
        # Without the preamble's function bodies when that pays; again in full when a
        # project body was among them (see libclang.SKIP_PREAMBLE_BODIES).
        if skip_preamble_bodies is None:
            skip_preamble_bodies = skipping_preamble_bodies_pays(command, unsaved)
        # A parse that builds a preamble drops clang's word on the flags, so it is asked
        # then anyway; else only when some flag may be one clang does not know.
        flag_diagnostics, ignored = [], []
        if skip_preamble_bodies or not surely_known(args):
            flag_diagnostics = Extractor(libclang.parse_flags_alone(args)).run().diagnostics
            ignored = unknown_flags([d.message for d in flag_diagnostics], args)
            args = [arg for arg in args if arg not in ignored]
        attempts = (True, False) if skip_preamble_bodies else (False,)
        for skip in attempts:
            tu = libclang.parse(command.file, args, skip_preamble_bodies=skip, unsaved=unsaved)
            extractor = Extractor(tu, bodies_skipped_in_preamble=skip, unsaved=unsaved)
            facts = extractor.run()
            del tu
            if extractor.missed_project_bodies:
                continue
            if skip:
                kept = [d for d in flag_diagnostics if not unknown_flags([d.message], ignored)]
                facts.diagnostics += [replace(d, file=facts.file) for d in kept]
            facts.diagnostics += [ignored_flag_note(facts.file, flag) for flag in ignored]
            if not facts.machines and not facts.states and mentions_statechart(facts):
                facts.diagnostics.append(Diagnostic(facts.file, 0, 0, "note", NOTHING_FOUND, True))
            return facts
    except Exception as err:  # libclang reports a failed parse as a bare error
        return Failure(command.file, f"clang could not parse it ({err})")


def analyze(request: Request, progress: Callable[[int, int], None] | None = None) -> Model:
    """The model of every planned translation unit: from the cache where it is still
    valid, else parsed in worker processes.  ``progress(done, total)`` follows the run.
    With ``request.facts``, the model of the shard files ``sclint facts`` wrote instead
    (shards.py): what this run would have analysed, read back."""
    if request.facts:
        from sclint.analyzer.shards import merged_analysis

        return merged_analysis(request, progress).model()
    commands = plan(request)
    analysis = Analysis(request, commands, progress)
    analysis.run(range(len(commands)))
    return analysis.model()


class Analysis:
    """One run's results by plan number: from the cache, parsed, or skipped by the
    pre-filter.  ``run`` analyses some of the plan's TUs (all of them, or a shard's)."""

    def __init__(self, request: Request, commands: list[CompileCommand], progress=None):
        from sclint.analyzer.cache import FactsCache

        self.request, self.commands, self.progress = request, commands, progress
        self.cache = FactsCache(request.cache_dir, root=request.root) if request.cache_dir is not None else None
        self.results: dict[int, TUFacts | Failure] = {}
        self.from_cache: list[int] = []
        self.screening = None

    def run(self, numbers, prefilter=None) -> None:
        """Analyse the TUs ``numbers``; ``prefilter``: one that has read their files already."""
        from sclint.analyzer.prefilter import Screening

        commands, cache, results, unsaved = self.commands, self.cache, self.results, self.request.unsaved
        for number in numbers:
            cached = cache.get(commands[number]) if cache and commands[number].file not in unsaved else None
            if cached is not None and not self.reads_unsaved(cached):
                results[number] = cached
                self.from_cache.append(number)
        todo = [n for n in numbers if n not in results]
        self.report_progress()
        # an unsaved TU is always parsed; the pre-filter reads the editor's text of the headers
        screened = [n for n in todo if commands[n].file not in unsaved]
        self.screening = Screening(commands, screened, prefilter, unsaved) if self.request.prefilter else None
        always = [n for n in todo if commands[n].file in unsaved]
        self.parse(always + self.screening.to_parse if self.screening else todo)
        if self.screening:
            self.parse_named_and_skip()
        if cache:
            cache.evict()

    def parse_named_and_skip(self) -> None:
        """After the pre-filter's TUs: those that name a class of the results (they may post
        its event), then the others are skipped, with no facts."""
        from sclint.analyzer.facts import TUFacts

        self.parse(self.screening.also_to_parse(self.results.values()))
        for number in self.screening.skipped:
            self.results[number] = TUFacts(self.commands[number].file)
        self.report_progress()

    def reads_unsaved(self, facts: TUFacts) -> bool:
        """Whether the TU is, or includes, a file of ``request.unsaved``."""
        unsaved = self.request.unsaved
        return facts.file in unsaved or not unsaved.keys().isdisjoint(facts.includes)

    def report_progress(self) -> None:
        if self.progress:
            self.progress(len(self.results), len(self.commands))

    def parse(self, numbers: list[int]) -> None:
        if numbers:
            # Load the bindings and libclang.so here, once: every worker is forked from this
            # process and inherits them, instead of each paying the import (30-40 ms a TU).
            import sclint.analyzer.extract  # noqa: F401
        from sclint.analyzer.runner import default_jobs, run_parallel

        commands, results = self.commands, self.results
        by_command = {id(commands[n]): n for n in numbers}
        to_parse = [commands[n] for n in numbers]
        jobs = self.request.jobs or default_jobs()
        unsaved = self.request.unsaved
        analyse = partial(analyze_one, unsaved=unsaved) if unsaved else analyze_one
        while_waiting, self.request.while_parsing = self.request.while_parsing, None
        for command, result in run_parallel(to_parse, analyse, jobs, self.request.tu_timeout, while_waiting):
            results[by_command[id(command)]] = result
            if self.cache and not isinstance(result, Failure) and not self.reads_unsaved(result):
                self.cache.put(command, result)
            self.report_progress()

    def model(self) -> Model:
        # here, not at the top: planning a run, and a run whose findings are reused, need none of them
        from sclint.analyzer.factsdata import files_named
        from sclint.analyzer.merge import Merger

        merger = Merger()
        failures = []
        for number in range(len(self.commands)):  # in plan order, so that the model is deterministic
            result = self.results[number]
            if isinstance(result, Failure):
                failures.append(result)
            else:
                merger.add(result)
        model = merger.build(failures)
        model.from_cache = sorted(merger.display(self.commands[n].file) for n in self.from_cache)
        if self.screening:
            shown = [merger.display(command.file) for command in self.commands]
            model.skipped = sorted(shown[n] for n in self.screening.skipped)
            model.in_doubt = sorted((shown[n], why) for n, why in self.screening.doubts.items())
        # every file the run read, for the findings memo's stamps
        inputs = set(self.screening.prefilter.files_read()) if self.screening else set()
        for result in self.results.values():
            if not isinstance(result, Failure):
                inputs.update((result.file, *result.includes), files_named(result))
        model.inputs = sorted(inputs - {""})
        return model
