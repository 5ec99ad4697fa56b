"""``sclint diagram``: formats by extension, one file per machine, Graphviz missing."""

from __future__ import annotations

from paths import FIXTURES
from sclint.cli import diagram as diagram_command
from sclint.cli import main
from sclint.cli.diagram import machine_file_names
from sclint.model import Location, Machine
from sclint.reporters.mermaid import FRONT_MATTER, LAYOUTS

SEVERAL = str(FIXTURES / "constructs" / "several_machines.cpp")
TRAFFIC = str(FIXTURES / "document" / "traffic_light.cpp")


def test_extension_picks_the_format(in_root, tmp_path):
    starts = [
        ("d.dot", b"digraph"),
        ("d.svg", b"<?xml"),
        ("d.png", b"\x89PNG"),
        ("d.pdf", b"%PDF"),
        ("d.mmd", FRONT_MATTER.encode() + b"stateDiagram-v2"),
    ]
    for name, start in starts:
        assert main(["diagram", TRAFFIC, "-o", str(tmp_path / name)]) == 0
        assert (tmp_path / name).read_bytes().startswith(start), name


def test_dash_writes_dot_to_stdout(in_root, capsys):
    assert main(["diagram", TRAFFIC, "-o", "-"]) == 0
    assert capsys.readouterr().out.startswith("digraph statechart {")


def test_machine_placeholder_writes_one_file_per_machine(in_root, tmp_path):
    assert main(["diagram", SEVERAL, "-o", str(tmp_path / "{machine}.dot")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["Fan.dot", "Lamp.dot", "Tank.dot"]
    lamp = (tmp_path / "Lamp.dot").read_text()
    assert "LampOn" in lamp and "FanFast" not in lamp


def test_without_placeholder_all_machines_share_one_drawing_each_in_its_frame(in_root, tmp_path):
    out = tmp_path / "all.dot"
    assert main(["diagram", SEVERAL, "-o", str(out)]) == 0
    assert out.read_text().count('subgraph "cluster.c_3A.S.') >= 3 + 1  # three frames, plus FanRunning


def test_machine_option_selects_by_short_name(in_root, tmp_path, capsys):
    out = tmp_path / "fan.mmd"
    assert main(["diagram", SEVERAL, "--machine", "Fan", "-o", str(out)]) == 0
    assert "FanSlow" in out.read_text() and "Lamp" not in out.read_text()
    assert main(["diagram", SEVERAL, "--machine", "Nope", "-o", str(out)]) == 2
    assert "no machine named 'Nope' (machines: Fan, Lamp, Tank)" in capsys.readouterr().err


def test_unknown_extension_is_a_usage_error(in_root, tmp_path, capsys):
    assert main(["diagram", TRAFFIC, "-o", str(tmp_path / "d.txt")]) == 2
    assert "unknown diagram format '.txt'" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_findings_are_drawn(in_root, tmp_path):
    out = tmp_path / "motion.dot"
    assert main(["diagram", str(FIXTURES / "document" / "motion_old.cpp"), "-o", str(out)]) == 0
    lines = out.read_text().splitlines()
    close = next(line for line in lines if line.strip().startswith('"c_3A.S.close_5Fto_5Ftarget" ['))
    assert 'style="rounded,dashed"' in close and "SC101" in close


def test_missing_graphviz_still_writes_the_dot_and_says_what_to_install(in_root, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    out = tmp_path / "d.svg"
    assert main(["diagram", TRAFFIC, "-o", str(out)]) == 2
    assert not out.exists()
    assert (tmp_path / "d.dot").read_text().startswith("digraph statechart {")
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'dot' not found" in err[0] and "apt-get install graphviz" in err[0]


UNREACHABLE_SOURCE = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
struct EvGo : sc::event< EvGo > {};
struct Idle;
struct Robot : sc::state_machine< Robot, Idle > {};
struct Idle : sc::simple_state< Idle, Robot >
{
  typedef sc::transition< EvGo, Idle > reactions;
};
struct Parked : sc::simple_state< Parked, Robot >%s
{
  typedef sc::transition< EvGo, Idle > reactions;
};
"""


def parked_statement(tmp_path, comment: str = "", config: str | None = None) -> str:
    source = tmp_path / "robot.cpp"
    source.write_text(UNREACHABLE_SOURCE % comment)
    if config is not None:
        (tmp_path / ".sclint.toml").write_text(config)
    out = tmp_path / "robot.dot"
    assert main(["diagram", str(source), "-o", str(out)]) == 0
    return next(line for line in out.read_text().splitlines() if line.strip().startswith('"c_3A.S.Parked" ['))


def test_diagrams_honour_suppression_comments_and_the_configuration(tmp_path):
    """A diagram shows the findings `sclint check` reports: a NOSCLINT comment or an
    ignored rule leaves the unreachable state drawn as any other."""
    assert 'style="rounded,dashed"' in parked_statement(tmp_path)
    suppressed = parked_statement(tmp_path, "  // NOSCLINT(SC101)")
    assert 'style="rounded"' in suppressed and "SC101" not in suppressed
    ignored = parked_statement(tmp_path, config='ignore = ["unreachable-state"]\n')
    assert 'style="rounded"' in ignored and "SC101" not in ignored


def test_mermaid_layout_is_dagre_unless_the_flag_or_the_configuration_asks_for_elk(tmp_path):
    """ELK's front matter only on request (GitHub's Mermaid cannot draw it); the flag
    replaces the configuration's mermaid-layout."""
    source = tmp_path / "robot.cpp"
    source.write_text(UNREACHABLE_SOURCE % "")
    out = tmp_path / "robot.mmd"

    def front_matter(*flags: str) -> str:
        assert main(["diagram", str(source), "-o", str(out), *flags]) == 0
        return out.read_text().split("stateDiagram-v2\n")[0]

    assert front_matter() == LAYOUTS["dagre"] == FRONT_MATTER
    assert front_matter("--mermaid-layout", "elk") == LAYOUTS["elk"] == "---\nconfig:\n  layout: elk\n---\n"
    (tmp_path / ".sclint.toml").write_text('mermaid-layout = "elk"\n')
    assert front_matter() == LAYOUTS["elk"]
    assert front_matter("--mermaid-layout", "dagre") == LAYOUTS["dagre"]


def test_machines_named_alike_get_a_file_each_told_apart_by_source_and_the_run_says_so(
    in_root, tmp_path, monkeypatch, capsys
):
    """The 2013 thesis's two versions of FSMMotion, two programs in one folder."""
    written = []
    monkeypatch.setattr(
        diagram_command, "write_output", lambda path, text: written.append(path) or (tmp_path / path).write_text(text)
    )
    assert main(["diagram", str(FIXTURES / "document"), "-o", "{machine}.mmd"]) == 0
    assert len(written) == len(set(written)) == 9  # no file written twice
    assert {"FSMMotion-motion_new.mmd", "FSMMotion-motion_old.mmd"} <= set(written) and "FSMMotion.mmd" not in written
    for stem in ("motion_new", "motion_old"):
        assert (
            f"%% machine FSMMotion (fixtures/document/{stem}.cpp:" in (tmp_path / f"FSMMotion-{stem}.mmd").read_text()
        )
    [line] = capsys.readouterr().err.splitlines()
    assert line == (
        "sclint: 2 machines would share one file name; writing "
        "FSMMotion-motion_new.mmd (FSMMotion of fixtures/document/motion_new.cpp), "
        "FSMMotion-motion_old.mmd (FSMMotion of fixtures/document/motion_old.cpp)"
    )


def test_file_names_stay_distinct_when_source_stems_are_alike_too():
    def machine(usr, name, file, line=1):
        return Machine(usr=usr, name=name, kind="sync", location=Location(file, line, 1))

    machines = [
        machine("1", "Door", "a/door.cpp"),
        machine("2", "Door", "b/door.cpp"),
        machine("3", "ns::Door", "c/ns.cpp"),
        machine("4", "ns_Door", "c/flat.cpp"),
        machine("5", "Lamp", "a/door.cpp"),
    ]
    assert machine_file_names(machines) == {
        "1": "Door-door-1",
        "2": "Door-door-2",
        "3": "ns_Door-ns",
        "4": "ns_Door-flat",
        "5": "Lamp",
    }
