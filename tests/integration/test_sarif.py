"""SARIF 2.1.0: every log written here is validated against the official schema and read
back with sarif-tools; locations, fingerprints, invocations and GitHub's limits."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from sarif.loader import load_sarif_file

from models import model_of
from paths import BOOST_EXAMPLES, FIXTURES, ROOT
from sarif_schema import SCHEMA, VALIDATOR
from sclint.findings import Related, Subject
from sclint.model import Diagnostic, Failure, Location, Model
from sclint.reporters import sarif
from sclint.rules import REGISTRY, Rule, run_all
from snapshot import assert_snapshot

DOC = """Says something about a state.

## What it does
Reports what it reports.

## Why is this bad?
Because.
"""
RULES = [
    Rule("SC101", "unreachable-state", "warning", DOC, check=None, tags=("reachability",)),
    Rule("SC202", "missing-reactions-typedef", "note", DOC, check=None),
    Rule("SC401", "crtp-mismatch", "error", DOC, check=None, tags=("structure", "typo")),
]
#: A rule the logs below do not describe.
UNLISTED = Rule("SC999", "unlisted", "warning", DOC, check=None)


def written(model, findings, rules=RULES, **options) -> dict:
    """The log, after checking it against the schema."""
    log = json.loads(sarif.render(model, findings, rules, **options))
    errors = sorted(VALIDATOR.iter_errors(log), key=str)
    assert not errors, "\n".join(f"{list(e.absolute_path)}: {e.message}" for e in errors)
    return log


def sources(texts: dict[str, str]):
    return lambda path: texts[path]


def rule_of(rule_id: str) -> Rule:
    return next(rule for rule in [*RULES, UNLISTED] if rule.id == rule_id)


def finding(rule="SC101", line=3, column=8, subject="Idle", file="src/machine.cpp", **fields):
    """A finding of the rule (by id, in RULES or UNLISTED); ``fields`` replace its own."""
    about = Subject("state", f"c:@S@{subject}", subject)
    return replace(rule_of(rule).finding(f"{subject} is bad", Location(file, line, column), about), **fields)


SOURCE = "#include <x>\n\nstruct Idle : sc::simple_state< Idle, M > {};\n"


def results_of(findings, texts=None, **options):
    log = written(Model(), findings, read_source=sources(texts or {"src/machine.cpp": SOURCE}), **options)
    return log["runs"][0]["results"]


def test_a_result_has_rule_level_message_and_a_relative_primary_location():
    (result,) = results_of([finding()])
    assert result["ruleId"] == "SC101" and result["ruleIndex"] == 0
    assert result["level"] == "warning"
    assert result["message"] == {"text": "Idle is bad"}
    (location,) = result["locations"]
    assert location["physicalLocation"]["artifactLocation"] == {"uri": "src/machine.cpp", "uriBaseId": "%SRCROOT%"}


def test_the_region_spans_the_name_at_the_location():
    (result,) = results_of([finding()])
    assert result["locations"][0]["physicalLocation"]["region"] == {
        "startLine": 3,
        "startColumn": 8,
        "endLine": 3,
        "endColumn": 12,  # "Idle"
    }


def test_the_region_is_one_column_where_no_name_starts():
    (result,) = results_of([finding(column=1, subject="x")], {"src/machine.cpp": "\n\n{ }\n"})
    region = result["locations"][0]["physicalLocation"]["region"]
    assert (region["startColumn"], region["endColumn"]) == (1, 2)


def test_srcroot_is_declared_as_the_current_directory(in_root):
    log = written(Model(), [finding()], read_source=sources({"src/machine.cpp": SOURCE}))
    assert log["runs"][0]["originalUriBaseIds"] == {"%SRCROOT%": {"uri": ROOT.as_uri() + "/"}}


def test_a_file_outside_the_source_root_gets_an_absolute_uri(tmp_path):
    outside = "/usr/include/odd name.hpp"
    (result,) = results_of([finding(file=outside)], {outside: SOURCE}, source_root=str(tmp_path))
    assert result["locations"][0]["physicalLocation"]["artifactLocation"] == {
        "uri": "file:///usr/include/odd%20name.hpp"
    }


def test_related_locations_carry_the_notes():
    related = (Related(Location("src/machine.cpp", 1, 1), "first listed here"),)
    (result,) = results_of([finding(related=related)])
    assert result["relatedLocations"] == [
        {
            "id": 0,
            "physicalLocation": {
                "artifactLocation": {"uri": "src/machine.cpp", "uriBaseId": "%SRCROOT%"},
                "region": {"startLine": 1, "startColumn": 1, "endLine": 1, "endColumn": 2},
            },
            "message": {"text": "first listed here"},
        }
    ]


def test_the_level_is_the_findings_severity_the_rules_or_as_configured():
    results = results_of([finding(rule="SC202"), finding(rule="SC202", severity="error", line=1)])
    assert sorted(r["level"] for r in results) == ["error", "note"]


def test_a_finding_of_an_unlisted_rule_has_no_rule_index():
    (result,) = results_of([finding(rule="SC999")])
    assert "ruleIndex" not in result and result["level"] == "warning"


def fingerprint(findings, text):
    results = results_of(findings, {"src/machine.cpp": text})
    return [r["partialFingerprints"]["primaryLocationLineHash"] for r in results]


def test_the_fingerprint_survives_unrelated_lines_moving():
    before = fingerprint([finding(line=3)], SOURCE)
    after = fingerprint([finding(line=5)], "// a comment\n\n" + SOURCE)
    assert before == after


def test_the_fingerprint_changes_with_the_line_the_rule_or_the_subject():
    base = fingerprint([finding()], SOURCE)
    assert fingerprint([finding()], SOURCE.replace("Idle, M", "Idle, N")) != base
    assert fingerprint([finding(rule="SC202")], SOURCE) != base
    assert fingerprint([finding(subject="Other")], SOURCE) != base


def test_identical_findings_are_told_apart_by_an_occurrence_counter():
    text = "struct Idle;\nstruct Idle;\n"
    hashes = fingerprint([finding(line=1, column=1), finding(line=2, column=1)], text)
    assert [h.split(":")[1] for h in hashes] == ["1", "2"]
    assert hashes[0].split(":")[0] == hashes[1].split(":")[0]


def test_an_unreadable_file_still_gets_a_result():
    def unreadable(path):
        raise FileNotFoundError(path)

    (result,) = written(Model(), [finding()], read_source=unreadable)["runs"][0]["results"]
    assert result["locations"][0]["physicalLocation"]["region"]["endColumn"] == 9


def test_the_driver_describes_each_rule_from_its_doc():
    driver = written(Model(), [])["runs"][0]["tool"]["driver"]
    assert (driver["name"], driver["version"], driver["semanticVersion"]) == ("sclint", "0.1.0", "0.1.0")
    assert driver["informationUri"].startswith("https://")
    (first, note, error) = driver["rules"]
    assert first["id"] == "SC101" and first["name"] == "unreachable-state"
    assert first["shortDescription"] == {"text": "Says something about a state."}
    assert first["fullDescription"] == {"text": "Reports what it reports."}
    assert first["help"] == {"text": DOC, "markdown": DOC}
    assert first["defaultConfiguration"] == {"level": "warning"}
    assert first["properties"] == {"tags": ["reachability"], "precision": "high"}
    assert (note["properties"]["precision"], error["properties"]["precision"]) == ("medium", "very-high")


def test_descriptions_are_cut_to_githubs_limit():
    long_doc = "x" * 2000 + "\n\n## What it does\n" + "word " * 400
    long = Rule("SC101", "unreachable-state", "warning", long_doc, check=None)
    (descriptor,) = written(Model(), [], [long])["runs"][0]["tool"]["driver"]["rules"]
    assert len(descriptor["shortDescription"]["text"]) == sarif.MAX_DESCRIPTION
    assert len(descriptor["fullDescription"]["text"]) == sarif.MAX_DESCRIPTION
    assert descriptor["fullDescription"]["text"].endswith("…")


def test_results_are_capped_keeping_the_most_severe(monkeypatch):
    monkeypatch.setattr(sarif, "MAX_RESULTS", 2)
    findings = [finding(line=n, subject=f"S{n}", severity=s) for n, s in [(1, "note"), (2, "error"), (3, "warning")]]
    log = written(Model(), findings, read_source=sources({"src/machine.cpp": SOURCE}))
    run = log["runs"][0]
    assert [r["level"] for r in run["results"]] == ["error", "warning"]
    (notice,) = run["invocations"][0]["toolExecutionNotifications"]
    assert notice["message"]["text"].startswith("1 results left out")


def test_a_clean_run_is_successful_without_notifications():
    (invocation,) = written(Model(), [])["runs"][0]["invocations"]
    assert invocation == {"executionSuccessful": True, "toolExecutionNotifications": []}


def test_failures_and_clang_errors_become_notifications():
    model = Model(
        failures=[Failure("src/broken.cpp", "libclang could not parse it")],
        diagnostics=[
            Diagnostic("src/a.cpp", 4, 2, "error", "unknown type name 'Foo'"),
            Diagnostic("src/a.cpp", 9, 1, "warning", "unused variable"),
        ],
    )
    (invocation,) = written(model, [], read_source=sources({"src/a.cpp": ""}))["runs"][0]["invocations"]
    assert invocation["executionSuccessful"] is False
    texts = [(n["level"], n["message"]["text"]) for n in invocation["toolExecutionNotifications"]]
    assert texts == [
        ("error", "no facts from this file: libclang could not parse it"),
        ("error", "clang error: unknown type name 'Foo'"),
    ]
    clang = invocation["toolExecutionNotifications"][1]["locations"][0]["physicalLocation"]
    assert clang["artifactLocation"]["uri"] == "src/a.cpp" and clang["region"]["startLine"] == 4


def test_the_log_is_deterministic_and_has_no_timestamps(in_root):
    model = model_of(FIXTURES / "document" / "motion_old.cpp")
    first = sarif.render(model, run_all(model), REGISTRY)
    assert first == sarif.render(model, run_all(model), REGISTRY)
    assert not [key for key in keys(json.loads(first)) if key.lower().endswith("timeutc")]


def keys(value):
    if isinstance(value, dict):
        for key, inner in value.items():
            yield key
            yield from keys(inner)
    elif isinstance(value, list):
        for inner in value:
            yield from keys(inner)


FIXTURE_FILES = sorted(
    list((FIXTURES / "document").glob("*.cpp"))
    + list((FIXTURES / "constructs").glob("*.cpp"))
    + [FIXTURES / "constructs" / "custom_reaction_out_of_line"]
)


@pytest.mark.parametrize("path", FIXTURE_FILES, ids=lambda p: p.name)
def test_every_fixture_gives_a_valid_log_that_sarif_tools_reads(in_root, tmp_path, path):
    model = model_of(path)
    findings = run_all(model)
    log = written(model, findings, rules=REGISTRY)
    out = tmp_path / "out.sarif"
    out.write_text(json.dumps(log))
    read = load_sarif_file(str(out))
    assert read.get_result_count() == len(findings)
    assert read.get_distinct_tool_names() == ["sclint"]


@pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="libboost1.74-doc is not installed")
def test_boost_camera_gives_a_valid_log(in_root):
    model = model_of(BOOST_EXAMPLES / "Camera")
    log = written(model, run_all(model), rules=REGISTRY)
    assert log["runs"][0]["invocations"][0]["executionSuccessful"] is True


def test_sarif_summary_counts_the_results(tmp_path):
    findings = [finding(), finding(rule="SC202", line=1), finding(rule="SC401", line=2)]
    out = tmp_path / "out.sarif"
    out.write_text(sarif.render(Model(), findings, RULES, read_source=sources({"src/machine.cpp": SOURCE})))
    summary = subprocess.run(
        [str(Path(sys.executable).with_name("sarif")), "summary", str(out)], capture_output=True, text=True, check=True
    ).stdout
    for level in ("error: 1", "warning: 1", "note: 1"):
        assert level in summary


def test_snapshot_of_the_old_motion_machine(in_root):
    """Real model locations, hand-made findings: the golden file does not move with the rules."""
    model = model_of(FIXTURES / "document" / "motion_old.cpp")
    machine = next(iter(model.machines.values()))
    close = next(s for s in machine.states.values() if s.name == "close_to_target")
    movement = next(s for s in machine.states.values() if s.name == "movement")
    findings = [
        rule_of("SC101").about(close, "state 'close_to_target' cannot be entered"),
        rule_of("SC202").about(
            movement,
            "events handled identically",
            at=movement.reactions[0].location,
            related=tuple(Related(r.location, "handled here") for r in movement.reactions[1:3]),
        ),
    ]
    log = written(model, findings)
    text = (json.dumps(log, indent=2, ensure_ascii=False) + "\n").replace(ROOT.as_uri() + "/", "file:///SRCROOT/")
    assert_snapshot("sarif/motion_old.sarif", text)


def test_the_schema_is_the_official_one_and_ships_in_the_clone():
    """A user's clone has only itself: the schema lies in tests/data, unchanged from OASIS."""
    schema = json.loads(SCHEMA.read_text())
    assert schema["id"] == "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
    assert schema["id"] in (ROOT / "tests" / "data" / "README.md").read_text()
    outside = ("/work/sh" + "ared", '"sh' + 'ared"')  # spelled apart, so that this file does not match itself
    readers = [p.name for p in (ROOT / "tests").rglob("*.py") if any(s in p.read_text() for s in outside)]
    assert readers == []
