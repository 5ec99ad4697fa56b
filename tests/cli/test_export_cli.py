"""``sclint export``: one machine a file, ``{machine}`` as for ``diagram``, the formats'
names for C++ names (two that the formats' rules make alike stay apart)."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from paths import FIXTURES
from sclint.cli import main

SEVERAL = str(FIXTURES / "constructs" / "several_machines.cpp")
TRAFFIC = str(FIXTURES / "document" / "traffic_light.cpp")
OLD_MOTION = str(FIXTURES / "document" / "motion_old.cpp")
SCXML = "{http://www.w3.org/2005/07/scxml}"
SCLINT = "{urn:sclint:boost-statechart}"

#: Two states whose names each format's rule for identifiers makes alike: ``a::S`` and
#: ``a_S`` (a door whose latch is a class in a namespace, beside a flat helper state).
ALIKE = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/transition.hpp>

namespace sc = boost::statechart;

struct EvFlip : sc::event< EvFlip > {};
struct a_S;
namespace a { struct S; }
struct Door : sc::state_machine< Door, a_S > {};
struct a_S : sc::simple_state< a_S, Door > {
  typedef sc::transition< EvFlip, a::S > reactions;
};
namespace a {
struct S : sc::simple_state< S, Door > {
  typedef sc::transition< EvFlip, a_S > reactions;
};
}
"""


@pytest.mark.parametrize("fmt", ["plantuml", "scxml", "xstate"])
def test_one_machine_goes_to_stdout(in_root, capsys, fmt):
    assert main(["export", TRAFFIC, "--format", fmt]) == 0
    out = capsys.readouterr().out
    start = {"plantuml": "@startuml", "scxml": "<?xml", "xstate": "{"}[fmt]
    assert out.startswith(start) and "running" in out


def test_several_machines_need_the_placeholder_or_machine(in_root, tmp_path, capsys):
    out = tmp_path / "all.scxml"
    assert main(["export", SEVERAL, "--format", "scxml", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "3 machines (Fan, Lamp, Tank) cannot share" in err and "{machine}.scxml" in err
    assert not out.exists()
    assert main(["export", SEVERAL, "--format", "scxml"]) == 2
    assert "cannot share stdout" in capsys.readouterr().err


def test_machine_placeholder_writes_one_file_per_machine(in_root, tmp_path):
    assert main(["export", SEVERAL, "--format", "xstate", "-o", str(tmp_path / "{machine}.json")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["Fan.json", "Lamp.json", "Tank.json"]
    lamp = json.loads((tmp_path / "Lamp.json").read_text())
    assert lamp["id"] == "Lamp" and "LampOn" in lamp["states"]


def test_machine_option_chooses_one(in_root, capsys):
    assert main(["export", SEVERAL, "--format", "plantuml", "--machine", "Fan"]) == 0
    out = capsys.readouterr().out
    assert "FanSlow" in out and "Lamp" not in out
    assert main(["export", SEVERAL, "--format", "plantuml", "--machine", "Nope"]) == 2
    assert "no machine named 'Nope' (machines: Fan, Lamp, Tank)" in capsys.readouterr().err


def test_the_extension_picks_the_format_when_none_is_given(in_root, tmp_path, capsys):
    for name, start in (("d.puml", "@startuml"), ("d.scxml", "<?xml"), ("d.json", "{")):
        assert main(["export", TRAFFIC, "-o", str(tmp_path / name)]) == 0
        assert (tmp_path / name).read_text().startswith(start), name
    assert main(["export", TRAFFIC, "-o", str(tmp_path / "d.txt")]) == 2
    assert "--format says what to write to '.txt' files: plantuml, scxml or xstate" in capsys.readouterr().err
    assert main(["export", TRAFFIC]) == 2
    assert "--format says what to write to stdout" in capsys.readouterr().err


def test_unknown_placeholder_and_format_are_usage_errors(in_root, tmp_path, capsys):
    assert main(["export", SEVERAL, "--format", "scxml", "-o", str(tmp_path / "{name}.scxml")]) == 2
    assert "unknown placeholder {name}" in capsys.readouterr().err
    assert main(["export", SEVERAL, "--format", "svg"]) == 2
    assert "invalid choice: 'svg'" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_findings_only_when_asked(in_root, capsys):
    assert main(["export", OLD_MOTION, "--format", "plantuml"]) == 0
    assert "SC101" not in capsys.readouterr().out
    assert main(["export", OLD_MOTION, "--format", "plantuml", "--findings"]) == 0
    drawn = capsys.readouterr().out
    assert "##[dashed]gray" in drawn and "SC101: state 'close_to_target' cannot be entered" in drawn
    assert main(["export", OLD_MOTION, "--format", "scxml", "--findings"]) == 0
    assert "<!-- SC101: state 'close_to_target' cannot be entered" in capsys.readouterr().out
    assert main(["export", OLD_MOTION, "--format", "xstate", "--findings"]) == 0
    state = state_named(json.loads(capsys.readouterr().out), "close_to_target")
    assert any("SC101" in finding for finding in state["meta"]["sclint"]["findings"])


def state_named(config: dict, key: str) -> dict:
    """A state of an XState config, at any depth, by its key."""
    for name, state in config.get("states", {}).items():
        found = state if name == key else state_named(state, key)
        if found:
            return found
    return {}


def test_names_alike_after_the_formats_rules_stay_apart(tmp_path, capsys):
    source = tmp_path / "door.cpp"
    source.write_text(ALIKE)
    assert main(["export", str(source), "--format", "plantuml"]) == 0
    puml = capsys.readouterr().out
    assert 'state "a::S" as a_S_2 ' in puml and 'state "a_S" as a_S ' in puml
    assert "a_S --> a_S_2 : EvFlip" in puml and "a_S_2 --> a_S : EvFlip" in puml

    assert main(["export", str(source), "--format", "scxml"]) == 0
    root = ET.fromstring(capsys.readouterr().out.split("\n", 1)[1])
    states = {s.get(f"{SCLINT}name"): s for s in root.iter(f"{SCXML}state")}
    assert states["a_S"].get("id") == "a_S" and states["a::S"].get("id") == "a_S-2"
    assert states["a_S"].find(f"{SCXML}transition").get("target") == "a_S-2"

    assert main(["export", str(source), "--format", "xstate"]) == 0
    config = json.loads(capsys.readouterr().out)
    assert config["states"]["a::S"]["id"] == "a::S" and config["states"]["a_S"]["id"] == "a_S"
    assert config["states"]["a_S"]["on"]["EvFlip"][0]["target"] == "#a::S"
