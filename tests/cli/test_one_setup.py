"""Every command, both sides of ``diff`` and the language server read a project's
configuration the same way (``sclint.session.prepare``): its ``extra-args``,
``compile-commands`` and ``exclude`` mean the same machines to all of them, and an
input the configuration excludes whole gives every one of them the same exit 2."""

from __future__ import annotations

import json
import subprocess

import pytest

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, EXIT_FINDINGS, main
from sclint.lsp.analysis import Settings, run_analysis

#: A machine that exists only with the configuration's flag and the database's: a command
#: that forgot either sees no machine at all.  ``Parked`` is entered by nothing (SC101).
MACHINE = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>
namespace sc = boost::statechart;
#if defined(USE_MACHINE) && defined(FROM_DATABASE)
struct EvGo : sc::event< EvGo > {};
struct Idle;
struct Lamp : sc::state_machine< Lamp, Idle > {};
struct On;
struct Idle : sc::simple_state< Idle, Lamp > {
  typedef sc::transition< EvGo, On > reactions;
};
struct On : sc::simple_state< On, Lamp > {
  typedef sc::transition< EvGo, Idle > reactions;
};
struct Parked : sc::simple_state< Parked, Lamp > {
  typedef sc::transition< EvGo, Idle > reactions;
};
void run() {
  Lamp lamp;
  lamp.initiate();
  lamp.process_event( EvGo() );
}
#endif
int main() { return 0; }
"""

#: A second machine, in the file the configuration excludes: no command may show it.
EXCLUDED = MACHINE.replace("Lamp", "Fan").replace("EvGo", "EvSpin")


@pytest.fixture
def project(tmp_path, monkeypatch):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "m.cpp").write_text(MACHINE)
    (tmp_path / "src" / "excluded.cpp").write_text(EXCLUDED)
    build = tmp_path / "out" / "debug"
    build.mkdir(parents=True)
    entries = [
        {"directory": str(tmp_path), "file": f"src/{name}", "arguments": ["c++", "-std=c++17", "-DFROM_DATABASE"]}
        for name in ("m.cpp", "excluded.cpp")
    ]
    (build / "compile_commands.json").write_text(json.dumps(entries))
    (tmp_path / "pyproject.toml").write_text(
        '[tool.sclint]\nextra-args = ["-DUSE_MACHINE"]\ncompile-commands = "out/debug"\nexclude = ["excluded.cpp"]\n'
    )
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SCLINT_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_every_command_sees_the_machine_the_configuration_describes(project, capsys):
    code, out, _ = run(capsys, "check", "src/m.cpp", "--format", "json")
    assert code == EXIT_FINDINGS
    assert {(f["rule"], f["message"].split("'")[1]) for f in json.loads(out)["findings"]} == {("SC101", "Parked")}

    code, out, _ = run(capsys, "model")
    assert code == EXIT_CLEAN
    assert [m["name"] for m in json.loads(out)["machines"]] == ["Lamp"]

    code, out, _ = run(capsys, "table", "src/m.cpp", "--format", "json")
    assert code == EXIT_CLEAN
    assert [m["name"] for m in json.loads(out)["machines"]] == ["Lamp"]

    code, _, _ = run(capsys, "diagram", "src/m.cpp", "-o", "lamp.mmd")
    assert code == EXIT_CLEAN
    drawn = (project / "lamp.mmd").read_text()
    assert "Parked" in drawn and "Fan" not in drawn

    code, _, _ = run(capsys, "report", "-o", "report.html")
    assert code == EXIT_CLEAN
    report = (project / "report.html").read_text()
    assert "Lamp" in report and "Fan" not in report

    code, _, _ = run(capsys, "facts", "-o", "facts.json")
    assert code == EXIT_CLEAN
    code, out, _ = run(capsys, "check", "--facts", "facts.json", "--format", "json")
    assert code == EXIT_FINDINGS
    assert [f["rule"] for f in json.loads(out)["findings"]] == ["SC101"]

    analysis = run_analysis({str(project / "src" / "m.cpp"): MACHINE}, Settings())
    assert analysis.problem == ""
    assert [m.name for m in analysis.model.machines.values()] == ["Lamp"]
    assert [f.rule for f in analysis.findings] == ["SC101"]


def commit_all() -> None:
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@example.com"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "."], check=True)
    subprocess.run([*git, "commit", "-qm", "a lamp"], check=True)


def test_both_sides_of_a_diff_see_the_machine_the_configuration_describes(project, capsys):
    commit_all()
    docked = "struct Docked : sc::simple_state< Docked, {} > {{}};\n#endif"
    (project / "src" / "m.cpp").write_text(MACHINE.replace("#endif", docked.format("Lamp")))
    (project / "src" / "excluded.cpp").write_text(EXCLUDED.replace("#endif", docked.format("Fan")))
    code, out, err = run(capsys, "diff", "--base", "HEAD", "--format", "json")
    assert code == EXIT_CLEAN, err
    [machine] = json.loads(out)["machines"]
    assert machine["name"] == "Lamp"
    assert machine["states"]["added"] == ["Docked"]
    assert machine["states"]["removed"] == []


COMMANDS = [
    ["check"],
    ["model"],
    ["table"],
    ["diagram", "-o", "x.mmd"],
    ["report", "-o", "r.html"],
    ["facts", "-o", "f.json"],
    ["diff", "--base", "HEAD"],
]


@pytest.mark.parametrize("command", COMMANDS, ids=lambda words: words[0])
def test_every_command_refuses_alike_when_the_configuration_excludes_every_input(project, capsys, command):
    (project / "pyproject.toml").write_text('[tool.sclint]\ncompile-commands = "out/debug"\nexclude = ["src"]\n')
    commit_all()  # for diff
    code, out, err = run(capsys, *command)
    assert code == EXIT_FAILURE
    assert err.strip().endswith(f"every input is excluded by {project / 'pyproject.toml'}")
    assert not any((project / name).exists() for name in ("x.mmd", "r.html", "f.json"))
