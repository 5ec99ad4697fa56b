"""Every fixture's Mermaid diagram drawn by the real Mermaid (tools/, in Debian's chromium).

Golden files say what we write; only Mermaid says what it makes of it.  Each diagram is
what ``sclint diagram FILE -o x.mmd`` writes, and must render; in the picture, every state
must stand inside its parent composite, and an orthogonal state's states inside their
own region, one region each.  All diagrams are drawn in one chromium, once per run
(conftest.pictures).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from renderers import (
    TOOLS,
    Box,
    MermaidPicture,
    diagram_name,
    drawn_inputs,
    drawn_model,
    mermaid_picture,
    require_mermaid,
)
from sclint.model import Machine, State
from sclint.reporters.diagram import diagram
from sclint.reporters.mermaid import mermaid_ids, to_mermaid
from sclint.rules import run_all

#: Diagrams the real Mermaid draws wrong today, with their defect (strict: when the fix
#: lands the test fails until the mark is removed).
DEFECTS: dict[str, str] = {}
RENDER_DEFECTS: dict[str, str] = {}


def marked(names: list[str], defects: dict[str, str]) -> list:
    return [
        pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=defects[n])) if n in defects else n for n in names
    ]


def mermaid_of(name: str, layout: str = "dagre") -> str:
    """What ``sclint diagram`` writes to a .mmd file: all machines of the input, with findings."""
    model = drawn_model(name)
    return to_mermaid(model, run_all(model), layout=layout)


def picture_of(pictures: Path, name: str) -> MermaidPicture:
    picture = mermaid_picture(pictures, diagram_name(name))
    assert picture.error is None, f"Mermaid cannot draw {diagram_name(name)}.mmd:\n{picture.error}"
    return picture


@pytest.mark.parametrize("name", marked(drawn_inputs(), RENDER_DEFECTS))
def test_mermaid_renders_without_error(pictures, name):
    picture = picture_of(pictures, name)
    assert picture.svg.startswith("<svg")


def regions_of(parent: State, machine: Machine) -> int:
    return max([len(parent.initial)] + [child.region + 1 for child in machine.children(parent.usr)])


def region_around(picture: MermaidPicture, box: Box, parent: Box) -> int | None:
    """The innermost region of the picture inside ``parent`` that holds ``box``."""
    holding = [
        (region.area(), i) for i, region in enumerate(picture.regions) if region.inside(parent) and box.inside(region)
    ]
    return min(holding)[1] if holding else None


@pytest.mark.parametrize("name", marked(drawn_inputs(), DEFECTS))
def test_mermaid_draws_every_state_inside_its_parent_and_region(in_root, pictures, name):
    picture = picture_of(pictures, name)
    model = drawn_model(name)
    ids = mermaid_ids(diagram(model, []))
    wrong = []
    for machine in model.machines.values():
        for state in machine.states.values():
            box = picture.box(ids[state.usr])
            if box is None:
                wrong.append(f"{state.name} is not drawn")
                continue
            # the machine is drawn (as a frame) only when the diagram holds several
            around = picture.box(ids[state.parent]) if state.parent in ids else None
            if state.parent in machine.states or around is not None:
                if around is None or not box.inside(around):
                    wrong.append(f"{state.name} is drawn outside {model.name(state.parent)}")
        for parent in (s for s in machine.states.values() if regions_of(s, machine) > 1):
            around = picture.box(ids[parent.usr])
            if around is None:
                continue  # said above
            drawn_in: dict[int, set[int | None]] = {}
            for child in machine.children(parent.usr):
                box = picture.box(ids[child.usr])
                if box is not None:
                    drawn_in.setdefault(child.region, set()).add(region_around(picture, box, around))
            for region, dividers in sorted(drawn_in.items()):
                if None in dividers or len(dividers) > 1:
                    wrong.append(f"the states of region {region} of {parent.name} are not drawn inside one region")
            drawn = [next(iter(d)) for d in drawn_in.values() if len(d) == 1]
            if len(set(drawn)) < len(drawn):
                wrong.append(f"states of different regions of {parent.name} are drawn in one region")
    assert not wrong, "\n".join(wrong)


def test_mmdc_draws_a_diagram_offline_as_the_tests_measure_it(in_root, pictures, tmp_path):
    """mermaid-cli's own command, as a user runs it, with the puppeteer config of tools/:
    every state where the pictures the tests measure (render-diagrams.mjs) have it, with
    each layout (one Markdown file of both drawings: one browser)."""
    require_mermaid()
    source = tmp_path / "keyboard.md"
    blocks = [mermaid_of("document/keyboard.cpp", layout) for layout in ("dagre", "elk")]
    source.write_text("".join(f"```mermaid\n{block}```\n\n" for block in blocks), encoding="utf-8")
    done = subprocess.run(
        [
            str(TOOLS / "node_modules" / ".bin" / "mmdc"),
            "-p",
            str(TOOLS / "puppeteer-config.json"),
            "-q",
            "-i",
            str(source),
            "-o",
            str(tmp_path / "keyboard.out.md"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    for number, measured in ((1, "keyboard"), (2, "keyboard.elk")):
        svg = (tmp_path / f"keyboard.out-{number}.svg").read_text()
        assert all(f"-state-{state}-" in svg for state in ("NumLockOff", "CapsLockOn", "ScrollLockOff"))
        assert node_places(svg) == node_places((pictures / "document" / f"{measured}.svg").read_text()), measured


def node_places(svg: str) -> list[tuple[str, str]]:
    """(state, translate) of every node of a Mermaid SVG, its diagram's id left out, and
    the random part of the ids Mermaid makes for a region's pseudo-states."""
    places = re.findall(r'<g class="node [^"]*" id="[^"]*-state-([^"]*)-\d+"[^>]* transform="([^"]*)"', svg)
    assert places, "no state found in the SVG"
    return [(re.sub(r"^id-[\w-]+", "id", state), place) for state, place in places]
