"""The simulator against Boost.Statechart itself: generated machines, compiled and run.

Random charts (tests/charts.py: orthogonal regions, every history mode and history as
inner initial state, deferral, custom reactions whose react() returns one of several
results, catch-alls, terminations, events posted in constructors, destructors,
actions and react() bodies, some under a condition) are written as C++, compiled by
g++ against the real Boost, and run on event sequences the programs choose from a seed
(tests/support/boost_run.py); the same charts' models, as sclint's analyzer reads them
from that C++, are replayed on ``sclint.simulator`` with the choices the programs made.
After initiate() and after every event, Boost's list of active innermost states (in
its order, which decides dispatch) with their outer states must be the simulator's;
where a program stops because its events post events without end, the simulator must
stop at the same bound.  Then semantics planted wrong in the simulator, one at a time,
must each show differences: the comparison can fail.

``SCLINT_SOAK=1`` (``make soak``) runs ten times as many charts.
"""

from __future__ import annotations

import os
import shutil
import time
from collections import Counter
from dataclasses import replace

import pytest
from hypothesis import HealthCheck, given, seed, settings

from boost_run import Replay, build, run
from charts import Batch, Chart, batches
from planted import PLANTED
from sclint.analyzer import Request, analyze
from sclint.simulator import Simulator
from soak import SOAK, sized

CHARTS_PER_PROGRAM = 25
MIN_CHARTS = sized(300)
PROGRAMS = -(-MIN_CHARTS // CHARTS_PER_PROGRAM)


def drawn_batches(count: int, round_: int) -> list[Batch]:
    """``count`` batches of one-file charts with posts, as Hypothesis draws them with the
    seed ``round_``: the same ones every run (in ``make soak``, new ones)."""
    found: list[Batch] = []

    @settings(max_examples=count, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(batch=batches(CHARTS_PER_PROGRAM, files=1, posting=True))
    def draw(batch: Batch):
        found.append(batch)

    (draw if SOAK else seed(round_)(draw))()
    return found


def drawn(count: int) -> list[Batch]:
    """``count`` batches of charts, no two alike.  About a quarter of the charts
    Hypothesis draws are copies of its simplest (one state): a copy would count as a
    chart and test nothing more, so only the first of charts alike is kept, and more are
    drawn until there are enough."""
    wanted, round_ = count * CHARTS_PER_PROGRAM, 0
    distinct: dict[str, Chart] = {}
    while len(distinct) < wanted:
        missing = -(-(wanted - len(distinct)) // CHARTS_PER_PROGRAM)
        for batch in drawn_batches(missing + missing // 3 + 1, round_):
            for chart in batch.charts:
                detail = chart.namespace.endswith("::detail")
                distinct.setdefault(f"{detail} {replace(chart, namespace='')!r}", chart)
        round_ += 1
    charts = list(distinct.values())[:wanted]
    for number, chart in enumerate(charts):  # one model holds them all: names of their own
        chart.namespace = f"c{number}" + ("::detail" if chart.namespace.endswith("::detail") else "")
    return [Batch(1, charts[at : at + CHARTS_PER_PROGRAM]) for at in range(0, wanted, CHARTS_PER_PROGRAM)]


class Cost:
    """CPU seconds of this process and its children (g++, clang's workers, the programs) by phase."""

    def __init__(self):
        self.laps: dict[str, float] = {}
        self.start = time.perf_counter()
        self.last = self.cpu()

    @staticmethod
    def cpu() -> float:
        used = os.times()
        return used.user + used.system + used.children_user + used.children_system

    def lap(self, phase: str) -> None:
        now = self.cpu()
        self.laps[phase] = round(now - self.last, 1)
        self.last = now

    @property
    def wall(self) -> float:
        return time.perf_counter() - self.start


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ runs the generated machines on the real Boost")
def test_the_simulator_does_what_boost_does(tmp_path, monkeypatch):
    root = tmp_path / "programs"
    cost = Cost()
    programs = build(drawn(PROGRAMS), root)
    cost.lap("g++")
    failed = [p for p in programs if p.executable is None]
    assert not failed, f"g++ rejects {failed[0].folder}:\n{failed[0].errors}"
    units = [str(program.folder / "chart.cpp") for program in programs]
    model = analyze(Request(paths=units, extra_args=["-I", str(root)], cache_dir=None))
    cost.lap("analysis")
    errors = [d for d in model.diagnostics if d.severity in ("error", "fatal")]
    assert not errors and not model.failures, f"clang rejects the charts: {errors[:3]} {model.failures[:3]}"
    replayed = []
    for program in programs:
        replays = [Replay(model, chart) for chart in program.batch.charts]
        replayed += [(replays[sequence.chart], sequence, program) for sequence in run(program)]
    cost.lap("programs")

    def differences() -> list[str]:
        return [
            f"{program.folder}: {line}"
            for replay, sequence, program in replayed
            for line in replay.differences(sequence)
        ]

    found = differences()
    cost.lap("simulator")
    counts = Counter(
        moment.stopped or ("choices" if moment.choices else "steps")
        for _, sequence, _ in replayed
        for moment in sequence.moments
    )
    charts = sum(len(p.batch.charts) for p in programs)
    print(f"Boost differential: {charts} charts, {len(replayed)} sequences, {dict(counts)}, {len(found)} differences")
    print(f"Boost differential: CPU seconds {cost.laps}, wall {cost.wall:.1f} s")
    assert charts >= MIN_CHARTS
    assert found == [], "\n".join(found[:10])
    # the sequences exercise what the simulator must get right
    assert counts["choices"] > 0 and counts["posts"] > 0

    caught = {}
    for name, planted in PLANTED.items():
        with monkeypatch.context() as patch:
            patch.setattr(Simulator, name, planted)
            caught[planted.__name__] = len(differences())
    assert all(caught.values()), f"a planted simulator bug went unseen: {caught}"
