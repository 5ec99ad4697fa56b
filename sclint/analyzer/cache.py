"""Per-translation-unit facts cache, so that a warm run re-parses nothing.

An entry is found by a hash of the TU's path, content and flags, of the sclint and
libclang versions (the library's and its bindings') and of the analyzer's code; it holds
the facts and the files the TU included, each with its size, mtime and content hash, and
it is used only while every one of them still matches (a changed header invalidates
exactly the TUs that include it).

The cache lives in the analysed tree, so it is read as a stranger's data: an entry is
JSON (``sclint-cache/1``, the facts in ``factsdata``'s ``sclint-facts/1``), never
unpickled, and checked whole before use.  An entry that is malformed, truncated,
oversized, from another format, or whose facts name a file it does not stamp, is a miss,
never an error: the TU is parsed again and the entry rewritten.  Nothing in the folder
is followed through a symlink: entries and sub-folders are opened relative to the
folder with O_NOFOLLOW, so a planted link makes a miss and no write lands outside.

Entries are written to a temporary file and renamed, so concurrent runs can share the
folder and none reads a torn entry.  The folder is bounded in size: the least recently
used entries go first.  It holds a ``.gitignore`` of ``*`` and a ``CACHEDIR.TAG``, as
ruff's and pytest's do, so that it is neither committed nor backed up.
"""

from __future__ import annotations

import contextlib
import os
import re
from collections.abc import Callable, Iterator
from dataclasses import fields, is_dataclass, replace
from pathlib import Path
from stat import S_ISREG
from typing import TYPE_CHECKING, NamedTuple, TypeVar

from sclint import __version__
from sclint.analyzer import factsdata
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.factsdata import FactsDataError

if TYPE_CHECKING:
    from sclint.analyzer.facts import TUFacts

CACHE_ENV = "SCLINT_CACHE_DIR"
DEFAULT_DIR = ".sclint_cache"
DEFAULT_LIMIT = 256 * 1024 * 1024
FORMAT = "sclint-cache/1"
#: An entry larger than this is not sclint's (the largest measured, a 1,000-state machine's, is ~2 MiB).
MAX_ENTRY_BYTES = 64 * 1024 * 1024
#: The folder's markers: git ignores everything in it; backup tools skip it (bford.info/cachedir).
MARKERS = {
    ".gitignore": b"# Created by sclint automatically.\n*\n",
    "CACHEDIR.TAG": b"Signature: 8a477f597d28d172789f06886806bc55\n"
    b"# This file is a cache directory tag created by sclint.\n"
    b"# For information about cache directory tags, see https://bford.info/cachedir/\n",
}
#: What eviction may remove: entries, and precompiled headers (``.pch``, pch.py) beside
#: theirs (``.pickle``: entries of sclint before the JSON format, never read now), each in
#: the sub-folder named by its key's first two digits.
ENTRY_NAME = re.compile(r"([0-9a-f]{2})[0-9a-f]{62}\.(?:json|pch|pickle)")
SUBFOLDER_NAME = re.compile(r"[0-9a-f]{2}")

_DIRECTORY = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC
#: O_NONBLOCK: a FIFO planted as an entry must not block the open.
_READ = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC
_CREATE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC


class FileStamp(NamedTuple):
    """A file as an entry saw it (a tuple: a warm run checks ~650 of them per TU)."""

    path: str
    size: int
    mtime_ns: int
    digest: str


#: An entry's file stamps, by column, with the JSON type of each column's items.
_STAMP_COLUMNS = {"also": str, "size": int, "mtime_ns": int, "sha1": str}


#: Stands for the checkout's root in a rooted cache's keys and entries: an absolute,
#: normalized path (as entries must hold), of a folder no project is in; a path below it
#: is never looked at, since entries are moved to the reader's root before their check.
ROOT_MARK = os.path.join(os.sep, ".sclint-checkout-root")


def relocate(value, old: str, new: str):
    """``value`` (facts, paths) with each path below the folder ``old`` moved below ``new``:
    an entry made in one checkout serves the same tree checked out anywhere else."""
    return map_strings(
        value, lambda text: new + text[len(old) :] if text.startswith(old + os.sep) or text == old else text
    )


def map_strings(value, change: Callable[[str], str]):
    """``value`` (facts, a model, findings: dataclasses, tuples, lists, sets and dicts of
    them) with ``change`` applied to every string in it."""
    if isinstance(value, str):
        return change(value)
    if is_dataclass(value) and not isinstance(value, type):
        return replace(value, **{f.name: map_strings(getattr(value, f.name), change) for f in fields(value) if f.init})
    if isinstance(value, tuple) and hasattr(value, "_fields"):
        return type(value)(*(map_strings(item, change) for item in value))
    if isinstance(value, (list, tuple, set, frozenset)):
        return type(value)(map_strings(item, change) for item in value)
    if isinstance(value, dict):
        return {map_strings(k, change): map_strings(item, change) for k, item in value.items()}
    return value


def relocate_text(text: str, old: str, new: str) -> str:
    """``text`` (a flag: ``-I/old/include``, ``-I/old``) with the folder ``old`` in it
    replaced by ``new`` wherever it is a whole folder."""
    return re.sub(re.escape(old) + r"(?=/|$)", lambda _: new, text)


def default_dir() -> Path:
    return Path(os.environ.get(CACHE_ENV) or DEFAULT_DIR)


def analyzer_digest() -> str:
    """A hash of the analyzer's own code: facts made by other code are other facts, even
    under the same version number (a development checkout, a patched install)."""
    import hashlib  # here and in FactsCache, not at the top: see CacheFolder

    digest = hashlib.sha1()
    for source in sorted(Path(__file__).parent.glob("*.py")) + [Path(__file__).parent.parent / "model.py"]:
        digest.update(source.read_bytes())
    return digest.hexdigest()


def wheel_native_folders() -> list[str]:
    """The libclang wheel's ``native/`` folders (libclang.so, clang's resource headers),
    found without importing the bindings, which a start that parses nothing need not load."""
    from importlib.util import find_spec

    spec = find_spec("clang")
    return [os.path.join(p, "native") for p in spec.submodule_search_locations or []] if spec else []


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


Entry = TypeVar("Entry")


class CacheFolder:
    """The cache folder's entries, each ``<key>.json`` in the sub-folder named by the
    key's first two digits, read and written never through a symlink, bounded in size.
    The facts cache keeps its entries here, and so does the findings memo (sclint.memo),
    whose warm runs import neither hashlib nor the OpenSSL it loads: the facts cache
    imports it where it hashes."""

    def __init__(self, folder: Path, limit: int = DEFAULT_LIMIT):
        self.folder = Path(folder)
        self.limit = limit
        self._marked = False
        #: (entry, why) of each entry found unusable in this run: a sentence for a person.
        self.rejected: list[tuple[str, str]] = []

    def load(self, key: str, decode: Callable[[bytes], Entry | None]) -> Entry | None:
        """What ``decode`` makes of the entry ``key``: None when there is none or when
        ``decode`` finds it out of date; a FactsDataError from ``decode``, or an entry that
        is a symlink or no regular file, is a miss too, noted in ``rejected``.  An entry
        used is marked recently used, so that eviction takes it last."""
        name = f"{key}.json"
        try:
            with self._subfolder(key[:2]) as sub:
                fd = os.open(name, _READ, dir_fd=sub)
                try:
                    value = decode(self._read_entry(fd))
                    if value is not None:
                        os.utime(fd)  # recently used: evicted last
                finally:
                    os.close(fd)
        except FileNotFoundError:
            return None
        except OSError as err:  # a symlink: ELOOP for an entry, ENOTDIR for a sub-folder
            self._reject(name, f"cannot be read: a symlink or no regular file ({err.strerror or err})")
            return None
        except FactsDataError as err:
            self._reject(name, str(err))
            return None
        return value

    def store(self, key: str, text: bytes) -> None:
        """Write the entry ``key`` whole or not at all; a read-only or full disk, or a
        planted symlink, costs the next run's speed, never a result."""
        self._write(f"{key}.json", key, lambda fd: _write_all(fd, text))

    def store_file(self, key: str, suffix: str, source: str) -> bool:
        """Copy the file ``source`` in beside the entry ``key``, as ``<key><suffix>``,
        whole or not at all; whether it was."""

        def copy(fd: int) -> None:
            with open(source, "rb") as f:
                for block in iter(lambda: f.read(1 << 20), b""):
                    _write_all(fd, block)

        return self._write(f"{key}{suffix}", key, copy)

    def _write(self, name: str, key: str, write: Callable[[int], None]) -> bool:
        # named before it exists (not mkstemp), so that an interrupt at any point knows what to remove
        tmp = f".{os.urandom(6).hex()}.tmp"
        try:
            with self._subfolder(key[:2], create=True) as sub:
                try:
                    fd = os.open(tmp, _CREATE, 0o644, dir_fd=sub)
                    try:
                        write(fd)
                    finally:
                        os.close(fd)
                    os.replace(tmp, name, src_dir_fd=sub, dst_dir_fd=sub)  # replaces a symlink, never follows it
                except BaseException:  # interrupted too: no half-written entry left behind
                    with contextlib.suppress(OSError):
                        os.unlink(tmp, dir_fd=sub)
                    raise
        except OSError:
            return False
        return True

    def copy_out(self, key: str, suffix: str, target: str, size: int, sha256: str, limit: int) -> bool:
        """Copy the file ``<key><suffix>`` beside the entry ``key`` to ``target`` (a new
        file in a folder of this run's own) when it has ``size`` bytes (at most ``limit``)
        whose SHA-256 is ``sha256``; else, or when it is a symlink or no regular file, a
        miss noted in ``rejected``, and no ``target``.  Checked as copied: what is checked
        is what is used, whatever happens to the entry meanwhile."""
        import hashlib

        name = f"{key}{suffix}"
        digest, copied = hashlib.sha256(), 0
        try:
            with self._subfolder(key[:2]) as sub:
                fd = os.open(name, _READ, dir_fd=sub)
                try:
                    info = os.fstat(fd)
                    if not S_ISREG(info.st_mode) or info.st_size != size or size > limit:
                        return self._missed(name, f"not the file its entry names ({info.st_size:,} bytes)", target)
                    with open(target, "xb") as out, open(fd, "rb", closefd=False) as f:
                        for block in iter(lambda: f.read(1 << 20), b""):
                            copied += len(block)
                            if copied > size:
                                break
                            digest.update(block)
                            out.write(block)
                    os.utime(fd)  # recently used: evicted last
                finally:
                    os.close(fd)
        except FileNotFoundError:
            return self._missed(name, "", target)
        except OSError as err:
            return self._missed(name, f"cannot be read: a symlink or no regular file ({err.strerror or err})", target)
        if copied != size or digest.hexdigest() != sha256:
            return self._missed(name, "its bytes are not those its entry names: corrupt or replaced", target)
        return True

    def _missed(self, name: str, why: str, target: str) -> bool:
        with contextlib.suppress(OSError):
            os.unlink(target)
        if why:
            self._reject(name, why)
        return False

    def _reject(self, name: str, why: str) -> None:
        self.rejected.append((str(self.folder / name[:2] / name), why))

    def _read_entry(self, fd: int) -> bytes:
        stat = os.fstat(fd)
        if not S_ISREG(stat.st_mode):
            raise FactsDataError("not a regular file")
        if stat.st_size > MAX_ENTRY_BYTES:
            raise FactsDataError(f"{stat.st_size:,} bytes, more than an entry can be")
        with open(fd, "rb", closefd=False) as f:
            return f.read(MAX_ENTRY_BYTES + 1)

    @contextlib.contextmanager
    def _subfolder(self, name: str, create: bool = False) -> Iterator[int]:
        """A descriptor of the folder's sub-folder ``name``; OSError (ELOOP, ENOTDIR) when
        the folder or that sub-folder is a symlink or no folder."""
        if create:
            self._create_folder()
        top = os.open(self.folder, _DIRECTORY)
        try:
            if create:
                with contextlib.suppress(FileExistsError):
                    os.mkdir(name, dir_fd=top)
            sub = os.open(name, _DIRECTORY, dir_fd=top)
        finally:
            os.close(top)
        try:
            yield sub
        finally:
            os.close(sub)

    def _create_folder(self) -> None:
        """The folder, with its markers when it has none (once a run: it may predate them)."""
        if self._marked:
            return
        self.folder.mkdir(parents=True, exist_ok=True)
        top = os.open(self.folder, _DIRECTORY)
        try:
            for name, text in MARKERS.items():
                try:
                    fd = os.open(name, _CREATE, 0o644, dir_fd=top)
                except FileExistsError:  # ours, or planted: neither is written through
                    continue
                try:
                    _write_all(fd, text)
                finally:
                    os.close(fd)
        finally:
            os.close(top)
        self._marked = True

    def evict(self) -> None:
        """Remove least recently used entries until the folder is under its limit:
        precompiled headers first.  A header is some 15 to 35 MB and rebuilt by the next
        parse that wants it; an entry of facts is small and spares a whole parse, so many
        headers must never push the facts out.  A header goes with its entry, and an
        entry with its header, so that neither is left without the other."""
        groups: dict[tuple[str, str], list[tuple[int, int, str]]] = {}  # (folder, key) -> (mtime, size, name)
        try:
            with os.scandir(self.folder) as listing:
                folders = [
                    e.name for e in listing if SUBFOLDER_NAME.fullmatch(e.name) and e.is_dir(follow_symlinks=False)
                ]
            for folder in folders:
                with self._subfolder(folder) as sub, os.scandir(sub) as listing:
                    for entry in listing:
                        match = ENTRY_NAME.fullmatch(entry.name)
                        if match and match[1] == folder and entry.is_file(follow_symlinks=False):
                            stat = entry.stat(follow_symlinks=False)
                            key = entry.name.partition(".")[0]
                            groups.setdefault((folder, key), []).append((stat.st_mtime_ns, stat.st_size, entry.name))
        except OSError:
            return
        total = sum(size for files in groups.values() for _, size, _ in files)

        def order(group: tuple[tuple[str, str], list[tuple[int, int, str]]]) -> tuple[bool, int]:
            files = group[1]
            return not any(name.endswith(".pch") for _, _, name in files), max(mtime for mtime, _, _ in files)

        for (folder, _), files in sorted(groups.items(), key=order):
            if total <= self.limit:
                break
            for _, size, name in files:
                try:
                    with self._subfolder(folder) as sub:
                        os.unlink(name, dir_fd=sub)
                    total -= size
                except OSError:
                    pass


class FactsCache(CacheFolder):
    """``root``: the checkout the analysed tree is in (None: none).  A rooted cache keys
    and stores paths below it relative to it, so that ``sclint diff`` finds the entries of
    the working tree for the files a base revision's temporary checkout has unchanged."""

    def __init__(self, folder: Path, limit: int = DEFAULT_LIMIT, root: str | None = None):
        from sclint.analyzer.libclang import version

        super().__init__(folder, limit)
        self.root = os.path.abspath(root) if root else None
        self._salt = f"{__version__}\0{analyzer_digest()}\0{version()}".encode()
        self._digests: dict[tuple[str, int, int], str] = {}  # one hash per file per run
        self._checked: dict[tuple[str, int, int, str], bool] = {}  # one stat per file per run: TUs share headers

    # -- file stamps --------------------------------------------------------------------

    def _file_digest(self, path: str, stat: os.stat_result) -> str:
        key = (path, stat.st_size, stat.st_mtime_ns)
        digest = self._digests.get(key)
        if digest is None:
            import hashlib

            with open(path, "rb") as f:
                digest = hashlib.sha1(f.read()).hexdigest()
            self._digests[key] = digest
        return digest

    def stamp(self, path: str) -> FileStamp | None:
        try:
            stat = os.stat(path)
            if not S_ISREG(stat.st_mode):
                return None  # a FIFO or a device: reading it to hash it could block forever
            return FileStamp(path, stat.st_size, stat.st_mtime_ns, self._file_digest(path, stat))
        except OSError:
            return None

    def _matches(self, stamp: FileStamp) -> bool:
        try:
            stat = os.stat(stamp.path)
        except OSError:
            return False
        if not S_ISREG(stat.st_mode):
            return False  # an entry naming /dev/zero must not have sclint hash it forever
        if (stat.st_size, stat.st_mtime_ns) == (stamp.size, stamp.mtime_ns):
            return True
        try:
            return stat.st_size == stamp.size and self._file_digest(stamp.path, stat) == stamp.digest
        except OSError:
            return False

    def key(self, command: CompileCommand) -> str | None:
        source = self.stamp(command.file)
        if source is None:
            return None
        file, args = command.file, command.args
        if self.root:  # the path below the root and the flags naming it, wherever the root is
            file = relocate(file, self.root, ROOT_MARK)
            args = tuple(relocate_text(arg, self.root, ROOT_MARK) for arg in args)
        # surrogateescape: a file name or flag that is not UTF-8 is still its own bytes
        text = "\0".join((file, source.digest, *args)).encode("utf-8", "surrogateescape")
        import hashlib

        return hashlib.sha256(self._salt + b"\0" + text).hexdigest()

    # -- entries --------------------------------------------------------------------------

    def get(self, command: CompileCommand) -> TUFacts | None:
        key = self.key(command)
        return None if key is None else self.load(key, lambda text: self._facts_of(text, command))

    def _facts_of(self, text: bytes, command: CompileCommand) -> TUFacts | None:
        """The entry's facts when it is whole and every file it stamps is unchanged; None
        when one changed; FactsDataError when it is not an entry of this TU."""
        if len(text) > MAX_ENTRY_BYTES:
            raise FactsDataError("grew past the size an entry can be while it was read")
        data = factsdata.loads(text)
        if type(data) is not dict or data.keys() != {"format", "facts", "inputs"} or data["format"] != FORMAT:
            raise FactsDataError(f"not an entry of the {FORMAT} format")
        facts = factsdata.from_data(data["facts"])
        if self.root:
            facts = relocate(facts, ROOT_MARK, self.root)
        if facts.file != os.path.abspath(command.file):
            raise FactsDataError(f"holds the facts of {facts.file[:200]}, not of this translation unit")
        stamps = self._stamps(data["inputs"], facts)
        if all(map(self._checked.get, stamps)):  # each already found unchanged in this run
            return facts
        return facts if all(map(self.still_valid, stamps)) else None

    def _stamps(self, inputs: object, facts: TUFacts) -> list[tuple[str, int, int, str]]:
        """The entry's file stamps: of the TU's includes, then of the ``also`` files (those
        its facts name that it does not include: a header under another, symlinked name),
        as columns, so that a warm run's ~650 stamps a TU are checked in C (map, zip, set)."""
        if type(inputs) is not dict or inputs.keys() != _STAMP_COLUMNS.keys():
            raise FactsDataError(f"inputs: not an object of {', '.join(_STAMP_COLUMNS)}")
        try:
            also = factsdata.decode_paths(inputs["also"])
            if self.root:
                also = relocate(also, ROOT_MARK, self.root)
        except FactsDataError as err:
            raise err.inside("inputs.also") from None
        paths = facts.includes + also
        for name, kind in _STAMP_COLUMNS.items():
            column = inputs[name]
            if name != "also" and (type(column) is not list or len(column) != len(paths)):
                raise FactsDataError(f"inputs.{name}: not a list of one item per stamped file")
            if not set(map(type, column)) <= {kind}:
                raise FactsDataError(f"inputs.{name}: an item that is not {factsdata.json_name(kind)}")
        named = factsdata.files_named(facts)
        named.difference_update((facts.file, ""))
        if not named.issubset(paths) or not named.issuperset(also):
            stray = sorted(named.difference(paths)) or sorted(set(also) - named)
            raise FactsDataError(f"names a file it does not stamp, or stamps one it does not name: {stray[0][:200]}")
        return list(zip(paths, inputs["size"], inputs["mtime_ns"], inputs["sha1"], strict=True))

    def still_valid(self, stamp: tuple[str, int, int, str]) -> bool:
        valid = self._checked.get(stamp)
        if valid is None:
            valid = self._checked[stamp] = self._matches(FileStamp(*stamp))
        return valid

    def put(self, command: CompileCommand, facts: TUFacts) -> None:
        key = self.key(command)
        if key is None:
            return
        # every file the facts name, so that a reader can check they are the TU's own
        also = sorted(factsdata.files_named(facts) - {facts.file, ""} - set(facts.includes))
        stamps = [self.stamp(p) for p in [*facts.includes, *also]]
        if any(s is None for s in stamps):
            return  # an included file vanished meanwhile: nothing trustworthy to store
        _, sizes, mtimes, digests = zip(*stamps, strict=True) if stamps else ((),) * 4
        if self.root:  # stored below the stand-in root: any checkout of the tree reads them
            facts, also = relocate(facts, self.root, ROOT_MARK), relocate(also, self.root, ROOT_MARK)
        inputs = {"also": also, "size": sizes, "mtime_ns": mtimes, "sha1": digests}
        self.store(key, factsdata.dumps({"format": FORMAT, "facts": factsdata.to_data(facts), "inputs": inputs}))
