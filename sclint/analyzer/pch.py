"""Precompiled headers: Boost's headers parsed once a run (or once for many runs), not
once per translation unit.

About 85 % of a statechart TU's parse is Boost's headers and the standard headers they
include, the same in every TU.  Before the TUs are parsed, each one's preamble is read
(``preamble.PreambleReader``: the #includes of system and Boost headers and the #defines
it meets first), and TUs whose flags are the same and whose preambles begin alike share
one precompiled header of those directives, built once by libclang in a worker and
parsed before each of them with ``-include-pch``.  With its function bodies: skipping
them would halve what a TU costs with it, but a TU whose code breaks a Boost template
then loses clang's errors inside the template's body, which sclint shows
(bench/RESULTS.md).  A header that one TU alone would use costs more to build than it
saves in one run: it is built only when it can be kept for the next ones, which it pays
back from the first (the TU parsed again after an edit, or another file that begins
alike), and only when it holds a machine header: one of less saves nothing.  Such a
header holds the TU's directives up to its first machine header, the run that other
files most often begin with, so that a later run's TU alone finds it kept.

Never a wrong header.  A TU gets a header only of the very directives it begins with,
with its own flags: a macro defined before the Boost includes, another ``-std``, a
forced include make another group, or none.  A header is used only when clang built it
without an error and every file in it is a system or Boost header; its warnings are
given to each TU that uses it, as the TU's own parse would have.  The TU is parsed with
the directives the header stands for blanked in its text (``Preamble.blanked``): what
clang reads is the header, then the rest, as without it.  A TU whose clang rejects the
header is parsed again without it.  What the header holds is added to the TU's
includes: the facts are those of a parse without it.

Cache.  A header is cache data like the facts (``HeaderCache``): found by a hash of the
flags, the directives, the current folder and the sclint and libclang versions; its entry
stamps every file it holds, as a facts entry does; and it is written whole or not at all.
clang loads only files of the run's own private folder (``tempfile.mkdtemp``): a header
built in this run, or a cached one copied there as its hash is checked.  The cache folder
is often in the analysed tree, and a precompiled header is no data sclint can read
safely: clang's reader trusts it.  So an entry also holds a keyed hash (HMAC-SHA256) of
the header and of the entry, with a key kept outside the analysed tree
(``$XDG_CACHE_HOME/sclint/pch.key``, made on first use, readable by its owner alone): a
header this user's sclint did not write is a miss, never loaded.  Without that key no
header is kept between runs.
"""

from __future__ import annotations

import contextlib
import hashlib
import hmac
import os
import shutil
import stat
import tempfile
from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field, replace

from sclint import __version__
from sclint.analyzer import factsdata
from sclint.analyzer.cache import FactsCache, analyzer_digest
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import HeaderUse
from sclint.analyzer.factsdata import FactsDataError
from sclint.analyzer.flags import parse_arguments
from sclint.analyzer.preamble import MACHINE_HEADERS, Preamble, PreambleReader
from sclint.analyzer.request import SOURCE_SUFFIXES
from sclint.model import Diagnostic, Failure

FORMAT = "sclint-pch/1"
#: Flags that put something before the TU's own text: its preamble is not what it begins with.
FORCED = ("-include", "--include", "-imacros", "-include-pch", "-Xclang")
#: The key of the entries' keyed hash: in the user's own cache folder, never in the analysed tree.
KEY_NAME = os.path.join("sclint", "pch.key")
KEY_BYTES = 32
ENTRY_FIELDS = {"format", "key", "size", "sha256", "inputs", "diagnostics", "mac"}
#: A precompiled header larger than this is not sclint's (Boost.Statechart's with the
#: standard library is some 15 MB).
MAX_HEADER_BYTES = 1024 * 1024 * 1024


@dataclass(frozen=True)
class Header:
    """A precompiled header to build: a worker's task, as a TU's CompileCommand is."""

    file: str  # its source's name (clang reads the text from memory): in the run's folder
    key: str  # the hash of what it depends on besides the files it includes
    args: tuple[str, ...]  # clang's, for the header
    source: bytes
    label: str  # what it holds, for -v: its first #include and how many more

    @property
    def output(self) -> str:
        return self.file.removesuffix(".hpp") + ".pch"


@dataclass
class Precompiled:
    """A precompiled header ready in the run's folder."""

    path: str
    label: str
    #: Every file it holds, as the extractor names includes: added to a TU's includes.
    includes: frozenset[str]
    #: clang's warnings about its files (a TU's own parse would have given them).
    diagnostics: list[Diagnostic] = field(default_factory=list)


@dataclass
class Use:
    """A TU's precompiled header, and the text clang parses with it: the TU's files whose
    directives the header stands for, those blanked (``Preamble.blanked``)."""

    header: Precompiled
    texts: dict[str, bytes]


@dataclass
class Plan:
    """Which planned TU is parsed with which header, and why the others with none."""

    headers: dict[str, Header] = field(default_factory=dict)  # by key
    uses: dict[int, str] = field(default_factory=dict)  # plan number -> key
    texts: dict[int, dict[str, bytes]] = field(default_factory=dict)  # plan number -> Use.texts
    none: dict[int, HeaderUse] = field(default_factory=dict)  # plan number -> why no header


def language_of(command: CompileCommand) -> str | None:
    """The language clang parses the TU as: the last ``-x``, else its name's."""
    language = None
    args = iter(command.args)
    for arg in args:
        if arg == "-x":
            language = next(args, None)
        elif arg.startswith("-x") and len(arg) > 2:
            language = arg[2:]
    if language is None and command.file.endswith(SOURCE_SUFFIXES):
        language = "c++"
    return language


def header_args(args: list[str]) -> tuple[str, ...]:
    """The TU's arguments, less its language, for a C++ header."""
    kept, values = [], iter(args)
    for arg in values:
        if arg == "-x":
            next(values, None)
        elif not arg.startswith("-x"):
            kept.append(arg)
    return ("-x", "c++-header", *kept)


#: Without a cache that keeps a header for later runs, building one costs about a parse,
#: and each TU it serves saves about four fifths of one: it pays from two TUs on
#: (bench/RESULTS.md, "Precompiled headers": PingPong's and StopWatch's pairs).
SHARED_AT_LEAST = 2


def plan_headers(
    commands: list[CompileCommand],
    numbers: list[int],
    prefilter,
    folder: str,
    unsaved=None,
    alone: bool = True,
    among: Iterable[int] = (),
) -> Plan:
    """The headers for the TUs ``numbers``; ``prefilter``: a pre-filter whose include
    folders and lookups the preamble reader shares; ``folder``: the run's private folder;
    ``alone``: whether to build a header that fewer than ``SHARED_AT_LEAST`` of them use
    (one that can be kept: then only one that holds a machine header); ``among``: the
    other TUs whose preambles decide which runs of directives are shared (the whole
    plan's, so that a TU gets the same header whichever others a run parses with it: a
    shard, or a run whose others' facts are cached, gets the header kept by the run that
    parsed them all).

    TUs whose flags are the same share the header of the longest run of directives that
    they begin with alike, from the first #include of a machine header on (the one that
    brings nearly all of Boost.Statechart's): among those runs, each TU takes the one the
    most TUs begin with, then the longest; a TU that no other begins as it does, the
    shortest (up to its machine header: a later run's TU alone most often begins so)."""
    plan = Plan()
    preambles: dict[int, tuple[tuple[str, ...], Preamble]] = {}
    wanted = set(numbers)
    for number in dict.fromkeys([*numbers, *among]):
        found = _preamble_of(commands[number], prefilter, unsaved)
        if isinstance(found, HeaderUse):
            if number in wanted:
                plan.none[number] = found
        else:
            preambles[number] = found
    counts: Counter[tuple] = Counter()
    for flags, preamble in preambles.values():
        texts = tuple(d.text for d in preamble.directives)
        counts.update((flags, texts[:end]) for end in range(preamble.anchor() or 0, len(texts) + 1))
    chosen: dict[int, int] = {}  # plan number -> how many of its directives its header holds
    for number in numbers:
        if number in preambles:
            flags, preamble = preambles[number]
            texts = tuple(d.text for d in preamble.directives)
            ends = [e for e in range(preamble.anchor() or 0, len(texts) + 1) if preamble.directives[e - 1].header]
            if max(counts[flags, texts[:e]] for e in ends) == 1:
                # no other TU begins as it does: the run up to its machine header, which
                # the next run's TUs (another file, alone after its edit) most often begin with
                chosen[number] = ends[0]
            else:
                chosen[number] = max(ends, key=lambda e: (counts[flags, texts[:e]], e))
    runs = Counter(_run_of(preambles[number], end) for number, end in chosen.items())
    cwd = os.getcwd()
    for number, end in chosen.items():
        flags, preamble = preambles[number]
        shared = runs[_run_of(preambles[number], end)]
        begin = "begins" if shared == 1 else "begin"
        if shared < SHARED_AT_LEAST and not alone:
            plan.none[number] = HeaderUse(
                f"no precompiled header: only {shared} of the run's translation units {begin} as it does;"
                f" with no cache to keep it, a header pays when {SHARED_AT_LEAST} do"
            )
            continue
        machine = preamble.first_including(MACHINE_HEADERS)
        if shared < SHARED_AT_LEAST and (machine is None or machine > end):
            # a header without one holds too little of a TU's parse to pay for its build
            # (bench/RESULTS.md: BitMachine.cpp's)
            plan.none[number] = HeaderUse(
                f"no precompiled header: only {shared} of the run's translation units {begin} as it does, and"
                " its leading #includes hold no Boost.Statechart machine header: a header of them saves nothing"
            )
            continue
        source = preamble.source(end)
        key = hashlib.sha256("\0".join((cwd, *flags, "")).encode("utf-8", "surrogateescape") + source).hexdigest()
        if key not in plan.headers:
            included = [d.header for d in preamble.directives[:end] if d.header]
            label = f"<{included[0]}>" + (f" and {len(included) - 1} more #includes" if len(included) > 1 else "")
            file = os.path.join(folder, f"{key[:32]}.hpp")
            plan.headers[key] = Header(file, key, flags, source, label)
        plan.uses[number] = key
        plan.texts[number] = preamble.blanked(end)
    return plan


def _run_of(read: tuple[tuple[str, ...], Preamble], end: int) -> tuple:
    flags, preamble = read
    return flags, tuple(d.text for d in preamble.directives[:end])


def _preamble_of(command: CompileCommand, prefilter, unsaved) -> tuple[tuple[str, ...], Preamble] | HeaderUse:
    """(the flags of the TU's header, its preamble), or why it can have none."""
    why = _unfit(command, unsaved)
    if why is None:
        args = parse_arguments(command)
        search = prefilter.search_path(tuple(args))
        if isinstance(search, str):
            why = search
        else:
            preamble = PreambleReader(search, prefilter.find, unsaved).read(command.file)
            if preamble.anchor() is not None:
                return header_args(args), preamble
            end = preamble.end and replace(preamble.end, file=os.path.normpath(os.path.abspath(preamble.end.file)))
            said = "no precompiled header: no Boost.Statechart header is among its leading #includes"
            return HeaderUse(said, end, preamble.ended)
    return HeaderUse(f"no precompiled header: {why}")


def _unfit(command: CompileCommand, unsaved) -> str | None:
    """Why a TU can have no precompiled header whatever its text, or None."""
    if language_of(command) != "c++":
        return "it is not parsed as C++"
    for arg in command.args:
        if arg.startswith(FORCED):
            return f"its flags put text before its own ({arg})"
    if unsaved and command.file in unsaved:
        return "the editor holds unsaved text of it"
    return None


# -- building, in a worker ---------------------------------------------------------------


def build(header: Header) -> Precompiled | Failure:
    """The precompiled header, built and checked; a Failure says why it is unusable.
    Runs in a worker process, as a TU's parse does."""
    from clang import cindex

    from sclint.analyzer import libclang
    from sclint.analyzer.compdb import unknown_flags
    from sclint.analyzer.extract import Extractor
    from sclint.analyzer.statechart import is_boost_header

    args = list(header.args)
    # clang ignores a flag it does not know; the TU's parse says so itself
    ignored = unknown_flags([d.spelling for d in libclang.parse_flags_alone(args).diagnostics], args)
    args = [arg for arg in args if arg not in ignored]
    tu = libclang.index().parse(
        header.file, args, unsaved_files=[(header.file, header.source)], options=libclang.PRECOMPILE_OPTIONS
    )
    errors = [d for d in tu.diagnostics if d.severity >= cindex.Diagnostic.Error]
    if errors:
        return Failure(header.file, f"clang reports an error in its headers: {errors[0].spelling}")
    included = libclang.included_files(tu)
    for name in sorted(included):
        if is_boost_header(name):  # first: asking clang costs more, and most of them are Boost's
            continue
        if not cindex.SourceLocation.from_position(tu, tu.get_file(name), 1, 1).is_in_system_header:
            return Failure(header.file, f"it would hold {name}, which is neither a system nor a Boost header")
    try:
        tu.save(header.output)
    except cindex.TranslationUnitSaveError as err:
        return Failure(header.file, f"clang could not write it ({err})")
    # its files and clang's warnings, named as a TU's facts name them; not the facts of
    # its declarations, which are in no project file (checked above): no walk of them
    extractor = Extractor(tu)
    warnings = [d for d in extractor.diagnostics() if d.file != extractor.facts.file]
    return Precompiled(header.output, header.label, frozenset(map(extractor.real_path, included)), warnings)


# -- the run's folder and the cache -------------------------------------------------------


@contextlib.contextmanager
def run_folder() -> Iterator[str]:
    """A folder of this run alone (mode 0700), removed at its end, whatever happens."""
    folder = tempfile.mkdtemp(prefix="sclint-pch-")
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def user_key(create: bool = True) -> bytes | None:
    """The key of the entries' keyed hash, from the user's cache folder (made with a
    random key when ``create``); None when there is none that only its owner can read."""
    home = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    path = os.path.join(home, KEY_NAME)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except FileNotFoundError:
        if not create:
            return None
        try:
            os.makedirs(os.path.dirname(path), mode=0o700, exist_ok=True)
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
            try:
                os.write(fd, os.urandom(KEY_BYTES))
            finally:
                os.close(fd)
        except OSError:  # a read-only home, or another sclint made it meanwhile
            pass
        return user_key(create=False)
    except OSError:
        return None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode) or info.st_uid != os.getuid() or info.st_mode & 0o077:
            return None
        key = os.read(fd, KEY_BYTES + 1)
    finally:
        os.close(fd)
    return key if len(key) == KEY_BYTES else None


class HeaderCache:
    """Precompiled headers kept between runs in the cache folder (see the module's doc):
    ``<key>.json``, the entry, and ``<key>.pch``, the header, side by side."""

    def __init__(self, folder: FactsCache, key: bytes):
        from sclint.analyzer.libclang import version

        self.folder, self._key = folder, key
        self._salt = f"{FORMAT}\0{__version__}\0{analyzer_digest()}\0{version()}"

    def entry_key(self, header: Header) -> str:
        return hashlib.sha256(f"{self._salt}\0{header.key}".encode()).hexdigest()

    def _mac(self, entry: dict) -> str:
        body = factsdata.dumps({name: value for name, value in entry.items() if name != "mac"})
        return hmac.new(self._key, body, hashlib.sha256).hexdigest()

    def get(self, header: Header, still_valid: Callable[[tuple], bool]) -> Precompiled | None:
        """The cached header, copied to ``header.output`` once its entry's keyed hash, its
        stamps (``still_valid``: the facts cache's check of one) and its bytes' hash hold;
        None when there is none that does (a miss, noted in the folder's ``rejected``)."""
        key = self.entry_key(header)
        entry = self.folder.load(key, lambda text: self._entry_of(text, header, key, still_valid))
        if entry is None:
            return None
        precompiled, size, sha256 = entry
        if not self.folder.copy_out(key, ".pch", header.output, size, sha256, MAX_HEADER_BYTES):
            return None
        return precompiled

    def _entry_of(self, text: bytes, header: Header, key: str, still_valid) -> tuple[Precompiled, int, str] | None:
        entry = factsdata.loads(text)
        if type(entry) is not dict or entry.keys() != ENTRY_FIELDS or entry["format"] != FORMAT or entry["key"] != key:
            raise FactsDataError(f"not an entry of the {FORMAT} format")
        if type(entry["mac"]) is not str or not hmac.compare_digest(entry["mac"], self._mac(entry)):
            raise FactsDataError("its keyed hash is not one this user's sclint made: planted, or another user's")
        try:  # written by this user's sclint, then: the shape put() gives it
            inputs, decode = entry["inputs"], factsdata.codec(Diagnostic)[1]
            diagnostics = [decode(item) for item in entry["diagnostics"]]
            stamps = list(zip(inputs["path"], inputs["size"], inputs["mtime_ns"], inputs["sha1"], strict=True))
            precompiled = Precompiled(header.output, header.label, frozenset(inputs["path"]), diagnostics)
            found = precompiled, int(entry["size"]), str(entry["sha256"])
        except (KeyError, TypeError, ValueError) as err:
            raise FactsDataError(f"not an entry of the {FORMAT} format ({err})") from None
        return found if all(still_valid(stamp) for stamp in stamps) else None

    def put(self, header: Header, built: Precompiled, stamp) -> None:
        """Keep a header built in this run; ``stamp(path)``: the facts cache's stamps."""
        stamps = [stamp(path) for path in sorted(built.includes)]
        if any(s is None for s in stamps):
            return  # a file it holds vanished meanwhile
        digest, size = hashlib.sha256(), 0
        with open(built.path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
                size += len(block)
        encode, _ = factsdata.codec(Diagnostic)
        paths, sizes, mtimes, sha1s = (list(column) for column in zip(*stamps, strict=True)) if stamps else ([],) * 4
        key = self.entry_key(header)
        entry = {
            "format": FORMAT,
            "key": key,
            "size": size,
            "sha256": digest.hexdigest(),
            "inputs": {"path": paths, "size": sizes, "mtime_ns": mtimes, "sha1": sha1s},
            "diagnostics": [encode(d) for d in built.diagnostics],
        }
        entry["mac"] = self._mac(entry)
        # the header first: an entry is never found before the header it names
        if self.folder.store_file(key, ".pch", built.path):
            self.folder.store(key, factsdata.dumps(entry))
