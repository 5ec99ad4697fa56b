"""Diagrams read at a glance: measured on the picture the real renderer draws.

Every input the tests draw (the bundled machines, Boost's examples, the fixtures) as
Graphviz draws it, as Mermaid draws it (mermaid-cli's Mermaid: with dagre, as sclint
writes it, and with ELK, as ``--mermaid-layout elk`` asks, for the inputs of
renderers.drawn_with_elk) and as the HTML report shows it, laid out in Debian's chromium
(conftest.pictures): no edge label may overlap another label or a state, cross the
border of a composite, a region or the machine (or lie outside a frame that holds its
whole line), or lie farther than renderers.NEAR from the line it names.
"""

from __future__ import annotations

import re

import pytest

from renderers import (
    NEAR,
    PICTURES,
    Box,
    Geometry,
    Label,
    diagram_name,
    distance,
    drawn_inputs,
    drawn_with_elk,
    geometry,
    line_of,
    measured,
    overlap,
)
from sclint.reporters.dot import dot_id

#: (input, renderer) pairs drawn hard to read today, with what is wrong (strict: a fix
#: fails the test until its mark is removed).
DEFECTS: dict[tuple[str, str], str] = {}


@pytest.mark.parametrize(
    ("name", "renderer"),
    [
        pytest.param(*case, marks=pytest.mark.xfail(strict=True, reason=DEFECTS[case])) if case in DEFECTS else case
        for case in (
            (name, renderer)
            for name in drawn_inputs()
            for renderer in PICTURES
            if renderer != "mermaid-elk" or drawn_with_elk(name)
        )
    ],
)
def test_edge_labels_neither_overlap_nor_cross_frames_nor_stray(pictures, name, renderer):
    if renderer == "mermaid-elk":  # (the .mmd as written is checked by test_mermaid_render)
        error = pictures / f"{diagram_name(name)}.elk.error.txt"
        assert not error.exists(), error.read_text()
    found = measured(pictures / diagram_name(name), renderer)
    assert found.counts() == (0, 0, 0), "\n".join(found.overlaps + found.crossings + found.far)


def frame(drawing: Geometry, name: str) -> Box:
    [box] = [box for frame_name, box in drawing.frames if frame_name == name]
    return box


def label_of(drawing: Geometry, text: str) -> Label:
    [found] = [label for label in drawing.labels if label.text == text]
    return found


def near_its_line(drawing: Geometry, label: Label) -> bool:
    return min(distance(label.box, point) for point in line_of(drawing, label.edge)) <= NEAR


def test_an_arrow_into_a_composite_is_labelled_outside_it_by_its_line(pictures):
    """Issue 30, 1: dot placed the label of an edge clipped at a composite's frame beside
    the unclipped line, inside the composite by its initial bullet (the traffic light's
    evStartStop read as the label of the initial arrow)."""
    drawing = geometry(pictures / "document", "traffic_light.graphviz")
    running = frame(drawing, f"cluster.{dot_id('c:@S@running')}")
    labels = [label for label in drawing.labels if label.text == "evStartStop"]
    assert len(labels) == 2  # stopped -> running, running -> stopped
    for label in labels:
        assert not overlap(label.box, running), f"{label.text} lies on or in running's frame"
        assert near_its_line(drawing, label)


def test_a_label_stays_inside_the_frames_around_its_line(pictures):
    """Issue 30, 2: dot placed labels over the frames of composites and of the machine
    (motion_old's three-event label crossed two)."""
    drawing = geometry(pictures / "document", "motion_old.graphviz")
    labels = [label for label in drawing.labels if label.text == "evTrajectoryDone\nevMotionDoneAndClose\nevMoveStop"]
    assert len(labels) == 2  # from close_to_target and from movement
    for label in labels:
        for name in ("c:@S@MotionBase", "c:@S@FSMMotion"):
            assert label.box.inside(frame(drawing, f"cluster.{dot_id(name)}"))
    camera = geometry(pictures / "boost", "Camera.graphviz")
    label = label_of(camera, "EvInFocus / Shooting::DisplayFocused")
    assert label.box.inside(frame(camera, f"cluster.{dot_id('c:@S@Shooting')}"))


def test_mermaid_draws_parallel_reactions_as_one_labelled_transition(pictures):
    """Issue 30, 3: Mermaid drew one transition per event, their labels over each other
    ("evMoveStopMotionDoneAndClose"); and the note listing a composite's reactions landed
    outside the machine."""
    mmd = (pictures / "document" / "motion_old.mmd").read_text()
    assert mmd.count("close_to_target --> wait_for_command") == 1
    drawing = geometry(pictures / "document", "motion_old")
    line = min(other.box.bottom - other.box.top for other in drawing.labels)
    for label in (label for label in drawing.labels if label.text == "evTrajectoryDoneevMotionDoneAndCloseevMoveStop"):
        assert label.box.bottom - label.box.top >= 3 * line - 1, "not three lines"
    pairs = re.findall(r"^\s*(\S+ --> \S+)", mmd, re.M)
    assert len(pairs) == len(set(pairs)), "two transitions join the same states"
    [listed] = [box for node, box in drawing.nodes if "MotionBase_listed" in node]
    assert listed.inside(frame(drawing, "MotionBase"))


def test_a_composites_self_transition_loops_out_of_its_frame(pictures):
    """Issue 30, 5: StopWatch's Active --EvReset--> Active was a spike out of empty space
    beside the initial bullet; it leaves the frame, passes its label and comes back."""
    drawing = geometry(pictures / "boost", "StopWatch.graphviz")  # two programs, an Active each
    resets = [label for label in drawing.labels if label.text == "EvReset"]
    assert len(resets) == 2
    for label in resets:
        active = frame(drawing, f"cluster.{label.edge.split('.reaction')[0]}")
        assert not overlap(label.box, active) and near_its_line(drawing, label)
        line = line_of(drawing, label.edge)
        ends = [point for point in line if point.box(0).inside(active, slack=3)]
        assert ends and all(on_frame(point, active) for point in ends), "the loop does not start and end on the frame"


def on_frame(point, box: Box, slack: float = 3.0) -> bool:
    return (
        min(abs(point.x - box.left), abs(box.right - point.x), abs(point.y - box.top), abs(box.bottom - point.y))
        <= slack
    )
