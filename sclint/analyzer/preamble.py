"""Whether skipping the preamble's function bodies pays for a translation unit: a
prediction from its text alone, made before it is parsed."""

from __future__ import annotations

import re

from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.includes import project_sources

#: A ``)`` then a ``{`` with no ``;`` between: a function body, give or take a false
#: alarm (which only costs the speed-up; the extractor still finds real misses).
_BODY = re.compile(rb"\)[^;{}()]*\{")
#: What makes clang instantiate Boost's function templates: a state class, a transit<>,
#: an explicit instantiation, starting a machine or feeding it an event.
_INSTANTIATES = re.compile(
    rb"\b(?:simple_state|state|transit)\s*<|\btemplate\s+(?:struct|class)\b|\b(?:process_event|initiate|post_event)\s*\("
)
#: Skipping the preamble's bodies spares their parse and every instantiation of them,
#: but builds and then reads back a precompiled preamble, which costs about as much as a
#: TU of a few states saves: bench/RESULTS.md has where it pays, TU by TU.
SKIPPING_PAYS_FROM = 20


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
