"""The SCXML and XState exports against sclint's simulator, which Boost itself proves
(tests/integration/test_boost_differential.py).

Generated machines (tests/support/charts.py) without what a W3C statechart runs
otherwise than Boost, each left out by construction, for the reason given:

- deferral, which neither SCXML nor XState has: the charts are drawn without it;
- what the exports list as Boost-only (``Chart.boost_only``, the comment at the top of
  each SCXML document): an event Boost gives to one of several orthogonal regions only
  (W3C statecharts give it to each), a forward before a catch-all, a region that
  terminated inside a state whose history is restored (Boost's history keeps the
  state, SCXML's the ``<final>``), a deep history restored from inside its own state
  (Boost stores histories as inner states exit, SCXML as the state exits): such
  charts are left out and more drawn;
- posted events, which neither export runs: the charts post none.

SCION (SCXML) and XState run random event sequences on them, and the simulator's
route to each state (what ``sclint path`` prints), and must hold the simulator's
configuration after the start and after every event.  @xstate/graph's shortest path to
each state must be as long as the simulator's route, and lead there in the simulator
too.  One more machine's histories restore other states than their defaults, which
few generated ones do; then simulators with semantics planted wrong
(tests/support/planted.py) must disagree: the comparisons can fail.

One node process runs every machine (tools/run-statecharts.mjs).  ``make soak`` runs
ten times as many machines.
"""

from __future__ import annotations

import random
from collections import Counter
from dataclasses import dataclass

from hypothesis import HealthCheck, given, settings

from charts import Chart, ReactionSpec, StateSpec, charts, expected_model
from interpreters import Exported, Runs, Step, exported, run_interpreters
from planted import PLANTED
from sclint.simulator import Simulator, route
from simulated import Simulated, relocated, with_other_event
from soak import SOAK, sized

MIN_CHARTS = sized(200)
RUNS, LENGTH = 4, 15  # random event sequences of each machine, events in each


def drawn(count: int) -> list[tuple[Exported, Simulated]]:
    """``count`` machines without Boost-only features, the same ones every run (in ``make
    soak``, new ones)."""
    found: list[tuple[Exported, Simulated]] = []

    @settings(
        max_examples=2 * count,
        deadline=None,
        database=None,
        derandomize=not SOAK,
        suppress_health_check=list(HealthCheck),
    )
    @given(chart=charts("gen", files=1, deferring=False))
    def draw(chart: Chart):
        if len(found) == count:
            return
        model = relocated(expected_model([with_other_event(chart)]))
        (usr,) = model.machines
        machine = exported(model, usr, f"chart {len(found)}")
        if not machine.chart.boost_only:
            found.append((machine, Simulated(model, machine)))

    draw()
    assert len(found) == count, f"only {len(found)} charts without Boost-only features were drawn"
    return found


@dataclass
class Compared:
    """The machines, what the simulator did with them, and what the interpreters did."""

    machines: list[Exported]
    simulated: list[Simulated]
    runs: list[list[list[Step]]]  # each machine's random runs, then its routes' steps
    scion: list[Runs]
    xstate: list[Runs]


def remembering() -> Chart:
    """A chart whose histories restore other states than their defaults (few generated
    ones do): B2 by deep history, B by shallow history."""
    outer = StateSpec("Outer", None, 0, 0, initial=["A"], history="full")
    b = StateSpec("B", "Outer", 0, 0, initial=["B1"])
    states = [outer, StateSpec("A", "Outer", 0, 0), b, StateSpec("B1", "B", 0, 0), StateSpec("B2", "B", 0, 0)]
    states.append(StateSpec("Off", None, 0, 0))
    states[1].reactions.append(ReactionSpec("transition", "Ev0", target="B"))
    states[3].reactions.append(ReactionSpec("transition", "Ev1", target="B2"))
    outer.reactions.append(ReactionSpec("transition", "Ev2", target="Off"))
    states[5].reactions += [
        ReactionSpec("transition", "Ev0", target="A", history="shallow"),
        ReactionSpec("transition", "Ev1", target="A", history="deep"),
    ]
    return Chart("remembering", "Machine", "Outer", ["Ev0", "Ev1", "Ev2"], states)


def compare(count: int) -> Compared:
    pairs = drawn(count)
    model = relocated(expected_model([remembering()]))
    (usr,) = model.machines
    machine = exported(model, usr, "remembering")
    pairs.append((machine, Simulated(model, machine)))
    machines, simulated = [m for m, _ in pairs], [s for _, s in pairs]
    rng = random.Random(29)
    runs = []
    for sim in simulated:
        routes = [route(sim.simulator, usr) for usr in sim.states]
        assert all(found.complete for found in routes)
        by_route = [sim.as_steps(found.edges) for found in routes if found.edges is not None]
        assert None not in by_route, f"a route's choices are more than one event's data can say:\n{sim.machine.scxml}"
        runs.append([steps for steps, _ in sim.random_runs(rng, RUNS, LENGTH)] + by_route)
    scion, xstate = run_interpreters(machines, runs, [sim.search() for sim in simulated])
    return Compared(machines, simulated, runs, scion, xstate)


def configurations_apart(compared: Compared) -> list[str]:
    """Where SCION or XState holds another configuration than the simulator."""
    wrong = []
    for machine, sim, runs, *interpreted in zip(
        compared.machines, compared.simulated, compared.runs, compared.scion, compared.xstate, strict=True
    ):
        for fmt, found in zip(("SCION", "XState"), interpreted, strict=True):
            if found.error:
                wrong.append(f"{machine.name}: {fmt} refused it: {found.error.splitlines()[0]}")
                continue
            for steps, theirs in zip(runs, found.configurations, strict=True):
                ours = sim.replay(steps)
                if ours is None:
                    wrong.append(f"{machine.name}: the simulator does not go one way through {steps}")
                    continue
                for step, (configuration, their) in enumerate(zip(ours, theirs, strict=True)):
                    if sim.leaves(configuration) != their:
                        wrong.append(
                            f"{machine.name}: after {steps[:step]}: the simulator holds "
                            f"{sorted(sim.leaves(configuration))}, {fmt} {sorted(their)}\n{machine.scxml}"
                        )
                        break
    return wrong


def paths_apart(compared: Compared) -> tuple[list[str], Counter[int | None]]:
    """Where @xstate/graph's shortest path to a state and the simulator's route differ
    in length, or @xstate/graph's does not get there in the simulator; and how many
    states have a path of each length (None: neither has one)."""
    wrong, lengths = [], Counter()
    for machine, sim, by_xstate in zip(compared.machines, compared.simulated, compared.xstate, strict=True):
        for usr in sim.states:
            ours = route(sim.simulator, usr)
            theirs = min(
                (steps for leaves, steps in by_xstate.paths.items() if usr in sim.active(leaves)), key=len, default=None
            )
            length = None if ours.edges is None else len(ours.edges) - 1  # the first edge is initiate()'s
            if (None if theirs is None else len(theirs)) != length:
                said = "none" if theirs is None else f"{len(theirs)} events {theirs}"
                wrong.append(f"{machine.name}: to {usr}: the simulator's route {length}, @xstate/graph's {said}")
                continue
            lengths[length] += 1
            if theirs is None:
                continue
            replayed = sim.replay(theirs)
            if replayed is None or usr not in sim.simulator.active(replayed[-1]):
                wrong.append(f"{machine.name}: @xstate/graph's path {theirs} does not lead to {usr} in the simulator")
    return wrong, lengths


def test_the_exports_run_as_the_simulator_does(monkeypatch):
    compared = compare(MIN_CHARTS)
    steps = sum(len(steps) for runs in compared.runs for steps in runs)
    wrong = configurations_apart(compared)
    print(f"{len(compared.machines)} machines, {sum(map(len, compared.runs))} runs, {steps} events: {len(wrong)} apart")
    assert not wrong, "\n".join(wrong[:3])
    wrong, lengths = paths_apart(compared)
    print(f"states by the length of their shortest path (None: unreachable): {sorted(lengths.items(), key=str)}")
    assert not wrong, "\n".join(wrong[:5])
    assert len(compared.machines) >= MIN_CHARTS and max(n for n in lengths if n is not None) >= 2
    # the comparisons can fail: each semantics planted wrong in the simulator shows
    for name in ("_restore", "_react"):  # the others are about order and deferral, which sets of states do not show
        with monkeypatch.context() as patch:
            patch.setattr(Simulator, name, PLANTED[name])
            assert configurations_apart(compared), f"a simulator with {PLANTED[name].__name__} agrees"
            if name == "_react":  # history does not shorten a way in
                assert paths_apart(compared)[0], f"a simulator with {PLANTED[name].__name__} has the same paths"
