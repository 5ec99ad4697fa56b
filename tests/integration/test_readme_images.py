"""The README's diagrams (docs/img/*.png) are what ``sclint diagram`` draws today.

Each picture is ``sclint diagram INPUT -o NAME.png`` through the real Graphviz: the test
draws it again and compares it with the committed file, so that a change to the drawing
cannot leave the README showing an old one.  With SCLINT_UPDATE_SCREENSHOTS=1 it writes
them instead (docs/img/report.png, the report's, is made by tests/browser/).
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from paths import BOOST_EXAMPLES, FACTS_CACHE, FIXTURES, ROOT

UPDATE = os.environ.get("SCLINT_UPDATE_SCREENSHOTS") == "1"
IMAGES = {
    "camera.png": BOOST_EXAMPLES / "Camera",
    "keyboard.png": BOOST_EXAMPLES / "Keyboard",
    "traffic_light.png": FIXTURES / "document" / "traffic_light.cpp",
    "motion_old.png": FIXTURES / "document" / "motion_old.cpp",
}


@pytest.mark.parametrize("name", sorted(IMAGES))
def test_readme_diagram_is_what_sclint_draws(tmp_path, name):
    committed = ROOT / "docs" / "img" / name
    drawn = committed if UPDATE else tmp_path / name
    source = os.path.relpath(IMAGES[name], ROOT)
    command = [sys.executable, "-m", "sclint", "diagram", source, "-o", str(drawn), "--cache-dir", str(FACTS_CACHE)]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert committed.is_file(), f"docs/img/{name} is missing: run SCLINT_UPDATE_SCREENSHOTS=1 pytest -k readme_diagram"
    assert drawn.read_bytes() == committed.read_bytes(), (
        f"docs/img/{name} is not what sclint draws now: run SCLINT_UPDATE_SCREENSHOTS=1 pytest -k readme_diagram"
    )
