"""`sclint report --trace` in a real browser: the traffic light of the bundled machines
and a recording of a run of it (written here: started, one timeout, so it never reached
orange).  The reactions taken are drawn green with how often, those never taken grey;
states never entered grey; the machine's section lists what the run never took, and a
state's details say how often it was entered."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from browser import visit
from paths import FACTS_CACHE, FIXTURES, ROOT

LIGHT = FIXTURES / "document" / "traffic_light.cpp"
GREEN, GREY = "rgb(26, 127, 55)", "rgb(154, 154, 154)"


def record(seq: int, kind: str, states: list[list[str]], event: str | None = None) -> str:
    fields = {"schema": "sclint-trace/1", "machine": "synchronous", "instance": 1, "seq": seq, "time_ns": seq}
    fields |= {"kind": kind} | ({"event": event} if event else {}) | {"queue": "folded", "states": states}
    return json.dumps(fields) + "\n"


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("traced")
    run = folder / "run.sctrace"
    run.write_text(
        record(0, "start", [])
        + record(1, "initiate", [["stopped"]])
        + record(2, "event", [["running", "red"]], "evStartStop")
        + record(3, "event", [["running", "green"]], "evTimeout")
    )
    out = folder / "report.html"
    command = ["report", "--cache-dir", str(FACTS_CACHE), "--trace", str(run), str(LIGHT), "-o", str(out)]
    done = subprocess.run([sys.executable, "-m", "sclint", *command], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return out


def stroke(locator) -> str:
    return locator.evaluate("element => getComputedStyle(element).stroke")


def test_the_diagram_shows_what_the_run_took_and_entered(chromium, report):
    with visit(chromium, report) as seen:
        part = seen.page.locator("section.machine").first
        svg = part.locator("svg.diagram.traced")
        taken = svg.locator("g.edge.taken[data-from]")
        never = svg.locator("g.edge.never-taken[data-from]")
        # stopped -> running, red -> green: taken; green -> orange, orange -> red, running -> stopped: not
        # (each arrow is two dot edges: to its label, and on)
        assert (taken.count(), never.count()) == (2 * 2, 3 * 2)
        assert stroke(taken.first.locator("path").first) == GREEN
        assert stroke(never.first.locator("path").first) == GREY
        labels = svg.locator("g.node.taken text").all_text_contents()
        assert sorted(labels) == ["evStartStop 1×", "evTimeout 1×"]
        orange = svg.locator('g.state[aria-label="state running/orange"]')
        assert "never-entered" in orange.get_attribute("class")
        assert "never entered" in orange.locator("text").all_text_contents()
        red = svg.locator('g.state[aria-label="state running/red"]')
        assert red.get_attribute("class") == "node state entered"
        assert red.locator("path, polygon").first.evaluate("e => getComputedStyle(e).fill") == "rgb(230, 244, 234)"
        run = part.locator(".run")
        assert run.locator("p.figures").inner_text() == (
            "states entered 4/5 80.0%, reactions taken 2/5 40.0%, in 4 records of 1 recording"
        )
        assert run.locator("ul.never-entered li").all_inner_texts() == [f"'orange' ({LIGHT.relative_to(ROOT)}:66)"]
        assert len(run.locator("ul.never-taken li").all_inner_texts()) == 3
        red.click()
        assert part.locator(".details p.entered").inner_text() == "entered once"
        assert seen.console_errors == [] and seen.requests == []
