"""How legible sclint's diagrams are: the edge labels that overlap, cross a frame or stray.

    python bench/diagrams.py [--folder DIR] [--list] [--front-matter FILE]

Draws every input the tests draw (renderers.drawn_inputs(): the fixtures, the bundled
machines, Boost's examples) with every renderer as the tests do (tests/support/renderers.py:
Graphviz's SVG, Mermaid through mermaid-cli's Mermaid, the HTML report's SVGs), measures
them in Debian's chromium, and prints per renderer the diagrams drawn and the labels that
overlap another label or a state, cross a frame's border, or lie farther than 25 px from
their line; ``--list`` names each.  The same measurement as
tests/browser/test_diagram_geometry.py, summed: run it on two checkouts to compare two
ways of drawing.  ``--front-matter`` puts a Mermaid front matter (a file holding
``---``, ``config:``, ... ``---``) in place of sclint's before every .mmd and draws them
again: Mermaid's options (``layout: elk``, ``flowchart: {curve: linear}``) measured
without changing sclint.
Needs ``make tools/node_modules/.installed``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests" / "support")]

from renderers import (  # noqa: E402  (the tests' inputs and renderers)
    PICTURES,
    diagram_name,
    draw_pictures,
    drawn_inputs,
    measured,
    render_diagrams,
)
from sclint.reporters.mermaid import FRONT_MATTER  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--folder", type=Path, help="draw here (default: a temporary folder)")
    parser.add_argument("--list", action="store_true", help="name every label counted")
    parser.add_argument("--front-matter", type=Path, help="put this file's text before every .mmd")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        folder = args.folder or Path(scratch)
        draw_pictures(folder)
        if args.front_matter:
            for mmd in folder.rglob("*.mmd"):
                mmd.write_text(args.front_matter.read_text() + mmd.read_text().removeprefix(FRONT_MATTER))
            render_diagrams(folder)
        print(f"{'renderer':12} {'diagrams':>8} {'overlaps':>8} {'crossings':>9} {'far':>5}")
        for renderer in PICTURES:
            totals = [0, 0, 0]
            for name in drawn_inputs():
                found = measured(folder / diagram_name(name), renderer)
                totals = [t + c for t, c in zip(totals, found.counts(), strict=True)]
                if args.list:
                    for line in found.overlaps + found.crossings + found.far:
                        print(f"  {renderer} {name}: {line}")
            print(f"{renderer:12} {len(drawn_inputs()):8} {totals[0]:8} {totals[1]:9} {totals[2]:5}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
