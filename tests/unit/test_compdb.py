"""Compile databases: discovery as clang-tidy does it, and entries turned into parse flags."""

from __future__ import annotations

import json

import pytest

from sclint.analyzer import Request, plan
from sclint.analyzer.compdb import DatabaseError, command_from_entry, find_database, load_database


def test_entry_drops_compiler_output_and_source_and_resolves_paths():
    entry = {
        "directory": "/proj/build",
        "file": "../src/door.cpp",
        "arguments": [
            "/usr/bin/c++",
            "-I../include",
            "-isystem",
            "third",
            "-DX=1",
            "-MD",
            "-MF",
            "door.d",
            "-c",
            "../src/door.cpp",
            "-o",
            "door.o",
            "-std=c++20",
        ],
    }
    command = command_from_entry(entry)
    assert command.file == "/proj/src/door.cpp"
    assert command.args == ("-I/proj/include", "-isystem", "/proj/build/third", "-DX=1", "-std=c++20")


def test_entry_command_string_is_split_like_a_shell():
    entry = {"directory": "/p", "file": "a.cpp", "command": "g++ -DNAME='\"x y\"' -Iinc -oa.o -c a.cpp"}
    assert command_from_entry(entry).args == ('-DNAME="x y"', "-I/p/inc")


def test_glued_path_flags_are_split_at_the_longest_flag():
    entry = {"directory": "/p", "file": "a.cpp", "arguments": ["cc", "-isystemvendor", "-iquote", "q", "a.cpp"]}
    assert command_from_entry(entry).args == ("-isystem/p/vendor", "-iquote", "/p/q")


ENTRY = 'an object with "directory", "file", and "command" or "arguments"'


@pytest.mark.parametrize(
    "text, message",
    [
        ("{not json", "is not valid JSON: Expecting property name enclosed in double quotes at line 1, column 2"),
        ("", f"is empty: a compile database is a JSON list of entries, each {ENTRY}"),
        ("  \n", f"is empty: a compile database is a JSON list of entries, each {ENTRY}"),
        ("[]", "has no entries"),
        ('{"a": 1}', f"must hold a JSON list of entries, each {ENTRY}"),
        ("[1, 2, 3]", f": entry 1 is 1, not {ENTRY}"),
        (
            '[{"directory": "/", "file": "a.cpp", "command": "c++ a.cpp"}, "a.cpp"]',
            f': entry 2 is "a.cpp", not {ENTRY}',
        ),
        ('[{"directory": "/", "command": "c++ a.cpp"}]', f': entry 1 has no "file" (each entry is {ENTRY})'),
        ('[{"file": "a.cpp", "command": "c++ a.cpp"}]', f': entry 1 has no "directory" (each entry is {ENTRY})'),
        ('[{"directory": "/", "file": 7, "command": "c++"}]', ': entry 1 has a "file" that is not a string: 7'),
        (
            '[{"directory": "/", "file": "a.cpp"}]',
            ': entry 1 has neither "command" nor "arguments": nothing says how the file is compiled',
        ),
        (
            '[{"directory": "/", "file": "a.cpp", "command": "c++ \'a.cpp"}]',
            ': entry 1 has a "command" that cannot be split into arguments (no closing quotation)',
        ),
        (
            '[{"directory": "/", "file": "a.cpp", "arguments": []}]',
            ': entry 1 has "arguments" that are not a non-empty list of strings',
        ),
    ],
)
def test_unusable_database_is_one_sentence_naming_the_entry(tmp_path, text, message):
    path = tmp_path / "compile_commands.json"
    path.write_text(text)
    with pytest.raises(DatabaseError) as raised:
        load_database(path)
    assert str(raised.value) == f"{path}{'' if message.startswith(':') else ' '}{message}"


def test_a_build_dir_that_does_not_exist_is_said_to_be_missing(tmp_path):
    with pytest.raises(DatabaseError) as raised:
        find_database(str(tmp_path / "nosuchdir"), [])
    assert str(raised.value) == (
        f"-p {tmp_path / 'nosuchdir'}: no such folder (-p names the build folder holding compile_commands.json)"
    )


def test_explicit_build_dir_without_database_is_an_error(tmp_path):
    with pytest.raises(DatabaseError, match="no compile_commands.json"):
        find_database(str(tmp_path), [])


@pytest.mark.parametrize("folder", ["", "build", "out", "cmake-build-debug"])
def test_database_found_below_the_current_directory(tmp_path, monkeypatch, folder):
    (tmp_path / folder).mkdir(exist_ok=True)
    (tmp_path / folder / "compile_commands.json").write_text("[]")
    monkeypatch.chdir(tmp_path)
    assert find_database(None, []) == tmp_path / folder / "compile_commands.json"


def test_database_found_in_a_parent_of_an_input(tmp_path, monkeypatch):
    (tmp_path / "proj" / "src" / "deep").mkdir(parents=True)
    (tmp_path / "proj" / "build").mkdir()
    (tmp_path / "proj" / "build" / "compile_commands.json").write_text("[]")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    found = find_database(None, [str(tmp_path / "proj" / "src" / "deep" / "a.cpp")])
    assert found == tmp_path / "proj" / "build" / "compile_commands.json"


def test_database_found_above_the_current_directory_without_inputs(tmp_path, monkeypatch):
    """``cd src && sclint check``: it said "no input" with ../build/compile_commands.json there."""
    (tmp_path / "src" / "deep").mkdir(parents=True)
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "compile_commands.json").write_text("[]")
    monkeypatch.chdir(tmp_path / "src" / "deep")
    assert find_database(None, []) == tmp_path / "build" / "compile_commands.json"


def test_an_input_s_database_comes_before_one_above_the_current_directory(tmp_path, monkeypatch):
    for folder in ("work/build", "work/here", "lib/build"):
        (tmp_path / folder).mkdir(parents=True)
    (tmp_path / "work" / "build" / "compile_commands.json").write_text("[]")
    (tmp_path / "lib" / "build" / "compile_commands.json").write_text("[]")
    monkeypatch.chdir(tmp_path / "work" / "here")
    found = find_database(None, [str(tmp_path / "lib" / "a.cpp")])
    assert found == tmp_path / "lib" / "build" / "compile_commands.json"


def write_database(folder, sources, flags=("-std=c++17",)):
    entries = [
        {"directory": str(folder), "file": name, "arguments": ["c++", *flags, "-c", name, "-o", name + ".o"]}
        for name in sources
    ]
    (folder / "compile_commands.json").write_text(json.dumps(entries))


def test_database_without_paths_plans_every_entry(tmp_path):
    write_database(tmp_path, ["a.cpp", "b.cpp"], flags=("-Iinclude",))
    commands = plan(Request(build_dir=str(tmp_path)))
    assert [c.file for c in commands] == [str(tmp_path / "a.cpp"), str(tmp_path / "b.cpp")]
    assert commands[0].args == (f"-I{tmp_path / 'include'}",)


def test_paths_use_their_database_entry_and_default_flags_otherwise(tmp_path):
    # with a database every entry is planned (b.cpp too); a header is left to the TUs that include it
    write_database(tmp_path, ["a.cpp", "b.cpp"], flags=("-DFROM_DB",))
    (tmp_path / "a.cpp").write_text("")
    (tmp_path / "c.cpp").write_text("")
    (tmp_path / "h.hpp").write_text("")
    request = Request(paths=[str(tmp_path / n) for n in ("a.cpp", "c.cpp", "h.hpp")], extra_args=["-DEXTRA"])
    args = {c.file.rsplit("/", 1)[1]: c.args for c in plan(request)}
    assert args == {
        "a.cpp": ("-DFROM_DB", "-DEXTRA"),
        "b.cpp": ("-DFROM_DB", "-DEXTRA"),
        "c.cpp": ("-x", "c++", "-std=c++17", "-DEXTRA"),
    }
