"""Fuzzing: token-level mutants of the fixtures' sources (tokens deleted, duplicated or
swapped), analysed by the real command line in batches of 100: 100 in ``make test``,
2,000 in ``make soak``.  Whatever a mutant does to clang, sclint must not crash, hang
past the per-TU time-out, print a traceback or silently drop a translation unit: each
mutant gives facts or one ``sclint: error:`` line.

Affordable: a precompiled header of the Boost.Statechart headers, given to clang after
``--`` as a user could, takes a mutant from ~0.9 s to ~0.3 s; the headers' include lines
are still in the mutants (and mutated), they are just found already included.

Reproducible: the seed is fixed, and a failure names the batch; rebuild a batch's files
with ``mutants(batch)`` to look at them.  ``pytest -rP tests/cli/test_fuzz.py`` prints the
counts.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from cli_process import error_lines, run_sclint
from mutate import mutate
from paths import FIXTURES
from sclint.analyzer import libclang
from soak import SOAK

SEED = 20261212
BATCHES = 20 if SOAK else 1  # make test: 100 mutants; make soak: 2,000
BATCH_SIZE = 100
TU_TIMEOUT = 60  # seconds; the largest fixture parses in about one
SOURCES = sorted(FIXTURES.rglob("*.cpp"))
#: Folders the fixtures include headers from, so that a mutant still finds its headers.
INCLUDE_DIRS = sorted({p.parent for p in FIXTURES.rglob("*.hpp")} | {FIXTURES / "projects" / "door" / "include"})
#: What sclint may say about a mutant it could not analyse: clang crashing on it is
#: clang's bug, isolated in its worker; anything else (an internal error, a time-out) is not.
ACCEPTED_FAILURE = "the parser crashed"
STATECHART_HEADERS = (
    "state_machine", "simple_state", "state", "event", "event_base", "transition", "custom_reaction",
    "deferral", "in_state_reaction", "termination", "shallow_history", "deep_history",
)  # fmt: skip
#: What most fixtures include; not <iostream>, whose declarations slow the walk more than they save.
PRECOMPILED = [f"boost/statechart/{name}.hpp" for name in STATECHART_HEADERS] + [
    "boost/mpl/list.hpp",
    "boost/intrusive_ptr.hpp",
]
LANGUAGE = ["-std=c++17"]


@pytest.fixture(scope="module")
def precompiled(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("pch")
    header = folder / "fixtures.hpp"
    header.write_text("".join(f"#include <{name}>\n" for name in PRECOMPILED))
    unit = libclang.index().parse(str(header), ["-x", "c++-header", *LANGUAGE], options=0)
    assert not [d.spelling for d in unit.diagnostics if d.severity >= 3]
    unit.save(str(folder / "fixtures.pch"))
    return folder / "fixtures.pch"


def mutants(batch: int) -> dict[str, str]:
    """File name -> text of the batch's mutants, the same on every run."""
    rng = random.Random(f"{SEED}:{batch}")
    found = {}
    for number in range(BATCH_SIZE):
        source = rng.choice(SOURCES)
        text, edits = mutate(source.read_text(), rng, edits=rng.randint(1, 3))
        # what was done, at the end (the lines above keep their numbers), for whoever reads a failure
        found[f"mutant_{batch:02}_{number:03}_{source.stem}.cpp"] = text + f"\n// fuzz: {'; '.join(edits)}\n"
    return found


def test_mutants_are_reproducible_and_differ_from_their_sources():
    first = mutants(0)
    assert first == mutants(0)
    assert len(first) == BATCH_SIZE
    originals = {p.read_text() for p in SOURCES}
    assert sum(text not in originals for text in first.values()) >= BATCH_SIZE * 0.95


@pytest.mark.slow
@pytest.mark.parametrize("batch", range(BATCHES))
def test_mutated_fixtures_never_crash_hang_or_drop_a_unit(tmp_path, batch, precompiled):
    for name, text in mutants(batch).items():
        (tmp_path / name).write_text(text)
    flags = [*LANGUAGE, "-include-pch", str(precompiled), *(f"-I{folder}" for folder in INCLUDE_DIRS)]
    args = ["check", "--no-cache", "-j", "2", "--tu-timeout", str(TU_TIMEOUT), "--format", "json", "-o", "out.json"]
    # the run's own time-out: the slowest mutants, one after the other, and then some
    done = run_sclint(*args, ".", "--", *flags, cwd=tmp_path, timeout=BATCH_SIZE * TU_TIMEOUT / 2)
    assert done.returncode in (0, 1, 2), done.stderr
    failures = error_lines(done.stderr)  # and no traceback, nothing else
    unexpected = [line for line in failures if ACCEPTED_FAILURE not in line]
    assert not unexpected, f"batch {batch}:\n" + "\n".join(unexpected)
    summary = json.loads((tmp_path / "out.json").read_text())["summary"]
    assert summary["files"] + len(summary["failures"]) == BATCH_SIZE, "a translation unit was dropped"
    assert len(summary["failures"]) == len(failures)
    print(  # shown with pytest -rP
        f"fuzz batch {batch + 1} of {BATCHES}: {BATCH_SIZE} mutants ({BATCHES * BATCH_SIZE} in all), "
        f"{summary['files']} analysed, {len(failures)} crashed clang, {summary['error']} errors found"
    )
