"""Loading libclang from the libclang-ng wheel, and parsing one translation unit.

The wheel ships libclang.so and clang's resource headers (stddef.h, ...), so no system
LLVM is needed.  Its wrapper also adds its bundled libc++ headers with -isystem, which
breaks parsing against the libstdc++ that Debian's Boost is built for: we turn that off.
"""

from __future__ import annotations

from importlib import metadata

from clang import cindex

cindex.Config.libcxx_dir = None

#: CXTranslationUnit_KeepGoing (not exposed by cindex): a missing project header does
#: not stop the parse, so the rest of the file is still analysed.
KEEP_GOING = 0x200
PARSE_OPTIONS = KEEP_GOING
#: Skip the function bodies of the preamble (the #includes heading the main file):
#: SkipFunctionBodies | LimitSkipFunctionBodiesToPreamble, which needs the preamble
#: (PrecompiledPreamble | CreatePreambleOnFirstParse). Boost's bodies are then never
#: parsed nor instantiated; bench/RESULTS.md has what it saves.  The bodies of project
#: headers are skipped too, so the extractor says when it met one (and the TU is parsed
#: again in full): react() bodies and posted events live there.
SKIP_PREAMBLE_BODIES = 0x40 | 0x800 | 0x04 | 0x100

_index = None


def index() -> cindex.Index:
    """One Index per process (each worker of the pool makes its own)."""
    global _index
    if _index is None:
        _index = cindex.Index.create()
    return _index


def version() -> str:
    """The libclang wheel's version (part of the cache key: another clang, other facts)."""
    return metadata.version("libclang-ng")


def parse(path: str, args: list[str], skip_preamble_bodies: bool = False) -> cindex.TranslationUnit:
    options = PARSE_OPTIONS | (SKIP_PREAMBLE_BODIES if skip_preamble_bodies else 0)
    return index().parse(path, args, options=options)


#: The name of the empty file that ``parse_flags_alone`` parses.
FLAGS_PROBE = "sclint-flags-probe.cpp"


def parse_flags_alone(args: list[str]) -> cindex.TranslationUnit:
    """An empty file parsed with ``args``: what clang says of the flags themselves.
    A parse that builds a preamble drops those diagnostics (an unknown argument)."""
    return index().parse(FLAGS_PROBE, args, unsaved_files=[(FLAGS_PROBE, "")], options=PARSE_OPTIONS)
