"""Every fixture's PlantUML export drawn by PlantUML itself (its jar, fetched by make test).

Only PlantUML says what it makes of what we write: each diagram is what ``sclint export
FILE --format plantuml --findings`` writes for each machine, and must draw without an
error; in the picture, every state must stand inside its parent composite, and an
orthogonal state's states inside their own region, one region each.  All diagrams are
drawn by one Java process, once per run.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from renderers import (
    PlantumlPicture,
    drawn_inputs,
    drawn_model,
    plantuml_picture,
    render_plantuml,
    shared_between_workers,
)
from sclint.model import Machine, State
from sclint.reporters.names import distinct_ids
from sclint.reporters.plantuml import plantuml_name, to_plantuml
from sclint.rules import run_all


def file_name(name: str, machine: str) -> str:
    return plantuml_name(f"{name}-{machine}").replace("__", "_")


@pytest.fixture(scope="session")
def drawn(tmp_path_factory, drawn_models) -> Path:
    """The folder where every machine of drawn_inputs() was drawn (once, whichever worker asks first)."""
    with shared_between_workers(tmp_path_factory, "plantuml") as (folder, made):
        if not made:
            files = []
            for name in drawn_inputs():
                model = drawn_model(name)
                findings = run_all(model)
                names = distinct_ids([(usr, file_name(name, m.name)) for usr, m in model.machines.items()], str)
                for usr in model.machines:
                    path = folder / f"{names[usr]}.puml"
                    path.write_text(to_plantuml(model, usr, findings, link_from=str(folder)), encoding="utf-8")
                    files.append(path)
            done = render_plantuml(files)
            (folder / "plantuml.log").write_text(f"exit {done.returncode}\n{done.stdout}{done.stderr}")
    return folder


def machines_of(name: str) -> list[tuple[str, Machine]]:
    model = drawn_model(name)
    names = distinct_ids([(usr, file_name(name, m.name)) for usr, m in model.machines.items()], str)
    return [(names[usr], machine) for usr, machine in model.machines.items()]


def picture_of(drawn: Path, file: str) -> PlantumlPicture:
    svg = drawn / f"{file}.svg"
    assert svg.exists(), f"PlantUML drew no {file}.svg:\n{(drawn / 'plantuml.log').read_text()}"
    return plantuml_picture(svg.read_text(encoding="utf-8"))


def test_plantuml_draws_every_diagram_without_an_error(drawn):
    log = (drawn / "plantuml.log").read_text()
    assert log.startswith("exit 0\n"), log
    assert "rror" not in log, log


def regions_of(parent: State, machine: Machine) -> int:
    return max([len(parent.initial)] + [child.region + 1 for child in machine.children(parent.usr)])


@pytest.mark.parametrize("name", drawn_inputs())
def test_plantuml_draws_every_state_inside_its_parent_and_region(in_root, drawn, name):
    wrong = []
    for file, machine in machines_of(name):
        picture = picture_of(drawn, file)
        for state in machine.states.values():
            box = picture.states.get(state.name)
            if box is None:
                wrong.append(f"{state.name} is not drawn")
                continue
            if state.parent in machine.states:
                around = picture.states.get(machine.states[state.parent].name)
                if around is None or not box.inside(around):
                    wrong.append(f"{state.name} is drawn outside {machine.states[state.parent].name}")
        for parent in (s for s in machine.states.values() if regions_of(s, machine) > 1):
            around = picture.states.get(parent.name)
            if around is None:
                continue  # said above
            regions = picture.regions_of(around)
            if len(regions) != regions_of(parent, machine):
                wrong.append(f"{parent.name} is drawn with {len(regions)} regions, not {regions_of(parent, machine)}")
                continue
            for child in machine.children(parent.usr):
                box = picture.states.get(child.name)
                holding = [i for i, region in enumerate(regions) if box is not None and box.inside(region)]
                if box is not None and holding != [child.region]:
                    wrong.append(f"{child.name} of region {child.region} of {parent.name} is drawn in {holding}")
    assert not wrong, "\n".join(wrong)
