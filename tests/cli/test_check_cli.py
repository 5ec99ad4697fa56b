"""`sclint check`, `sclint rules`, `sclint rule`: output formats, exit codes, configuration."""

from __future__ import annotations

import copy
import dataclasses
import importlib
import json
import shutil

import pytest

import sclint.analyzer
from in_process import DUPLICATE, run
from models import model_of
from paths import FIXTURES
from sclint import cli
from sclint.config import Config
from sclint.docs import reference_markdown, rule_markdown
from sclint.findings import Finding, Related, Subject
from sclint.lint import lint
from sclint.model import Failure, Location, Model
from sclint.reporters import text
from sclint.rules import REGISTRY, find_rule

NOTE_ONLY = "fixtures/rules/missing-reactions-typedef/no_typedef.cpp"  # one note
CLEAN = "fixtures/rules/duplicate-reaction/clean.cpp"


def test_text_is_gcc_style_with_notes_and_a_summary_on_stderr(in_root, capsys):
    code, out, err = run(capsys, "check", DUPLICATE)
    assert code == cli.EXIT_FINDINGS
    assert out.splitlines() == [
        f"{DUPLICATE}:25:9: warning: state 'duplicated::Idle' already reacts to 'duplicated::EvGo': "
        "this reaction is never used [SC201 duplicate-reaction]",
        f"{DUPLICATE}:24:9: note: the reaction Boost uses for 'duplicated::EvGo'",
        f"{DUPLICATE}:33:9: warning: reaction to 'duplicated::EvStop' follows a catch-all for "
        "'sc::event_base' in state 'duplicated::Moving': it is never used [SC201 duplicate-reaction]",
        f"{DUPLICATE}:32:9: note: the catch-all that takes every event",
    ]
    assert err == "2 warnings in 1 file\n"


def test_clean_code_exits_zero_and_says_so(in_root, capsys):
    assert run(capsys, "check", CLEAN) == (cli.EXIT_CLEAN, "", "no findings in 1 file\n")


@pytest.mark.parametrize(
    "argv, expected",
    [
        ((NOTE_ONLY,), cli.EXIT_CLEAN),  # a note is below the default --fail-on warning
        ((NOTE_ONLY, "--fail-on", "note"), cli.EXIT_FINDINGS),
        ((DUPLICATE, "--fail-on", "error"), cli.EXIT_CLEAN),
        ((DUPLICATE, "--exit-zero"), cli.EXIT_CLEAN),
        ((DUPLICATE, "--ignore", "SC2"), cli.EXIT_CLEAN),
        ((DUPLICATE, "--select", "SC1,unused-suppression"), cli.EXIT_CLEAN),
        ((DUPLICATE, "--select", "SC20"), cli.EXIT_FINDINGS),
        ((DUPLICATE, "--select", "SC7"), cli.EXIT_FAILURE),  # selects no rule
        (("fixtures/rules/clang-diagnostic/undeclared.cpp",), cli.EXIT_FINDINGS),  # SC001 counts
    ],
)
def test_exit_codes(in_root, capsys, argv, expected):
    assert run(capsys, "check", *argv)[0] == expected


def test_a_bad_selector_is_one_line_naming_it(in_root, capsys):
    code, out, err = run(capsys, "check", DUPLICATE, "--ignore", "SC201,SC7")
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err == "sclint: error: --ignore: unknown rule selector 'SC7'\n"


def test_json_document(in_root, capsys):
    code, out, _ = run(capsys, "check", DUPLICATE, "--format", "json")
    document = json.loads(out)
    assert code == cli.EXIT_FINDINGS
    assert document["summary"] == {"note": 0, "warning": 2, "error": 0, "files": 1, "failures": []}
    first = document["findings"][0]
    assert first == {
        "rule": "SC201",
        "name": "duplicate-reaction",
        "severity": "warning",
        "message": "state 'duplicated::Idle' already reacts to 'duplicated::EvGo': this reaction is never used",
        "subject": "duplicated::Idle",
        "location": {"file": DUPLICATE, "line": 25, "column": 9},
        "related": [
            {
                "message": "the reaction Boost uses for 'duplicated::EvGo'",
                "location": {"file": DUPLICATE, "line": 24, "column": 9},
            }
        ],
    }


@pytest.mark.parametrize("output_format", ["sarif", "github"])
def test_other_formats_are_their_reporters_output(in_root, capsys, output_format):
    """The SARIF log describes every rule sclint has, whichever ran."""
    reporter = importlib.import_module(f"sclint.reporters.{output_format}")
    code, out, _ = run(capsys, "check", DUPLICATE, "--format", output_format)
    model = model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp")
    assert code == cli.EXIT_FINDINGS
    rules = [REGISTRY] if output_format == "sarif" else []
    assert out == reporter.render(model, lint(model, Config()), *rules)


def test_output_file(in_root, capsys, tmp_path):
    target = tmp_path / "out" / "findings.txt"
    code, out, err = run(capsys, "check", DUPLICATE, "-o", str(target))
    assert (code, out, err) == (cli.EXIT_FINDINGS, "", "2 warnings in 1 file\n")
    assert target.read_text().count("[SC201 duplicate-reaction]") == 2


def project(tmp_path, monkeypatch, config: str):
    """A copy of the duplicate-reaction fixture under src/, a clean one, and a config."""
    (tmp_path / "src").mkdir()
    shutil.copy(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp", tmp_path / "src")
    shutil.copy(FIXTURES / "rules" / "duplicate-reaction" / "clean.cpp", tmp_path)
    (tmp_path / ".sclint.toml").write_text(config)
    monkeypatch.chdir(tmp_path)


def test_configuration_file_applies_and_flags_override_it(tmp_path, monkeypatch, capsys):
    project(tmp_path, monkeypatch, 'ignore = ["duplicate-reaction"]\nseverity = { SC201 = "error" }\n')
    assert run(capsys, "check", ".") == (cli.EXIT_CLEAN, "", "no findings in 2 files\n")
    code, out, _ = run(capsys, "check", ".", "--ignore", "SC9")
    assert code == cli.EXIT_FINDINGS
    assert out.count(": error: ") == 2 and out.startswith("src/duplicate.cpp:25:9: error: ")


def test_configuration_excludes_inputs(tmp_path, monkeypatch, capsys):
    project(tmp_path, monkeypatch, 'exclude = ["src"]\n')
    assert run(capsys, "check", ".") == (cli.EXIT_CLEAN, "", "no findings in 1 file\n")


def test_unknown_configuration_key_is_one_line_naming_it(tmp_path, monkeypatch, capsys):
    project(tmp_path, monkeypatch, 'selct = ["SC1"]\n')
    code, out, err = run(capsys, "check", ".")
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err.count("\n") == 1 and "selct: unknown key" in err


def with_facts(monkeypatch, change):
    """Make `sclint check` see the duplicate fixture's model, changed by ``change``: run
    it with --no-cache, lest the findings memo show (or keep) another run's findings."""
    model = copy.deepcopy(model_of(FIXTURES / "rules" / "duplicate-reaction" / "duplicate.cpp"))
    change(model)
    monkeypatch.setattr(sclint.analyzer, "analyze", lambda request: model)  # as cli imports it


def test_failed_translation_units_exit_2_and_the_rest_is_still_reported(in_root, monkeypatch, capsys):
    failure = Failure("broken.cpp", "cannot read: Permission denied")
    with_facts(monkeypatch, lambda model: model.failures.append(failure))
    code, out, err = run(capsys, "check", "--no-cache", DUPLICATE)
    assert code == cli.EXIT_FAILURE
    assert out.count("[SC201 duplicate-reaction]") == 2
    denied = "sclint: error: broken.cpp: cannot read: Permission denied"
    assert err.splitlines() == [denied, "2 warnings in 1 file, 1 failed"]


def test_verbose_lists_what_was_unresolved(in_root, monkeypatch, capsys):
    def unresolve(model):
        model.states()[0].unresolved.append("history mode")

    with_facts(monkeypatch, unresolve)
    _, _, err = run(capsys, "check", "--no-cache", DUPLICATE, "-v")
    assert f"sclint: unresolved: {DUPLICATE}:21: state 'duplicated::Idle': history mode" in err.splitlines()
    assert "unresolved" not in run(capsys, "check", "--no-cache", DUPLICATE)[2]


def test_rules_lists_every_rule(capsys):
    code, out, _ = run(capsys, "rules")
    rows = [line.split(None, 3) for line in out.splitlines()]
    assert code == cli.EXIT_CLEAN
    assert [row[:3] for row in rows] == [[r.id, r.name, r.severity] for r in REGISTRY]
    assert [row[3] for row in rows] == [r.summary for r in REGISTRY]


def test_rules_markdown_is_the_reference(capsys):
    assert run(capsys, "rules", "--markdown") == (cli.EXIT_CLEAN, reference_markdown(REGISTRY), "")


@pytest.mark.parametrize("key", ["SC201", "duplicate-reaction"])
def test_rule_prints_its_page(capsys, key):
    assert run(capsys, "rule", key) == (cli.EXIT_CLEAN, rule_markdown(find_rule("SC201")), "")


def test_unknown_rule_is_a_usage_error(capsys):
    code, out, err = run(capsys, "rule", "SC999")
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err == "sclint: error: no rule 'SC999' (try 'sclint rules')\n"


def test_summary_counts_most_severe_first_and_in_the_singular_for_one():
    def finding(severity):
        return Finding(
            "SC201", "duplicate-reaction", severity, "m", Location("a.cpp", 1, 1), Subject("state", "c:@S@S", "S")
        )

    model = Model(files=["a.cpp"])
    findings = [finding("note"), finding("error"), finding("note"), finding("warning")]
    assert text.summary(model, findings) == "1 error, 1 warning, 2 notes in 1 file"
    assert text.summary(dataclasses.replace(model, files=[]), []) == "no findings in 0 files"


def test_text_reporter_names_the_rule_by_id_and_name_and_gives_each_note_a_line():
    related = (Related(Location("b.hpp", 1, 2), "here"),)
    finding = Finding(
        "SC998", "made-up", "note", "m", Location("a.cpp", 3, 4), Subject("state", "c:@S@S", "S"), related
    )
    assert text.render(Model(), [finding]) == "a.cpp:3:4: note: m [SC998 made-up]\nb.hpp:1:2: note: here\n"
