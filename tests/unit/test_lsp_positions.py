"""The language server's positions: the model's 1-based lines and byte columns against
LSP's 0-based lines and UTF-16 characters, on text with multi-byte and astral characters."""

from __future__ import annotations

from lsprotocol import types

from sclint.lsp.positions import character_of, index_of, offset_of, path_of, range_of, uri_of, word_at
from sclint.model import Location

#: "é" is 2 bytes in UTF-8 and 1 UTF-16 unit; "𝄞" 4 bytes and 2 units.
TEXT = "int a;\n/* é 𝄞 */ struct Idle {};\n"


def test_a_byte_column_after_wide_characters_is_their_utf16_length():
    line = TEXT.splitlines()[1]
    column = len(line[: line.index("Idle")].encode("utf-8")) + 1  # 1-based, in bytes
    assert character_of(line, column) == (line.index("Idle"), line.index("Idle") + 1)  # 𝄞 takes two units
    assert index_of(line, line.index("Idle") + 1) == line.index("Idle")


def test_a_range_covers_the_name_that_starts_at_the_location():
    line = TEXT.splitlines()[1]
    column = len(line[: line.index("Idle")].encode("utf-8")) + 1
    start = line.index("Idle") + 1
    assert range_of(Location("m.cpp", 2, column), TEXT) == types.Range(
        types.Position(1, start), types.Position(1, start + 4)
    )
    whole_line = range_of(Location("m.cpp", 2, 0), TEXT)  # no column: the whole line
    assert whole_line.end == types.Position(1, len(line) + 1)
    assert range_of(Location("m.cpp", 0, 0), TEXT).end == types.Position(0, 0)


def test_the_word_under_the_cursor_and_its_byte_column():
    line = TEXT.splitlines()[1]
    inside = types.Position(1, line.index("Idle") + 1 + 2)  # on the "l" of Idle, in UTF-16 units
    assert word_at(TEXT, inside) == ("Idle", len(line[: line.index("Idle")].encode("utf-8")) + 1)
    assert word_at(TEXT, types.Position(5, 0)) is None


def test_offsets_and_uris():
    line = TEXT.splitlines()[1]
    column = len(line[: line.index("Idle")].encode("utf-8")) + 1
    assert TEXT[offset_of(TEXT, Location("m.cpp", 2, column)) :].startswith("Idle {}")
    assert path_of(uri_of("/tmp/a b/m.cpp")) == "/tmp/a b/m.cpp"
    assert path_of("untitled:Untitled-1") is None
