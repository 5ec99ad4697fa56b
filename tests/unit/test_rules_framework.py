"""The rule registry's contract: ids, names, docs, phases, run_all(), and docs/rules.md."""

from __future__ import annotations

import re

import pytest

from paths import ROOT
from sclint.docs import REFERENCE_COMMAND, reference_markdown, rule_markdown
from sclint.findings import SEVERITIES, Related, Subject
from sclint.model import Event, Location, Machine, Model, State
from sclint.rules import DOC_SECTIONS, REGISTRY, Rule, find_rule, rule, run_all

KEBAB = re.compile(r"^[a-z]+(-[a-z]+)*$")


def test_ids_are_unique_well_formed_and_sorted():
    ids = [r.id for r in REGISTRY]
    assert len(ids) == len(set(ids))
    assert all(re.fullmatch(r"SC\d{3}", id) for id in ids), ids
    assert ids == sorted(ids)


def test_names_are_unique_and_kebab_case():
    names = [r.name for r in REGISTRY]
    assert len(names) == len(set(names))
    assert all(KEBAB.match(name) for name in names), names


@pytest.mark.parametrize("declared", REGISTRY, ids=lambda r: r.id)
def test_doc_has_a_summary_and_the_sections_in_order(declared):
    assert declared.severity in SEVERITIES
    assert declared.summary and not declared.summary.startswith("#")
    headings = re.findall(r"^## (.+)$", declared.doc, flags=re.MULTILINE)
    assert headings == list(DOC_SECTIONS), f"{declared.id}: sections {headings}"
    for section in re.split(r"^## .+$", declared.doc, flags=re.MULTILINE)[1:]:
        assert section.strip(), f"{declared.id}: an empty section"


def test_find_rule_by_id_name_and_lowercase_id():
    assert find_rule("SC201").name == "duplicate-reaction"
    assert find_rule("sc201").name == "duplicate-reaction"
    assert find_rule("duplicate-reaction").id == "SC201"
    assert find_rule("no-such-rule") is None


def test_rule_decorator_dedents_the_doc_and_rejects_unknown_severities():
    @rule("SC999", "made-up", "note")
    def check(model):
        """One line.

        ## What it does
        Nothing.
        """
        yield from ()

    assert check.RULE.doc == "One line.\n\n## What it does\nNothing."
    with pytest.raises(ValueError):
        rule("SC998", "made-up", "fatal")


S = Subject("state", "c:@S@S", "S")


def at(line: int) -> Location:
    return Location("a.cpp", line, 1)


def test_run_all_sorts_by_location_and_skips_later_phases():
    def unsorted(model):
        yield made_up.finding("second", at(9), S)
        yield made_up.finding("first", at(2), S)

    def later(suppressions):
        raise AssertionError("a suppressions-phase rule must not run over the model")

    made_up = Rule("SC998", "made-up", "note", "", unsorted)
    findings = run_all(Model(), [made_up, Rule("SC999", "later", "note", "", later, phase="suppressions")])
    assert [(f.location.line, f.label, f.severity) for f in findings] == [
        (2, "SC998 made-up", "note"),
        (9, "SC998 made-up", "note"),
    ]


def test_a_finding_about_a_thing_is_at_its_declaration_unless_placed_elsewhere():
    made_up = Rule("SC998", "made-up", "error", "", check=None)
    machine = Machine("c:@S@M", "M", "sync", at(1))
    state = State("c:@S@S", "S", machine.usr, machine.usr, at(3))
    note = (Related(at(7), "see here"),)
    assert made_up.about(state, "m", related=note) == made_up.finding("m", at(3), S, note)
    about_event = made_up.about(Event("c:@S@E", "E", at(5)), "m", at=at(6))
    assert (about_event.location, about_event.subject) == (at(6), Subject("event", "c:@S@E", "E"))
    about_machine = made_up.about(machine, "m")
    assert (about_machine.label, about_machine.severity) == ("SC998 made-up", "error")
    assert about_machine.subject == Subject("machine", "c:@S@M", "M")


def test_rule_page_demotes_sections_but_not_preprocessor_lines_in_code():
    page = rule_markdown(find_rule("clang-diagnostic"), depth=2)
    assert page.startswith("## SC001 clang-diagnostic\n")
    assert "\n### What it does\n" in page and "\n## What it does\n" not in page
    assert '\n#include "timers.hpp"' in page


def test_docs_rules_md_is_generated_from_the_docstrings():
    committed = (ROOT / "docs" / "rules.md").read_text(encoding="utf-8")
    assert committed == reference_markdown(REGISTRY), f"docs/rules.md is stale: run `{REFERENCE_COMMAND}`"
