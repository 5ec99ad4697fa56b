"""Configuration: where it is found, what it accepts, what it rejects, and how it selects."""

from __future__ import annotations

import re

import pytest

from sclint.config import (
    MERMAID_LAYOUTS,
    Config,
    ConfigError,
    check_selectors,
    find_config,
    from_table,
    load_config,
)
from sclint.findings import Subject
from sclint.model import Location
from sclint.rules import duplicate_reaction, missing_reactions_typedef, unreachable_state


def ids(config: Config) -> set[str]:
    return {r.id for r in config.enabled_rules()}


def test_found_upward_from_the_inputs_and_sclint_toml_wins(tmp_path):
    (tmp_path / "pyproject.toml").write_text("[tool.sclint]\nignore = ['SC2']\n")
    src = tmp_path / "src" / "deep"
    src.mkdir(parents=True)
    (src / "a.cpp").write_text("")
    assert find_config([str(src / "a.cpp")]) == tmp_path / "pyproject.toml"
    (tmp_path / "src" / ".sclint.toml").write_text("ignore = ['SC1']\n")
    assert find_config([str(src / "a.cpp")]) == tmp_path / "src" / ".sclint.toml"
    assert find_config([str(src)]) == tmp_path / "src" / ".sclint.toml"


def test_a_pyproject_without_a_sclint_table_is_passed_over(tmp_path):
    (tmp_path / ".sclint.toml").write_text("")
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "pyproject.toml").write_text("[tool.ruff]\nline-length = 100\n")
    assert find_config([str(tmp_path / "lib")]) == tmp_path / ".sclint.toml"


def test_without_inputs_the_search_starts_in_the_current_folder(tmp_path, monkeypatch):
    (tmp_path / ".sclint.toml").write_text("")
    monkeypatch.chdir(tmp_path)
    assert find_config([]) == tmp_path / ".sclint.toml"


def test_pyproject_table_is_read_with_paths_relative_to_its_folder(tmp_path):
    path = tmp_path / "pyproject.toml"
    path.write_text(
        "[tool.sclint]\n"
        "select = ['SC2', 'crtp-mismatch']\n"
        "severity = { missing-reactions-typedef = 'warning', SC201 = 'error' }\n"
        "compile-commands = 'build'\n"
        "extra-args = ['-DX=1']\n"
    )
    config = load_config(path)
    assert ids(config) == {"SC201", "SC202", "SC203", "SC204", "SC205", "SC401"}
    assert config.severity == {"SC202": "warning", "SC201": "error"}
    assert config.compile_commands == str(tmp_path / "build")
    assert config.extra_args == ["-DX=1"]


@pytest.mark.parametrize(
    "table, named",
    [
        ({"selct": ["SC1"]}, "selct"),
        ({"select": ["SC9999"]}, "select"),
        ({"ignore": ["no-such-rule"]}, "ignore"),
        ({"ignore": "SC1"}, "ignore"),
        ({"severity": {"SC777": "note"}}, "severity.SC777"),
        ({"severity": {"SC101": "fatal"}}, "severity.SC101"),
        ({"per-file-ignores": {"tests/*": ["SC8"]}}, "per-file-ignores.tests/*"),
        ({"per-file-ignores": {"tests/*": "SC1"}}, "per-file-ignores.tests/*"),
        ({"compile-commands": 3}, "compile-commands"),
        ({"mermaid-layout": "neato"}, "mermaid-layout"),
    ],
)
def test_bad_keys_and_values_name_the_key(table, named):
    with pytest.raises(ConfigError, match=rf"^x: {re.escape(named)}: "):
        from_table(table, prefix="x: ")


def test_errors_in_a_file_name_the_file_and_the_table(tmp_path):
    path = tmp_path / "pyproject.toml"
    path.write_text("[tool.sclint]\nexclud = []\n")
    with pytest.raises(ConfigError, match=r"pyproject.toml: tool\.sclint\.exclud: unknown key"):
        load_config(path)
    path.write_text("[tool.sclint\n")
    with pytest.raises(ConfigError, match=r"pyproject.toml: "):
        load_config(path)


def test_selectors_are_prefixes_or_names_and_ignore_wins():
    assert ids(Config(select=["SC1"])) == {"SC101", "SC102", "SC103", "SC104", "SC105"}
    assert ids(Config(select=["sc20"], ignore=["SC202", "misnamed-reactions-typedef"])) == {"SC201", "SC204", "SC205"}
    assert "SC901" in ids(Config())
    with pytest.raises(ConfigError, match="--select: unknown rule selector 'SC7'"):
        check_selectors(["SC7"], "--select")


def test_per_file_ignores_match_paths_and_bare_names_below_the_root(tmp_path):
    config = from_table(
        {"per-file-ignores": {"generated/*": ["SC2"], "legacy.cpp": ["unreachable-state"]}}, root=str(tmp_path)
    )

    def kept(rule, path):
        return config.apply([rule.finding("m", Location(str(path), 1, 1), Subject("state", "c:@S@S", "S"))]) != []

    duplicate, unreachable = duplicate_reaction.check.RULE, unreachable_state.check.RULE
    assert not kept(duplicate, tmp_path / "generated" / "a.cpp")
    assert kept(unreachable, tmp_path / "generated" / "a.cpp")
    assert not kept(unreachable, tmp_path / "old" / "legacy.cpp")
    assert kept(unreachable, tmp_path / "old" / "legacy2.cpp")


def test_severity_overrides_replace_the_rules_defaults():
    config = Config(severity={"SC202": "error"})
    no_reactions = missing_reactions_typedef.check.RULE
    findings = [no_reactions.finding("m", Location("a.cpp", 1, 1), Subject("state", "c:@S@S", "S"))]
    assert no_reactions.severity == "note" and [f.severity for f in config.apply(findings)] == ["error"]


def test_exclude_globs_match_files_and_the_folders_above_them(tmp_path):
    config = Config(exclude=["third_party", "*_test.cpp"], root=str(tmp_path))
    assert config.excluded(str(tmp_path / "third_party" / "lib" / "a.cpp"))
    assert config.excluded(str(tmp_path / "src" / "door_test.cpp"))
    assert not config.excluded(str(tmp_path / "src" / "door.cpp"))


def test_the_mermaid_layouts_are_those_the_mermaid_writer_has():
    from sclint.reporters.mermaid import LAYOUTS

    assert MERMAID_LAYOUTS == tuple(LAYOUTS)
    assert from_table({"mermaid-layout": "elk"}).mermaid_layout == "elk" and Config().mermaid_layout == "dagre"
