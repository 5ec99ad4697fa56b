"""The command line run inside the test process, its output as capsys caught it."""

from __future__ import annotations

from sclint import cli

DUPLICATE = "fixtures/rules/duplicate-reaction/duplicate.cpp"  # two warnings, each with a note


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err
