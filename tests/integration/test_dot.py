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
from renderers import Box, DotPicture, Point, drawn_inputs, drawn_model, render_dot
from sclint.findings import Subject
from sclint.graphviz import run_dot
from sclint.model import Location, Machine, Model, Reaction, State
from sclint.reporters.diagram import DEAD_END, NO_REACTIONS, UNREACHABLE, diagram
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


def arrows(text: str, tail: str, head: str) -> list[str]:
    """Each arrow from ``tail`` to ``head``: its label's node statement, then its edge on
    from the label to ``head`` (the edge from ``tail`` to the label is drawn alike)."""
    found = []
    for label in re.findall(rf'^\s*"{re.escape(tail)}" -> "([^"]+\.label)" \[', text, re.M):
        found += [f"{statement(text, label)}\n{onward}" for onward in edges(text, label, head)]
    return found


def test_composite_state_is_a_cluster_and_never_a_node(in_root):
    text = drawing(DOCUMENT / "traffic_light.cpp")
    running = dot_id("c:@S@running")
    assert f'subgraph "cluster.{running}" {{' in text
    assert not re.search(rf'^\s*"{re.escape(running)}" \[', text, re.M)
    # transitions to and from it are clipped at its border, through their label
    entering = f"{dot_id('c:@S@stopped')}.reaction0.{running}.initial0"
    assert f'lhead="cluster.{running}"' in edges(text, f"{entering}.label", f"{running}.initial0")[0]
    leaving = f"{running}.reaction0.{dot_id('c:@S@stopped')}"
    assert f'ltail="cluster.{running}"' in edges(text, f"{running}.initial0", f"{leaving}.label")[0]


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
    [hang_up] = arrows(text, dot_id("c:@N@radio@S@Call"), f"{tuner}.H")
    assert 'label="EvHangUp"' in hang_up
    [resume] = arrows(text, dot_id("c:@N@radio@S@Call"), f"{tuner}.Hstar")
    assert 'label="EvResume"' in resume


def test_termination_ends_in_a_bullseye_of_the_terminating_states_container(in_root):
    text = drawing(CONSTRUCTS / "termination.cpp")
    alive, machine = dot_id("c:@N@proc@S@Alive"), dot_id("c:@N@proc@S@Process")
    assert 'peripheries="2"' in statement(cluster_body(text, f"cluster.{alive}"), f"{alive}.final")
    [exit_edge] = arrows(text, dot_id("c:@N@proc@S@Working"), f"{alive}.final")
    assert 'label="EvExit"' in exit_edge
    [kill] = arrows(text, f"{alive}.initial0", f"{machine}.final")
    [to_label] = edges(text, f"{alive}.initial0", f"{alive}.reaction0.{machine}.final.label")
    assert f'ltail="cluster.{alive}"' in to_label and "EvKill" in kill


def test_custom_reaction_is_one_dashed_edge_per_possible_target(in_root):
    text = drawing(CONSTRUCTS / "custom_reaction_results.cpp")
    ready = dot_id("c:@N@job@S@Ready")
    for head in (dot_id("c:@N@job@S@Running"), dot_id("c:@N@job@S@Suspended"), f"{dot_id('c:@N@job@S@Shell')}.final"):
        [edge] = arrows(text, ready, head)
        assert 'style="dashed"' in edge and 'label="EvCommand"' in edge


def test_parallel_reactions_share_one_edge_listing_their_events(in_root):
    text = drawing(DOCUMENT / "motion_new.cpp")
    [edge] = arrows(text, dot_id("c:@S@movement"), dot_id("c:@S@wait_and_try_again"))
    assert 'label="evObstacle\\nevObstacleSide\\nevObstacleBehind"' in edge
    assert edge.splitlines()[0].count(".cpp:") == 3  # the label's tooltip names each reaction's line


def test_deferrals_and_in_state_reactions_are_listed_in_the_label(in_root):
    camera = drawing(BOOST_EXAMPLES / "Camera")
    assert "EvShutterFull / defer" in statement(camera, dot_id("c:@S@Focusing"))
    counting = statement(drawing(CONSTRUCTS / "in_state_reaction.cpp"), dot_id("c:@N@counter@S@Counting"))
    assert "EvTick / in state: Counting::tick" in counting and "EvIgnore / in state" in counting


def test_findings_are_drawn_on_their_states(in_root):
    model = model_of(DOCUMENT / "traffic_light.cpp")
    at = Location("fixtures/document/traffic_light.cpp", 1, 1)
    findings = [
        UNREACHABLE.finding("never entered", at, Subject("state", "c:@S@green", "green")),
        DEAD_END.finding("never left", at, Subject("state", "c:@S@orange", "orange")),
        NO_REACTIONS.finding("no reactions", at, Subject("state", "c:@S@stopped", "stopped")),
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
    assert '"c_3A.S.node.reaction0.c_3A.S.edge_3E_23I.label" -> "c_3A.S.edge_3E_23I"' in text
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


def joined_at_labels(picture: DotPicture) -> list[tuple[Point, Point]]:
    """The edges, an arrow's two (``ID.out`` to its label, ``ID`` on from it) counted as
    one, from where the first starts to where the second points."""
    ends = dict(zip(picture.edge_ids, picture.edges, strict=True))
    return [
        (ends[f"{ident}.out"][0], tip) if f"{ident}.out" in ends else (start, tip)
        for ident, (start, tip) in ends.items()
        if not ident.endswith(".out")
    ]


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=GRAPHVIZ_DEFECTS[n]))
        if n in GRAPHVIZ_DEFECTS
        else n
        for n in drawn_inputs()
    ],
)
def test_graphviz_draws_every_state_in_its_parent_and_every_transition(in_root, drawn_models, name):
    """Through the real dot: each state a node (a cluster when composite) inside its
    parent's cluster, each transition an arrow from its state to its target, and an
    arrow to a composite ending on its frame (not inside, on its initial bullet)."""
    model = drawn_model(name)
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
            for start, tip in joined_at_labels(picture)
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


def test_graphviz_gives_each_part_its_own_id(in_root, drawn_models):
    """An id names one part of the picture (a page finds a state by it).  dot hands a
    cluster's id down to a cluster inside that names none, so a composite's outline and
    its regions name their own."""
    doubled = {}
    for name in drawn_inputs():
        model = drawn_model(name)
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
    [shadowed] = arrows(text, idle, idle)
    assert 'fontcolor="gray55"' in shadowed and 'style="dashed", color="gray55"' in shadowed
    assert "shadowed (SC201): Boost never uses it" in shadowed
    [live] = arrows(text, idle, moving)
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
    svg = run_dot(to_dot(model, []), "svg").decode()
    assert 'href="src/%3Ca%20href%3D%22x%22%3E/odd.cpp#L3"' in svg
    ET.fromstring(svg)


@pytest.mark.parametrize(
    "name", [n for n in drawn_inputs() if "orthogonal" in n or "Keyboard" in n or "keyboard" in n or "region" in n]
)
def test_graphviz_draws_orthogonal_regions_in_source_order(in_root, name):
    """Issue 30, 4: dot drew Keyboard's regions ScrollLock | CapsLock | NumLock, the
    reverse of the source (Mermaid keeps it): region 0 is leftmost."""
    model = drawn_model(name)
    picture = render_dot(to_dot(model, []))
    checked = 0
    for drawing in diagram(model, []):
        for container, regions in drawing.regions.items():
            if len(regions) > 1:
                boxes = [picture.box(f"{dot_id(container)}.region{r.index}", "cluster") for r in regions]
                lefts = [box.left for box in boxes]
                assert lefts == sorted(lefts), f"regions of {drawing.display_of(container)} are drawn out of order"
                checked += 1
    assert checked


def with_state_beside(model: Model, machine_usr: str, name: str) -> Model:
    """A copy of the model with one more state, named ``name``, directly in the machine,
    joined to nothing: an edit far from the rest of the machine."""
    import copy

    from sclint.model import natural_key

    edited = copy.deepcopy(model)
    machine = edited.machines[machine_usr]
    added = State(f"c:@S@{name}", name, machine.usr, machine.usr, machine.location, has_reactions_typedef=True)
    states = [*machine.states.values(), added]
    machine.states = {s.usr: s for s in sorted(states, key=lambda s: natural_key(s.name))}
    edited.names[added.usr] = name
    return edited


def relative_order(picture: DotPicture, ids: list[str]) -> set[tuple[str, str, str]]:
    """Which of each two states is left of, and which above, the other."""
    centres = {}
    for ident in ids:
        box = picture.box(ident, "node") or picture.box(ident, "cluster")
        centres[ident] = ((box.left + box.right) / 2, (box.top + box.bottom) / 2)
    found = set()
    for a in ids:
        for b in ids:
            if centres[a][0] < centres[b][0] - 1:
                found.add((a, "left of", b))
            if centres[a][1] < centres[b][1] - 1:
                found.add((a, "above", b))
    return found


@pytest.mark.parametrize("name", ["document/motion_old.cpp", "document/competition.cpp", "boost:Camera"])
def test_an_unrelated_state_changes_neither_the_rest_of_the_text_nor_its_layout(in_root, name):
    """Same machine, same picture: a state added beside the others (joined to nothing)
    only adds lines to the dot and Mermaid text, and leaves every other state where it
    was relative to the others, so that a committed diagram's diff stays small."""
    from sclint.reporters.mermaid import to_mermaid

    model = drawn_model(name)
    (machine,) = model.machines.values()
    edited = with_state_beside(model, machine.usr, "Afaraway")
    for write in (lambda m: to_dot(m, [], show_legend=False), lambda m: to_mermaid(m, [])):
        before, after = write(model).splitlines(), write(edited).splitlines()
        assert [line for line in after if line in before] == before, "lines of the other states changed"
    ids = [dot_id(usr) for usr in machine.states]
    before = relative_order(render_dot(to_dot(model, [])), ids)
    after = relative_order(render_dot(to_dot(edited, [])), ids)
    assert before == after, f"moved: {sorted(before ^ after)[:6]}"


def receiver_model() -> Model:
    """A receiver that five states leave for Idle on EvGarbled (as a GPS reader's machine
    returns to its first state on every invalid word): the thicket of issue 30, 7."""
    at = Location("receiver.cpp", 3, 1)
    machine = Machine("c:@S@Receiver", "Receiver", "sync", at, initial=["c:@S@Idle"])
    names = ["Idle", "Header", "Length", "Payload", "Checksum", "Trailer"]
    states = {
        f"c:@S@{n}": State(f"c:@S@{n}", n, machine.usr, machine.usr, at, has_reactions_typedef=True) for n in names
    }
    for here, there in zip(names, [*names[1:], names[1]], strict=True):  # Trailer starts over at Header
        states[f"c:@S@{here}"].reactions = [
            Reaction(f"c:@S@{here}", "transition", "c:@S@EvNext", at, targets=(f"c:@S@{there}",))
        ]
    for name in names[1:]:
        garbled = Reaction(f"c:@S@{name}", "transition", "c:@S@EvGarbled", at, targets=("c:@S@Idle",), index=1)
        states[f"c:@S@{name}"].reactions.append(garbled)
    machine.states = states
    events = {"c:@S@EvNext": "EvNext", "c:@S@EvGarbled": "EvGarbled"}
    return Model(
        machines={machine.usr: machine},
        names={machine.usr: "Receiver", **{u: s.name for u, s in states.items()}, **events},
    )


def test_group_shared_draws_a_reaction_many_states_share_as_one_arrow():
    """Issue 30, 7: many states' reactions to one event and target (GPS: eleven
    Ev_gps_word_invalid back to S0) made a thicket; --group-shared N draws them as one
    arrow through a junction, in dot and in Mermaid."""
    from sclint.reporters.mermaid import to_mermaid

    model = receiver_model()
    assert to_dot(model, []).count('label="EvGarbled"') == 5
    text = to_dot(model, [], shared_from=3)
    assert text.count('label="EvGarbled"') == 1 and text.count('shape="diamond"') == 1
    junction = next(re.finditer(r'"([^"]+\.junction)" \[', text)).group(1)
    assert len(re.findall(rf'-> "{re.escape(junction)}"', text)) == 5
    picture = render_dot(text)
    assert picture.box(junction, "node") is not None
    assert to_dot(model, [], shared_from=6).count('label="EvGarbled"') == 5  # only five share it
    mermaid = to_mermaid(model, [], shared_from=3)
    assert mermaid.count("<<choice>>") == 1 and mermaid.count(": EvGarbled") == 1
    assert mermaid.count("--> Idle_shared1") == 5
