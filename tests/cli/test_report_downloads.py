"""The HTML report offers each machine as the exports write it: PlantUML, SCXML and
XState, with the findings the report shows."""

from __future__ import annotations

import re
import urllib.parse

from models import model_of
from paths import FIXTURES
from sclint.cli import main
from sclint.config import Config
from sclint.lint import lint
from sclint.reporters.plantuml import to_plantuml
from sclint.reporters.scxml import to_scxml
from sclint.reporters.xstate import to_xstate

SEVERAL = FIXTURES / "constructs" / "several_machines.cpp"
OLD_MOTION = FIXTURES / "document" / "motion_old.cpp"
DOWNLOAD = re.compile(r'<a download="([^"]+)" href="data:([^;]+);charset=utf-8,([^"]+)">')


def test_each_machine_downloads_as_the_exports_write_it(in_root, tmp_path):
    page = tmp_path / "report.html"
    assert main(["report", str(OLD_MOTION), str(SEVERAL), "-o", str(page)]) == 0
    offered = {name: (kind, urllib.parse.unquote(text)) for name, kind, text in DOWNLOAD.findall(page.read_text())}
    extensions = (".puml", ".scxml", ".json")
    assert sorted(offered) == sorted(f"{m}{e}" for m in ("FSMMotion", "Fan", "Lamp", "Tank") for e in extensions)
    assert offered["FSMMotion.scxml"][0] == "application/scxml+xml"
    model = model_of(OLD_MOTION, SEVERAL)  # a catch-all takes every event of the model, the other file's too
    (usr,) = (u for u, m in model.machines.items() if m.name == "FSMMotion")
    findings = lint(model, Config())
    link_from = str(tmp_path.relative_to(in_root)) if tmp_path.is_relative_to(in_root) else str(tmp_path)
    assert offered["FSMMotion.scxml"][1] == to_scxml(model, usr, findings)
    assert offered["FSMMotion.json"][1] == to_xstate(model, usr, findings)
    assert "SC101: state 'close_to_target' cannot be entered" in offered["FSMMotion.puml"][1]
    assert offered["FSMMotion.puml"][1] == to_plantuml(model, usr, findings, link_from=link_from)
