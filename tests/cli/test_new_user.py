"""What a new user trips over first (issue 15): mistakes on the command line are one
line and exit 2, --help says what each command takes, recording a baseline succeeds."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from in_process import DUPLICATE, run
from models import model_of
from paths import FACTS_CACHE, ROOT
from sclint import cli

TRAFFIC_LIGHT = "fixtures/document/traffic_light.cpp"


def help_of(capsys, *command) -> str:
    with pytest.raises(SystemExit):
        cli.main([*command, "--help"])
    return capsys.readouterr().out


@pytest.mark.parametrize("command", ["model", "table", "check", "diagram", "report"])
def test_help_of_each_command_that_parses_says_flags_after_a_double_dash_go_to_clang(capsys, command):
    text = help_of(capsys, command)
    assert f"usage: sclint {command} [options] [paths ...] [-- CLANG_FLAGS ...]" in text
    assert "Flags after -- go to clang" in " ".join(text.split())


def test_model_writes_to_a_file_with_o(in_root, capsys, tmp_path):
    out = tmp_path / "model.json"
    code, stdout, _ = run(capsys, "model", "--cache-dir", str(FACTS_CACHE), TRAFFIC_LIGHT, "-o", str(out))
    assert (code, stdout) == (cli.EXIT_CLEAN, "")
    assert json.loads(out.read_text())["schema"] == "sclint-model/3"


def test_the_argument_of_rule_is_explained(capsys):
    assert "a rule's id (SC101) or name (unreachable-state)" in " ".join(help_of(capsys, "rule").split())


def test_an_unknown_placeholder_in_a_diagram_file_name_is_a_usage_error(in_root, capsys, tmp_path):
    output = str(tmp_path / "{mach}.svg")
    code, out, err = run(capsys, "diagram", TRAFFIC_LIGHT, "-o", output)
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err == f"sclint: error: -o {output}: unknown placeholder {{mach}} (the only one is {{machine}})\n"
    assert list(tmp_path.iterdir()) == []


def test_recording_a_baseline_exits_zero_and_the_next_run_reports_nothing_old(in_root, capsys, tmp_path):
    baseline = tmp_path / "sclint-baseline.sarif"
    code, out, err = run(capsys, "check", "--cache-dir", str(FACTS_CACHE), DUPLICATE, "--write-baseline", str(baseline))
    assert (code, out, err) == (cli.EXIT_CLEAN, "", "2 warnings in 1 file\n")
    assert len(json.loads(baseline.read_text())["runs"][0]["results"]) == 2
    code, out, err = run(capsys, "check", "--cache-dir", str(FACTS_CACHE), DUPLICATE, "--baseline", str(baseline))
    assert (code, out, err) == (cli.EXIT_CLEAN, "", "no findings in 1 file\n")


@pytest.mark.parametrize("argv", [["-o", "x.sarif"], ["--format", "json"], ["--baseline", "old.sarif"]])
def test_write_baseline_takes_no_other_output(in_root, capsys, tmp_path, argv):
    code, out, err = run(capsys, "check", DUPLICATE, "--write-baseline", str(tmp_path / "b.sarif"), *argv)
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err.startswith("sclint: error: ") and err.count("\n") == 1
    assert not (tmp_path / "b.sarif").exists()


@pytest.mark.parametrize("name", ["CMakeLists.txt", "README", "notes.md"])
def test_a_named_file_that_is_not_c_or_cpp_is_refused_in_one_line(capsys, tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_text("project(door CXX)\n")
    code, out, err = run(capsys, "check", name)
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err == (
        f"sclint: error: {name}: not a C or C++ file (its name does not end in .cpp, .hpp, ...); "
        "to parse it anyway, give its language after --, e.g. -- -x c++\n"
    )


def test_a_file_of_another_suffix_is_parsed_when_its_language_is_given(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # it names Boost.Statechart, so the pre-filter has it parsed (and the summary counts it)
    (tmp_path / "machine.inc").write_text("// boost::statechart\nint answer = 42;\n")
    assert run(capsys, "check", "--no-cache", "machine.inc", "--", "-x", "c++") == (
        cli.EXIT_CLEAN,
        "",
        "no findings in 1 file\n",
    )


@pytest.mark.parametrize("name", ["lamp.c", "lamp.tpp", "lamp.cppm", "lamp.C"])
def test_every_c_or_cpp_name_pre_commit_passes_is_accepted(capsys, tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_text("int answer = 42;\n")
    code, _, err = run(capsys, "check", "--no-cache", name)
    assert code == cli.EXIT_CLEAN, err


SOURCE = "the 2013 thesis on timers for Boost.Statechart and the Boost Statechart viewer"


def user_facing_texts(capsys) -> dict[str, str]:
    from sclint.rules import REGISTRY

    texts = {path: (ROOT / path).read_text() for path in ("README.md", "Makefile", "docs/rules.md")}
    texts.update({path.name: path.read_text() for path in (ROOT / "docs" / "ci").glob("*.md")})
    texts.update({f"rule {rule.id}": rule.doc for rule in REGISTRY})
    texts.update({f"sclint {command} --help": help_of(capsys, command) for command in cli.COMMANDS})
    texts["sclint --help"] = help_of(capsys)
    return texts


def test_no_user_facing_text_speaks_of_the_document(capsys):
    """A user never read the source material: it is named, and examples are described by what they are."""
    texts = user_facing_texts(capsys)
    speaking = [name for name, text in texts.items() if re.search(r"\bthe document\b|\bdocument's", text, re.I)]
    assert speaking == []


def test_the_readme_names_the_source_of_the_examples_once_and_says_what_the_folder_holds():
    readme = (ROOT / "README.md").read_text()
    assert " ".join(readme.split()).count(SOURCE) == 1
    assert "`fixtures/document/` (the folder is named after that source)" in " ".join(readme.split())


REAL_BOOST = Path("/usr/include/boost/statechart/custom_reaction.hpp")
MISSING_REACT = "fixtures/rules/custom-reaction-without-react/missing_react.cpp"
NOT_ENABLED = "fixtures/rules/history-not-enabled/not_enabled.cpp"


@pytest.mark.skipif(not REAL_BOOST.is_file(), reason="the bundled Boost headers instantiate nothing: no error there")
def test_a_clang_error_in_a_boost_header_shows_at_the_project_line_that_instantiated_it(in_root, capsys):
    code, out, _ = run(capsys, "check", "--cache-dir", str(FACTS_CACHE), MISSING_REACT, NOT_ENABLED)
    assert code == cli.EXIT_FINDINGS
    lines = out.splitlines()
    assert lines[-2:] == [
        f"{MISSING_REACT}:39:8: error: no member named 'react' in 'no_react::On' "
        f"(clang, in {REAL_BOOST}:42, instantiated from here)",
        # one line for the cascade of one line, led by Boost's static assertion
        f"{NOT_ENABLED}:61:10: error: static assertion failed due to requirement 'mpl_::bool_<false>::value': "
        + lines[-1].split("'mpl_::bool_<false>::value': ", 1)[1],
    ]
    assert lines[-1].endswith("instantiated from here; and 12 more errors there)")
    [boost_error] = [d for d in model_of(MISSING_REACT).diagnostics if d.severity == "error"]
    assert (boost_error.file, boost_error.in_project) == (str(REAL_BOOST), False)
    assert boost_error.to_json()["instantiated_at"] == {"file": MISSING_REACT, "line": 39, "column": 8}


def test_a_unit_the_pre_filter_skips_is_counted_as_skipped_not_analysed(capsys, tmp_path, monkeypatch):
    """A binary file named .cpp among them: it was "no findings in 1 file"."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "blob.cpp").write_bytes(bytes(range(256)) * 4)
    (tmp_path / "lamp.cpp").write_text("// boost::statechart\nint answer = 42;\n")
    assert run(capsys, "check", "--no-cache", ".") == (cli.EXIT_CLEAN, "", "no findings in 1 file, 1 skipped\n")
