"""The transition table and statistics (``sclint table``): counts checked against the
document's machines and Boost's examples, the four formats, and golden files."""

from __future__ import annotations

import csv
import io
import json

import pytest

from models import model_of
from paths import BOOST_EXAMPLES, FIXTURES
from sclint.cli import main
from sclint.findings import Subject
from sclint.model import Location
from sclint.reporters import names, table
from sclint.reporters.diagram import diagram
from sclint.rules import missing_reactions_typedef, unreachable_state, unused_event
from snapshot import assert_snapshot

DOCUMENT = FIXTURES / "document"
CONSTRUCTS = FIXTURES / "constructs"

#: (states, transitions, events reacted to) as the 2013 thesis and its digest (§3) state them.
DOCUMENT_COUNTS = {
    "traffic_light": (5, 5, 2),
    "motion_new": (5, 15, 8),
    "motion_old": (6, 23, 9),
    "async_motion": (5, 20, 5),
    "line_follower": (3, 3, 3),
}


def only_machine(report: dict) -> dict:
    (machine,) = report["machines"]
    return machine["statistics"]


@pytest.mark.parametrize("stem", sorted(DOCUMENT_COUNTS))
def test_document_machines_have_the_documents_counts(in_root, stem):
    stats = only_machine(table.statistics(model_of(DOCUMENT / f"{stem}.cpp"), []))
    assert (stats["states"], stats["transitions"], stats["events"]) == DOCUMENT_COUNTS[stem]


def test_traffic_light_counts_the_custom_reactions_target_as_a_transition(in_root):
    stats = only_machine(table.statistics(model_of(DOCUMENT / "traffic_light.cpp"), []))
    assert stats["transitions_by_kind"] == {"transition": 4, "custom": 1}
    assert (stats["leaf_states"], stats["composite_states"], stats["max_depth"]) == (4, 1, 2)
    assert stats["regions"] == 2  # the machine's and running's


def test_a_discarding_catch_all_is_no_transition_and_no_event(in_root):
    """motion_new's MotionBase logs and discards every event: a custom reaction without targets."""
    stats = only_machine(table.statistics(model_of(DOCUMENT / "motion_new.cpp"), []))
    assert stats["custom_reactions"] == 1
    assert stats["transitions_by_kind"] == {"transition": 15, "custom": 0}
    assert stats["events"] == 8


def test_two_machines_are_counted_apart_and_added_up(in_root):
    report = table.statistics(model_of(DOCUMENT / "two_machines.cpp"), [])
    assert [(m["name"], m["statistics"]["states"]) for m in report["machines"]] == [
        ("first::MyStateMachine", 3),
        ("second::MyStateMachine2", 3),
    ]
    assert report["total"]["states"] == 6
    assert report["total"]["transitions"] == sum(m["statistics"]["transitions"] for m in report["machines"])


@pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="libboost1.74-doc is not installed")
@pytest.mark.parametrize(
    "folder, expected",
    [
        # Camera: NotShooting{Idle, Configuring}, Shooting{Focusing, Focused, Storing}
        ("Camera", {"states": 7, "transitions": 6, "deferrals": 1, "regions": 3, "max_depth": 2}),
        # Keyboard: Active with three orthogonal regions of On/Off each
        ("Keyboard", {"states": 7, "transitions": 6, "regions": 4, "max_depth": 2}),
        ("StopWatch/StopWatch.cpp", {"states": 3, "transitions": 3, "regions": 2, "max_depth": 2}),
    ],
)
def test_boost_examples_counts(folder, expected):
    stats = only_machine(table.statistics(model_of(BOOST_EXAMPLES / folder), []))
    assert {key: stats[key] for key in expected} == expected


@pytest.mark.parametrize("stem, expected", [("history_shallow", 1), ("history_deep", 1), ("history_full", 2)])
def test_history_pseudo_states_are_distinct_composite_and_mode_pairs(in_root, stem, expected):
    stats = only_machine(table.statistics(model_of(CONSTRUCTS / f"{stem}.cpp"), []))
    assert stats["history_pseudo_states"] == expected


def test_deferrals_in_state_reactions_and_terminations_are_counted(in_root):
    model = model_of(CONSTRUCTS / "in_state_reaction.cpp", CONSTRUCTS / "termination.cpp", CONSTRUCTS / "deferral.cpp")
    total = table.statistics(model, [])["total"]
    kinds = [row.kind for row in table.rows(model)]
    assert total["in_state_reactions"] == kinds.count("in_state") > 0
    assert total["terminations"] == kinds.count("termination") > 0
    assert total["deferrals"] == kinds.count("deferral") > 0


def test_rows_show_state_paths_relative_to_the_machines_namespace(in_root):
    rows = table.rows(model_of(CONSTRUCTS / "history_full.cpp"))
    assert [(r.state, r.event, r.targets) for r in rows] == [
        ("Call", "EvHangUp", ("Tuner/FM (shallow history)",)),
        ("Call", "EvResume", ("Tuner/AM (deep history)",)),
        ("Tuner", "EvPhone", ("Call",)),
        ("Tuner/AM", "EvBand", ("Tuner/FM",)),
        ("Tuner/FM", "EvBand", ("Tuner/AM",)),
    ]
    assert {r.machine for r in rows} == {"radio::Radio"}


def test_custom_reaction_rows_list_their_targets_and_other_outcomes(in_root):
    rows = table.rows(model_of(CONSTRUCTS / "custom_reaction_results.cpp"))
    (custom,) = [r for r in rows if r.kind == "custom"]
    assert custom.targets == ("Shell/Running", "Shell/Suspended", "(defer)", "(discard)", "(forward)", "(terminate)")


def test_rows_carry_the_action_and_the_reactions_location(in_root):
    rows = table.rows(model_of(CONSTRUCTS / "transition_action.cpp"))
    refund = next(r for r in rows if r.event == "EvRefund")
    assert (refund.state, refund.action) == ("Selling/Paid", "Selling::refund")
    assert refund.cells()[-1] == "fixtures/constructs/transition_action.cpp:60"


def test_split_scope_keeps_template_arguments_whole():
    assert names.split_scope("a::b<c::d, e::f>::g") == ["a", "b<c::d, e::f>", "g"]
    assert names.split_scope("Machine") == ["Machine"]


def finding(rule_module, subject, line=1):
    return rule_module.check.RULE.finding("message", Location("x.cpp", line, 1), subject)


def state(model, name):
    return Subject.of(next(s for s in model.states() if s.name == name))


def test_findings_are_counted_by_severity_per_machine_and_in_total(in_root):
    model = model_of(DOCUMENT / "motion_old.cpp")
    findings = [
        finding(unreachable_state, state(model, "close_to_target")),  # a warning
        finding(missing_reactions_typedef, state(model, "lost")),  # a note
        finding(unused_event, Subject("event", "c:@S@evUnused", "evUnused")),  # about an event: in the total only
        finding(missing_reactions_typedef, state(model, "movement")),
    ]
    report = table.statistics(model, findings)
    assert only_machine(report)["findings"] == {"error": 0, "warning": 1, "note": 2}
    assert report["total"]["findings"] == {"error": 0, "warning": 2, "note": 2}


def test_events_defined_and_unused_are_project_wide(in_root):
    report = table.statistics(model_of(DOCUMENT / "motion_old.cpp"), [])
    assert "events_defined" not in only_machine(report)
    model = model_of(DOCUMENT / "motion_old.cpp")
    assert report["total"]["events_defined"] == len(model.events)
    assert report["total"]["events_unused"] == len(model.events) - report["total"]["events"]


@pytest.mark.parametrize("stem, timers", [("motion_old", True), ("async_motion", False)])
def test_text_columns_are_aligned(in_root, stem, timers):
    """Every line of the transition table is its cells padded to the ruler's widths (the
    timer column only where a state of the machine arms a timer)."""
    model = model_of(DOCUMENT / f"{stem}.cpp")
    heading, ruler, *lines = table.render(model, [], "text").split("\n\n")[0].splitlines()
    widths = [len(dashes) for dashes in ruler.split("  ")]
    assert len(widths) == len(table.HEADINGS) - (0 if timers else 1)
    assert len(lines) == len(table.rows(model))
    shown = [table.HEADINGS, *(r.cells() for r in table.rows(model))]
    if not timers:
        shown = [table.without(table.TIMER_COLUMN, cells) for cells in shown]
    for cells, line in zip(shown, [heading, *lines], strict=True):
        assert line == "  ".join(cell.ljust(width) for cell, width in zip(cells, widths, strict=True)).rstrip()


def test_markdown_escapes_what_would_break_the_table():
    heading, lines = ("A", "B"), [("x|y", "S<T>"), ("  indented", "a*b_c")]
    text = table.markdown_table(heading, lines)
    assert "| x\\|y | S&lt;T&gt; |" in text
    assert "| &nbsp;&nbsp;indented | a\\*b\\_c |" in text


def test_csv_reads_back_as_the_rows(in_root):
    model = model_of(DOCUMENT / "motion_old.cpp")
    read = list(csv.reader(io.StringIO(table.render(model, [], "csv"))))
    assert tuple(read[0]) == table.COLUMNS
    assert [tuple(line) for line in read[1:]] == [row.cells() for row in table.rows(model)]


def test_json_has_the_issues_shape(in_root):
    report = json.loads(table.render(model_of(DOCUMENT / "traffic_light.cpp"), [], "json"))
    assert set(report) == {"machines", "total"}
    (machine,) = report["machines"]
    assert machine["name"] == "synchronous"
    assert {"states", "transitions", "events"} <= set(machine["statistics"])
    assert machine["rows"][0] == {
        "state": "running",
        "event": "evStartStop",
        "timer": None,
        "kind": "transition",
        "shadowed": False,
        "targets": ["stopped"],
        "action": "",
        "location": "fixtures/document/traffic_light.cpp:35",
    }


def test_unknown_format_is_refused():
    with pytest.raises(ValueError, match="unknown table format"):
        table.render(model_of(DOCUMENT / "line_follower.cpp"), [], "html")


@pytest.mark.parametrize("stem", sorted(p.stem for p in DOCUMENT.glob("*.cpp")))
def test_text_snapshot_of_each_document_machine(in_root, stem):
    assert_snapshot(f"table/{stem}.txt", table.render(model_of(DOCUMENT / f"{stem}.cpp"), [], "text"))


@pytest.mark.parametrize("fmt, suffix", [("markdown", "md"), ("csv", "csv"), ("json", "json")])
def test_other_formats_snapshot(in_root, fmt, suffix):
    assert_snapshot(f"table/motion_old.{suffix}", table.render(model_of(DOCUMENT / "motion_old.cpp"), [], fmt))


def test_cli_writes_the_table_to_a_file(in_root, tmp_path):
    out = tmp_path / "table.json"
    assert main(["table", str(DOCUMENT / "line_follower.cpp"), "--format", "json", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["total"]["transitions"] == 3


def test_cli_prints_aligned_text_by_default(in_root, capsys):
    assert main(["table", str(DOCUMENT / "line_follower.cpp")]) == 0
    assert capsys.readouterr().out.startswith("Machine       State  Event")


def test_cli_refuses_an_unknown_format(in_root, capsys):
    assert main(["table", str(DOCUMENT / "line_follower.cpp"), "--format", "html"]) == 2
    assert "invalid choice" in capsys.readouterr().err


def test_rows_keep_list_order_within_a_state_and_mark_shadowed_reactions(in_root):
    """Boost tries a state's reactions in list order: the later EvGo (to Idle, first by
    name) is never used, and a reader must not take it for the live one."""
    model = model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp")
    rows = table.rows(model)
    assert [(r.state, r.event, r.targets, r.shadowed) for r in rows] == [
        ("Idle", "EvGo", ("Moving",), False),
        ("Idle", "EvGo", ("Idle",), True),
        ("Moving", "boost::statechart::event_base", ("Idle",), False),
        ("Moving", "EvStop", ("Idle",), True),
    ]
    assert rows[1].cells()[4] == "transition (shadowed, SC201)" and rows[0].cells()[4] == "transition"
    text = table.render(model, [], "text")
    assert text.index("Moving  ") < text.index("transition (shadowed, SC201)  Idle")
    assert [r["shadowed"] for r in json.loads(table.render(model, [], "json"))["machines"][0]["rows"]] == [
        False,
        True,
        False,
        True,
    ]


def test_a_custom_reactions_transit_keeps_its_action(in_root):
    """transit< Moving >( &Walker::note_start, go ) in react(): the action is the model's,
    the table's and the diagram label's."""
    model = model_of(CONSTRUCTS / "custom_reaction_action.cpp")
    (custom,) = [r for r in table.rows(model) if r.kind == "custom"]
    assert (custom.targets, custom.action) == (("Moving",), "Walker::note_start")
    (reaction,) = [r for r in model.reactions() if r.kind == "custom"]
    assert reaction.action == "logged::Walker::note_start"
    [edge] = [e for d in diagram(model, []) for e in d.edges if e.kind == "custom"]
    assert edge.label == "EvGo / Walker::note_start"
