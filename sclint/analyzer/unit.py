"""The facts of one translation unit: its parse and extraction, in a worker process."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from sclint.analyzer.compdb import CompileCommand, surely_known, unknown_flags
from sclint.analyzer.flags import ignored_flag_note, parse_arguments
from sclint.model import Diagnostic, Failure

if TYPE_CHECKING:
    from sclint.analyzer.facts import TUFacts
    from sclint.analyzer.pch import Use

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


@dataclass
class Parsed:
    """What a worker sends back of a TU: its facts (or Failure), and why it was parsed
    without the precompiled header it was given, if it was."""

    result: TUFacts | Failure
    rejected: str | None = None


def analyze_one(
    command: CompileCommand,
    boost_headers: str = "auto",
    unsaved: dict[str, str] | None = None,
    header: Use | None = None,
    rejected: Callable[[str], object] | None = None,
) -> TUFacts | Failure:
    """Facts of one translation unit, or a Failure; never raises.  ``boost_headers``:
    see ``boost_include_flags``; ``unsaved``: see ``Request.unsaved``; ``header``: a
    precompiled header of the TU's preamble (pch.py) to parse it with, and ``rejected``
    is told why, when the TU is parsed without it after all."""
    failure = unreadable(command, unsaved)
    if failure:
        return failure
    args = parse_arguments(command, boost_headers)
    try:
        # clang is asked of the flags only when some flag may be one it does not know
        flags = Flags(args) if surely_known(args) else Flags.asked(args)
        facts, why = extracted_with(header, command.file, flags.args, unsaved) if header else (None, "")
        if why and rejected:
            rejected(why)
        if facts is None:
            facts = extracted(command.file, flags.args, unsaved)
        return flags.finished(facts, dropped=False)
    except Exception as err:  # libclang reports a failed parse as a bare error
        return failed_parse(command.file, args, err)


def failed_parse(file: str, args: list[str], err: Exception) -> Failure:
    """What to say of a parse of ``file`` with ``args`` that libclang failed with ``err``."""
    refused = refused_flag(args)
    if refused is not None:
        return Failure(file, f"clang refuses the flag {refused} (the parse succeeds without it)")
    return Failure(file, f"clang could not parse it, and libclang gives no reason ({err})")


def unreadable(command: CompileCommand, unsaved: dict[str, str] | None) -> Failure | None:
    """Why the TU cannot be parsed at all, or None."""
    import stat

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
    return None


@dataclass
class Flags:
    """A TU's arguments for clang, less those clang said it does not know (when asked:
    ``asked``), with what it said of them."""

    args: list[str]
    diagnostics: list[Diagnostic] = field(default_factory=list)
    ignored: list[str] = field(default_factory=list)

    @classmethod
    def asked(cls, args: list[str]) -> Flags:
        from sclint.analyzer import libclang
        from sclint.analyzer.extract import Extractor

        diagnostics = Extractor(libclang.parse_flags_alone(args)).run().diagnostics
        ignored = unknown_flags([d.message for d in diagnostics], args)
        return cls([arg for arg in args if arg not in ignored], diagnostics, ignored)

    def finished(self, facts: TUFacts, dropped: bool) -> TUFacts:
        """The facts with sclint's notes: each flag left out, and a unit that names
        Boost.Statechart but gave nothing; with ``dropped`` (the parse built a preamble,
        which drops them), clang's other words on the flags too."""
        if dropped:
            kept = [d for d in self.diagnostics if not unknown_flags([d.message], self.ignored)]
            facts.diagnostics += [replace(d, file=facts.file) for d in kept]
        facts.diagnostics += [ignored_flag_note(facts.file, flag) for flag in self.ignored]
        if not facts.machines and not facts.states and mentions_statechart(facts):
            facts.diagnostics.append(Diagnostic(facts.file, 0, 0, "note", NOTHING_FOUND, True))
        return facts


def refused_flag(args: list[str]) -> str | None:
    """The flag without which clang takes the command line, when a parse failed:
    libclang then says only "Error parsing translation unit", for ``-std=c++99`` as for
    ``-std=c99`` on C++.  Each try parses an empty file (milliseconds), after a failure
    only."""
    from sclint.analyzer import libclang

    try:
        libclang.parse_flags_alone(args)
        return None  # the flags are not the cause
    except Exception:  # the same bare error
        pass
    for at, arg in enumerate(args):
        if arg.startswith("-") and arg != "-x":
            try:
                libclang.parse_flags_alone(args[:at] + args[at + 1 :])
            except Exception:  # not this one
                continue
            return arg
    return None


def extracted_with(use: Use, file: str, args: list[str], unsaved: dict[str, str] | None) -> tuple[TUFacts | None, str]:
    """(the facts of a parse with the precompiled header, ""), or (None, why not): the
    TU is then parsed without it.  The header's files join the TU's includes, and its
    warnings the TU's diagnostics, as a parse without it gives them."""
    from sclint.analyzer import libclang
    from sclint.analyzer.extract import Extractor

    header = use.header
    texts: dict[str, str | bytes] = {**(unsaved or {}), **use.texts}
    try:
        tu = libclang.parse(file, [*args, "-include-pch", header.path], unsaved=texts)
    except libclang.cindex.TranslationUnitLoadError:  # what a header clang cannot read makes of the parse
        return None, "clang did not take it (the parse with it failed)"
    for diagnostic in tu.diagnostics:
        if header.path in diagnostic.spelling or "precompiled header" in diagnostic.spelling:
            return None, f"clang did not take it ({diagnostic.spelling})"
    facts = Extractor(tu).run()
    facts.includes = sorted(header.includes.union(facts.includes))
    facts.diagnostics = header.diagnostics + facts.diagnostics
    return facts, ""


def extracted(file: str, args: list[str], unsaved: dict[str, str] | None) -> TUFacts:
    """The facts of one parse; the translation unit is freed before this returns."""
    from sclint.analyzer import libclang
    from sclint.analyzer.extract import Extractor

    return Extractor(libclang.parse(file, args, unsaved=unsaved)).run()
