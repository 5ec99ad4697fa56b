"""The SCXML and XState exports run by the interpreters that read them (tools/).

SCION loads every SCXML document sclint exports, and XState creates and runs every
machine config: each fixture's machines and 200 generated ones.  Both run the same
random event sequences, and as both formats carry the same chart, their configurations
must be the same after every event.
"""

from __future__ import annotations

import random

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from charts import Chart, ReactionSpec, StateSpec, charts, expected_model
from interpreters import exported, random_runs, run_interpreters
from renderers import drawn_inputs, drawn_model

CHARTS_PER_BATCH = 25
MIN_CHARTS = 200
SETTINGS = {
    "deadline": None,
    "database": None,
    "phases": [Phase.explicit, Phase.reuse, Phase.generate],  # no shrinking: a batch runs node
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.large_base_example],
}


def disagreements(machines, all_runs, scion, xstate) -> list[str]:
    wrong = []
    for machine, runs, by_scion, by_xstate in zip(machines, all_runs, scion, xstate, strict=True):
        for fmt, found in (("SCION", by_scion), ("XState", by_xstate)):
            if found.error:
                wrong.append(f"{machine.name}: {fmt} refused it: {found.error.splitlines()[0]}")
        if by_scion.error or by_xstate.error or machine.chart.boost_only:
            continue  # W3C's semantics and XState's differ where Boost's do (the chart's boost_only)
        for number, (a, b) in enumerate(zip(by_scion.configurations, by_xstate.configurations, strict=True)):
            for step, (x, y) in enumerate(zip(a, b, strict=True)):
                if x != y:
                    events = ", ".join(f"{e}{f' ({c})' if c else ''}" for e, c in runs[number][:step])
                    wrong.append(
                        f"{machine.name}: after [{events}]: SCION {sorted(x)}, XState {sorted(y)}\n{machine.scxml}"
                    )
                    break
    return wrong


def test_every_fixture_machine_loads_and_runs_alike_in_scion_and_xstate(in_root, drawn_models):
    machines = []
    for name in drawn_inputs():
        model = drawn_model(name)
        machines += [exported(model, usr, f"{name}:{m.name}") for usr, m in model.machines.items()]
    rng = random.Random(29)
    runs = [random_runs(machine, rng, runs=3, length=12) for machine in machines]
    scion, xstate = run_interpreters(machines, runs)
    wrong = disagreements(machines, runs, scion, xstate)
    assert not wrong, "\n".join(wrong)


def test_a_transition_into_the_reacting_state_exits_it_first():
    """Boost exits the reacting state for a target inside it (here its own deep history),
    so that the history it stores on the way is what the target restores; SCXML's
    external transitions do so, XState v5's only with ``reenter``."""
    outer = StateSpec("Outer", None, 0, 0, initial=["Middle"], history="deep")
    middle = StateSpec("Middle", "Outer", 0, 0, initial=["Inner"])
    inner = StateSpec("Inner", "Middle", 0, 0)
    other = StateSpec("Other", "Outer", 0, 0)
    outer.reactions.append(ReactionSpec("transition", "EvBack", target="Other", history="deep"))
    model = expected_model([Chart("back", "Machine", "Outer", ["EvBack"], [outer, middle, inner, other])])
    (usr,) = model.machines
    machine = exported(model, usr, "back")
    scion, xstate = run_interpreters([machine], [[[("back::EvBack", None)]]])
    for runs in (scion[0], xstate[0]):
        assert runs.error is None
        assert runs.configurations == [[{("state", "back::Inner", None)}] * 2]


def test_generated_machines_load_and_run_alike_in_scion_and_xstate():
    """Batches are drawn until MIN_CHARTS machines without Boost-only features (a
    chart's ``boost_only``) are among them; every machine drawn is loaded and run, all
    of them in one node process (a start of node, SCION and XState costs a second)."""
    machines: list = []
    runs: list = []

    def compared() -> int:
        return sum(not machine.chart.boost_only for machine in machines)

    @settings(max_examples=4 * -(-MIN_CHARTS // CHARTS_PER_BATCH), **SETTINGS)
    @given(
        drawn=st.lists(charts("gen", files=1), min_size=CHARTS_PER_BATCH, max_size=CHARTS_PER_BATCH),
        seed=st.integers(0, 2**16),
    )
    def draw(drawn, seed):
        if compared() >= MIN_CHARTS:
            return
        rng = random.Random(seed)
        batch = len(machines) // CHARTS_PER_BATCH
        for number, chart in enumerate(drawn):
            model = expected_model([chart])
            (usr,) = model.machines
            machines.append(exported(model, usr, f"batch {batch} chart {number}"))
            runs.append(random_runs(machines[-1], rng, runs=4, length=15))

    draw()
    scion, xstate = run_interpreters(machines, runs)
    wrong = disagreements(machines, runs, scion, xstate)
    assert not wrong, "\n".join(wrong[:3])
    assert compared() >= MIN_CHARTS
