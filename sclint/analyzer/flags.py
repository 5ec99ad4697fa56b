"""The flags sclint parses a translation unit with, beyond the build's: the bundled
Boost.Statechart declarations when no Boost is installed, and its own error policy."""

from __future__ import annotations

import os

from sclint.analyzer.compdb import ANALYSIS_FLAGS, CompileCommand, without_error_policy
from sclint.analyzer.includes import search_path, standard_folders
from sclint.model import Diagnostic

#: Declaration-only Boost.Statechart headers (boost_decls/README.md), parsed instead of
#: Boost's when the machine has none: the same model, and no template instantiation.
BUNDLED_BOOST = os.path.join(os.path.dirname(os.path.abspath(__file__)), "boost_decls")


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
    search = search_path(args, standard_folders)
    return () if any(root in search.angle for root in search.boost_roots) else bundled


def parse_arguments(command: CompileCommand, boost_headers: str = "auto") -> list[str]:
    """The arguments clang parses ``command`` with: the build's, less its error policy,
    then the bundled Boost's folder (when needed) and sclint's own policy, last."""
    return [*without_error_policy(command.args), *boost_include_flags(command.args, boost_headers), *ANALYSIS_FLAGS]


def ignored_flag_note(file: str, flag: str) -> Diagnostic:
    """What ``sclint check -v`` says of a flag left out of the parse of ``file``."""
    return Diagnostic(file, 0, 0, "note", f"ignored '{flag}', a flag this clang does not know", True)
