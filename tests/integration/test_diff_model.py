"""The diff and its drawing as pure functions of two models: random charts (tests/support/charts.py)
compared with themselves and with each other, the drawing through the real ``dot``."""

from __future__ import annotations

import subprocess
from collections import Counter

from hypothesis import HealthCheck, given, settings

from charts import charts, expected_model
from sclint.diff import Side, compare, reaction_key
from sclint.reporters.diagram import diff_diagrams
from sclint.reporters.dot import dot_of
from sclint.reporters.mermaid import FRONT_MATTER, mermaid_of

#: Two charts in one namespace: the same machine's name, other states and reactions.
PAIRS = {"base": charts("n0", 1), "head": charts("n0", 1)}
EXAMPLES = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def side(chart) -> Side:
    return Side(expected_model([chart]), [], [])


@EXAMPLES
@given(**PAIRS)
def test_a_model_against_itself_is_an_empty_diff(base, head):
    assert compare(side(base), side(base), "a", "b")["machines"] == []


@EXAMPLES
@given(**PAIRS)
def test_states_and_reactions_added_and_removed_are_the_differences(base, head):
    old, new = side(base), side(head)
    [machine] = compare(old, new, "a", "b")["machines"] or [None]
    if machine is None:
        return  # the same chart twice
    [before] = old.model.machines.values()
    [after] = new.model.machines.values()
    names_before = {s.name for s in before.states.values()}
    names_after = {s.name for s in after.states.values()}
    assert set(machine["states"]["added"]) == names_after - names_before
    assert set(machine["states"]["removed"]) == names_before - names_after
    keys_before = Counter(reaction_key(old.model, r) for r in before.reactions())
    keys_after = Counter(reaction_key(new.model, r) for r in after.reactions())

    def keys(listed):
        return Counter((r["state"], r["kind"], r["event"], tuple(r["targets"])) for r in listed)

    assert keys(machine["reactions"]["added"]) == keys_after - keys_before
    assert keys(machine["reactions"]["removed"]) == keys_before - keys_after


@EXAMPLES
@given(**PAIRS)
def test_the_marked_drawing_holds_both_sides_and_dot_accepts_it(base, head):
    old, new = side(base), side(head)
    [name] = [m.name for m in new.model.machines.values()]
    [drawing] = diff_diagrams((old.model, []), (new.model, []), [name])
    head_names = {s.name for s in new.model.states()}
    drawn = {node.qualified: node.change for node in drawing.states.values()}
    assert head_names <= drawn.keys()
    base_names = {s.name for s in old.model.states()}
    assert {n for n, change in drawn.items() if change == "added"} == head_names - base_names
    assert {n for n, change in drawn.items() if change == "removed"} <= base_names - head_names
    assert {n for n, change in drawn.items() if change is None} == head_names & base_names
    subprocess.run(["dot", "-Tsvg", "-o", "/dev/null"], input=dot_of([drawing]), text=True, check=True)
    assert mermaid_of([drawing]).startswith(FRONT_MATTER + "stateDiagram-v2\n")
