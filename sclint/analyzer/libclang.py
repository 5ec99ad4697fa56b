"""Loading libclang from the libclang-ng wheel, and parsing one translation unit.

The wheel ships libclang.so and clang's resource headers (stddef.h, ...), so no system
LLVM is needed.  Its wrapper also adds its bundled libc++ headers with -isystem, which
breaks parsing against the libstdc++ that Debian's Boost is built for: we turn that off.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import sys
from collections.abc import Mapping

from clang import cindex

from sclint.model import Location

cindex.Config.libcxx_dir = None
_WHEEL_LIBRARY = os.path.join(cindex.Config.library_path or "", "libclang.so")
if cindex.Config.library_file is None and sys.platform.startswith("linux") and os.path.isfile(_WHEEL_LIBRARY):
    # the file the bindings would load, named for them: finding it, they import
    # platform, a cost to every start, to learn the system's name
    cindex.Config.library_file = _WHEEL_LIBRARY

#: CXTranslationUnit_KeepGoing (not exposed by cindex): a missing project header does
#: not stop the parse, so the rest of the file is still analysed.
KEEP_GOING = 0x200
PARSE_OPTIONS = KEEP_GOING
#: CXTranslationUnit_PrecompiledPreamble and CreatePreambleOnFirstParse: an open file's
#: unit (kept.py) precompiles its preamble as it is parsed, and its reparses reuse it.
PRECOMPILED_PREAMBLE = 0x04
PREAMBLE_ON_FIRST_PARSE = 0x100
#: A precompiled header of system and Boost headers (pch.py): ForSerialization, with
#: the function bodies, whose instantiation errors a TU's parse reports (bench/RESULTS.md
#: has what skipping them would save, and why it is not done).
PRECOMPILE_OPTIONS = KEEP_GOING | 0x10

_index = None


def index() -> cindex.Index:
    """One Index per process (each worker of the pool makes its own)."""
    global _index
    if _index is None:
        _index = cindex.Index.create()
    return _index


def version() -> str:
    """The library's version ("clang version 22.1.4") and a hash of its bindings' code
    (cindex.py), part of the cache key: another clang or other bindings may give other
    facts.  Asked of them, not of the wheel's metadata: importing importlib.metadata is
    slow, and a run would pay it before its first worker starts."""
    with open(cindex.__file__, "rb") as bindings:
        digest = hashlib.sha1(bindings.read()).hexdigest()[:16]
    return f"{cindex._CXString.from_result(_clang_version())}, bindings {digest}"


def parse(path: str, args: list[str], unsaved: Mapping[str, str | bytes] | None = None) -> cindex.TranslationUnit:
    """A parse in full: every function body, Boost's too, so that clang's errors in
    the instantiations of Boost's templates are reported (bench/RESULTS.md has what
    skipping the preamble's bodies saved, and why it is not done).  ``unsaved``: the
    text of files as an editor holds them (by absolute path), read by clang instead of
    the files on disk."""
    return index().parse(path, args, unsaved_files=list((unsaved or {}).items()), options=PARSE_OPTIONS)


#: The name of the empty file that ``parse_flags_alone`` parses.
FLAGS_PROBE = "sclint-flags-probe.cpp"


def parse_flags_alone(args: list[str]) -> cindex.TranslationUnit:
    """An empty file parsed with ``args``: what clang says of the flags themselves.
    A parse that builds a preamble drops those diagnostics (an unknown argument).

    clang's driver also prints its warnings about unknown warning options to stderr
    itself, whatever the index was told: they are all in the returned TU's
    diagnostics, so stderr is closed to it meanwhile, else every TU of a GCC build
    would print them between sclint's findings."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
        return index().parse(FLAGS_PROBE, args, unsaved_files=[(FLAGS_PROBE, "")], options=PARSE_OPTIONS)
    finally:
        os.dup2(saved, 2)
        os.close(saved)


# -- lean calls for the extractor's hot loops ----------------------------------------
# The walk asks the kind and the file of ~2,000 top-level cursors per TU to keep the
# project's few, and a TU lists ~1,000 #includes.  cindex guards every Cursor property
# with a second libclang call (is the cursor null?), answers ``location.file`` with
# four out-parameters and a File object, and ``get_includes()`` with a FileInclusion
# (two more locations) per #include.  These ask libclang for what is needed alone;
# the bindings never hand out a null cursor, so the guard has nothing to catch here.


def _prototype(name: str, restype, *argtypes):
    function = cindex.conf.lib._FuncPtr((name, cindex.conf.lib))
    function.restype, function.argtypes = restype, list(argtypes)
    return function


_file_address = _prototype(
    "clang_getInstantiationLocation",
    None,
    cindex.SourceLocation,
    ctypes.POINTER(ctypes.c_void_p),
    ctypes.c_void_p,
    ctypes.c_void_p,
    ctypes.c_void_p,
)
_file_name = _prototype("clang_getFileName", cindex._CXString, ctypes.c_void_p)
_clang_version = _prototype("clang_getClangVersion", cindex._CXString)
_file_contents = _prototype(
    "clang_getFileContents", ctypes.c_void_p, cindex.TranslationUnit, ctypes.c_void_p, ctypes.POINTER(ctypes.c_size_t)
)
_inclusions = _prototype(
    "clang_getInclusions",
    None,
    cindex.TranslationUnit,
    ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.py_object),
    ctypes.py_object,
)


def children(cursor: cindex.Cursor) -> list[cindex.Cursor]:
    """``cursor.get_children()``, unguarded."""
    found: list[cindex.Cursor] = []

    def visit(child, _parent, _data):
        child._tu = cursor._tu  # the TU must outlive its cursors
        found.append(child)
        return 1  # CXChildVisit_Continue

    cindex.conf.lib.clang_visitChildren(cursor, cindex.cursor_visit_callback(visit), None)
    return found


def kind_of(cursor: cindex.Cursor) -> cindex.CursorKind:
    """``cursor.kind``, unguarded."""
    return cindex.CursorKind.from_id(cursor._kind_id)


def location_of(cursor: cindex.Cursor) -> cindex.SourceLocation:
    """``cursor.location``, unguarded."""
    return cindex.conf.lib.clang_getCursorLocation(cursor)


def file_of(location: cindex.SourceLocation) -> int:
    """The file a location is in, as libclang's handle (stable within its TU); 0: none."""
    address = ctypes.c_void_p()
    _file_address(location, ctypes.byref(address), None, None, None)
    return address.value or 0


def file_name(handle: int) -> str:
    return cindex._CXString.from_result(_file_name(handle))


def file_text(tu: cindex.TranslationUnit, location: cindex.SourceLocation) -> bytes:
    """The text of the file a location is in, as clang read it (an editor's unsaved
    text too); b"" when it is in no file."""
    handle = file_of(location)
    size = ctypes.c_size_t()
    address = _file_contents(tu, handle, ctypes.byref(size)) if handle else None
    return ctypes.string_at(address, size.value) if address else b""


def included_files(tu: cindex.TranslationUnit) -> set[str]:
    """The names of the files the TU includes (not the main file), each once."""
    handles: set[int] = set()

    def visit(handle, _stack, depth, _data):
        if depth:
            handles.add(handle)

    _inclusions(tu, _inclusions.argtypes[1](visit), None)
    return {file_name(handle) for handle in handles}


def specialized_template(cursor: cindex.Cursor) -> cindex.Cursor | None:
    """The template a specialization (or a member of one) was made from; None: none.
    cindex wraps no method around this call, so the cursor's TU is attached here."""
    template = cindex.conf.lib.clang_getSpecializedCursorTemplate(cursor)
    if template == cindex.conf.lib.clang_getNullCursor():
        return None
    template._tu = cursor._tu  # the TU must outlive its cursors
    return template


def location(cursor: cindex.Cursor) -> Location:
    """Where a cursor is, as model data (absolute path; "" when in no file)."""
    loc = cursor.location
    return Location(os.path.abspath(loc.file.name) if loc.file else "", loc.line, loc.column)
