"""The pre-filter (sclint/analyzer/prefilter.py) on tiny trees: what is followed, in which
folders, and what is doubt.  That it loses no fact on real code:
tests/integration/test_prefilter_no_loss.py."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from sclint.analyzer import Request, analyze
from sclint.analyzer.compdb import DEFAULT_FLAGS, CompileCommand
from sclint.analyzer.facts import EventFact, TUFacts
from sclint.analyzer.flags import boost_include_flags
from sclint.analyzer.prefilter import Prefilter, Screening
from sclint.model import Location

STATECHART_INCLUDE = "#include <boost/statechart/state_machine.hpp>\n"


def tree(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def verdict(root: Path, *flags: str, main: str = "main.cpp", prefilter: Prefilter | None = None):
    command = CompileCommand(str(root / main), str(root), (*DEFAULT_FLAGS, *flags))
    return (prefilter or Prefilter()).verdict(command)


# -- what is followed ------------------------------------------------------------------


def test_stl_only_unit_is_skipped(tmp_path):
    tree(tmp_path, {"main.cpp": '#include <vector>\n#include <map>\n#include "a.hpp"\n', "a.hpp": "#include <set>\n"})
    found = verdict(tmp_path)
    assert not found.parse and not found.doubt


def test_statechart_through_a_project_header_is_parsed(tmp_path):
    tree(tmp_path, {"main.cpp": '#include "a.hpp"\n', "a.hpp": '#include "b.hpp"\n', "b.hpp": STATECHART_INCLUDE})
    found = verdict(tmp_path)
    assert found.parse and not found.doubt and "b.hpp" in found.reason


def test_own_copy_of_the_templates_is_parsed(tmp_path):
    """A project that declares the templates itself, as sclint's boost_decls do."""
    tree(tmp_path, {"main.cpp": "namespace boost { namespace statechart { template< class > class event; } }\n"})
    assert verdict(tmp_path).parse


def test_quoted_include_looks_beside_the_includer_first(tmp_path):
    tree(
        tmp_path,
        {
            "main.cpp": '#include "sub/x.hpp"\n',
            "sub/x.hpp": '#include "y.hpp"\n',
            "sub/y.hpp": STATECHART_INCLUDE,  # beside x.hpp: the one the preprocessor reads
            "inc/y.hpp": "// harmless\n",
        },
    )
    assert verdict(tmp_path, "-I", str(tmp_path / "inc")).parse
    tree(tmp_path, {"sub/y.hpp": "// harmless\n", "inc/y.hpp": STATECHART_INCLUDE})
    assert not verdict(tmp_path, "-I", str(tmp_path / "inc")).parse  # the first match wins


def test_iquote_serves_quoted_includes_only(tmp_path):
    tree(tmp_path, {"main.cpp": '#include "h.hpp"\n', "q/h.hpp": STATECHART_INCLUDE})
    assert not verdict(tmp_path, "-iquote", str(tmp_path / "q")).doubt
    assert verdict(tmp_path, "-iquote", str(tmp_path / "q")).parse
    tree(tmp_path, {"main.cpp": "#include <h.hpp>\n"})
    found = verdict(tmp_path, "-iquote", str(tmp_path / "q"))
    assert found.parse and found.doubt and "none of its include folders" in found.reason


def test_isystem_headers_are_followed(tmp_path):
    """An installed library may use Boost.Statechart in its headers."""
    tree(tmp_path, {"main.cpp": "#include <lib/fsm.hpp>\n", "sys/lib/fsm.hpp": STATECHART_INCLUDE})
    assert verdict(tmp_path, "-isystem", str(tmp_path / "sys")).parse


def test_a_missing_header_is_doubt_in_the_project_not_in_a_system_header(tmp_path):
    tree(tmp_path, {"main.cpp": '#include "generated/version.h"\n'})
    found = verdict(tmp_path)
    assert found.parse and found.doubt and "'generated/version.h'" in found.reason
    tree(tmp_path, {"main.cpp": "#include <lib/a.hpp>\n", "sys/lib/a.hpp": "#include <platform/absent.h>\n"})
    assert not verdict(tmp_path, "-isystem", str(tmp_path / "sys")).parse


def test_computed_include_is_doubt_a_comment_is_not(tmp_path):
    tree(tmp_path, {"main.cpp": "#define HEADER <vector>\n#include HEADER\n"})
    found = verdict(tmp_path)
    assert found.doubt and "line 2" in found.reason
    tree(tmp_path, {"main.cpp": "/* each\n   #include's guard protects it */\n"})
    assert not verdict(tmp_path).parse


def test_continued_lines_and_digraphs_are_directives(tmp_path):
    tree(
        tmp_path,
        {
            "main.cpp": '#include \\\n  "a.hpp"\n%:include "b.hpp"\n',
            "a.hpp": "",
            "b.hpp": STATECHART_INCLUDE,
        },
    )
    assert verdict(tmp_path).parse
    tree(tmp_path, {"b.hpp": "", "a.hpp": STATECHART_INCLUDE})
    assert verdict(tmp_path).parse


def test_forced_includes_are_followed(tmp_path):
    tree(tmp_path, {"main.cpp": "int x;\n", "force.hpp": STATECHART_INCLUDE, "plain.hpp": "#include <vector>\n"})
    assert verdict(tmp_path, "-include", str(tmp_path / "force.hpp")).parse
    assert verdict(tmp_path, "-imacros", str(tmp_path / "force.hpp")).parse
    assert not verdict(tmp_path, "-include", str(tmp_path / "plain.hpp")).parse
    assert verdict(tmp_path, "-include", str(tmp_path / "absent.hpp")).doubt


@pytest.mark.parametrize(
    "flags",
    [
        ("-include-pch", "x.pch"),
        ("-fmodules",),
        ("@flags.rsp",),
        ("-Xclang", "-load"),
        ("-DBOOST_USER_CONFIG=<my_config.hpp>",),
        ("-DHEADER=<boost/statechart/event.hpp>",),
    ],
)
def test_flags_sclint_does_not_follow_are_doubt(tmp_path, flags):
    tree(tmp_path, {"main.cpp": "int x;\n"})
    assert verdict(tmp_path, *flags).parse


def test_unreadable_main_file_and_a_fifo_header_are_parsed(tmp_path):
    tree(tmp_path, {"ok.cpp": '#include "pipe.hpp"\n'})
    os.symlink(tmp_path / "absent.cpp", tmp_path / "main.cpp")
    found = verdict(tmp_path)
    assert found.parse and found.doubt and "cannot be read" in found.reason
    os.mkfifo(tmp_path / "pipe.hpp")  # never opened: it would block
    assert verdict(tmp_path, main="ok.cpp").doubt


def test_cycles_end_and_nesting_is_bounded(tmp_path):
    tree(tmp_path, {"main.cpp": '#include "a.hpp"\n', "a.hpp": '#include "b.hpp"\n', "b.hpp": '#include "a.hpp"\n'})
    assert not verdict(tmp_path).parse
    chain = {f"h{i}.hpp": f'#include "h{i + 1}.hpp"\n' for i in range(205)}
    tree(tmp_path, {"main.cpp": '#include "h0.hpp"\n', **chain, "h205.hpp": ""})
    found = verdict(tmp_path)
    assert found.doubt and "200 deep" in found.reason


def test_boost_headers_are_not_followed_below_a_folder_that_holds_statechart(tmp_path):
    """Boost's configuration headers include macros; they are not followed, unless the
    project sets one of Boost's configuration macros to a header."""
    root = tree(
        tmp_path / "fake",
        {
            "boost/statechart/state_machine.hpp": "",
            "boost/config.hpp": "#include BOOST_USER_CONFIG\n",
        },
    )
    tree(tmp_path, {"main.cpp": "#include <boost/config.hpp>\n"})
    assert not verdict(tmp_path, "-isystem", str(root)).parse
    tree(tmp_path, {"main.cpp": '#define BOOST_USER_CONFIG "mine.hpp"\n#include <boost/config.hpp>\n'})
    assert verdict(tmp_path, "-isystem", str(root)).doubt
    (root / "boost" / "statechart" / "state_machine.hpp").rename(root / "boost" / "statechart" / "state.hpp")
    # without Boost.Statechart's state_machine.hpp, as for clang's flags and the
    # extractor, it is a folder like any other
    tree(tmp_path, {"main.cpp": "#include <boost/config.hpp>\n"})
    assert verdict(tmp_path, "-isystem", str(root)).doubt


def test_the_bundled_headers_folder_counts(tmp_path):
    """With no Boost installed sclint adds its own headers' folder: Boost's headers there
    are Boost's (not followed), and without it the header would be doubt."""
    tree(tmp_path, {"main.cpp": "#include <boost/mpl/list.hpp>\n"})
    command = CompileCommand(str(tmp_path / "main.cpp"), str(tmp_path), DEFAULT_FLAGS)
    bundled = boost_include_flags(DEFAULT_FLAGS, "bundled")
    assert not Prefilter(compiler=[]).verdict(command, bundled).parse
    assert Prefilter(compiler=[]).verdict(command).doubt


def test_each_file_is_read_once_a_run(tmp_path, monkeypatch):
    tree(tmp_path, {"shared.hpp": "#include <vector>\n#include <string>\n"})
    for i in range(5):
        tree(tmp_path, {f"u{i}.cpp": '#include "shared.hpp"\n'})
    prefilter, reads = Prefilter(), []
    original = prefilter._read
    monkeypatch.setattr(prefilter, "_read", lambda text: reads.append(text) or original(text))
    for i in range(5):
        assert not verdict(tmp_path, main=f"u{i}.cpp", prefilter=prefilter).parse
    assert len(reads) == len(set(prefilter._scanned))  # every file once
    assert len(reads) > 5 + 10  # the five units, shared.hpp and the STL's headers


def test_a_unit_that_names_an_event_is_parsed_after_the_others(tmp_path):
    tree(
        tmp_path,
        {
            "machine.cpp": STATECHART_INCLUDE,
            "api.hpp": "struct EvGo;\nvoid send( const EvGo & );\n",
            "sender.cpp": '#include "api.hpp"\nvoid press( const EvGo & e ) { send( e ); }\n',
            "other.cpp": "#include <vector>\n",
            "paste.cpp": "#define EVENT( name ) Ev##name\n",
        },
    )
    names = ("machine.cpp", "sender.cpp", "other.cpp", "paste.cpp")
    commands = [CompileCommand(str(tmp_path / n), str(tmp_path), DEFAULT_FLAGS) for n in names]
    screening = Screening(commands, [0, 1, 2, 3])
    assert screening.to_parse == [0] and screening.skipped == [1, 2, 3]
    assert screening.also_to_parse([TUFacts(commands[0].file)]) == []  # no classes: nothing to name
    event = EventFact("c:@N@ns@S@EvGo", "ns::EvGo", Location(commands[0].file, 1, 1))
    machine = TUFacts(commands[0].file, events=[event])
    assert screening.also_to_parse([machine]) == [1, 3]
    assert screening.skipped == [2]
    assert "names 'EvGo'" in screening.doubts[1] and "##" in screening.doubts[3]


def test_a_broken_unit_that_names_no_statechart_is_skipped_not_reported(tmp_path):
    """It cannot hold a state, errors or not, so clang's errors in it are not sclint's
    to report (SC001 is about what the model may miss); -v counts it as skipped."""
    tree(tmp_path, {"broken.cpp": "struct Broken : {\n  int\n"})
    model = analyze(Request(paths=[str(tmp_path / "broken.cpp")]))
    assert len(model.skipped) == 1 and model.files == model.skipped
    assert (model.diagnostics, model.failures) == ([], [])
