"""Which machines ``model``, ``table``, ``diagram`` and ``report`` show: with a compile
database every unit is analysed, and the paths named choose the machines (those with
their class or a state in them, or that a named source includes), as they choose ``check``'s findings; ``--machine``
takes a glob of the qualified or the unqualified name."""

from __future__ import annotations

import json

import pytest

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, main

MACHINE = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
namespace {ns} {{
struct EvNext : sc::event< EvNext > {{}};
struct Off;
struct {name} : sc::state_machine< {name}, Off > {{}};
struct On;
struct Off : sc::simple_state< Off, {name} > {{ typedef sc::transition< EvNext, On > reactions; }};
struct On : sc::simple_state< On, {name} > {{ typedef sc::transition< EvNext, Off > reactions; }};
inline void run() {{ {name} m; m.initiate(); m.process_event( EvNext() ); }}
}}
"""

#: Three machines in three folders, one database for all of them.
MACHINES = {"camera": ("cam", "Camera"), "lens": ("cam", "LensDrive"), "door": ("home", "Door")}


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    """The project, made once: its facts are cached, so each command parses nothing again."""
    tmp_path = tmp_path_factory.mktemp("machines")
    entries = []
    for folder, (ns, name) in MACHINES.items():
        (tmp_path / folder).mkdir()
        (tmp_path / folder / f"{folder}.cpp").write_text(MACHINE.format(ns=ns, name=name))
        entries.append({"directory": str(tmp_path), "file": f"{folder}/{folder}.cpp", "arguments": ["c++", "-c"]})
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "compile_commands.json").write_text(json.dumps(entries))
    return tmp_path


@pytest.fixture
def project(tree, monkeypatch):
    monkeypatch.chdir(tree)
    monkeypatch.setenv("SCLINT_CACHE_DIR", str(tree / "cache"))
    return tree


def shown(capsys, *argv) -> list[str]:
    """The machines a command shows (model and table as JSON, diagram as Mermaid's frames)."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == EXIT_CLEAN, err
    if argv[0] in ("model", "table"):
        return sorted(machine["name"] for machine in json.loads(out)["machines"])
    return sorted(line.split()[1] for line in out.splitlines() if line.startswith("%% machine "))


def test_paths_choose_the_machines_every_command_shows(project, capsys):
    assert shown(capsys, "model") == ["cam::Camera", "cam::LensDrive", "home::Door"]
    assert shown(capsys, "model", "camera/") == ["cam::Camera"]
    assert shown(capsys, "table", "camera/", "door/door.cpp", "--format", "json") == ["cam::Camera", "home::Door"]
    assert main(["diagram", "lens/", "-o", "lens.mmd"]) == EXIT_CLEAN
    assert "LensDrive" in (project / "lens.mmd").read_text()
    assert "Camera" not in (project / "lens.mmd").read_text()
    assert main(["report", "door/", "-o", "door.html"]) == EXIT_CLEAN
    report = (project / "door.html").read_text()
    assert "home::Door" in report and "cam::Camera" not in report


@pytest.mark.parametrize(
    ("pattern", "machines"),
    [
        ("Camera", ["cam::Camera"]),
        ("cam::*", ["cam::Camera", "cam::LensDrive"]),
        ("*Dr*", ["cam::LensDrive"]),
        ("D*", ["home::Door"]),
        ("home::Door", ["home::Door"]),
    ],
)
def test_machine_takes_a_glob_of_the_qualified_or_the_short_name(project, capsys, pattern, machines):
    assert shown(capsys, "model", "--machine", pattern) == machines
    assert shown(capsys, "table", "--machine", pattern, "--format", "json") == machines


def test_a_glob_that_matches_no_machine_names_the_machines_there_are(project, capsys):
    for command in (["model"], ["table"], ["diagram", "-o", "x.mmd"], ["report", "-o", "x.html"]):
        assert main([*command, "--machine", "Toaster*"]) == EXIT_FAILURE
        err = capsys.readouterr().err
        assert "no machine named 'Toaster*' (machines: cam::Camera, cam::LensDrive, home::Door)" in err
    assert not (project / "x.mmd").exists()
    assert not (project / "x.html").exists()


def test_a_diagram_of_paths_without_a_machine_says_which_machines_there_are(project, capsys):
    (project / "util").mkdir(exist_ok=True)
    (project / "util" / "strings.cpp").write_text("int length() { return 0; }\n")
    assert main(["diagram", "util/", "-o", "x.mmd"]) == EXIT_FAILURE
    err = capsys.readouterr().err
    known = "cam::Camera, cam::LensDrive, home::Door"
    assert f"no machine is in util/ or included by a source there (machines: {known})" in err


def test_a_source_folder_chooses_the_machines_its_sources_include(tmp_path, monkeypatch, capsys):
    """The layout of a library: the machine in headers under include/, the sources in src/
    include them; ``sclint diagram src/`` is the README's pre-commit hook's command."""
    (tmp_path / "include").mkdir()
    (tmp_path / "include" / "gate.hpp").write_text(MACHINE.format(ns="yard", name="Gate"))
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "gate.cpp").write_text('#include "gate.hpp"\nint main() { yard::run(); }\n')
    (tmp_path / "src" / "other.cpp").write_text("int other() { return 1; }\n")
    entries = [
        {"directory": str(tmp_path), "file": f"src/{name}", "arguments": ["c++", "-Iinclude", "-c"]}
        for name in ("gate.cpp", "other.cpp")
    ]
    (tmp_path / "compile_commands.json").write_text(json.dumps(entries))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SCLINT_CACHE_DIR", str(tmp_path / "cache"))
    assert shown(capsys, "model", "src/") == ["yard::Gate"]
    assert main(["diagram", "src/", "-o", "gate.mmd"]) == EXIT_CLEAN
    assert "%% machine yard::Gate" in (tmp_path / "gate.mmd").read_text()
    assert shown(capsys, "model", "src/other.cpp") == []
