"""SC102's documentation says how to mark a state that is final by design; both ways it
names do what it says."""

from __future__ import annotations

import re

from sclint.cli import EXIT_CLEAN, EXIT_FINDINGS, main
from sclint.rules.dead_end_state import check as dead_end_state

MACHINE = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/in_state_reaction.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/termination.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
struct EvFault : sc::event< EvFault > {{}};
struct Working;
struct Robot : sc::state_machine< Robot, Working > {{}};
struct Failed;
struct Working : sc::simple_state< Working, Robot > {{
  typedef sc::transition< EvFault, Failed > reactions;
}};
{failed}
void run() {{
  Robot robot;
  robot.initiate();
  robot.process_event( EvFault() );
}}
"""


def documented_suppression() -> str:
    """The doc's code block that holds the suppression comment."""
    [block] = [b for b in re.findall(r"```cpp\n(.*?)```", dead_end_state.RULE.doc, re.S) if "NOSCLINT(SC102)" in b]
    return block


def check(tmp_path, capsys, failed: str) -> tuple[int, str]:
    source = tmp_path / "robot.cpp"
    source.write_text(MACHINE.format(failed=failed))
    code = main(["check", "--no-cache", str(source)])
    return code, capsys.readouterr().out


def test_a_state_with_no_way_out_is_a_dead_end(tmp_path, capsys):
    code, out = check(tmp_path, capsys, "struct Failed : sc::simple_state< Failed, Robot > {};")
    assert code == EXIT_FINDINGS
    assert re.search(r"robot.cpp:\d+:\d+: warning: .*\[SC102 dead-end-state\]", out)


def test_the_documented_comment_marks_it_final_by_design(tmp_path, capsys):
    code, out = check(tmp_path, capsys, documented_suppression())
    assert (code, out) == (EXIT_CLEAN, "")


def test_a_termination_is_a_way_out(tmp_path, capsys):
    failed = """struct EvDone : sc::event< EvDone > {};
struct Failed : sc::simple_state< Failed, Robot > { typedef sc::termination< EvDone > reactions; };
void finish( Robot & robot ) { robot.process_event( EvDone() ); }"""
    code, out = check(tmp_path, capsys, failed)
    assert (code, out) == (EXIT_CLEAN, "")
