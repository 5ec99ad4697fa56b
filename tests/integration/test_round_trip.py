"""Round trip: random valid charts -> C++ -> sclint's analyzer -> the same charts.

Each Hypothesis example is a batch of charts in one set of 1 to 3 files (analysis
costs most per translation unit, so one run checks many machines).  The extracted
model must equal the generated one exactly: machines, states, parents, regions,
initial states, history modes, and every reaction's kind, event, targets, history,
action and results.  A sample of batches is also compiled by g++ (with a driver that
runs every machine, so that Boost's templates and static assertions are instantiated),
which proves that the generator writes only charts Boost accepts.

``SCLINT_SOAK=1`` (``make soak``) checks ten times as many charts.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from charts import Batch, batches, describe, emit, emit_driver, expected_model
from sclint.analyzer import Request, analyze
from soak import sized

CHARTS_PER_BATCH = 25
MIN_CHARTS = sized(200)  # issue 7: at least 200 in make test, 2,000 in make soak
BATCHES = -(-MIN_CHARTS // CHARTS_PER_BATCH)
COMPILED_BATCHES = 3  # 75 charts through g++ (a compile each; the first batch Hypothesis draws is its simplest)
SETTINGS = {
    "deadline": None,
    "database": None,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.large_base_example],
}


def differences(expected: dict, got: dict) -> list[str]:
    """Readable lines: which machine, state and key differ."""
    lines = []
    for machine, want in expected.items():
        have = got.get(machine)
        if have is None:
            lines.append(f"{machine}: not extracted")
            continue
        lines += [
            f"{machine}: {key}: {want[key]!r} != {have[key]!r}"
            for key in ("kind", "initial", "posts")
            if want[key] != have[key]
        ]
        for state in sorted(want["states"].keys() | have["states"].keys()):
            a, b = want["states"].get(state), have["states"].get(state)
            if a is None or b is None:
                lines.append(f"{machine}: state {state}: {'extra' if a is None else 'missing'}")
                continue
            lines += [f"{state}: {key}: expected {a[key]!r}, extracted {b[key]!r}" for key in a if a[key] != b[key]]
    lines += [f"{machine}: extracted, never generated" for machine in got.keys() - expected.keys()]
    return lines


@pytest.mark.slow
def test_extracted_model_equals_generated_chart(tmp_path_factory):
    checked: list[int] = []  # charts per batch, to count and report

    @settings(max_examples=BATCHES, **SETTINGS)
    @given(batch=batches(CHARTS_PER_BATCH, posting=True), jobs=st.sampled_from([1, 2]))
    def round_trip(batch: Batch, jobs: int):
        folder = tmp_path_factory.mktemp("charts")
        units = emit(batch, folder)
        model = analyze(Request(paths=[str(u) for u in units], jobs=jobs, use_database=False))
        assert model.failures == []
        errors = [d for d in model.diagnostics if d.severity in ("error", "fatal")]
        assert errors == [], f"clang rejects {folder}: {errors[:3]}"
        expected = expected_model(batch.charts)
        mismatches = differences(describe(expected), describe(model))
        assert not mismatches, f"{folder} ({batch.files} files):\n" + "\n".join(mismatches[:40])
        assert {e.name for e in model.events.values()} == {e.name for e in expected.events.values()}
        checked.append(len(batch.charts))

    round_trip()
    print(f"round trip: {sum(checked)} charts in {len(checked)} analysis runs")
    assert sum(checked) >= MIN_CHARTS


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is needed to prove the emitted C++ valid")
def test_generated_charts_are_valid_boost_statechart_code(tmp_path_factory):
    compiled: list[int] = []

    @settings(max_examples=COMPILED_BATCHES, **SETTINGS)
    @given(batch=batches(CHARTS_PER_BATCH, posting=True))
    def compile_with_gxx(batch: Batch):
        folder = tmp_path_factory.mktemp("compiled")
        emit(batch, folder)
        driver = emit_driver(batch, folder)
        done = subprocess.run(
            ["g++", "-fsyntax-only", "-std=c++17", "-w", str(driver)], cwd=folder, capture_output=True, text=True
        )
        assert done.returncode == 0, f"g++ rejects the generated charts in {folder}:\n{done.stderr[-3000:]}"
        compiled.append(len(batch.charts))

    compile_with_gxx()
    print(f"g++: {sum(compiled)} generated charts compiled")
    assert sum(compiled) >= COMPILED_BATCHES * CHARTS_PER_BATCH
