"""Diagrams read at a glance: measured on the picture the real renderer draws.

Every input the tests draw (the bundled machines, Boost's examples, the fixtures) as
Graphviz draws it, as Mermaid draws it (mermaid-cli's Mermaid) and as the HTML report
shows it, laid out in Debian's chromium (conftest.pictures): no edge label may overlap
another label or a state, cross the border of a composite, a region or the machine (or
lie outside a frame that holds its whole line), or lie farther than renderers.NEAR from
the line it names.
"""

from __future__ import annotations

import pytest

from renderers import PICTURES, diagram_name, drawn_inputs, measured

#: (input, renderer) pairs drawn hard to read today, with what is wrong (strict: a fix
#: fails the test until its mark is removed).
DEFECTS: dict[tuple[str, str], str] = {
    ("boost:PingPong", "mermaid"): "1 overlapping",
    ("constructs/context_outer_state.cpp", "graphviz"): "2 crossing",
    ("constructs/context_outer_state.cpp", "report"): "2 crossing",
    ("constructs/custom_reaction_results.cpp", "mermaid"): "3 overlapping",
    ("constructs/history_deep.cpp", "graphviz"): "1 far",
    ("constructs/history_deep.cpp", "mermaid"): "1 overlapping",
    ("constructs/history_deep.cpp", "report"): "1 far",
    ("constructs/history_full.cpp", "graphviz"): "1 crossing",
    ("constructs/history_full.cpp", "report"): "1 crossing",
    ("constructs/history_shallow.cpp", "graphviz"): "1 crossing",
    ("constructs/history_shallow.cpp", "report"): "1 crossing",
    ("constructs/orthogonal_regions.cpp", "graphviz"): "2 crossing",
    ("constructs/orthogonal_regions.cpp", "report"): "2 crossing",
    ("constructs/several_machines.cpp", "graphviz"): "1 crossing",
    ("constructs/several_machines.cpp", "report"): "1 crossing",
    ("constructs/termination.cpp", "graphviz"): "2 crossing",
    ("constructs/termination.cpp", "report"): "2 crossing",
    ("constructs/timer_wrapper.cpp", "graphviz"): "1 crossing",
    ("constructs/timer_wrapper.cpp", "report"): "1 crossing",
    ("constructs/transition_action.cpp", "graphviz"): "1 far",
    ("constructs/transition_action.cpp", "report"): "1 far",
    ("constructs/transition_into_nested.cpp", "graphviz"): "6 crossing, 2 far",
    ("constructs/transition_into_nested.cpp", "mermaid"): "1 overlapping",
    ("constructs/transition_into_nested.cpp", "report"): "6 crossing, 2 far",
    ("document/competition.cpp", "graphviz"): "1 crossing, 1 far",
    ("document/competition.cpp", "report"): "1 crossing, 1 far",
    ("document/motion_new.cpp", "graphviz"): "3 crossing",
    ("document/motion_new.cpp", "mermaid"): "6 overlapping",
    ("document/motion_new.cpp", "report"): "3 crossing",
    ("document/motion_old.cpp", "graphviz"): "3 crossing",
    ("document/motion_old.cpp", "mermaid"): "8 overlapping, 1 far",
    ("document/motion_old.cpp", "report"): "3 crossing",
    ("document/traffic_light.cpp", "graphviz"): "1 crossing, 1 far",
    ("document/traffic_light.cpp", "report"): "1 crossing, 1 far",
    ("document/two_machines.cpp", "graphviz"): "4 crossing",
    ("document/two_machines.cpp", "report"): "4 crossing",
    ("real/aliased_boost_event/control.cpp", "mermaid"): "1 overlapping",
    ("real/history_as_initial_state/vault.cpp", "graphviz"): "1 crossing",
    ("real/history_as_initial_state/vault.cpp", "report"): "1 crossing",
    ("real/machine_nested_in_missing_class/table.cpp", "mermaid"): "1 overlapping",
    ("real/reaction_helper_templates/session.cpp", "mermaid"): "1 overlapping, 1 far",
    ("real/variadic_state_wrapper/scrubber.cpp", "graphviz"): "1 crossing",
    ("real/variadic_state_wrapper/scrubber.cpp", "report"): "1 crossing",
    ("rules/dead-end-state/clean.cpp", "mermaid"): "1 overlapping",
    ("rules/duplicate-reaction/duplicate.cpp", "mermaid"): "2 overlapping",
    ("rules/equivalent-events/clean.cpp", "mermaid"): "1 overlapping, 1 far",
    ("rules/equivalent-events/equivalent.cpp", "graphviz"): "1 crossing",
    ("rules/equivalent-events/equivalent.cpp", "mermaid"): "1 overlapping",
    ("rules/equivalent-events/equivalent.cpp", "report"): "1 crossing",
    ("rules/event-never-posted/passed_as_argument.cpp", "mermaid"): "1 overlapping",
    ("rules/history-not-enabled/clean.cpp", "graphviz"): "2 crossing, 1 far",
    ("rules/history-not-enabled/clean.cpp", "report"): "2 crossing, 1 far",
    ("rules/history-not-enabled/not_enabled.cpp", "graphviz"): "2 crossing",
    ("rules/history-not-enabled/not_enabled.cpp", "report"): "2 crossing",
    ("rules/invalid-orthogonal-region/invalid_region.cpp", "graphviz"): "2 crossing, 2 far",
    ("rules/invalid-orthogonal-region/invalid_region.cpp", "mermaid"): "1 overlapping",
    ("rules/invalid-orthogonal-region/invalid_region.cpp", "report"): "2 crossing, 2 far",
    ("rules/unreachable-state/clean.cpp", "graphviz"): "1 crossing",
    ("rules/unreachable-state/clean.cpp", "mermaid"): "1 overlapping",
    ("rules/unreachable-state/clean.cpp", "report"): "2 crossing",
    ("rules/unreachable-state/restored.cpp", "graphviz"): "3 crossing",
    ("rules/unreachable-state/restored.cpp", "mermaid"): "1 overlapping, 1 crossing, 1 far",
    ("rules/unreachable-state/restored.cpp", "report"): "3 crossing",
    ("rules/unreachable-state/unreachable.cpp", "mermaid"): "1 overlapping",
    ("rules/unused-suppression/clean.cpp", "graphviz"): "1 crossing",
    ("rules/unused-suppression/clean.cpp", "report"): "1 crossing",
}


@pytest.mark.parametrize(
    ("name", "renderer"),
    [
        pytest.param(*case, marks=pytest.mark.xfail(strict=True, reason=DEFECTS[case])) if case in DEFECTS else case
        for case in ((name, renderer) for name in drawn_inputs() for renderer in PICTURES)
    ],
)
def test_edge_labels_neither_overlap_nor_cross_frames_nor_stray(pictures, name, renderer):
    found = measured(pictures / diagram_name(name), renderer)
    assert found.counts() == (0, 0, 0), "\n".join(found.overlaps + found.crossings + found.far)
