"""A CMake project (fixtures/projects/door): its compile database is what `sclint check -p` reads.

The door machine is split over three headers and two sources; only the whole program
shows that every event is posted (src/main.cpp) and how Locked is entered
(src/closed.cpp), so these tests also show what analysing fewer files would get wrong.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest

from door import UNREACHABLE_IN_HEADER
from paths import FACTS_CACHE, FIXTURES
from sclint import cli

DOOR = FIXTURES / "projects" / "door"
pytestmark = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")


def configure(source, build):
    subprocess.run(
        ["cmake", "-S", str(source), "-B", str(build), "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"],
        check=True,
        capture_output=True,
    )
    assert (build / "compile_commands.json").is_file()


def check(capsys, *argv):
    code = cli.main(["check", "--cache-dir", str(FACTS_CACHE), *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def door_build(tmp_path_factory):
    build = tmp_path_factory.mktemp("door") / "build"
    configure(DOOR, build)
    return build


@pytest.fixture
def jammed(tmp_path, monkeypatch):
    """A copy of the project with an unreachable state in a header both sources include."""
    project = tmp_path / "door"
    shutil.copytree(DOOR, project)
    header = project / "include" / "door" / "closed.hpp"
    header.write_text(header.read_text().replace("#endif\n", UNREACHABLE_IN_HEADER + "\n#endif\n"))
    configure(project, project / "build")
    monkeypatch.chdir(project)
    return project


def test_the_project_is_clean_through_its_database(door_build, monkeypatch, capsys):
    monkeypatch.chdir(DOOR)
    assert check(capsys, "-p", str(door_build)) == (cli.EXIT_CLEAN, "", "no findings in 2 files\n")


def test_a_header_passed_alone_is_checked_through_the_units_that_include_it(door_build, monkeypatch, capsys):
    monkeypatch.chdir(DOOR)
    found = check(capsys, "-p", str(door_build), "include/door/locked.hpp")
    assert found == (cli.EXIT_CLEAN, "", "no findings in 2 files\n")
    # without a database, through the source beside it that includes it (parsed alone, the
    # header could not see that main.cpp posts its events: four false SC302 notes)
    assert check(capsys, "include/door/locked.hpp", "--", "-Iinclude") == (
        cli.EXIT_CLEAN,
        "",
        "sclint: note: include/door/locked.hpp: no compile database, so analysed through the sources "
        "that include it with -I include: src/closed.cpp\nno findings in 1 file\n",
    )


def test_a_finding_in_a_shared_header_is_reported_once(jammed, capsys):
    code, out, err = check(capsys, "-p", "build")
    assert code == cli.EXIT_FINDINGS
    assert out == (
        "include/door/closed.hpp:36:10: warning: state 'door::Jammed' cannot be entered: "
        "no transition enters it [SC101 unreachable-state]\n"
    )
    assert err == "1 warning in 2 files\n"


def test_only_findings_in_the_files_passed_and_the_headers_their_sources_include(jammed, capsys):
    """A header passed stands for itself; a source passed for itself and the project
    headers it includes, as it does without a database."""
    finding = "include/door/closed.hpp:36:10: warning: state 'door::Jammed'"
    assert check(capsys, "-p", "build", "include/door/locked.hpp")[:2] == (cli.EXIT_CLEAN, "")
    for passed in (
        ["include/door/closed.hpp"],
        ["include"],
        ["src/main.cpp"],
        ["src/closed.cpp", "include/door/locked.hpp"],
    ):
        code, out, _ = check(capsys, "-p", "build", *passed)
        assert code == cli.EXIT_FINDINGS and out.startswith(finding), passed


def test_the_database_is_found_in_build_without_p(jammed, capsys):
    code, out, _ = check(capsys, "include/door/closed.hpp")
    assert code == cli.EXIT_FINDINGS and out.count("[SC101 unreachable-state]") == 1
