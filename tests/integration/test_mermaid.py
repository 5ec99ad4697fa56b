"""The Mermaid stateDiagram-v2: blocks, regions, what Mermaid cannot show, golden files."""

from __future__ import annotations

import pytest

from models import model_of
from paths import BOOST_EXAMPLES, FIXTURES
from sclint.findings import Subject
from sclint.model import Location
from sclint.reporters.diagram import UNREACHABLE
from sclint.reporters.mermaid import FRONT_MATTER, to_mermaid
from sclint.reporters.mermaid import text as label
from snapshot import assert_snapshot

CONSTRUCTS, DOCUMENT = FIXTURES / "constructs", FIXTURES / "document"


def test_composite_states_are_blocks_with_their_initial_state(in_root):
    text = to_mermaid(model_of(DOCUMENT / "traffic_light.cpp"), [])
    assert text.startswith(FRONT_MATTER + "stateDiagram-v2\n")
    block = text[text.index('state "running" as running {') : text.index("    }")]
    assert "[*] --> red" in block and "red --> green : evTimeout" in block
    assert "orange --> red : evTimeout (custom)" in block
    assert "stopped --> running : evStartStop" in text.split("    }")[1]


def test_orthogonal_regions_are_separated_by_dashes(in_root):
    text = to_mermaid(model_of(BOOST_EXAMPLES / "Keyboard"), [])
    block = text[text.index('state "Active" as Active {') :]
    assert block.count("\n        --\n") == 2
    assert block.count("[*] --> ") == 3


def test_history_is_said_in_a_comment_and_points_at_the_default(in_root):
    text = to_mermaid(model_of(CONSTRUCTS / "history_deep.cpp"), [])
    assert "%% Help --EvBack--> deep history of Editing (default Insert)" in text
    # Insert is inside Editing: the arrow meets Editing and its label names Insert
    assert "editor__Help --> editor__Editing : EvBack (H*) (to Insert)" in text


def test_labels_hold_no_character_mermaid_reads_as_syntax(in_root):
    text = to_mermaid(model_of(CONSTRUCTS / "in_state_reaction.cpp"), [])
    assert "counter__Counting : EvTick / in state#58; Counting#58;#58;tick" in text
    assert "#58;" not in "".join(line for line in text.splitlines() if line.lstrip().startswith("%%"))


def test_an_orthogonal_states_transitions_stand_in_their_region(in_root):
    text = to_mermaid(model_of(CONSTRUCTS / "orthogonal_regions.cpp"), [])
    first, second = text[: text.index("        --")], text[text.index("        --") :]
    assert "media__Paused --> media__Playing : EvPlayPause" in first
    assert "media__Loud --> media__Muted : EvMute" in second


def test_an_arrow_into_a_nested_state_meets_its_outermost_composite(in_root):
    text = to_mermaid(model_of(CONSTRUCTS / "transition_into_nested.cpp"), [])
    # one transition for the two reactions from Paused into Playback (issue 30, 3)
    assert "player__Paused --> player__Playback : EvPlay (to Playing)<br/>EvPause (to Stopped)" in text
    assert "player__Standby --> player__Powered : EvPower (to Stopped)" in text
    assert "player__Stopped" not in text[text.index('    }\n    state "Standby"') :]


LEAVING_A_NESTED_STATE = """
#include <boost/statechart/event.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
namespace leave {
struct EvOut : sc::event< EvOut > {};
struct EvBack : sc::event< EvBack > {};
struct Outer; struct Inner; struct Away;
struct Door : sc::state_machine< Door, Outer > {};
struct Outer : sc::simple_state< Outer, Door, Inner > {};
struct Inner : sc::simple_state< Inner, Outer > { typedef sc::transition< EvOut, Away > reactions; };
struct Away : sc::simple_state< Away, Door > { typedef sc::transition< EvBack, Outer > reactions; };
}
"""


def test_an_arrow_out_of_a_nested_state_leaves_from_its_outermost_composite(tmp_path):
    source = tmp_path / "door.cpp"
    source.write_text(LEAVING_A_NESTED_STATE, encoding="utf-8")
    text = to_mermaid(model_of(source), [])
    assert "    leave__Outer --> leave__Away : EvOut (from Inner)" in text
    assert "leave__Inner -->" not in text


def test_termination_goes_to_the_end_of_its_block(in_root):
    text = to_mermaid(model_of(CONSTRUCTS / "termination.cpp"), [])
    alive = text[text.index('state "Alive" as proc__Alive {') : text.index("    }")]
    assert "proc__Working --> [*] : EvExit" in alive
    assert "    proc__Alive --> [*] : EvKill" in text


def test_several_machines_are_each_a_block(in_root):
    text = to_mermaid(model_of(CONSTRUCTS / "namespaces.cpp"), [])
    assert 'state "printer::Printer" as printer__Printer {' in text
    assert 'state "scanner::Scanner" as scanner__Scanner {' in text
    assert "printer__Idle" in text and "scanner__Idle" in text  # same short names, distinct ids


def test_findings_become_classes_on_leaf_states(in_root):
    model = model_of(DOCUMENT / "motion_old.cpp")
    at = Location("fixtures/document/motion_old.cpp", 1, 1)
    close = Subject.of(next(s for s in model.states() if s.name == "close_to_target"))
    text = to_mermaid(model, [UNREACHABLE.finding("never entered", at, close)])
    assert "%% SC101: never entered" in text
    assert "class close_to_target unreachable" in text and "classDef unreachable" in text


def test_label_text_cannot_end_a_statement(in_root):
    assert label('a;b"c#') == "a#59;b#quot;c#35;"


SNAPSHOT_INPUTS = sorted(p for folder in (CONSTRUCTS, DOCUMENT) for p in folder.glob("*.cpp"))


@pytest.mark.parametrize("path", SNAPSHOT_INPUTS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_mermaid_snapshot(in_root, path):
    assert_snapshot(f"mermaid/{path.parent.name}/{path.stem}.mmd", to_mermaid(model_of(path), []))


def test_a_shadowed_reaction_says_so_on_its_transition(in_root):
    """Mermaid cannot grey out one transition: the label and a comment say it is never used."""
    text = to_mermaid(model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp"), [])
    # a leaf's self-transition is a bare loop, listed in the state (issue 30: Mermaid put
    # the loop's label over the state's other labels)
    assert (
        "duplicated__Idle : \u21ba EvGo (shadowed, SC201)" in text and "duplicated__Idle --> duplicated__Idle\n" in text
    )
    assert "duplicated__Idle --> duplicated__Moving : EvGo\n" in text
    assert "%% (shadowed, SC201): a reaction Boost never uses" in text
