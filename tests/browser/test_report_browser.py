"""The HTML report in a real browser (Debian's chromium under Playwright, tests/support/browser.py):
it loads from file:// without console errors and fetches nothing; a click or the
keyboard selects a state and shows its reactions, findings and source; the findings
filter by rule and severity; a finding leads to its state; the diagram pans and zooms,
also a machine of 40 states and 200 reactions; the focus view shows a state with its
neighbours.  The README's screenshot (docs/img/report.png) is made here."""

from __future__ import annotations

import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from browser import visit
from hostile_report import HOSTILE, hostile_page
from models import model_of
from paths import BOOST_EXAMPLES, FACTS_CACHE, FIXTURES, ROOT
from sclint.reporters import table
from sclint.reporters.names import Namer

#: The inputs of the report most tests read: the examples of the 2013 thesis, the fixtures
#: of real-world patterns (with their clang errors), and two of Boost's examples.
EXAMPLES = [FIXTURES / "document", FIXTURES / "real", BOOST_EXAMPLES / "Camera", BOOST_EXAMPLES / "Keyboard"]
SCREENSHOT = ROOT / "docs" / "img" / "report.png"
#: Set to 1 to write docs/img/report.png again (else the test only checks the committed one).
UPDATE_SCREENSHOTS = os.environ.get("SCLINT_UPDATE_SCREENSHOTS") == "1"
SCREENSHOT_SIZE = (1280, 800)


def big_machine(groups: int = 4, inner: int = 9, fanout: int = 5) -> str:
    """A machine the size of Ceph's peering machine: 4 composites of 9 states (40 states),
    each state with 5 transitions (200 reactions), across the composites."""
    events = [f"Ev{i}" for i in range(2 * fanout)]
    phases = [f"Phase{g}" for g in range(groups)]
    steps = [[f"Step{g}_{i}" for i in range(inner)] for g in range(groups)]

    def state(name: str, context: str, targets: list[str], first_event: int, initial: str = "") -> str:
        reactions = ", ".join(f"sc::transition< {events[first_event + k]}, {t} >" for k, t in enumerate(targets))
        return (
            f"struct {name} : sc::simple_state< {name}, {context}{', ' + initial if initial else ''} > "
            f"{{ typedef mpl::list< {reactions} > reactions; }};"
        )

    lines = [
        *(f"#include <boost/statechart/{h}.hpp>" for h in ("state_machine", "simple_state", "transition")),
        "#include <boost/mpl/list.hpp>",
        "namespace sc = boost::statechart;",
        "namespace mpl = boost::mpl;",
        *(f"struct {e} : sc::event< {e} > {{}};" for e in events),
        *(f"struct {s};" for s in phases + [s for row in steps for s in row]),
        f"struct Peering : sc::state_machine< Peering, {phases[0]} > {{}};",
    ]
    for g in range(groups):
        lines.append(state(phases[g], "Peering", steps[(g + 1) % groups][:fanout], fanout, steps[g][0]))
        for i in range(inner):
            targets = [
                steps[g][(i + 1) % inner],
                steps[g][(i + 2) % inner],
                steps[(g + 1) % groups][i],
                steps[(g + 2) % groups][(i + 3) % inner],
                phases[(g + 3) % groups],
            ]
            lines.append(state(steps[g][i], phases[g], targets, 0))
    return "\n".join(lines) + "\n"


def write_report(folder: Path, *paths: Path) -> Path:
    out = folder / "report.html"
    command = ["report", "--cache-dir", str(FACTS_CACHE), *map(str, paths), "-o", str(out)]
    done = subprocess.run([sys.executable, "-m", "sclint", *command], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def examples(tmp_path_factory) -> Path:
    return write_report(tmp_path_factory.mktemp("examples"), *EXAMPLES)


@pytest.fixture(scope="module")
def big(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("big")
    (folder / "peering.cpp").write_text(big_machine())
    return write_report(folder, folder / "peering.cpp")


def quiet(seen) -> None:
    """What a user's console would show, and what the page asked for: nothing."""
    assert seen.console_errors == []
    assert seen.requests == []


def state_node(part, name: str):
    return part.locator(f'g.state[aria-label="state {name}"]')


def transform(part) -> tuple[float, float, float]:
    """(x, y, scale) of a diagram's view."""
    style = part.locator(".canvas").get_attribute("style")
    x, y, scale = re.fullmatch(r"transform: translate\((\S+)px, (\S+)px\) scale\((\S+)\);", style).groups()
    return float(x), float(y), float(scale)


def machine_section(page, name: str):
    """The section of the machine of this name (the first, for a name two machines share)."""
    heading = page.locator("h2", has_text=re.compile(f"^{re.escape(name)} "))
    return page.locator("section.machine").filter(has=heading).first


def expected_rows(model, machine_name: str, state_path: str):
    """The transition table's rows (cells by column name) out of and into a state."""
    [machine] = [m for m in model.machines.values() if m.name == machine_name]
    rows = table.machine_rows(model, machine)
    namer = Namer(model, machine)
    [usr] = [u for u in machine.states if namer.path(u) == state_path]
    out = [dict(zip(table.COLUMNS, row.cells(), strict=True)) for row in rows if row.reaction.state == usr]
    into = [dict(zip(table.COLUMNS, row.cells(), strict=True)) for row in rows if usr in row.reaction.targets]
    return machine.states[usr], out, into


@pytest.mark.parametrize("which", ["examples", "big", "hostile"])
def test_the_report_loads_from_a_file_without_console_errors_and_fetches_nothing(chromium, request, tmp_path, which):
    path = hostile_page(tmp_path) if which == "hostile" else request.getfixturevalue(which)
    with visit(chromium, path) as seen:
        assert seen.page.locator("section.machine svg.diagram").count() >= 1
        quiet(seen)


def test_clicking_a_state_shows_its_reactions_in_and_out_and_its_source(chromium, examples, in_root):
    model = model_of(*EXAMPLES)
    green, out, into = expected_rows(model, "synchronous", "running/green")
    with visit(chromium, examples) as seen:
        part = machine_section(seen.page, "synchronous")
        state_node(part, "running/green").click()
        details = part.locator(".details")
        assert details.locator("h3.state-name").inner_text() == "running/green"
        # the table's rows: out, event and targets; in, source and event; then kind, location
        # (no action here)
        assert all(not c["action"] for c in out + into)
        shown_out = details.locator(".reactions-out li").all_inner_texts()
        assert shown_out == [f"{c['event']} \u2192 {c['targets']}\n{c['kind']} \u00b7 {c['location']}" for c in out]
        shown_in = details.locator(".reactions-in li").all_inner_texts()
        assert shown_in == [f"{c['state']} \u2014{c['event']}\u2192\n{c['kind']} \u00b7 {c['location']}" for c in into]
        link = details.locator(".source a")
        assert link.inner_text() == f"fixtures/document/traffic_light.cpp:{green.location.line}"
        assert link.get_attribute("href").endswith(f"/fixtures/document/traffic_light.cpp#L{green.location.line}")
        assert state_node(part, "running/green").get_attribute("class") == "node state selected"
        # the state's rows in the transition table are marked
        assert part.locator(".transitions tr.current").count() == len(out)
        quiet(seen)


def test_a_state_shows_how_to_get_here(chromium, examples):
    """The shortest event sequence to the state, as ``sclint path`` gives it, or why
    there is none."""
    with visit(chromium, examples) as seen:
        part = machine_section(seen.page, "synchronous")
        state_node(part, "running/orange").click()
        assert part.locator(".details p.way").inner_text() == "initiate(), then evStartStop, evTimeout, evTimeout"
        part = machine_section(seen.page, "Camera")
        state_node(part, "Shooting/Focused").click()
        way = part.locator(".details p.way").inner_text()
        assert way.startswith("initiate(), then EvShutterHalf, if the react() of the reaction at ")
        assert way.endswith("returns transit< Shooting >()")
        quiet(seen)


def test_a_state_shows_its_findings(chromium, examples):
    with visit(chromium, examples) as seen:
        part = machine_section(seen.page, "Camera")
        state_node(part, "NotShooting/Idle").click()  # an unrelated state first: the details change
        state_node(part, "Shooting/Storing").click()
        findings = part.locator(".details .state-findings li").all_inner_texts()
        assert len(findings) == 1 and "[SC202 missing-reactions-typedef]" in findings[0]
        quiet(seen)


def test_the_keyboard_selects_states_tab_enter_and_arrows(chromium, examples):
    with visit(chromium, examples) as seen:
        page = seen.page
        part = machine_section(page, "Keyboard")
        part.locator('[data-action="actual"]').click()
        for _ in range(5):
            page.keyboard.press("Tab")
            if page.evaluate("document.activeElement.matches('g.state')"):
                break
        first = page.evaluate("document.activeElement.getAttribute('aria-label')")
        assert first and first.startswith("state ")
        page.keyboard.press("Enter")
        assert "state " + part.locator(".details h3.state-name").inner_text() == first
        seen_names = {first}
        for key in ("ArrowDown", "ArrowRight", "ArrowDown", "ArrowLeft"):
            page.keyboard.press(key)
            now = page.evaluate("document.activeElement.getAttribute('aria-label')")
            assert "state " + part.locator(".details h3.state-name").inner_text() == now
            seen_names.add(now)
        assert len(seen_names) >= 3  # the arrows moved between states
        quiet(seen)


def test_an_arrow_from_an_inner_state_goes_to_a_state_beside_it_not_out(chromium, examples):
    """↓ from Idle went to NotShooting, the outer state whose box holds it."""
    with visit(chromium, examples) as seen:
        page = seen.page
        part = machine_section(page, "Camera")
        part.locator('[data-action="actual"]').click()
        inner = state_node(part, "NotShooting/Idle")
        inner.click()
        inner.focus()
        for key in ("ArrowDown", "ArrowUp", "ArrowRight", "ArrowLeft"):
            inner.focus()
            page.keyboard.press(key)
            now = page.evaluate("document.activeElement.getAttribute('aria-label')")
            assert now not in ("state NotShooting", "state Camera"), key
        quiet(seen)


def visible_findings(page) -> list[tuple[str, str]]:
    rows = page.locator(".findings tbody tr:visible")
    return [(row.get_attribute("data-rule"), row.get_attribute("data-severity")) for row in rows.all()]


def test_the_findings_filter_by_rule_and_by_severity(chromium, examples):
    with visit(chromium, examples) as seen:
        page = seen.page
        every = visible_findings(page)
        assert len({rule for rule, _ in every}) >= 3 and len({severity for _, severity in every}) == 3
        page.select_option("#rule-filter", "SC202")
        assert visible_findings(page) == [f for f in every if f[0] == "SC202"] != []
        page.select_option("#rule-filter", "")
        page.select_option("#severity-filter", "error")
        errors = [f for f in every if f[1] == "error"]
        assert visible_findings(page) == errors != []
        assert page.inner_text("#findings-shown") == f"{len(errors)} of {len(every)} shown"
        page.select_option("#rule-filter", "SC202")
        assert visible_findings(page) == []  # SC202 gives notes only
        page.select_option("#severity-filter", "")
        page.select_option("#rule-filter", "")
        assert visible_findings(page) == every
        quiet(seen)


def test_a_finding_leads_to_its_state_in_the_diagram(chromium, examples):
    with visit(chromium, examples) as seen:
        row = seen.page.locator('.findings tbody tr[data-rule="SC101"]').first
        row.locator("button.goto").click()
        node = seen.page.locator(f'g.state[data-state="{row.get_attribute("data-state")}"]')
        assert "selected" in node.get_attribute("class").split()
        part = seen.page.locator("section.machine", has=node)
        assert part.locator(".details h3.state-name").inner_text() == "MotionBase/close_to_target"
        view, box = part.locator(".viewport").bounding_box(), node.bounding_box()
        assert view["x"] <= box["x"] and box["x"] + box["width"] <= view["x"] + view["width"]
        assert view["y"] <= box["y"] and box["y"] + box["height"] <= view["y"] + view["height"]
        assert 0 <= view["y"] < seen.page.viewport_size["height"]  # scrolled to the diagram
        quiet(seen)


def test_a_big_machine_fits_pans_and_zooms(chromium, big):
    with visit(chromium, big) as seen:
        page = seen.page
        part = page.locator("section.machine").first
        viewport = part.locator(".viewport")
        viewport.scroll_into_view_if_needed()  # the mouse works on what is in sight
        view = viewport.bounding_box()
        x0, y0, fitted = transform(part)
        width = page.evaluate("document.querySelector('svg.diagram').width.baseVal.value")
        assert width > 3000 and fitted < 0.3 and width * fitted <= view["width"]  # all of it in sight
        page.mouse.move(view["x"] + view["width"] / 2, view["y"] + view["height"] / 2)
        before = part.locator(".canvas").get_attribute("style")
        page.mouse.wheel(0, -600)
        page.wait_for_function("old => document.querySelector('.canvas').getAttribute('style') !== old", arg=before)
        _, _, zoomed = transform(part)
        assert zoomed > fitted * 1.5
        part.locator('[data-action="zoom-out"]').click()
        assert transform(part)[2] == pytest.approx(zoomed / 1.25, rel=1e-4)  # CSS keeps 6 digits
        x1, y1, scale = transform(part)
        start = (view["x"] + 20, view["y"] + 20)  # a corner: no state there
        page.mouse.move(*start)
        page.mouse.down()
        page.mouse.move(start[0] + 120, start[1] + 60, steps=6)
        page.mouse.up()
        assert transform(part) == pytest.approx((x1 + 120, y1 + 60, scale), rel=1e-4)
        assert part.locator("g.state.selected").count() == 0  # a drag selects nothing
        part.locator('[data-action="actual"]').click()
        assert transform(part)[2] == pytest.approx(1)
        part.locator('[data-action="fit"]').click()
        assert transform(part) == pytest.approx((x0, y0, fitted), rel=1e-4)
        quiet(seen)


def test_the_focus_view_shows_a_state_with_its_parents_and_neighbours(chromium, big, in_root):
    model = model_of(big.parent / "peering.cpp")
    [machine] = model.machines.values()
    usr = next(u for u, s in machine.states.items() if s.name == "Step1_3")
    sources = {r.state for r in machine.reactions() if usr in r.targets}
    targets = {t for r in machine.states[usr].reactions for t in r.targets}
    expected = {machine.states[u].name for u in {usr, *machine.ancestors(usr), *sources, *targets}}
    with visit(chromium, big) as seen:
        page = seen.page
        part = page.locator("section.machine").first
        key = state_node(part, "Phase1/Step1_3").get_attribute("data-state")
        part.locator(f'.transitions tr[data-state="{key}"]').first.click()  # a row leads to its state
        assert part.locator(".details h3.state-name").inner_text() == "Phase1/Step1_3"
        before = transform(part)
        part.locator('[data-action="focus"]').click()
        assert part.locator('[data-action="focus"]').get_attribute("aria-pressed") == "true"
        focused = part.locator("g.state.in-focus").evaluate_all("nodes => nodes.map(n => n.getAttribute('aria-label'))")
        assert {label.rpartition("/")[2].removeprefix("state ") for label in focused} == expected
        into = [r for r in machine.reactions() if usr in r.targets]
        # each arrow: its label (a node of its own) and the two edges through it
        arrows = len(into) + len(machine.states[usr].reactions)
        assert part.locator("g.node.in-focus[data-from]").count() == arrows == 10
        assert part.locator("g.edge.in-focus").count() == 2 * arrows
        far = state_node(part, "Phase3/Step3_8")
        assert far.evaluate("n => getComputedStyle(n).opacity") == "0.12"
        card = part.locator(".focus-card")
        assert card.locator(".in li").count() == 5 and card.locator(".out li").count() == 5
        assert card.locator(".self .name").inner_text() == "Phase1/Step1_3"
        assert transform(part) != before
        page.keyboard.press("Escape")
        assert part.locator('[data-action="focus"]').get_attribute("aria-pressed") == "false"
        assert part.locator("g.state.in-focus").count() == 0 and card.is_hidden()
        quiet(seen)


def test_hostile_names_stay_text(chromium, tmp_path):
    dialogs = []
    with visit(chromium, hostile_page(tmp_path)) as seen:
        page = seen.page
        page.on("dialog", lambda dialog: dialogs.append(dialog.message) or dialog.dismiss())
        assert page.evaluate("document.querySelectorAll('img').length") == 0
        part = page.locator("section.machine").first
        state_node(part, f"A{HOSTILE}").click()
        assert part.locator(".details h3.state-name").inner_text() == f"A{HOSTILE}"
        assert HOSTILE in page.locator(".findings tbody td").nth(2).inner_text()
        assert page.evaluate("document.querySelectorAll('img').length") == 0 and dialogs == []
        quiet(seen)


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", "not a PNG"
    return struct.unpack(">II", data[16:24])


def test_the_readme_screenshot(chromium, examples, tmp_path):
    """Made here: a state selected in the old motion machine, whose unreachable state the
    2013 thesis found.  Written to docs/img/ only with SCLINT_UPDATE_SCREENSHOTS=1, so a
    test run leaves a clean clone clean; the committed one must be this test's size."""
    with visit(chromium, examples, viewport=SCREENSHOT_SIZE) as seen:
        page = seen.page
        part = page.locator("section.machine", has=page.locator("h2 small", has_text="motion_old.cpp"))
        state_node(part, "MotionBase/movement").click()
        part.locator("h2").evaluate("heading => heading.scrollIntoView({block: 'start'})")
        shot = tmp_path / "report.png"
        page.screenshot(path=str(shot))
        quiet(seen)
    assert png_size(shot.read_bytes()) == SCREENSHOT_SIZE
    if UPDATE_SCREENSHOTS:
        SCREENSHOT.write_bytes(shot.read_bytes())
    assert SCREENSHOT.is_file(), "docs/img/report.png is missing: run SCLINT_UPDATE_SCREENSHOTS=1 pytest -k screenshot"
    assert png_size(SCREENSHOT.read_bytes()) == SCREENSHOT_SIZE
    assert SCREENSHOT.stat().st_size > 20_000  # a picture, not a blank page
