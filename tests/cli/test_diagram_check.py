"""``sclint diagram --check``: committed diagrams compared with what would be written."""

from __future__ import annotations

import os

from paths import FACTS_CACHE, FIXTURES
from sclint import cli

SEVERAL = str(FIXTURES / "constructs" / "several_machines.cpp")
TRAFFIC = str(FIXTURES / "document" / "traffic_light.cpp")


def diagram(capsys, *argv):
    code = cli.main(["diagram", "--cache-dir", str(FACTS_CACHE), *argv])
    return code, capsys.readouterr().err


def test_a_current_diagram_passes_and_is_left_alone(tmp_path, capsys):
    out = tmp_path / "traffic.mmd"
    assert diagram(capsys, TRAFFIC, "-o", str(out)) == (cli.EXIT_CLEAN, "")
    os.utime(out, (0, 0))
    assert diagram(capsys, TRAFFIC, "-o", str(out), "--check") == (cli.EXIT_CLEAN, "")
    assert out.stat().st_mtime == 0


def test_a_stale_diagram_is_named_and_not_rewritten(tmp_path, capsys):
    out = tmp_path / "traffic.svg"
    assert diagram(capsys, TRAFFIC, "-o", str(out)) == (cli.EXIT_CLEAN, "")
    out.write_bytes(out.read_bytes().replace(b"evTimeout", b"evTimedOut"))
    stale = out.read_bytes()
    code, err = diagram(capsys, TRAFFIC, "-o", str(out), "--check")
    assert code == cli.EXIT_FINDINGS
    assert err == (
        f"sclint: {out} differs from the code's diagram; "
        f"to update it, run: sclint diagram --cache-dir {FACTS_CACHE} {TRAFFIC} -o {out}\n"
    )
    assert out.read_bytes() == stale


def test_a_missing_diagram_fails_and_nothing_is_written(tmp_path, capsys):
    out = tmp_path / "traffic.dot"
    code, err = diagram(capsys, TRAFFIC, "-o", str(out), "--check", "--", "-DLIGHT=1")
    assert code == cli.EXIT_FINDINGS
    assert err == (
        f"sclint: {out} is missing; "
        f"to create it, run: sclint diagram --cache-dir {FACTS_CACHE} {TRAFFIC} -o {out} -- -DLIGHT=1\n"
    )
    assert list(tmp_path.iterdir()) == []


def test_one_file_per_machine_names_only_the_stale_one(tmp_path, capsys):
    pattern = str(tmp_path / "{machine}.dot")
    assert diagram(capsys, SEVERAL, "-o", pattern) == (cli.EXIT_CLEAN, "")
    (tmp_path / "Fan.dot").write_text("digraph old {}\n")
    code, err = diagram(capsys, SEVERAL, "-o", pattern, "--check")
    assert code == cli.EXIT_FINDINGS
    assert err.splitlines() == [
        f"sclint: {tmp_path / 'Fan.dot'} differs from the code's diagram; "
        f"to update it, run: sclint diagram --cache-dir {FACTS_CACHE} {SEVERAL} -o '{pattern}'"
    ]


def test_check_needs_a_file_to_compare(capsys):
    code, err = diagram(capsys, TRAFFIC, "--check")
    assert code == cli.EXIT_FAILURE
    assert err == "sclint: error: --check compares diagram files: name them with -o\n"
