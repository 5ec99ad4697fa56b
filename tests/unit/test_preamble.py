"""A TU's preamble, read from text (preamble.py), and the precompiled headers TUs share
(pch.plan_headers): on tiny trees, with no parse."""

from __future__ import annotations

from pathlib import Path

import pytest

from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import HeaderUse
from sclint.analyzer.pch import plan_headers
from sclint.analyzer.preamble import PreambleReader, logical_lines
from sclint.analyzer.prefilter import Prefilter
from sclint.analyzer.run import said_of
from sclint.model import Location


@pytest.fixture
def tree(tmp_path):
    """A folder of system headers and one holding a stand-in for Boost.Statechart."""
    system = tmp_path / "system"
    boost = tmp_path / "boost_root" / "boost" / "statechart"
    for header in ("state_machine.hpp", "event.hpp", "simple_state.hpp"):
        (boost / header).parent.mkdir(parents=True, exist_ok=True)
        (boost / header).write_text(f"// {header}\n")
    system.mkdir()
    (system / "sys.h").write_text("int sys;\n")
    (tmp_path / "src").mkdir()
    return tmp_path


def flags(tree: Path, *more: str) -> tuple[str, ...]:
    return ("-x", "c++", "-std=c++17", "-isystem", str(tree / "system"), "-isystem", str(tree / "boost_root"), *more)


def read(tree: Path, text: str, *more: str, headers: dict[str, str] | None = None):
    for name, body in (headers or {}).items():
        (tree / "src" / name).write_text(body)
    main = tree / "src" / "main.cpp"
    main.write_text(text)
    prefilter = Prefilter(compiler=[])
    search = prefilter.search_path(flags(tree, *more))
    return PreambleReader(search, prefilter.find).read(str(main)), main


def test_the_leading_includes_and_defines_until_the_code(tree):
    preamble, main = read(
        tree,
        "// a comment\n#include <boost/statechart/state_machine.hpp>\n#define LIMIT 30 // why\n"
        "#include <sys.h>\n\nstruct Machine;\n#include <boost/statechart/event.hpp>\n",
    )
    assert [d.text for d in preamble.directives] == [
        "#include <boost/statechart/state_machine.hpp>",
        "#define LIMIT 30 // why",
        "#include <sys.h>",
    ]
    assert [d.header for d in preamble.directives] == ["boost/statechart/state_machine.hpp", None, "sys.h"]
    assert (preamble.end, preamble.ended) == (Location(str(main), 6, 0), "its code begins")
    assert preamble.anchor() == 1
    assert preamble.source(2) == b"#include <boost/statechart/state_machine.hpp>\n#define LIMIT 30 // why\n"


@pytest.mark.parametrize(
    "line, why",
    [
        ("#ifdef DEBUG", "#ifdef DEBUG"),
        ("#include HEADER", "an #include of a macro"),
        ("#include <missing.hpp>", "'missing.hpp' is in none of its include folders"),
        ("#pragma pack(1)", "#pragma pack(1)"),
        ("#include <sys.h> /* a comment\n that goes on */", "a comment that spans its line's start or end"),
    ],
)
def test_the_preamble_ends_at_what_a_header_cannot_stand_for(tree, line, why):
    preamble, main = read(tree, f"#include <boost/statechart/event.hpp>\n{line}\n#include <sys.h>\n")
    assert len(preamble.directives) == 1
    assert (preamble.end, preamble.ended) == (Location(str(main), 2, 0), why)


def test_continued_lines_and_comments_are_copied_as_written(tree):
    preamble, _ = read(
        tree, "/* a\n   comment */ \n#define PAIR(a, b) \\\n  a, b\n#include <sys.h> // system\nint x;\n"
    )
    assert [d.text for d in preamble.directives] == ["#define PAIR(a, b) \\\n  a, b", "#include <sys.h> // system"]
    assert [line[0] for line in logical_lines("a\\\nb\n/* c\n */ d\n") if line[3].strip()] == [1, 4]


def test_project_headers_are_read_through_inside_their_include_guard(tree):
    headers = {
        "all.hpp": "#ifndef ALL_HPP\n#define ALL_HPP\n#include <boost/statechart/state_machine.hpp>\n"
        '#include "once.hpp"\n#endif // ALL_HPP\n',
        "once.hpp": "#pragma once\n#include <boost/statechart/event.hpp>\n",
        "machine.hpp": "#ifndef MACHINE_HPP\n#define MACHINE_HPP\n#include <sys.h>\nstruct Machine;\n#endif\n",
    }
    preamble, main = read(tree, '#include "all.hpp"\n#include "once.hpp"\n#include "machine.hpp"\n', headers=headers)
    texts = [d.text for d in preamble.directives]
    assert texts == [
        "#define ALL_HPP",
        "#include <boost/statechart/state_machine.hpp>",
        "#include <boost/statechart/event.hpp>",
        "#define MACHINE_HPP",
        "#include <sys.h>",
    ]
    assert [d.guard for d in preamble.directives] == ["ALL_HPP", None, None, "MACHINE_HPP", None]
    assert (preamble.end, preamble.ended) == (Location(str(tree / "src" / "machine.hpp"), 4, 0), "its code begins")
    source = preamble.source(5).decode()
    assert source.startswith("#ifdef ALL_HPP\n#error ")  # a guard defined before its header: the TU skips it
    assert source.endswith("#include <sys.h>\n#undef ALL_HPP\n#undef MACHINE_HPP\n")


def test_the_text_clang_parses_with_the_header_keeps_every_line_and_column(tree):
    headers = {"all.hpp": "#ifndef ALL_HPP\n#define ALL_HPP\n#include <boost/statechart/event.hpp>\n#endif\n"}
    text = '#include "all.hpp"\r\n#include <sys.h>  \\\n  // on\nstruct A {};\n'
    preamble, main = read(tree, text, headers=headers)
    blanked = preamble.blanked(len(preamble.directives))
    all_hpp = str(tree / "src" / "all.hpp")
    assert blanked[all_hpp] == b"#ifndef ALL_HPP\n#define ALL_HPP\n" + b" " * 37 + b"\n#endif\n"
    assert blanked[str(main)] == b'#include "all.hpp"\r\n' + b" " * 19 + b"\n" + b" " * 7 + b"\nstruct A {};\n"
    assert len(blanked[str(main)]) == len(text.encode())


def test_a_project_header_without_an_include_guard_ends_the_preamble_before_it(tree):
    headers = {"loose.hpp": "#include <sys.h>\n"}
    preamble, main = read(tree, '#include <boost/statechart/event.hpp>\n#include "loose.hpp"\n', headers=headers)
    assert [d.text for d in preamble.directives] == ["#include <boost/statechart/event.hpp>"]
    assert (preamble.end, preamble.ended) == (Location(str(main), 2, 0), "loose.hpp has no include guard")


def test_a_quoted_include_of_a_boost_header_is_kept_as_written(tree):
    preamble, _ = read(tree, '#include "boost/statechart/event.hpp"\nint x;\n')
    assert preamble.directives[0].header == "boost/statechart/event.hpp"
    assert preamble.directives[0].text == '#include "boost/statechart/event.hpp"'


# -- which TUs share a header --------------------------------------------------------


def command(tree: Path, name: str, text: str, *more: str) -> CompileCommand:
    path = tree / "src" / name
    path.write_text(text)
    return CompileCommand(str(path), str(path.parent), flags(tree, *more))


MACHINE = "#include <boost/statechart/state_machine.hpp>\n"
EVENT = "#include <boost/statechart/event.hpp>\n"


def test_tus_share_the_header_of_what_most_of_them_begin_with(tree):
    commands = [
        command(tree, "a.cpp", EVENT + MACHINE + "#include <sys.h>\nint a;\n"),
        command(tree, "b.cpp", EVENT + MACHINE + "#include <boost/statechart/simple_state.hpp>\nint b;\n"),
        command(tree, "c.cpp", EVENT + MACHINE + "#include <boost/statechart/simple_state.hpp>\nint c;\n"),
        command(tree, "d.cpp", "#define BOOST_MPL_LIMIT_LIST_SIZE 30\n" + MACHINE + "int d;\n"),
        command(tree, "e.cpp", EVENT + MACHINE + "int e;\n", "-std=c++20"),
        command(tree, "f.cpp", EVENT + MACHINE + "int f;\n", "-include", str(tree / "system" / "sys.h")),
        command(tree, "g.cpp", "#include <sys.h>\nint g;\n"),
        command(tree, "h.c", MACHINE + "int h;\n", "-x", "c"),
    ]
    plan = plan_headers(commands, list(range(len(commands))), Prefilter(compiler=[]), str(tree / "run"))
    a, b, c, d, e = (plan.uses.get(n) for n in range(5))
    assert a == b == c  # the two includes all three begin with, not the three that two do
    assert plan.headers[a].source == (EVENT + MACHINE).encode()
    assert list(plan.uses.values()).count(a) == 3
    assert len({a, d, e}) == 3  # a macro before the Boost includes, another -std: headers of their own
    assert plan.headers[d].source.startswith(b"#define BOOST_MPL_LIMIT_LIST_SIZE 30\n")
    assert plan.none == {
        5: HeaderUse("no precompiled header: its flags put text before its own (-include)"),
        6: HeaderUse(
            "no precompiled header: no Boost.Statechart header is among its leading #includes",
            Location(str(tree / "src" / "g.cpp"), 2, 0),
            "its code begins",
        ),
        7: HeaderUse("no precompiled header: it is not parsed as C++"),
    }
    assert plan.headers[a].label == "<boost/statechart/event.hpp> and 1 more #includes"
    assert plan.headers[a].file.startswith(str(tree / "run"))
    blanked = plan.texts[0][commands[0].file]
    assert blanked == b" " * (len(EVENT) - 1) + b"\n" + b" " * (len(MACHINE) - 1) + b"\n#include <sys.h>\nint a;\n"


def test_a_tu_parsed_apart_from_the_others_gets_the_header_they_share(tree):
    """A shard's TU, or the one TU of a run whose others' facts are cached: the whole
    plan's preambles choose its header, so it is the one a run of them all builds."""
    commands = [
        command(tree, "a.cpp", EVENT + MACHINE + "int a;\n"),
        command(tree, "b.cpp", EVENT + MACHINE + "int b;\n"),
        command(tree, "c.cpp", EVENT + MACHINE + "#include <sys.h>\nint c;\n"),
    ]
    together = plan_headers(commands, [0, 1, 2], Prefilter(compiler=[]), str(tree / "run"))
    apart = plan_headers(commands, [2], Prefilter(compiler=[]), str(tree / "run"), among=[0, 1, 2])
    alone = plan_headers(commands, [2], Prefilter(compiler=[]), str(tree / "run"))
    assert apart.uses == {2: together.uses[2]} and apart.headers[apart.uses[2]].source == (EVENT + MACHINE).encode()
    # alone, no other TU to share with: up to its machine header, what another file most often begins with
    assert alone.headers[alone.uses[2]].source == (EVENT + MACHINE).encode()
    no_cache = plan_headers(commands, [2], Prefilter(compiler=[]), str(tree / "run"), alone=False, among=[0, 1, 2])
    assert no_cache.uses == {} and "only 1 of the run's translation units begins" in no_cache.none[2].said


def test_v_names_where_the_leading_directives_end_as_the_run_shows_files():
    said = "no precompiled header: no Boost.Statechart header is among its leading #includes"
    shown = {"/p/a.cpp": "a.cpp"}.get
    assert said_of(HeaderUse(said, Location("/p/a.cpp", 3, 0), "its code begins"), shown) == (
        f"{said} (they end at a.cpp:3: its code begins)"
    )
    assert said_of(HeaderUse(said, Location("/p/a.cpp", 0, 0), "it cannot be read"), shown) == (
        f"{said} (they end at a.cpp: it cannot be read)"
    )
    assert said_of(HeaderUse(said, None, "its whole text is directives"), shown) == (
        f"{said} (its whole text is directives)"
    )
