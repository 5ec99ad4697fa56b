"""The real renderers our pictures are checked with, and where they drew each part.

Mermaid: tools/render-diagrams.mjs draws .mmd files with the Mermaid of tools/package.json
(mermaid-cli's) in Debian's chromium, and says where chromium put every state, composite
and region.  Graphviz: ``dot -Tsvg``, read back as nodes, clusters and edges.  Both give
boxes, so a test can ask "is this state drawn inside its parent?" of the real picture.
The same tool measures every diagram as chromium lays it out (Graphviz's SVGs too):
``legibility`` counts the edge labels that overlap, cross a frame or stray from their line.
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import json
import multiprocessing
import os
import re
import subprocess
import xml.etree.ElementTree as ET
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import pytest

from paths import BOOST_EXAMPLES, FACTS_CACHE, FIXTURES, ROOT
from soak import SOAK

TOOLS = ROOT / "tools"
#: The one chromium of every test: Debian's (package ``chromium``), never a downloaded one.
CHROMIUM = "/usr/bin/chromium"
#: Headless, and off the network: no background requests, updates, sync or QUIC probes.
#: Shared with mermaid-cli through its puppeteer config, so every browser we start is alike.
CHROMIUM_FLAGS: list[str] = json.loads((TOOLS / "puppeteer-config.json").read_text())["args"]


@functools.cache
def drawn_inputs() -> list[str]:
    """Every input a diagram is drawn of by the real renderers: each fixture file, each
    Boost.Statechart example (by its folder), named "constructs/x.cpp" or "boost:Keyboard"."""
    return sorted(str(p.relative_to(FIXTURES)) for p in FIXTURES.rglob("*.cpp")) + sorted(
        f"boost:{p.name}" for p in BOOST_EXAMPLES.iterdir() if p.is_dir()
    )


def drawn_path(name: str) -> Path:
    """The file or folder a name of drawn_inputs() stands for."""
    return BOOST_EXAMPLES / name.removeprefix("boost:") if name.startswith("boost:") else FIXTURES / name


def parse_drawn_inputs() -> None:
    """Every input of drawn_inputs() analysed in one run into the facts cache the tests
    share: its workers parse on every core, and TUs that begin with the same Boost
    headers share one precompiled header, where a run of one TU builds one of its own.
    Whoever asks for a model of one of them next (drawn_model(), or any test of a
    fixture file) reads facts (conftest.drawn_models makes this once a test run)."""
    from sclint.analyzer import Request, analyze

    analyze(Request(paths=[str(drawn_path(name)) for name in drawn_inputs()], cache_dir=FACTS_CACHE))


def drawn_model(name: str):
    """The model of one input of drawn_inputs(), alone, as ``sclint`` makes it of that
    file or folder (cached, as models.model_of)."""
    from models import model_of

    return model_of(drawn_path(name))


def diagram_name(name: str) -> str:
    """A name of drawn_inputs() as a path for its pictures: ``boost:Keyboard`` -> ``boost/Keyboard``."""
    return name.replace("boost:", "boost/").removesuffix(".cpp")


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


def render_diagrams(folder: Path) -> None:
    """Draw every .mmd under ``folder`` (NAME.svg, NAME.boxes.json or NAME.error.txt beside
    it) and measure every diagram there, the .svg files found too (NAME.geometry.json)."""
    require_mermaid()
    done = subprocess.run(["node", str(TOOLS / "render-diagrams.mjs"), str(folder)], capture_output=True, text=True)
    assert done.returncode == 0, f"render-diagrams.mjs failed:\n{done.stderr}"


def mermaid_picture(folder: Path, name: str) -> MermaidPicture:
    """What render_diagrams made of ``folder/name.mmd``."""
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


def mermaid_blocks(markdown: str) -> list[str]:
    """The ```mermaid blocks of a Markdown text."""
    return [part.split("\n```", 1)[0] for part in markdown.split("```mermaid\n")[1:]]


def assert_mermaid_draws(blocks: list[str], folder: Path) -> None:
    """Each block through the real Mermaid (mermaid-cli): drawn without error, every
    state it declares among the drawn nodes and clusters."""
    folder.mkdir()
    for number, block in enumerate(blocks):
        (folder / f"block{number}.mmd").write_text(block + "\n")
    render_diagrams(folder)
    for number, block in enumerate(blocks):
        picture = mermaid_picture(folder, f"block{number}")
        assert picture.error is None, block
        parts = set(picture.nodes) | set(picture.clusters)
        for ident in re.findall(r'^\s*state "[^"]*" as (\w+)', block, re.M):
            assert ident in parts, (ident, block)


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
        # (an arrow's label is a node of text alone: no shape to take a box of)
        parts=[(g.get("id"), bounds(points), g.get("class")) for g in groups if (points := shape_points(g))],
        # (an invisible edge, which orders regions, draws no line)
        edges=[edge_ends(g) for g in groups if g.get("class") == "edge" and g.find(f".//{SVG}path") is not None],
        edge_ids=[g.get("id") for g in groups if g.get("class") == "edge" and g.find(f".//{SVG}path") is not None],
    )


# --- Every renderer's pictures ---------------------------------------------------------

#: The pictures write_pictures makes of one input, by renderer: the file names after its stem.
PICTURES = {"graphviz": ".graphviz.svg", "mermaid": ".svg", "mermaid-elk": ".elk.svg", "report": ".report.*.svg"}


def drawn_with_elk(name: str) -> bool:
    """Whether an input of drawn_inputs() is drawn with ``--mermaid-layout elk`` too:
    every one in ``make soak``; in ``make test`` the bundled machines and Boost's
    examples, the whole machines among them (each picture costs as much as its dagre
    one, and the option is not the default)."""
    return SOAK or name.startswith(("document/", "boost:"))


def write_pictures(stem: Path, model, findings, elk: bool = True) -> None:
    """One input's diagrams as users get them, for render_diagrams to draw and measure:
    STEM.graphviz.svg as ``sclint diagram -o x.svg`` draws it, STEM.mmd as ``-o x.mmd``
    writes it (Mermaid draws STEM.svg) and, if ``elk``, STEM.elk.mmd as
    ``--mermaid-layout elk`` does, STEM.report.K.svg each machine's SVG as the HTML
    report shows it."""
    from sclint.graphviz import run_dot
    from sclint.reporters.dot import to_dot
    from sclint.reporters.mermaid import to_mermaid
    from sclint.reporters.report import Page, interactive_svg

    stem.parent.mkdir(parents=True, exist_ok=True)
    Path(f"{stem}.mmd").write_text(to_mermaid(model, findings), encoding="utf-8")
    if elk:
        Path(f"{stem}.elk.mmd").write_text(to_mermaid(model, findings, layout="elk"), encoding="utf-8")
    Path(f"{stem}.graphviz.svg").write_bytes(run_dot(to_dot(model, findings), "svg"))
    page = Page(model, findings, ".")
    for index, usr in enumerate(model.machines):
        svg = run_dot(to_dot(model, findings, machines=[usr], show_legend=False), "svg").decode()
        Path(f"{stem}.report.{index}.svg").write_text(interactive_svg(svg, page, page.diagrams[usr]), encoding="utf-8")


def draw_pictures(folder: Path) -> None:
    """Every input of drawn_inputs() drawn by every renderer into ``folder``, with its
    findings (write_pictures), and measured (render_diagrams).  The inputs are drawn in
    a process per core (their findings are Python's work, their pictures dot's), and
    render_diagrams draws with a page per core: whoever waits for the pictures waits
    on all the cores."""
    # (not multiprocessing.Pool: its workers are daemons, which may not fork the parses)
    with ProcessPoolExecutor(os.cpu_count(), mp_context=multiprocessing.get_context("fork")) as pool:
        list(pool.map(functools.partial(_draw_input, folder), drawn_inputs()))
    render_diagrams(folder)


def _draw_input(folder: Path, name: str) -> None:
    from sclint.rules import run_all

    model = drawn_model(name)
    write_pictures(folder / diagram_name(name), model, run_all(model), elk=drawn_with_elk(name))


def measured(stem: Path, renderer: str) -> Legibility:
    """The legibility of one input's pictures by one renderer (the report's has one per machine)."""
    found = Legibility()
    files = sorted(stem.parent.glob(stem.name + PICTURES[renderer]))
    # every input has a Graphviz and a Mermaid picture; one without machines has no report's
    assert files or renderer == "report", f"no picture of {stem} by {renderer}"
    for file in files:
        part = legibility(geometry(file.parent, file.name.removesuffix(".svg")))
        found.overlaps += part.overlaps
        found.crossings += part.crossings
        found.far += part.far
    return found


# --- Legibility -----------------------------------------------------------------------

#: How far (page pixels) an edge label may lie from the line it names.
NEAR = 25.0
#: How deep (page pixels) two boxes must run into each other to count as overlapping:
#: less is anti-aliasing, not a label drawn over something.
TOUCH = 1.0


class Label(NamedTuple):
    edge: str  # the id of the edge it names
    text: str
    box: Box


@dataclass
class Geometry:
    """A diagram as chromium laid it out (NAME.geometry.json), in page pixels."""

    labels: list[Label]
    #: (edge, points along its line and arrowhead) of every edge: Mermaid's by its id,
    #: dot's by its title, "tail->head"
    lines: list[tuple[str, list[Point]]]
    nodes: list[tuple[str, Box]]
    #: (name, box) of every frame: machine, composite, region, legend
    frames: list[tuple[str, Box]]


def geometry(folder: Path, name: str) -> Geometry:
    """What render_diagrams measured of ``folder/name.svg`` (or of ``name.mmd``'s picture)."""
    data = json.loads((folder / f"{name}.geometry.json").read_text())
    return Geometry(
        labels=[Label(label["edge"], label["text"], Box(*label["box"])) for label in data["labels"]],
        lines=[(line["edge"], [Point(*p) for p in line["points"]]) for line in data["lines"]],
        nodes=[(node["id"], Box(*node["box"])) for node in data["nodes"]],
        frames=[(frame["id"], Box(*frame["box"])) for frame in data["frames"]],
    )


def overlap(a: Box, b: Box) -> bool:
    """Whether the boxes run into each other by more than TOUCH both ways."""
    return min(a.right, b.right) - max(a.left, b.left) > TOUCH and min(a.bottom, b.bottom) - max(a.top, b.top) > TOUCH


def distance(box: Box, point: Point) -> float:
    dx = max(box.left - point.x, 0.0, point.x - box.right)
    dy = max(box.top - point.y, 0.0, point.y - box.bottom)
    return (dx * dx + dy * dy) ** 0.5


@dataclass
class Legibility:
    """What makes a diagram hard to read, one sentence each."""

    #: a label over another label, or over a state (any node)
    overlaps: list[str] = field(default_factory=list)
    #: a label across a frame's border, or outside a frame that holds its whole line
    crossings: list[str] = field(default_factory=list)
    #: a label farther than NEAR from its line
    far: list[str] = field(default_factory=list)

    def counts(self) -> tuple[int, int, int]:
        return len(self.overlaps), len(self.crossings), len(self.far)


def line_of(drawing: Geometry, edge: str) -> list[Point]:
    """The points of the line a label names: its edge's, or for a dot label drawn as a
    node of its own (``ID.label``), the two edges that run through it."""
    if edge.endswith(".label"):
        return [p for name, drawn in drawing.lines if edge in name.split("->") for p in drawn]
    return [p for name, drawn in drawing.lines if name == edge for p in drawn]


def legibility(drawing: Geometry) -> Legibility:
    found = Legibility()
    labels = drawing.labels
    for index, label in enumerate(labels):
        name = repr(label.text.replace("\n", " / "))
        for other in labels[index + 1 :]:
            if overlap(label.box, other.box):
                found.overlaps.append(f"label {name} overlaps label {other.text.replace(chr(10), ' / ')!r}")
        for node, box in drawing.nodes:
            if overlap(label.box, box):
                found.overlaps.append(f"label {name} overlaps node {node}")
        line = line_of(drawing, label.edge)
        for frame, box in drawing.frames:
            if overlap(label.box, box) and not label.box.inside(box, slack=TOUCH):
                found.crossings.append(f"label {name} crosses the border of {frame}")
            elif line and all(p.box(0).inside(box, slack=TOUCH) for p in line) and not label.box.inside(box, TOUCH):
                found.crossings.append(f"label {name} lies outside {frame}, which holds its line")
        if not line:
            found.far.append(f"label {name} names no line ({label.edge})")
        else:
            gap = min(distance(label.box, p) for p in line)
            if gap > NEAR:
                found.far.append(f"label {name} lies {gap:.0f} px from its line")
    return found


# --- PlantUML -------------------------------------------------------------------------

#: The one PlantUML jar the Makefile fetched (its version and checksum are the Makefile's).
PLANTUML_FOLDER = TOOLS / "plantuml"


def plantuml_jar() -> Path:
    jars = sorted(PLANTUML_FOLDER.glob("plantuml-mit-*.jar"))
    if len(jars) != 1 or not Path("/usr/bin/java").exists():
        pytest.fail("PlantUML is not installed: run `make test` (it fetches the jar; Debian's Java runs it)")
    return jars[0]


def render_plantuml(files: list[Path]) -> subprocess.CompletedProcess:
    """Draw .puml files as SVG beside them, in one Java process: ``-failfast2`` checks
    every file before drawing any and fails on the first error."""
    command = ["java", "-Djava.awt.headless=true", "-jar", str(plantuml_jar()), "-failfast2", "-tsvg"]
    return subprocess.run([*command, *map(str, files)], capture_output=True, text=True, timeout=600)


@dataclass
class PlantumlPicture:
    """PlantUML's SVG read back: the box of each state by the tooltip sclint gives it
    (its qualified name, then its place in parentheses), and the dashed lines PlantUML parts regions with."""

    states: dict[str, Box]
    dividers: list[Box]

    def regions_of(self, composite: Box) -> list[Box]:
        """The regions PlantUML drew in a composite: its box cut at the dividers inside
        it (those inside an inner composite are that one's)."""
        inner = [box for box in self.states.values() if box.inside(composite) and box != composite]
        own = [d for d in self.dividers if d.inside(composite) and not any(d.inside(b) for b in inner)]
        if not own:
            return [composite]
        horizontal = all(d.bottom - d.top < d.right - d.left for d in own)
        cuts = sorted((d.top if horizontal else d.left) for d in own)
        start, end = (composite.top, composite.bottom) if horizontal else (composite.left, composite.right)
        edges = [start, *cuts, end]
        if horizontal:
            return [Box(composite.left, a, composite.right, b) for a, b in zip(edges, edges[1:], strict=False)]
        return [Box(a, composite.top, b, composite.bottom) for a, b in zip(edges, edges[1:], strict=False)]


def plantuml_picture(svg: str) -> PlantumlPicture:
    """States are the links around rectangles (sclint links every state to its source);
    a link's title is the state's qualified name and its place in parentheses."""
    root = ET.fromstring(svg)
    states: dict[str, Box] = {}
    for link in root.iter(f"{SVG}a"):
        title = link.get("title") or ""
        rects = [[float(r.get(k)) for k in ("x", "y", "width", "height")] for r in link.iter(f"{SVG}rect")]
        if not rects or not title.endswith(")"):
            continue
        # a composite's outline is its largest rectangle (others fill its name and description)
        x, y, w, h = max(rects, key=lambda r: r[2] * r[3])
        states.setdefault(title.rpartition(" (")[0], Box(x, y, x + w, y + h))
    dividers = []
    for line in root.iter(f"{SVG}line"):
        if "stroke-dasharray" in (line.get("style") or ""):
            x1, y1, x2, y2 = (float(line.get(k)) for k in ("x1", "y1", "x2", "y2"))
            dividers.append(Box(min(x1, x2), min(y1, y2), max(x1, x2), max(y1, y2)))
    return PlantumlPicture(states, dividers)
