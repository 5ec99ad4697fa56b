"""The facts' plain-data format (sclint-facts/1): exact round trips of real TUs' facts,
and a clear refusal of anything else."""

from __future__ import annotations

import copy
import dataclasses
import json
import typing

import pytest

from cli_process import GOOD_CHART
from paths import FIXTURES
from sclint.analyzer import Request, factsdata, plan
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.factsdata import FactsDataError, from_data, loads, to_data
from sclint.analyzer.unit import analyze_one

#: TUs whose facts hold every kind of fact: react() bodies and transits, history,
#: orthogonal regions, posted events, an async machine, clang's diagnostics.
SOURCES = [
    FIXTURES / "constructs" / "custom_reaction_results.cpp",
    FIXTURES / "constructs" / "history_deep.cpp",
    FIXTURES / "constructs" / "orthogonal_regions.cpp",
    FIXTURES / "constructs" / "posting.cpp",
    FIXTURES / "constructs" / "async_machine.cpp",
    FIXTURES / "constructs" / "transition_action.cpp",
]

#: A good chart with a reaction to a type clang does not know: clang's diagnostics.
BROKEN = GOOD_CHART + (
    "struct Lost : sc::simple_state< Lost, Machine > { typedef sc::transition< EvGo, Missing > reactions; };\n"
)


#: Names Boost.Statechart but holds no machine: sclint's own "note" diagnostic.
NO_MACHINE = "#include <boost/statechart/event.hpp>\nint unrelated;\n"


@pytest.fixture(scope="module")
def all_facts(tmp_path_factory) -> list[TUFacts]:
    folder = tmp_path_factory.mktemp("broken")
    (folder / "broken.cpp").write_text(BROKEN)
    (folder / "no_machine.cpp").write_text(NO_MACHINE)
    inputs = [str(p) for p in SOURCES] + [str(folder / "broken.cpp"), str(folder / "no_machine.cpp")]
    commands = plan(Request(paths=inputs, use_database=False))
    facts = [analyze_one(command) for command in commands]
    assert all(isinstance(f, TUFacts) for f in facts), facts
    return facts


KINDS_OF_FACTS = ("machines", "states", "react_bodies", "posts", "diagnostics")


def test_real_facts_round_trip_exactly_through_json(all_facts):
    seen = set()
    for facts in all_facts:
        assert from_data(loads(factsdata.dumps(to_data(facts)))) == facts
        seen.update(name for name in KINDS_OF_FACTS if getattr(facts, name))
    assert seen == set(KINDS_OF_FACTS)  # the sources cover them all
    # every severity a diagnostic may have: a "note" refused here made such a TU miss
    # the cache on every run, parsed again each time
    assert {d.severity for f in all_facts for d in f.diagnostics} >= {"note", "warning", "error"}


def test_the_data_names_its_format_and_is_plain_json(all_facts):
    data = to_data(all_facts[0])
    assert data["format"] == factsdata.FORMAT == "sclint-facts/1"
    assert json.loads(json.dumps(data)) == data  # nothing JSON cannot hold as it is


@pytest.fixture
def data(all_facts) -> dict:
    """Plain data of the TU with react() bodies, to spoil."""
    return copy.deepcopy(to_data(all_facts[0]))


SPOILERS = {
    "another format": (lambda d: d.update(format="sclint-facts/2"), "not sclint-facts/1 data ('sclint-facts/2')"),
    "a list for an object": (
        lambda d: d["machines"].__setitem__(0, []),
        "machines[0]: expected an object, found a list",
    ),
    "a string for a line": (
        lambda d: d["states"][0]["location"].__setitem__(1, "12"),
        "states[0].location.line: expected an integer, found a string",
    ),
    "true for a line": (
        lambda d: d["states"][0]["location"].__setitem__(1, True),
        "states[0].location.line: expected an integer, found true or false",
    ),
    "a list for a file": (
        lambda d: d["states"][0]["location"].__setitem__(0, ["/a"]),
        "states[0].location.file: expected a string, found a list",
    ),
    "a float for a column": (
        lambda d: d["states"][0]["location"].__setitem__(2, 1.5),
        "states[0].location.column: expected an integer, found a number",
    ),
    "a missing field": (lambda d: d["states"][0].pop("history"), "states[0]: a StateFact that lacks history"),
    "an unknown field": (lambda d: d["states"][0].update(code="x"), "states[0]: a StateFact that has unknown 'code'"),
    "an unknown reaction kind": (
        lambda d: d["states"][0]["reactions_typedefs"][0]["reactions"][0].update(kind="explode"),
        "states[0].reactions_typedefs[0].reactions[0].kind: 'explode' is none of",
    ),
    "an unknown result": (
        lambda d: d["react_bodies"][0]["results"].append("jump"),
        "react_bodies[0].results[5]: 'jump' is none of transit",
    ),
    "a relative file": (
        lambda d: d["states"][0]["location"].__setitem__(0, "../../etc/passwd"),
        "states[0].location.file: a file name that is not an absolute, normalized path: '../../etc/passwd'",
    ),
    "a path that climbs": (
        lambda d: d["includes"].append("/usr/include/../../etc/shadow"),
        "a file name that is not an absolute, normalized path",
    ),
    "a NUL in a path": (lambda d: d["includes"].append("/usr/include/a\0b.h"), "a file name holding a NUL character"),
    "a huge string": (
        lambda d: d["names"].update({"c:@S@X": "x" * (factsdata.MAX_TEXT + 1)}),
        "names['c:@S@X']: a string of 65,537 characters, more than the 65,536 allowed",
    ),
    "a huge list": (
        lambda d: d.update(posts=[None] * (factsdata.MAX_ITEMS + 1)),
        "posts: 1,000,001 items, more than the 1,000,000 allowed",
    ),
    "a huge integer": (
        lambda d: d["states"][0]["location"].__setitem__(1, 10**30),
        "states[0].location.line: an integer out of range",
    ),
}


@pytest.mark.parametrize("spoil", SPOILERS.values(), ids=SPOILERS.keys())
def test_malformed_data_is_refused_with_where_and_why(data, spoil):
    change, message = spoil
    change(data)
    with pytest.raises(FactsDataError) as refused:
        from_data(data)
    assert message in str(refused.value)


@pytest.mark.parametrize(
    "text, message",
    [
        (b'{"format": "sclint-facts/1", "file": ', "not valid JSON (expecting value)"),
        (b"\x80\x04\x95 a pickle", "not valid JSON (not UTF-8 text)"),
        (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
        (b'{"line": NaN}', "NaN is not a number sclint writes"),
        (b'{"line": ' + b"9" * 5000 + b"}", "not valid JSON (an integer too long)"),
    ],
    ids=["truncated", "pickle", "deep", "nan", "long-integer"],
)
def test_text_that_is_not_json_is_refused_without_another_exception(text, message):
    with pytest.raises(FactsDataError) as refused:
        loads(text)
    assert message in str(refused.value)


def stored_classes(hint, found: dict[str, type] | None = None) -> dict[str, type]:
    """The dataclasses a codec of ``hint`` stores, by name: it and those its fields hold."""
    found = {} if found is None else found
    if dataclasses.is_dataclass(hint) and hint.__name__ not in found:
        found[hint.__name__] = hint
        hints = typing.get_type_hints(hint)
        for field in dataclasses.fields(hint):
            stored_classes(hints[field.name], found)
    for argument in typing.get_args(hint):  # list[X], X | None, dict[str, X], tuple[X, ...]
        stored_classes(argument, found)
    return found


def test_every_field_held_to_choices_or_paths_is_a_field_the_codecs_store():
    """The two tables name classes by name (so that reading findings imports no facts):
    a renamed class or field would leave its values unchecked, silently."""
    from sclint.memo import Report

    classes = stored_classes(TUFacts) | stored_classes(Report)
    assert len(set(map(id, classes.values()))) == len(classes)  # no two stored classes share a name
    for name, field in [*factsdata.CHOICES, *factsdata.PATHS]:
        assert field in {f.name for f in dataclasses.fields(classes[name])}, (name, field)
