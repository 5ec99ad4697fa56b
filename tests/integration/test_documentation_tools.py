"""docs/documentation-tools.md as a user follows it: its commands, its Doxyfile lines and
its page, run by Debian's doxygen on a small project; the page shows the machine's
diagram in each of the three forms (dot, SVG, PlantUML)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from paths import FIXTURES, ROOT
from renderers import plantuml_jar

DOC = ROOT / "docs" / "documentation-tools.md"
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```$", re.MULTILINE | re.DOTALL)


def blocks(kind: str) -> list[str]:
    return [text for info, text in BLOCK.findall(DOC.read_text()) if info == kind]


@pytest.fixture
def project(tmp_path) -> Path:
    (tmp_path / "src").mkdir()
    (tmp_path / "docs").mkdir()
    shutil.copy(FIXTURES / "constructs" / "state_machine_sync.cpp", tmp_path / "src" / "door.cpp")
    return tmp_path


def test_doxygen_shows_the_machine_as_documented(project):
    if not shutil.which("doxygen"):
        pytest.fail("doxygen is not installed: run `make test` (Debian's package doxygen)")
    (doxyfile,) = blocks("ini")
    doxyfile = re.sub(r"^PLANTUML_JAR_PATH .*$", f"PLANTUML_JAR_PATH = {plantuml_jar()}", doxyfile, flags=re.M)
    (project / "Doxyfile").write_text(doxyfile + "GENERATE_LATEX = NO\nQUIET = YES\n")
    (page,) = blocks("cpp")
    (project / "docs" / "machines.dox").write_text(page)
    (commands,) = blocks("sh")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    for command in commands.splitlines():
        done = subprocess.run(command, shell=True, cwd=project, env=env, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, f"{command}:\n{done.stderr}"
        assert "error" not in done.stderr.lower(), f"{command}:\n{done.stderr}"
    html = (project / "html" / "machines.html").read_text()
    shown = re.findall(r'<(?:iframe|object)[^>]*(?:src|data)="([^"]+\.svg)"', html)
    assert len(shown) == 3, html
    for name in shown:
        svg = ET.parse(project / "html" / name).getroot()
        texts = " ".join(t.text or "" for t in svg.iter("{http://www.w3.org/2000/svg}text"))
        assert all(state in texts for state in ("Closed", "Open", "Broken")), f"{name}: {texts}"
