"""Positions: the model's (1-based line, byte column) against LSP's (0-based line,
UTF-16 character), and file URIs against paths."""

from __future__ import annotations

import os
import re
from pathlib import Path
from urllib.parse import unquote, urlparse

from lsprotocol import types

from sclint.model import Location

IDENTIFIER = re.compile(r"[A-Za-z_]\w*")


def path_of(uri: str) -> str | None:
    parsed = urlparse(uri)
    return os.path.abspath(unquote(parsed.path)) if parsed.scheme == "file" else None


def uri_of(path: str) -> str:
    return Path(os.path.abspath(path)).as_uri()


def line_of(text: str, number: int) -> str:
    """Line ``number`` (1-based) of ``text``, "" past its end."""
    lines = text.splitlines()
    return lines[number - 1] if 0 < number <= len(lines) else ""


def character_of(line: str, byte_column: int) -> tuple[int, int]:
    """(index in the str, LSP character) of a 1-based byte column of ``line``."""
    prefix = line.encode("utf-8")[: max(byte_column - 1, 0)].decode("utf-8", "ignore")
    return len(prefix), utf16_length(prefix)


def utf16_length(text: str) -> int:
    return len(text.encode("utf-16-le")) // 2


def index_of(line: str, character: int) -> int:
    """The str index of an LSP character (UTF-16 units) of ``line``."""
    units = 0
    for index, ch in enumerate(line):
        if units >= character:
            return index
        units += 2 if ord(ch) > 0xFFFF else 1
    return len(line)


def offset_of(text: str, location: Location) -> int:
    """The str index in ``text`` of a location."""
    lines = text.splitlines(keepends=True)
    before = sum(len(line) for line in lines[: location.line - 1])
    return before + character_of(line_of(text, location.line), location.column)[0]


def range_of(location: Location, text: str) -> types.Range:
    """From the location to the end of the name that starts there (the whole line when the
    column is unknown, the first line when the line is)."""
    if location.line < 1:
        return types.Range(types.Position(0, 0), types.Position(0, 0))
    line = line_of(text, location.line)
    if location.column < 1:
        return types.Range(types.Position(location.line - 1, 0), types.Position(location.line - 1, utf16_length(line)))
    index, start = character_of(line, location.column)
    name = IDENTIFIER.match(line, index)
    end = start + (utf16_length(name.group()) if name else 1)
    return types.Range(types.Position(location.line - 1, start), types.Position(location.line - 1, end))


def word_at(text: str, position: types.Position) -> tuple[str, int] | None:
    """The identifier at ``position`` and its 1-based byte column, or None."""
    line = line_of(text, position.line + 1)
    index = index_of(line, position.character)
    for match in IDENTIFIER.finditer(line):
        if match.start() <= index <= match.end():
            return match.group(), len(line[: match.start()].encode("utf-8")) + 1
    return None
