"""The diagram model (sclint.reporters.diagram): one computation of what every drawing
shows, which dot and Mermaid only write as syntax."""

from __future__ import annotations

import subprocess
import sys

from models import model_of
from paths import FIXTURES, ROOT
from sclint.findings import Finding, Subject
from sclint.model import Location
from sclint.reporters import table
from sclint.reporters.diagram import diagram, marks_by_usr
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
    finding = Finding("SC101", "never entered", at, Subject("state", ours.usr, ours.name), severity="warning")
    first, second = diagram(model, [finding])
    assert first.node(ours.usr).mark.rules == {"SC101"}
    assert second.node(theirs.usr).mark.rules == frozenset()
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


def test_importing_the_dot_writer_loads_no_rule_module():
    """As `python -X importtime -c "import sclint.reporters.dot"` shows, and sys.modules
    confirms (importtime does not list what the registry loads through importlib)."""
    code = "import sys, sclint.reporters.dot, sclint.reporters.mermaid; print(*sorted(sys.modules), sep='\\n')"
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    timed = [line.rsplit("|", 1)[-1].strip() for line in done.stderr.splitlines() if "|" in line]
    assert "sclint.reporters.dot" in timed and "sclint.reporters.dot" in done.stdout.split()
    loaded = timed + done.stdout.split()
    assert not [name for name in loaded if name.startswith("sclint.rules")], "a rule module was imported"


def test_a_rules_findings_carry_its_name_and_severity(in_root):
    model = model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp")
    finding = next(f for f in run_all(model) if f.rule == "SC201")
    assert (finding.rule_name, finding.severity, finding.subject.kind) == ("duplicate-reaction", "warning", "state")
    assert finding.subject.usr in {s.usr for s in model.states()}
    assert to_dot(model, [finding]).count("SC201: ") == 1
