"""The diagram model (sclint.reporters.diagram): one computation of what every drawing
shows, which dot and Mermaid only write as syntax."""

from __future__ import annotations

from models import model_of
from paths import FIXTURES
from sclint.findings import Subject
from sclint.model import Location
from sclint.reporters import table
from sclint.reporters.diagram import UNREACHABLE, diagram, marks_by_usr
from sclint.reporters.dot import to_dot
from sclint.reporters.names import Namer
from sclint.rules import run_all

CONSTRUCTS = FIXTURES / "constructs"


def only(model, findings=()):
    (machine,) = diagram(model, list(findings))
    return machine


def test_nodes_carry_usr_name_parent_region_and_kind(in_root):
    radio = only(model_of(CONSTRUCTS / "history_full.cpp"))
    tuner = next(n for n in radio.states.values() if n.kind == "composite" and n.qualified.endswith("Tuner"))
    assert tuner.parent == radio.usr and radio.node(tuner.usr) is tuner
    fm = radio.node(next(usr for usr in radio.regions[tuner.usr][0].states if radio.node(usr).name.endswith("FM")))
    assert fm.parent == tuner.usr and fm.region == 0 and fm.initial
    history = [n for n in radio.pseudo_states[tuner.usr] if n.kind == "history"]
    assert [(n.history, n.name) for n in history] == [("deep", "H*"), ("shallow", "H")]


def test_edges_reach_states_history_and_final_states(in_root):
    radio = only(model_of(CONSTRUCTS / "history_full.cpp"))
    into_history = [e for e in radio.edges if e.target_kind == "history"]
    assert into_history and all(radio.node(e.default).parent == e.target for e in into_history)
    assert all(e.history in [n.history for n in radio.pseudo_states[e.target]] for e in into_history)
    ending = only(model_of(CONSTRUCTS / "termination.cpp"))
    finals = [e for e in ending.edges if e.target_kind == "final"]
    assert finals and {e.kind for e in finals} == {"termination"}
    assert all([n.kind for n in ending.pseudo_states[e.target]][-1] == "final" for e in finals)


def test_an_edge_knows_it_is_shadowed_and_whether_its_ends_are_composite(in_root):
    model = model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp")
    shadowed = {e.reaction.location.line for d in diagram(model, []) for e in d.edges if e.shadowed}
    reported = {f.location.line for f in run_all(model) if f.rule == "SC201"}
    assert shadowed == reported != set()
    radio = only(model_of(CONSTRUCTS / "history_full.cpp"))
    for edge in radio.edges:
        assert edge.source_composite == (radio.node(edge.source).kind == "composite")
        assert edge.target_composite == (edge.target_kind == "state" and radio.node(edge.target).kind == "composite")


def test_marks_are_by_usr_not_by_name(in_root):
    """Two machines' states with the same display name keep their own marks."""
    model = model_of(CONSTRUCTS / "namespaces.cpp")
    first, second = diagram(model, [])
    ours = first.node(next(usr for usr in first.regions[first.usr][0].states))
    theirs = next(n for n in second.states.values() if n.name == ours.name)
    at = Location("x.cpp", 1, 1)
    finding = UNREACHABLE.finding("never entered", at, Subject("state", ours.usr, ours.name))
    first, second = diagram(model, [finding])
    assert first.node(ours.usr).mark.rule_ids == {"SC101"} and first.node(ours.usr).mark.has(UNREACHABLE)
    assert second.node(theirs.usr).mark.rule_ids == frozenset()
    assert set(marks_by_usr([finding])) == {ours.usr}


def test_diagrams_and_the_table_name_states_alike(in_root):
    """One naming rule: the table's names (relative to the machine's namespace, template
    arguments kept whole) are the diagram's."""
    for source in (CONSTRUCTS / "template_machine.cpp", CONSTRUCTS / "namespaces.cpp"):
        model = model_of(source)
        for drawn in diagram(model, []):
            namer = Namer(model, model.machines[drawn.usr])
            states = list(drawn.states.values())
            assert states and all(n.name == namer.name(n.usr) for n in states)
    rows = table.rows(model_of(CONSTRUCTS / "namespaces.cpp"))
    assert rows and all("::" not in row.state for row in rows)


def test_a_rules_findings_carry_its_name_and_severity(in_root):
    model = model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp")
    finding = next(f for f in run_all(model) if f.rule == "SC201")
    assert (finding.rule_name, finding.severity, finding.subject.kind) == ("duplicate-reaction", "warning", "state")
    assert finding.subject.usr in {s.usr for s in model.states()}
    assert to_dot(model, [finding]).count("SC201: ") == 1


def test_states_and_listings_follow_the_natural_order_of_names(tmp_path):
    """Issue 30, 6 and issue 32, 9: S0, S1, S2, S10, not S0, S1, S10, S2: in the model,
    so in the diagrams, the table and every listing."""
    from sclint.model import natural_key
    from sclint.reporters.mermaid import to_mermaid

    assert sorted(["S10", "S2", "S1", "S0", "S11", "Ev2a", "Ev10"], key=natural_key) == [
        "Ev2a", "Ev10", "S0", "S1", "S2", "S10", "S11",
    ]  # fmt: skip
    names = ["S0", "S1", "S2", "S10", "S11"]
    states = "".join(f"struct {n} : sc::simple_state< {n}, M > {{}};\n" for n in reversed(names))
    source = tmp_path / "numbered.cpp"
    source.write_text(
        "#include <boost/statechart/state_machine.hpp>\n#include <boost/statechart/simple_state.hpp>\n"
        "namespace sc = boost::statechart;\n"
        f"{''.join(f'struct {n};' for n in names)}\nstruct M : sc::state_machine< M, S0 > {{}};\n{states}"
    )
    model = model_of(source)
    (machine,) = model.machines.values()
    assert [state.name for state in machine.states.values()] == names
    mermaid = to_mermaid(model, [])
    assert [mermaid.index(f'state "{n}"') for n in names] == sorted(mermaid.index(f'state "{n}"') for n in names)
    rows = [row.cells()[0] for row in table.machine_rows(model, machine)]
    assert rows == sorted(rows, key=natural_key)


def test_findings_of_misnamed_lists_and_missing_react_are_drawn_on_their_states():
    """Issue 30, 6: a state whose list Boost never reads (SC203), or whose custom reaction
    has no react() (SC204), was drawn as if all were well ("EvCheck / react()")."""
    from sclint.reporters.mermaid import to_mermaid

    for path, line in [
        (FIXTURES / "rules/custom-reaction-without-react/missing_react.cpp", "EvCheck / no react() (SC204)"),
        (FIXTURES / "rules/misnamed-reactions-typedef/misnamed.cpp", "not read (SC203)"),
    ]:
        model = model_of(path)
        findings = run_all(model)
        drawn = [n for d in diagram(model, findings) for n in d.states.values() if any(line in x for x in n.listed)]
        assert drawn, f"{path.name}: no state lists {line!r}"
        dot_text = to_dot(model, findings)
        assert line in dot_text and 'color="red"' in dot_text
        mermaid = to_mermaid(model, findings)
        assert "class " in mermaid and "noReactions" in mermaid


def test_the_legend_says_click_only_where_a_click_leads_to_the_source_and_explains_history_defaults():
    """Issue 30, 6: a PNG's legend said "click: its source"; nothing said what the dotted
    edge from H is."""
    from sclint.reporters.dot import dot_of

    assert "click" in dot_of([]) and "click" not in dot_of([], clickable=False)
    assert "history's default" in dot_of([], clickable=False)


def test_a_removed_state_is_not_drawn_dashed_as_an_unreachable_one_is():
    """Issue 30, 6: in a diff's drawing an unreachable added state was green and dashed,
    a removed one red and dashed: dashed now means unreachable alone."""
    from dataclasses import replace

    from sclint.reporters.diagram import with_changes
    from sclint.reporters.dot import dot_of

    model = model_of(FIXTURES / "document" / "traffic_light.cpp")
    (head,) = diagram(model, [])
    green = next(usr for usr, node in head.states.items() if node.name == "green")
    regions = {
        container: [replace(region, states=tuple(s for s in region.states if s != green)) for region in regions]
        for container, regions in head.regions.items()
    }
    states = {usr: node for usr, node in head.states.items() if usr != green}
    edges = [edge for edge in head.edges if green not in (edge.source, edge.target)]
    smaller = replace(head, states=states, regions=regions, edges=edges)
    text = dot_of([with_changes(smaller, head)])
    [removed] = [line for line in text.splitlines() if "<S>green</S>" in line]
    assert 'color="red"' in removed and "dashed" not in removed
