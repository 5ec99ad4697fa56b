"""The real renderers our pictures are checked with, and where they drew each part.

Mermaid: tools/render-mermaid.mjs draws .mmd files with the Mermaid of tools/package.json
(mermaid-cli's) in Debian's chromium, and says where chromium put every state, composite
and region.  Graphviz: ``dot -Tsvg``, read back as nodes, clusters and edges.  Both give
boxes, so a test can ask "is this state drawn inside its parent?" of the real picture.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import re
import subprocess
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOOLS = ROOT / "tools"
#: The one chromium of every test: Debian's (package ``chromium``), never a downloaded one.
CHROMIUM = "/usr/bin/chromium"
#: Headless, and off the network: no background requests, updates, sync or QUIC probes.
#: Shared with mermaid-cli through its puppeteer config, so every browser we start is alike.
CHROMIUM_FLAGS: list[str] = json.loads((TOOLS / "puppeteer-config.json").read_text())["args"]


class Box(NamedTuple):
    left: float
    top: float
    right: float
    bottom: float

    def inside(self, outer: Box, slack: float = 1.0) -> bool:
        return (
            self.left >= outer.left - slack
            and self.top >= outer.top - slack
            and self.right <= outer.right + slack
            and self.bottom <= outer.bottom + slack
        )

    def area(self) -> float:
        return (self.right - self.left) * (self.bottom - self.top)


@contextlib.contextmanager
def shared_between_workers(tmp_path_factory, name: str):
    """A folder made once per test run, however many xdist workers ask for it: yields
    (folder, made) under a lock, ``made`` False for the first, who must fill it."""
    base = tmp_path_factory.getbasetemp()
    root = base.parent if base.name.startswith("popen-gw") else base  # xdist: gwN/ under one root
    folder = root / name
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = folder / ".done"
        folder.mkdir(exist_ok=True)
        yield folder, done.exists()
        done.touch()


# --- Mermaid -------------------------------------------------------------------------


@dataclass
class MermaidPicture:
    """One .mmd as the real Mermaid drew it (``error`` set when it could not)."""

    error: str | None
    svg: str = ""
    #: Mermaid id -> box of each g.node (states and pseudo-states such as X_start).
    nodes: dict[str, Box] = field(default_factory=dict)
    #: Mermaid id -> box of each composite drawn as a cluster.
    clusters: dict[str, Box] = field(default_factory=dict)
    #: Boxes of the orthogonal regions (Mermaid's dividers; they carry no id).
    regions: list[Box] = field(default_factory=list)

    def box(self, mermaid_id: str) -> Box | None:
        return self.clusters.get(mermaid_id) or self.nodes.get(mermaid_id)


def require_mermaid() -> None:
    if not (TOOLS / "node_modules" / "mermaid").is_dir() or not Path(CHROMIUM).exists():
        pytest.fail("the Mermaid renderer is not installed: run `make test` (npm ci in tools/, Debian's chromium)")


def render_mermaid(folder: Path) -> None:
    """Draw every .mmd under ``folder`` (NAME.svg, NAME.boxes.json or NAME.error.txt beside it)."""
    require_mermaid()
    done = subprocess.run(["node", str(TOOLS / "render-mermaid.mjs"), str(folder)], capture_output=True, text=True)
    assert done.returncode == 0, f"render-mermaid.mjs failed:\n{done.stderr}"


def mermaid_picture(folder: Path, name: str) -> MermaidPicture:
    """What render_mermaid made of ``folder/name.mmd``."""
    error_file = folder / f"{name}.error.txt"
    error = error_file.read_text() if error_file.exists() else None
    boxes_file = folder / f"{name}.boxes.json"
    if not boxes_file.exists():
        return MermaidPicture(error=error or "no picture and no error")
    boxes = json.loads(boxes_file.read_text())
    return MermaidPicture(
        error=error,
        svg=(folder / f"{name}.svg").read_text(),
        nodes={n["id"]: Box(*n["box"]) for n in boxes["nodes"]},
        clusters={c["id"]: Box(*c["box"]) for c in boxes["clusters"] if not c["region"]},
        regions=[Box(*c["box"]) for c in boxes["clusters"] if c["region"]],
    )


# --- Graphviz -------------------------------------------------------------------------

SVG = "{http://www.w3.org/2000/svg}"
_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")


class Point(NamedTuple):
    x: float
    y: float

    def box(self, slack: float) -> Box:
        return Box(self.x - slack, self.y - slack, self.x + slack, self.y + slack)


@dataclass
class DotPicture:
    """dot's SVG read back: what is drawn where, by the id attribute of each part."""

    #: (id, box) of every node and cluster, in drawing order (dot hands a subgraph's id
    #: down to a cluster inside it that has none, so an id may come more than once)
    parts: list[tuple[str, Box, str]]
    #: (where the line starts, where its arrow points) of every edge
    edges: list[tuple[Point, Point]]
    #: the id attribute of each edge, in the order of ``edges``
    edge_ids: list[str] = field(default_factory=list)

    def box(self, element_id: str, kind: str) -> Box | None:
        """The box of the node or cluster (``kind``) with this id; of clusters sharing
        an id, the outermost is the one that was given it."""
        found = [box for ident, box, k in self.parts if ident == element_id and k == kind]
        return max(found, key=Box.area) if found else None

    def at(self, point: Point, ids: set[str]) -> str | None:
        """The innermost part of ``ids`` drawn at ``point`` (on its outline, or within)."""
        spot = point.box(0)
        holding = [(box.area(), ident) for ident, box, _ in self.parts if ident in ids and spot.inside(box, slack=2)]
        return min(holding)[1] if holding else None


def shape_points(group: ET.Element) -> list[Point]:
    """The points of the shapes of a node, cluster or edge group (its text left out)."""
    points = []
    for shape in group.iter():
        tag = shape.tag.removeprefix(SVG)
        if tag == "ellipse":
            cx, cy, rx, ry = (float(shape.get(k)) for k in ("cx", "cy", "rx", "ry"))
            points += [Point(cx - rx, cy - ry), Point(cx + rx, cy + ry)]
        elif tag in ("polygon", "polyline", "path"):
            numbers = [float(n) for n in _NUMBER.findall(shape.get("points") or shape.get("d") or "")]
            points += [Point(x, y) for x, y in zip(numbers[0::2], numbers[1::2], strict=False)]
    return points


def bounds(points: list[Point]) -> Box:
    return Box(min(p.x for p in points), min(p.y for p in points), max(p.x for p in points), max(p.y for p in points))


def edge_ends(group: ET.Element) -> tuple[Point, Point]:
    """Where an edge's line starts, and the tip of its arrow: the arrow's point farthest
    from where the line stops (an edge is clipped at its nodes' or clusters' outlines)."""
    line = shape_points(next(group.iter(f"{SVG}path")))
    arrow = [p for polygon in group.iter(f"{SVG}polygon") for p in shape_points(polygon)]
    end = line[-1]
    tip = max(arrow, key=lambda p: (p.x - end.x) ** 2 + (p.y - end.y) ** 2) if arrow else end
    return line[0], tip


def render_dot(dot_text: str) -> DotPicture:
    done = subprocess.run(["dot", "-Tsvg"], input=dot_text, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert not done.stderr, done.stderr  # a warning (e.g. an ignored lhead) is a drawing bug
    groups = [g for g in ET.fromstring(done.stdout).iter(f"{SVG}g") if g.get("class") in ("node", "edge", "cluster")]
    return DotPicture(
        parts=[(g.get("id"), bounds(shape_points(g)), g.get("class")) for g in groups if g.get("class") != "edge"],
        edges=[edge_ends(g) for g in groups if g.get("class") == "edge"],
        edge_ids=[g.get("id") for g in groups if g.get("class") == "edge"],
    )
