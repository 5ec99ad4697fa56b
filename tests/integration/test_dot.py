"""The dot drawing: UML conventions, findings, links, quoting, and validity on every input."""

from __future__ import annotations

import re
import subprocess
import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

import pytest

from models import model_of
from paths import BOOST_EXAMPLES, FIXTURES
from renderers import Box, DotPicture, Point, drawn_inputs, drawn_path, render_dot
from sclint.findings import Finding, Subject
from sclint.model import Location, Machine, Model, Reaction, State
from sclint.render import render
from sclint.reporters.diagram import diagram
from sclint.reporters.dot import dot_id, to_dot
from sclint.rules import run_all
from snapshot import assert_snapshot

DOCUMENT = FIXTURES / "document"
CONSTRUCTS = FIXTURES / "constructs"


def drawing(path: Path, findings=()) -> str:
    return to_dot(model_of(path), list(findings))


def statement(text: str, node: str) -> str:
    """The node statement declaring ``node`` (its id quoted, followed by attributes)."""
    found = re.findall(rf'^\s*"{re.escape(node)}" \[.*\];$', text, re.M)
    assert len(found) == 1, f"{node} declared {len(found)} times"
    return found[0]


def cluster_body(text: str, cluster: str) -> str:
    """The statements between ``subgraph "cluster" {`` and its closing brace."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip() == f'subgraph "{cluster}" {{')
    indent = len(lines[start]) - len(lines[start].lstrip())
    end = next(i for i in range(start + 1, len(lines)) if lines[i] == " " * indent + "}")
    return "\n".join(lines[start + 1 : end])


def edges(text: str, tail: str, head: str) -> list[str]:
    return re.findall(rf'^\s*"{re.escape(tail)}" -> "{re.escape(head)}" \[.*\];$', text, re.M)


def test_composite_state_is_a_cluster_and_never_a_node(in_root):
    text = drawing(DOCUMENT / "traffic_light.cpp")
    running = dot_id("c:@S@running")
    assert f'subgraph "cluster.{running}" {{' in text
    assert not re.search(rf'^\s*"{re.escape(running)}" \[', text, re.M)
    # transitions to and from it are clipped at its border
    [entering] = edges(text, dot_id("c:@S@stopped"), f"{running}.initial0")
    assert f'lhead="cluster.{running}"' in entering
    [leaving] = edges(text, f"{running}.initial0", dot_id("c:@S@stopped"))
    assert f'ltail="cluster.{running}"' in leaving


def test_initial_states_are_double_outlined_and_bullets_point_at_them(in_root):
    text = drawing(DOCUMENT / "traffic_light.cpp")
    assert 'peripheries="2"' in statement(text, dot_id("c:@S@red"))
    assert "peripheries" not in statement(text, dot_id("c:@S@green"))
    bullet = statement(text, f"{dot_id('c:@S@running')}.initial0")
    assert 'shape="point"' in bullet
    assert len(edges(text, f"{dot_id('c:@S@running')}.initial0", dot_id("c:@S@red"))) == 1


def test_orthogonal_regions_are_dashed_sub_clusters_each_with_its_bullet(in_root):
    text = drawing(CONSTRUCTS / "orthogonal_regions.cpp")
    player = dot_id("c:@N@media@S@Player")
    for region, initial in enumerate(["Paused", "Loud"]):
        body = cluster_body(text, f"cluster.{player}.region{region}")
        assert body.lstrip().startswith('graph [label="", style="dashed"')
        assert f'"{player}.initial{region}"' in body
        assert f'"{dot_id("c:@N@media@S@" + initial)}" [' in body


def test_history_pseudo_states_sit_inside_their_composite(in_root):
    text = drawing(CONSTRUCTS / "history_full.cpp")
    tuner = dot_id("c:@N@radio@S@Tuner")
    body = cluster_body(text, f"cluster.{tuner}")
    assert 'label="H",' in statement(body, f"{tuner}.H")
    assert 'label="H*",' in statement(body, f"{tuner}.Hstar")
    [hang_up] = edges(text, dot_id("c:@N@radio@S@Call"), f"{tuner}.H")
    assert 'label="EvHangUp"' in hang_up
    [resume] = edges(text, dot_id("c:@N@radio@S@Call"), f"{tuner}.Hstar")
    assert 'label="EvResume"' in resume


def test_termination_ends_in_a_bullseye_of_the_terminating_states_container(in_root):
    text = drawing(CONSTRUCTS / "termination.cpp")
    alive, machine = dot_id("c:@N@proc@S@Alive"), dot_id("c:@N@proc@S@Process")
    assert 'peripheries="2"' in statement(cluster_body(text, f"cluster.{alive}"), f"{alive}.final")
    [exit_edge] = edges(text, dot_id("c:@N@proc@S@Working"), f"{alive}.final")
    assert 'label="EvExit"' in exit_edge
    [kill] = edges(text, f"{alive}.initial0", f"{machine}.final")
    assert f'ltail="cluster.{alive}"' in kill


def test_custom_reaction_is_one_dashed_edge_per_possible_target(in_root):
    text = drawing(CONSTRUCTS / "custom_reaction_results.cpp")
    ready = dot_id("c:@N@job@S@Ready")
    for head in (dot_id("c:@N@job@S@Running"), dot_id("c:@N@job@S@Suspended"), f"{dot_id('c:@N@job@S@Shell')}.final"):
        [edge] = edges(text, ready, head)
        assert 'style="dashed"' in edge and 'label="EvCommand"' in edge


def test_parallel_reactions_share_one_edge_listing_their_events(in_root):
    text = drawing(DOCUMENT / "motion_new.cpp")
    [edge] = edges(text, dot_id("c:@S@movement"), dot_id("c:@S@wait_and_try_again"))
    assert 'label="evObstacle\\nevObstacleSide\\nevObstacleBehind"' in edge
    assert edge.count(".cpp:") == 3  # the tooltip names each reaction's line


def test_deferrals_and_in_state_reactions_are_listed_in_the_label(in_root):
    camera = drawing(BOOST_EXAMPLES / "Camera")
    assert "EvShutterFull / defer" in statement(camera, dot_id("c:@S@Focusing"))
    counting = statement(drawing(CONSTRUCTS / "in_state_reaction.cpp"), dot_id("c:@N@counter@S@Counting"))
    assert "EvTick / in state: Counting::tick" in counting and "EvIgnore / in state" in counting


def test_findings_are_drawn_on_their_states(in_root):
    model = model_of(DOCUMENT / "traffic_light.cpp")
    at = Location("fixtures/document/traffic_light.cpp", 1, 1)
    findings = [
        Finding("SC101", "never entered", at, Subject("state", "c:@S@green", "green"), severity="warning"),
        Finding("SC102", "never left", at, Subject("state", "c:@S@orange", "orange"), severity="warning"),
        Finding("SC202", "no reactions", at, Subject("state", "c:@S@stopped", "stopped"), severity="note"),
    ]
    text = to_dot(model, findings)
    green = statement(text, dot_id("c:@S@green"))
    assert 'style="rounded,dashed"' in green and 'color="gray55"' in green and "SC101: never entered" in green
    orange = statement(text, dot_id("c:@S@orange"))
    assert 'style="rounded,filled"' in orange and "<I>dead end</I>" in orange
    assert 'color="red"' in statement(text, dot_id("c:@S@stopped"))
    assert 'color="red"' not in statement(text, dot_id("c:@S@red"))


def test_every_node_and_edge_links_to_its_source_line(in_root):
    text = drawing(DOCUMENT / "competition.cpp")
    statements = [line for line in text.splitlines() if re.match(r'^\s*"[^"]+"( -> "[^"]+")? \[', line)]
    assert len(statements) > 10
    for line in statements:
        if line.strip().startswith('"legend"'):
            continue
        assert re.search(r'href="fixtures/document/competition\.cpp#L\d+"', line), line
        assert re.search(r'tooltip="[^"]*fixtures/document/competition\.cpp:\d+', line), line


def test_links_are_relative_to_the_drawings_folder(in_root):
    text = to_dot(model_of(DOCUMENT / "traffic_light.cpp"), [], link_from="docs/img")
    assert 'href="../../fixtures/document/traffic_light.cpp#L28"' in text


def hand_made_model() -> Model:
    """Names no analysed C++ has: dot keywords, ``::``, ``<>`` and quotes."""
    at = Location("odd.cpp", 3, 1)
    machine = Machine("c:@S@graph", "ns::graph", "sync", at, initial=["c:@S@node"])
    node = State("c:@S@node", "ns::node", machine.usr, machine.usr, at, has_reactions_typedef=True)
    edge = State("c:@S@edge>#I", 'ns::edge<"1">', machine.usr, machine.usr, at, has_reactions_typedef=True)
    node.reactions = [Reaction(node.usr, "transition", "c:@S@subgraph", at, targets=(edge.usr,), action="ns::a<b>")]
    edge.reactions = [Reaction(edge.usr, "deferral", "c:@S@strict", at)]
    machine.states = {edge.usr: edge, node.usr: node}
    names = {machine.usr: machine.name, node.usr: node.name, edge.usr: edge.name}
    names |= {"c:@S@subgraph": "ns::subgraph", "c:@S@strict": "ns::strict&"}
    return Model(machines={machine.usr: machine}, names=names)


def test_dot_keywords_and_cxx_punctuation_are_quoted_and_escaped():
    text = to_dot(hand_made_model(), [])
    assert '"c_3A.S.node" -> "c_3A.S.edge_3E_23I"' in text
    assert "edge&lt;&quot;1&quot;&gt;" in text and "strict&amp; / defer" in text
    assert 'label="subgraph / a<b>"' in text
    done = subprocess.run(["dot", "-Tsvg"], input=text, capture_output=True, text=True)
    assert done.returncode == 0 and not done.stderr, done.stderr


def test_ids_are_distinct_for_distinct_usrs():
    assert dot_id("c:@S@A_B") != dot_id("c:@S@A@B")
    assert dot_id("c:@S@A.B") != dot_id("c:@S@A@B")


def test_output_is_deterministic(in_root):
    model = model_of(BOOST_EXAMPLES / "Keyboard")
    assert to_dot(model, []) == to_dot(model, [])


#: Drawings the real dot shows wrong today, each with its defect (strict: a fix fails the
#: test until its mark is removed).
GRAPHVIZ_DEFECTS: dict[str, str] = {}


def on_border(point: Point, box: Box, slack: float = 2.0) -> bool:
    """Whether the point lies on the box's outline."""
    edges = (point.x - box.left, box.right - point.x, point.y - box.top, box.bottom - point.y)
    return point.box(0).inside(box, slack) and min(abs(d) for d in edges) <= slack


def joined_at_detours(picture: DotPicture) -> list[tuple[Point, Point]]:
    """The edges, those whose line ends on no node but where another starts (at an invisible
    point, as an edge meeting a composite's frame from inside goes) counted as one."""
    nodes = [box for _, box, kind in picture.parts if kind == "node"]
    ends = []
    for start, tip in picture.edges:
        onward = [
            t for s, t in picture.edges if abs(s.x - tip.x) < 1 and abs(s.y - tip.y) < 1 and (s, t) != (start, tip)
        ]
        on_node = any(tip.box(0).inside(box, slack=2) for box in nodes)
        ends += [(start, t) for t in onward] if onward and not on_node else [(start, tip)]
    return ends


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=GRAPHVIZ_DEFECTS[n]))
        if n in GRAPHVIZ_DEFECTS
        else n
        for n in drawn_inputs()
    ],
)
def test_graphviz_draws_every_state_in_its_parent_and_every_transition(in_root, name):
    """Through the real dot: each state a node (a cluster when composite) inside its
    parent's cluster, each transition an arrow from its state to its target, and an
    arrow to a composite ending on its frame (not inside, on its initial bullet)."""
    model = model_of(drawn_path(name))
    text = to_dot(model, run_all(model))
    picture = render_dot(text)
    for machine in model.machines.values():
        usrs = {dot_id(usr): usr for usr in machine.states}
        for state in machine.states.values():
            # a state holding states is a cluster, also without an inner initial state (SC402)
            kind = "cluster" if state.is_composite or machine.children(state.usr) else "node"
            box = picture.box(dot_id(state.usr), kind)
            assert box is not None, f"{state.name} is not drawn as a {kind}"
            around = picture.box(dot_id(state.parent), "cluster")
            assert around and box.inside(around), f"{state.name} is drawn outside {model.name(state.parent)}"
        drawn = {
            (usrs.get(picture.at(start, usrs.keys())), usrs.get(picture.at(tip, usrs.keys())))
            for start, tip in joined_at_detours(picture)
        }
        #: edge id -> the composite whose frame its arrow is clipped at
        clipped = {ident: lhead for lhead, ident in re.findall(r'lhead="cluster\.([^"]+)", id="([^"]+)"', text)}
        for ident, (_, tip) in zip(picture.edge_ids, picture.edges, strict=True):
            if ident in clipped:
                frame = picture.box(clipped[ident], "cluster")
                assert on_border(tip, frame), f"{ident} ends at {tip}, inside its composite's frame {frame}"
        for edge in (e for d in diagram(model, []) for e in d.edges if e.target_composite):
            reaction = f"{dot_id(edge.source)}.reaction{edge.reaction.index}."
            assert any(i.startswith(reaction) and h == dot_id(edge.target) for i, h in clipped.items()), (
                f"the arrow of {reaction} does not end on the frame of {model.name(edge.target)}"
            )
        for reaction in machine.reactions():
            for target in (t for t in reaction.targets if t in machine.states):
                # a history transition points at the H of the default's parent
                head = machine.states[target].parent if reaction.history else target
                where = f"{reaction.kind}, line {reaction.location.line}"
                arrow = f"{model.name(reaction.state)} -> {model.name(head)}"
                assert (reaction.state, head) in drawn, f"no arrow {arrow} ({where})"


def test_graphviz_gives_each_part_its_own_id(in_root):
    """An id names one part of the picture (a page finds a state by it).  dot hands a
    cluster's id down to a cluster inside that names none, so a composite's outline and
    its regions name their own."""
    doubled = {}
    for name in drawn_inputs():
        model = model_of(drawn_path(name))
        ids = Counter(ident for ident, _, _ in render_dot(to_dot(model, run_all(model))).parts)
        doubled.update({f"{name}: {ident}": n for ident, n in ids.items() if n > 1})
    assert not doubled, f"ids given to more than one part: {sorted(doubled)}"


SNAPSHOT_INPUTS = sorted(
    [p for folder in (CONSTRUCTS, DOCUMENT) for p in folder.glob("*.cpp")]
    + [CONSTRUCTS / "custom_reaction_out_of_line"]
)


@pytest.mark.parametrize("path", SNAPSHOT_INPUTS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_dot_snapshot(in_root, path):
    """Without findings, so the golden files change only when the drawing does."""
    assert_snapshot(f"dot/{path.parent.name}/{path.stem}.dot", to_dot(model_of(path), []))


def test_a_shadowed_reaction_is_drawn_dashed_and_grey_and_the_legend_says_so(in_root):
    text = drawing(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp")
    idle, moving = dot_id("c:@N@duplicated@S@Idle"), dot_id("c:@N@duplicated@S@Moving")
    [shadowed] = edges(text, idle, idle)
    assert 'style="dashed", color="gray55", fontcolor="gray55"' in shadowed
    assert "shadowed (SC201): Boost never uses it" in shadowed
    [live] = edges(text, idle, moving)
    assert "style=" not in live and "color=" not in live
    assert "shadowed (SC201): Boost never uses it" in statement(text, "legend")


def test_transitions_between_a_composite_and_its_inner_states_meet_its_frame():
    """An inner state's transition to its own composite (Boost exits and re-enters it) and the
    composite's transition to an inner state: dot clips only at a cluster the other end is
    outside of, so both go out to a point beside the frame; the real dot draws them onto it."""
    at = Location("nested.cpp", 3, 1)
    machine = Machine("c:@S@M", "M", "sync", at, initial=["c:@S@Outer"])
    outer = State("c:@S@Outer", "Outer", machine.usr, machine.usr, at, initial=["c:@S@A"], has_reactions_typedef=True)
    a = State("c:@S@A", "A", machine.usr, outer.usr, at, has_reactions_typedef=True)
    b = State("c:@S@B", "B", machine.usr, outer.usr, at, has_reactions_typedef=True)
    a.reactions = [Reaction(a.usr, "transition", "c:@S@EvRestart", at, targets=(outer.usr,))]
    outer.reactions = [Reaction(outer.usr, "transition", "c:@S@EvSkip", at, targets=(b.usr,))]
    machine.states = {a.usr: a, b.usr: b, outer.usr: outer}
    names = {s.usr: s.name for s in (machine, outer, a, b)} | {"c:@S@EvRestart": "EvRestart", "c:@S@EvSkip": "EvSkip"}
    text = to_dot(Model(machines={machine.usr: machine}, names=names), [])
    picture = render_dot(text)  # no warning: every lhead and ltail is one dot can clip at
    frame = picture.box(dot_id(outer.usr), "cluster")
    ends = dict(zip(picture.edge_ids, picture.edges, strict=True))
    restart, skip = "c_3A.S.A.reaction0.c_3A.S.Outer.initial0", "c_3A.S.Outer.reaction0.c_3A.S.B"
    assert on_border(ends[restart][1], frame), "A --EvRestart--> Outer does not end on Outer's frame"
    assert on_border(ends[f"{skip}.out"][0], frame), "Outer --EvSkip--> B does not start on Outer's frame"
    assert picture.at(ends[skip][1], {dot_id(b.usr)}) == dot_id(b.usr)


def test_a_source_path_holding_markup_still_gives_a_valid_svg(tmp_path):
    """dot writes links into its SVG as given: the link is percent-quoted, so that the
    SVG stays well-formed XML whatever the path holds."""
    model = hand_made_model()
    state = model.machines["c:@S@graph"].states["c:@S@node"]
    state.location = Location('src/<a href="x">/odd.cpp', 3, 1)
    svg = render(to_dot(model, []), "svg").decode()
    assert 'href="src/%3Ca%20href%3D%22x%22%3E/odd.cpp#L3"' in svg
    ET.fromstring(svg)
