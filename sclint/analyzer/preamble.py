"""A translation unit's preamble, read from its text before it is parsed: the leading
directives a precompiled header (pch.py) can stand for."""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace

from sclint.analyzer.includes import SearchPath
from sclint.analyzer.request import unsaved_bytes
from sclint.model import Location

# A TU's preamble, here: the #includes of system and Boost headers and the #defines that
# its preprocessing meets first, through the project headers it includes (whose own
# leading directives count, inside their include guard), up to the first line of code,
# conditional or include the scan cannot place.  A precompiled header of the first N of
# them, with those N lines blanked in the TU's text as clang is given it (``blanked``),
# leaves the TU what it was: the same directives in the same order with the same macros
# defined, at the same lines and columns.  A project header's directives count only when
# it has an include guard or #pragma once: entered again, it is skipped either way.  Text
# is read as bytes (latin-1 maps each byte to one character), so that what is copied and
# blanked is exactly what clang reads.

#: The headers that declare a machine: they include nearly all of Boost.Statechart's
#: headers (bench/RESULTS.md), so TUs share a precompiled header from the first of them on.
MACHINE_HEADERS = ("boost/statechart/state_machine.hpp", "boost/statechart/asynchronous_state_machine.hpp")
STATECHART_HEADERS = "boost/statechart/"
#: clang's limit on nested #includes.
MAX_DEPTH = 200

_DIRECTIVE_LINE = re.compile(r"[ \t]*(?:#|%:)[ \t]*([A-Za-z_]\w*)[ \t]*(.*)", re.S)
_MACRO = re.compile(r"[A-Za-z_]\w*")
_NOT_A_NEWLINE = re.compile(rb"[^\r\n]")
#: Where a preamble ends (line 0: the file as a whole), and why there.
End = tuple[Location, str]


@dataclass(frozen=True)
class Directive:
    """One leading directive, where its file writes it."""

    text: str  # as written (latin-1): its line(s), continuations and comments kept
    file: str
    start: int  # its bytes in the file
    end: int
    header: str | None = None  # what an #include names ("boost/statechart/event.hpp"); None: no #include
    #: The include guard of a project header that this #define defines: the TU keeps it.
    guard: str | None = None


@dataclass(frozen=True)
class Preamble:
    """A TU's leading directives, and where and why they end (``-v`` says it)."""

    directives: tuple[Directive, ...]
    end: Location | None  # where they end (line 0: the file as a whole); None: at the TU's end
    ended: str  # why they end there
    texts: dict[str, bytes]  # the files they are in, as read

    def anchor(self) -> int | None:
        """The number of directives up to the first that includes a machine header (else a
        Boost.Statechart header): a shared precompiled header holds at least those."""
        found = self.first_including(MACHINE_HEADERS)
        return found if found is not None else self.first_including((STATECHART_HEADERS,))

    def first_including(self, names: tuple[str, ...]) -> int | None:
        """The number of directives up to the first that includes a header whose name
        holds one of ``names``; None: none does."""
        for number, directive in enumerate(self.directives, 1):
            if directive.header and any(name in directive.header for name in names):
                return number
        return None

    def source(self, count: int) -> bytes:
        """The text of a header that stands for the first ``count`` directives: a
        project header's guard is defined where the header defines it (after a check that
        nothing before defined it, which would have made the TU skip the header) and
        undefined at the end, where the TU, whose text keeps the guard, takes over."""
        lines, guards = [], []
        for directive in self.directives[:count]:
            if directive.guard:
                guards.append(directive.guard)
                why = f"sclint: the include guard {directive.guard} is defined before its header"
                lines += [f"#ifdef {directive.guard}", f"#error {why}", "#endif"]
            lines.append(directive.text)
        lines += [f"#undef {guard}" for guard in guards]
        return ("\n".join(lines) + "\n").encode("latin-1")

    def blanked(self, count: int) -> dict[str, bytes]:
        """The text of each file of the first ``count`` directives with those directives
        (but guards) made spaces, line ends kept: what clang parses after the header."""
        texts: dict[str, bytearray] = {}
        for directive in self.directives[:count]:
            if not directive.guard:
                text = texts.setdefault(directive.file, bytearray(self.texts[directive.file]))
                text[directive.start : directive.end] = _NOT_A_NEWLINE.sub(b" ", text[directive.start : directive.end])
        return {path: bytes(text) for path, text in texts.items()}


def logical_lines(text: str) -> Iterator[tuple[int, int, int, str, bool]]:
    """(first line number, start, end, its code without comments, whether a comment
    spans its start or end) of each logical line (continued lines joined) of ``text``:
    a directive copied elsewhere must not begin or end inside a comment."""
    number, at, in_comment = 0, 0, False
    while at < len(text):
        start, first = at, number + 1
        end = text.find("\n", at)
        while end != -1 and (text[end - 1 : end] == "\\" or text[end - 2 : end] == "\\\r"):
            number += 1
            end = text.find("\n", end + 1)
        end = len(text) if end == -1 else end
        number, at = number + 1, end + 1
        started_in_comment = in_comment
        joined = re.sub(r"\\\r?\n", "", text[start:end].removesuffix("\r"))
        code, in_comment = _without_comments(joined, in_comment)
        yield first, start, end, code, started_in_comment or in_comment


def _without_comments(line: str, in_comment: bool) -> tuple[str, bool]:
    """``line`` less its comments (each one space, as the preprocessor makes it), and
    whether a block comment is still open at its end."""
    out: list[str] = []
    at, quote = 0, ""
    while at < len(line):
        if in_comment:
            end = line.find("*/", at)
            if end == -1:
                return "".join(out), True
            out.append(" ")
            at, in_comment = end + 2, False
        elif quote:
            out.append(line[at : at + 2] if line[at] == "\\" else line[at])
            if line[at] == quote:
                quote = ""
            at += 2 if line[at] == "\\" else 1
        elif line.startswith("//", at):
            return "".join(out), False
        elif line.startswith("/*", at):
            in_comment, at = True, at + 2
        else:
            quote = line[at] if line[at] in "\"'" else ""
            out.append(line[at])
            at += 1
    return "".join(out), in_comment


class PreambleReader:
    """Reads the preambles of TUs that share include folders (``search``), looking
    headers up with ``find(name, folders) -> (path, folder)`` (the pre-filter's, which
    remembers what it found)."""

    def __init__(
        self,
        search: SearchPath,
        find: Callable[[str, list[str]], tuple[str, str] | None],
        unsaved: dict[str, str] | None = None,
    ):
        self.search, self.find, self.unsaved = search, find, unsaved or {}

    def is_project(self, path: str, folder: str) -> bool:
        """Whether a header found in ``folder`` is the project's: neither a system
        header nor below ``boost/`` of a folder that holds Boost.Statechart."""
        if folder in self.search.system:
            return False
        return not any(path.startswith(os.path.join(root, "boost") + os.sep) for root in self.search.boost_roots)

    def read(self, main: str) -> Preamble:
        scan = _Scan(self, main)
        end, ended = scan.walk(main, 0) or (None, "its whole text is directives")
        return Preamble(tuple(scan.directives), end, ended, scan.texts)


class _Scan:
    """One TU's preamble as it is read."""

    def __init__(self, reader: PreambleReader, main: str):
        self.reader, self.main = reader, main
        self.directives: list[Directive] = []
        self.texts: dict[str, bytes] = {}
        #: Project headers entered already, with the guard that skips them again (None: #pragma once).
        self.entered: dict[str, str | None] = {}
        self.undefined: set[str] = set()  # macros #undef'd since they were defined
        self.guarded: set[str] = set()  # project headers with an include guard or #pragma once

    def walk(self, path: str, depth: int) -> End | None:
        """Adds the leading directives of ``path``; None when its whole text is
        directives (the scan goes on in its includer), else where and why the preamble ends."""
        data = self.texts.get(path) or unsaved_bytes(self.reader.unsaved, path)
        try:
            if data is None:
                # not blocking: a named pipe or a device given as a source must not hang the run
                with open(os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC), "rb") as f:
                    if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
                        return Location(path, 0, 0), "not a regular file"
                    data = f.read()
        except OSError:
            return Location(path, 0, 0), "it cannot be read"
        self.texts[path] = data
        text = data.decode("latin-1")
        header = path != self.main
        guard = expected = None  # the include guard, once its #define is read; its #ifndef's macro before
        seen_any, closed = False, False
        for number, start, end, code, spanned in logical_lines(text):
            where = Location(path, number, 0)
            if not code.strip():
                continue
            if spanned:
                return where, "a comment that spans its line's start or end"
            if closed:
                return where, "text after its include guard's #endif"
            found = _DIRECTIVE_LINE.fullmatch(code)
            if found is None:
                return where, "its code begins"
            name, rest = found[1], found[2].strip()
            macro = _MACRO.match(rest)
            written = Directive(text[start:end], path, start, end)
            if expected:
                if name != "define" or macro is None or macro[0] != expected:
                    return where, f"a conditional (#ifndef {expected} is no include guard)"
                guard, expected = expected, None
                self.guarded.add(path)
                self.directives.append(replace(written, guard=guard))
            elif name == "ifndef" and header and not seen_any and macro and macro[0] == rest:
                expected = macro[0]
            elif name == "endif" and guard:
                closed = True
            elif name in ("define", "undef") and macro:
                (self.undefined.add if name == "undef" else self.undefined.discard)(macro[0])
                self.directives.append(written)
            elif name == "pragma" and rest.split() == ["once"]:
                if header:
                    self.entered.setdefault(path, None)
                    self.guarded.add(path)
            elif name == "include":
                why = self.include(written, rest, where, depth)
                if why:
                    return why
            else:
                return where, f"#{name} {rest}".rstrip()
            seen_any = True
        if expected or (guard and not closed):
            return Location(path, 0, 0), "an #ifndef with no #endif"
        if guard:
            self.entered[path] = guard
        return None

    def include(self, written: Directive, operand: str, where: Location, depth: int) -> End | None:
        if operand[:1] == "<" and ">" in operand:
            name, quoted = operand[1 : operand.index(">")], False
        elif operand[:1] == '"' and '"' in operand[1:]:
            name, quoted = operand[1 : operand.index('"', 1)], True
        else:
            return where, "an #include of a macro"
        reader = self.reader
        found = reader.find(name, reader.search.folders(quoted, os.path.dirname(written.file)))
        if found is None:
            return where, f"'{name}' is in none of its include folders"
        path, folder = found
        if not reader.is_project(path, folder):
            self.directives.append(replace(written, header=name))
            return None
        if path in self.entered:
            guard = self.entered[path]
            if guard is None or guard not in self.undefined:
                return None  # its guard (or #pragma once) skips it
        if depth + 1 >= MAX_DEPTH:
            return where, f"#includes nested {MAX_DEPTH} deep"
        before = len(self.directives)
        why = self.walk(path, depth + 1)
        if path not in self.guarded:
            # Its directives are blanked in the TU's text: included again, it would then do
            # nothing where the original did them again.  Only a guarded header is read.
            del self.directives[before:]
            return where, f"{name} has no include guard"
        return why
