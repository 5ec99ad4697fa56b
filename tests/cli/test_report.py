"""``sclint report``: the HTML report's contents, its findings (check's), its exit codes,
and the escaping of what the analysed code names.  What the page does in a browser is
tests/browser/test_report_browser.py's."""

from __future__ import annotations

import copy
import json
import re
import shlex
import shutil
from pathlib import Path

import pytest

import sclint.analyzer
from hostile_report import HOSTILE, hostile_page
from models import model_of
from paths import FACTS_CACHE, FIXTURES, ROOT
from sclint import cli
from sclint.model import Failure, Location
from sclint.reporters import report, table
from sclint.reporters.dot import source_href

DOCUMENT = "fixtures/document"
TRAFFIC = "fixtures/document/traffic_light.cpp"
DUPLICATE = "fixtures/rules/duplicate-reaction/duplicate.cpp"


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def make_report(capsys, tmp_path, *argv, name="report.html"):
    out = tmp_path / name
    code, _, err = run(capsys, "report", "--cache-dir", str(FACTS_CACHE), *argv, "-o", str(out))
    return code, err, out


def page_data(text: str) -> dict:
    [data] = re.findall(r'<script type="application/json" id="sclint-data">(.*?)</script>', text, re.S)
    return json.loads(data)


def summary_figures(text: str) -> dict[str, int]:
    pairs = re.findall(r'data-figure="([^"]+)"><span class="value">(\d+)</span>', text)
    return {label: int(value) for label, value in pairs}


def check_findings(capsys, *paths) -> list[tuple]:
    code, out, _ = run(capsys, "check", "--cache-dir", str(FACTS_CACHE), "--format", "json", *paths)
    assert code in (cli.EXIT_CLEAN, cli.EXIT_FINDINGS)
    found = json.loads(out)["findings"]
    return [(f["severity"], f["message"], f"{f['location']['file']}:{f['location']['line']}") for f in found]


def test_the_report_of_the_examples_is_one_self_contained_page(in_root, capsys, tmp_path):
    code, err, out = make_report(capsys, tmp_path, DOCUMENT)
    assert code == cli.EXIT_CLEAN
    assert err == "1 warning, 3 notes in 8 files\n"  # check's summary line
    text = out.read_text()
    assert text.startswith("<!DOCTYPE html>")
    model = model_of(FIXTURES / "document")
    diagrams = re.findall(r'<svg [^>]*class="diagram"', text)
    assert text.count('<section class="machine"') == len(model.machines) == len(diagrams)
    # nothing to fetch: no external script, style sheet, image or frame; no URL but the SVG namespaces
    assert not re.search(r"<(link|iframe|img|object|embed)\b|\bsrc=|@import|url\(", text)
    assert set(re.findall(r"https?://[^\s\"'<>)]+", text)) <= {report.SVG_NS, report.XLINK_NS}
    assert report.asset("report.js") in text and report.asset("report.css") in text


def test_the_findings_are_checks_and_each_state_finding_leads_to_its_state(in_root, capsys, tmp_path):
    paths = (DOCUMENT, "fixtures/rules/duplicate-reaction", "fixtures/rules/unreachable-state")
    _, _, out = make_report(capsys, tmp_path, *paths)
    data = page_data(out.read_text())
    shown = [(f["severity"], f["message"], f["location"]) for f in data["findings"]]
    assert shown == check_findings(capsys, *paths)
    about_states = [i for state in data["states"].values() for i in state["findings"]]
    assert len(about_states) == len(set(about_states)) > 3
    text = out.read_text()
    for key, state in data["states"].items():
        for index in state["findings"]:
            assert data["findings"][index]["message"].count(state["name"].rpartition("/")[2]) >= 1
            assert f'<button class="goto" data-state="{key}">' in text


def test_summary_and_tables_are_the_table_reporters(in_root, capsys, tmp_path):
    _, _, out = make_report(capsys, tmp_path, DOCUMENT)
    text = out.read_text()
    model = model_of(FIXTURES / "document")
    data = page_data(text)
    rows = table.rows(model)
    assert [row["cells"] for row in data["rows"]] == [list(row.cells()[1:]) for row in rows]
    figures = summary_figures(text)
    assert figures == {
        "machines": 9,
        "states": sum(len(m.states) for m in model.machines.values()),
        "reactions": len(rows),
        "errors": 0,
        "warnings": 1,
        "notes": 3,
        "translation units analysed": 8,
        "failed": 0,
    }
    # each machine's statistics are its column of `sclint table`'s
    heading, lines = table.statistic_rows(table.statistics(model, []))
    first = text.split('<section class="machine"')[1]
    assert heading[1] == "AsyncMotion" and f"<th>states</th><td>{lines[0][1]}</td>" in first


def test_a_state_knows_its_reactions_in_and_out_and_its_parents(in_root, capsys, tmp_path):
    _, _, out = make_report(capsys, tmp_path, TRAFFIC)
    data = page_data(out.read_text())
    by_name = {state["name"]: key for key, state in data["states"].items()}
    green = data["states"][by_name["running/green"]]
    assert [data["rows"][i]["cells"][1] for i in green["out"]] == ["evTimeout"]
    assert [data["rows"][i]["state"] for i in green["in"]] == [by_name["running/red"]]
    assert green["parents"] == [by_name["running"]]
    inner = [by_name[f"running/{name}"] for name in ("green", "orange", "red")]
    assert data["states"][by_name["running"]]["children"] == inner


def test_select_and_baseline_choose_the_findings_as_for_check(in_root, capsys, tmp_path):
    _, _, out = make_report(capsys, tmp_path, DOCUMENT, "--select", "SC101")
    assert {f["label"] for f in page_data(out.read_text())["findings"]} == {"SC101 unreachable-state"}
    baseline = tmp_path / "baseline.sarif"
    run(capsys, "check", "--cache-dir", str(FACTS_CACHE), DUPLICATE, "--write-baseline", str(baseline))
    code, err, out = make_report(capsys, tmp_path, DUPLICATE, "--baseline", str(baseline))
    assert (code, err) == (cli.EXIT_CLEAN, "no findings in 1 file\n")
    assert page_data(out.read_text())["findings"] == []


def test_without_graphviz_nothing_is_written_and_the_old_report_stays(in_root, capsys, tmp_path, monkeypatch):
    old = tmp_path / "report.html"
    old.write_text("the report of yesterday\n")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    code, err, out = make_report(capsys, tmp_path, TRAFFIC)
    assert code == cli.EXIT_FAILURE
    assert err == (
        "sclint: error: Graphviz 'dot' not found on PATH (install it: apt-get install graphviz); no report written\n"
    )
    assert out.read_text() == "the report of yesterday\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.html"]


def test_a_unit_that_gave_no_facts_is_in_the_report_and_exits_2(in_root, capsys, tmp_path, monkeypatch):
    model = copy.deepcopy(model_of(FIXTURES / "document" / "traffic_light.cpp"))
    model.failures.append(Failure("broken.cpp", "cannot read: Permission denied"))
    monkeypatch.setattr(sclint.analyzer, "analyze", lambda request: model)  # as cli imports it
    code, err, out = make_report(capsys, tmp_path, TRAFFIC)
    assert code == cli.EXIT_FAILURE
    assert err.splitlines()[0] == "sclint: error: broken.cpp: cannot read: Permission denied"
    text = out.read_text()
    assert summary_figures(text)["failed"] == 1
    assert "broken.cpp: cannot read: Permission denied (no facts: its machines are missing from this report)" in text


def test_the_output_is_required(in_root, capsys):
    code, out, err = run(capsys, "report", TRAFFIC)
    assert (code, out) == (cli.EXIT_FAILURE, "")
    assert err == "sclint: error: the following arguments are required: -o\n"


def test_names_paths_and_messages_are_escaped(tmp_path):
    text = hostile_page(tmp_path).read_text()
    assert "<img" not in text and text.count("</style>") == 1  # the page's own style sheet
    assert text.count("</script>") == 2  # the page's own two scripts
    data = page_data(text)
    assert {s["name"] for s in data["states"].values()} == {f"A{HOSTILE}", 'B"\u2028</style>'}
    assert data["findings"][0]["location"] == f"src/{HOSTILE}/m.cpp:3"
    # a source link is a path: quoted, never a scheme or a host
    assert source_href(Location("javascript:alert(1)", 2, 1), ".") == "javascript%3Aalert%281%29#L2"
    assert source_href(Location("//evil.example/x.cpp", 2, 1), "/") == "/evil.example/x.cpp#L2"


@pytest.mark.parametrize("asset", report.ASSETS)
def test_the_assets_are_package_data(asset):
    root = Path(report.__file__).parent / "report_assets"
    assert (root / asset).is_file()
    pyproject = (Path(report.__file__).parents[2] / "pyproject.toml").read_text()
    assert f'"report_assets/*{Path(asset).suffix}"' in pyproject


def test_the_readmes_report_commands_parse_and_the_first_runs(capsys, tmp_path, monkeypatch):
    section = (ROOT / "README.md").read_text().split("## HTML report\n", 1)[1].split("\n## ", 1)[0]
    [block] = re.findall(r"^```sh\n(.*?)^```", section, re.M | re.S)
    commands = [shlex.split(line.split("  #")[0]) for line in block.splitlines()]
    assert len(commands) == 3 and all(words[:2] == ["sclint", "report"] for words in commands)
    for words in commands:
        cli.parse_arguments(words[1:])  # argparse's error would raise UsageError
    (tmp_path / "src").mkdir()
    shutil.copy(FIXTURES / "document" / "traffic_light.cpp", tmp_path / "src")
    monkeypatch.chdir(tmp_path)
    assert run(capsys, *commands[0][1:], "--cache-dir", str(FACTS_CACHE))[0] == cli.EXIT_CLEAN
    assert (tmp_path / "report.html").read_text().count('<section class="machine"') == 1
    assert "docs/img/report.png" in section
