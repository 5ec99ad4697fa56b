"""The statechart model as a Graphviz dot drawing.

UML conventions, as the Boost Statechart viewer (2013) drew them and as far as dot can: a composite
state is a cluster (never also a node), each orthogonal region a dashed sub-cluster, a
filled bullet points to each initial state, initial states are double-outlined, history
pseudo-states (H, H*) sit inside their composite, and termination ends in a bullseye.
Transitions to and from composites are clipped at the cluster border (``lhead`` /
``ltail``, which need an endpoint node inside the cluster: the bullet of its first
region); one that meets a composite's frame from inside (a self-transition of the
composite) goes out to an invisible point beside it and back onto the frame.  What is
drawn is the diagram model's (``sclint.reporters.diagram``); this module only writes it
as dot.  Findings are drawn on the states they are about.  Every node and edge links to
its source line.  Ids derive from USRs and everything is emitted in model order (sorted
by name), so the same model always gives the same text.
"""

from __future__ import annotations

import html
import os
import string
import urllib.parse

from sclint.findings import Finding
from sclint.model import Location, Model
from sclint.reporters.diagram import DEAD_END, DUPLICATE, NO_REACTIONS, UNREACHABLE, Edge, MachineDiagram, Node, diagram

GREY = "gray55"
ADDED, REMOVED = "green4", "red"  # a diff's changes (sclint diff)
DEAD_END_FILL = "#fde8cf"
FONT = "Helvetica"
#: Why a grey dashed edge is drawn: the reaction is listed but Boost never uses it.
SHADOWED = f"shadowed ({DUPLICATE}): Boost never uses it"
SMALL = 9  # point size of the reaction lines under a state's name

_ID_CHARS = frozenset(string.ascii_letters + string.digits)


def dot_id(usr: str) -> str:
    """A stable, XML-friendly id for a USR: letters and digits kept, ``@`` becomes ``.``,
    anything else ``_XX`` (its hex code), so distinct USRs never share an id."""
    return "".join(ch if ch in _ID_CHARS else "." if ch == "@" else f"_{ord(ch):02X}" for ch in usr)


def source_href(location: Location, link_from: str) -> str:
    """A link to the source line, relative to the folder ``link_from`` (an absolute path
    stays so), percent-quoted: dot writes links into its SVG as they are, so a path holding
    ``<`` or ``"`` would break the SVG, and none is read as a scheme (``javascript:``) or a
    host (``//``)."""
    target = location.file if os.path.isabs(location.file) else os.path.relpath(location.file, link_from)
    if target.startswith("//"):
        target = "/" + target.lstrip("/")
    return urllib.parse.quote(target, safe="/") + f"#L{location.line}"


def quote(text: str) -> str:
    """A dot double-quoted string; quoting every id also makes ``node``/``graph``/``::`` safe."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def attributes(**attrs: str | int | float | None) -> str:
    """``[a="x", b="y"]``; HTML labels are passed already wrapped in ``<...>``."""
    parts = []
    for key, value in attrs.items():
        if value is None:
            continue
        text = str(value)
        parts.append(f"{key}={text if text.startswith('<') and text.endswith('>') else quote(text)}")
    return "[" + ", ".join(parts) + "]" if parts else ""


class MachineDrawing:
    """The dot statements of one machine's diagram, framed as a cluster of its own."""

    def __init__(self, diagram: MachineDiagram, link_from: str):
        self.diagram = diagram
        self.display = diagram.display_of
        self.link_from = link_from
        self.lines: list[str] = []
        #: Edges are emitted after every node: an edge inside a cluster would pull a
        #: node it names first into that cluster.
        self.edges: list[str] = []
        #: A state's edges, grouped as drawn (see draw_edges), in state order.
        self.groups: dict[str, dict[tuple, list[Edge]]] = {}
        for edge in diagram.edges:
            key = (*self.edge_ends(edge), edge.kind == "custom", edge.shadowed, edge.change)
            self.groups.setdefault(edge.source, {}).setdefault(key, []).append(edge)
        #: The drawn edges that meet a composite's frame from inside it (a self-transition
        #: of the composite, an inner state's transition to it, its transition to an inner
        #: state): dot clips at a cluster only the end outside it, so such an edge goes out
        #: to an invisible point beside the composite and from there onto the frame.
        #: The point of each such group (by its key), and the points beside each composite.
        self.detour: dict[tuple, str] = {}
        self.detours: dict[str, list[str]] = {}
        for source, groups in self.groups.items():
            for key, group in groups.items():
                composite = self.framed_from_inside(group[0])
                if composite:
                    point = f"{dot_id(source)}.reaction{group[0].reaction.index}.{key[2]}.detour"
                    self.detour[key] = point
                    self.detours.setdefault(composite, []).append(point)

    # -- links and ids --------------------------------------------------------------

    def link(self, location: Location, what: str) -> dict[str, str]:
        """``href`` to the source line (relative to the drawing's folder) and a tooltip."""
        return {
            "href": source_href(location, self.link_from),
            "tooltip": f"{what}\n{location.file}:{location.line}",
        }

    def bullet_id(self, container: str, region: int) -> str:
        return f"{dot_id(container)}.initial{region}"

    def final_id(self, container: str) -> str:
        return f"{dot_id(container)}.final"

    def anchor_id(self, container: str) -> str:
        return f"{dot_id(container)}.anchor"

    def history_id(self, container: str, mode: str) -> str:
        return f"{dot_id(container)}.{'H' if mode == 'shallow' else 'Hstar'}"

    # -- emitting -------------------------------------------------------------------

    def emit(self, depth: int, text: str) -> None:
        self.lines.append("  " * depth + text)

    def cluster(self, depth: int, name: str) -> None:
        """Opens a subgraph; the caller closes it with ``}``."""
        self.emit(depth, f"subgraph {quote(name)} {{")

    def graph(self, depth: int, **attrs) -> None:
        self.emit(depth, f"graph {attributes(**attrs)};")

    def node(self, depth: int, name: str, **attrs) -> None:
        self.emit(depth, f"{quote(name)} {attributes(**attrs)};")

    def edge(self, tail: str, head: str, **attrs) -> None:
        self.edges.append(f"  {quote(tail)} -> {quote(head)} {attributes(**attrs)};")

    def draw(self) -> list[str]:
        diagram = self.diagram
        self.cluster(1, f"cluster.{dot_id(diagram.usr)}")
        link = self.link(diagram.location, f"{diagram.kind} machine {diagram.name}")
        label = f"<<B>{html.escape(diagram.name)}</B>>"
        frame = {"style": "solid", "color": "black", "penwidth": 1.5, "margin": 12}
        self.graph(2, label=label, **frame, id=dot_id(diagram.usr), **link)
        self.draw_contents(diagram.usr, 2)
        self.emit(1, "}")
        for source, groups in self.groups.items():
            self.draw_edges(source, groups)
        self.draw_history_defaults()
        return self.lines + self.edges

    def draw_contents(self, container: str, depth: int) -> None:
        """The bullets, states and pseudo-states inside a machine or composite state."""
        regions = self.diagram.regions[container]
        location = self.diagram.container_location(container)
        if self.anchored(container):
            link = self.link(location, self.display(container))
            self.node(depth, self.anchor_id(container), shape="point", style="invis", width=0.01, label="", **link)
        for pseudo in self.diagram.pseudo_states.get(container, ()):
            if pseudo.kind == "history":
                what = f"{pseudo.history} history of {self.display(container)}"
                attrs = {"shape": "circle", "label": pseudo.name, "width": 0.3, "fixedsize": "true", "fontsize": 10}
                self.node(depth, self.history_id(container, pseudo.history), **attrs, **self.link(location, what))
            else:
                what = f"final state (termination) in {self.display(container)}"
                attrs = {"shape": "point", "peripheries": 2, "width": 0.15, "color": "black"}
                self.node(depth, self.final_id(container), **attrs, **self.link(location, what))
        for region in regions:
            inner = depth
            if len(regions) > 1:
                self.cluster(depth, f"cluster.{dot_id(container)}.region{region.index}")
                tooltip = f"region {region.index} of {self.display(container)}"
                # an id of its own: a cluster that names none takes the enclosing one's
                ident = f"{dot_id(container)}.region{region.index}"
                self.graph(depth + 1, label="", style="dashed", color=GREY, margin=8, tooltip=tooltip, id=ident)
                inner = depth + 1
            bullet = self.bullet_id(container, region.index)
            if region.initial_declared:
                what = f"initial pseudo-state of {self.display(container)}"
                what += f", region {region.index}" if len(regions) > 1 else ""
                self.node(inner, bullet, shape="point", width=0.12, color="black", **self.link(location, what))
            for usr in region.states:
                self.draw_state(self.diagram.node(usr), inner)
            if region.initial and region.entered_through:  # through the H / H* pseudo-state
                head = self.history_id(container, region.entered_through)
                what = f"initial state of {self.display(container)}: {self.display(region.initial)}"
                what += f", entered through its {region.entered_through} history"
                self.edge(bullet, head, id=f"{bullet}.to.{head}", **self.link(location, what))
            elif region.initial:
                head, lhead = self.endpoint(region.initial)
                what = f"initial state of {self.display(container)}: {self.display(region.initial)}"
                self.edge(bullet, head, lhead=lhead, id=f"{bullet}.to.{head}", **self.link(location, what))
            if len(regions) > 1:
                self.emit(depth, "}")

    def label(self, node: Node) -> str:
        rows = [f"<B>{html.escape(node.name)}</B>"]
        rows += [f'<FONT POINT-SIZE="{SMALL}">{html.escape(line)}</FONT>' for line in node.listed]
        if DEAD_END in node.mark.rules:
            rows.append(f'<FONT POINT-SIZE="{SMALL}"><I>dead end</I></FONT>')
        return "<" + "<BR/>".join(rows) + ">"

    def style(self, node: Node) -> dict[str, str]:
        """Outline and fill from the findings about the state."""
        rules = node.mark.rules
        styles = ["rounded"]
        attrs: dict[str, str] = {}
        if UNREACHABLE in rules:
            styles.append("dashed")
            attrs.update(color=GREY, fontcolor=GREY)
        if DEAD_END in rules:
            styles.append("filled")
            attrs["fillcolor"] = DEAD_END_FILL
        if NO_REACTIONS in rules:
            attrs.update(color="red", penwidth="1.5")
        if node.change == "added":
            attrs.update(color=ADDED, fontcolor=ADDED, penwidth="2")
        elif node.change == "removed":
            styles.append("dashed")
            attrs.update(color=REMOVED, fontcolor=REMOVED)
        return {"style": ",".join(styles), **attrs}

    def tooltip_subject(self, node: Node) -> str:
        kind = "composite state" if node.kind == "composite" else "state"
        return f"{kind} {node.qualified}" + "".join(f"\n{m}" for m in node.mark.messages)

    def draw_state(self, node: Node, depth: int) -> None:
        link = self.link(node.location, self.tooltip_subject(node))
        if node.kind != "composite":
            peripheries = 2 if node.initial else None
            attrs = {"label": self.label(node), "shape": "box", "peripheries": peripheries, "id": dot_id(node.usr)}
            self.node(depth, dot_id(node.usr), **attrs, **self.style(node), **link)
            return
        for point in self.detours.get(node.usr, ()):
            self.node(depth, point, shape="point", style="invis", width=0.01, label="", **link)
        # dot gives clusters a single outline: an initial composite gets its second
        # outline from a tight unlabelled cluster around it.
        if node.initial:
            self.cluster(depth, f"cluster.{dot_id(node.usr)}.outline")
            color = self.style(node).get("color", "black")
            ident = f"{dot_id(node.usr)}.outline"  # its own, as for a region
            self.graph(depth + 1, label="", style="rounded", margin=4, color=color, id=ident, **link)
            depth += 1
        self.cluster(depth, f"cluster.{dot_id(node.usr)}")
        self.graph(depth + 1, label=self.label(node), margin=10, id=dot_id(node.usr), **self.style(node), **link)
        self.draw_contents(node.usr, depth + 1)
        self.emit(depth, "}")
        if node.initial:
            self.emit(depth - 1, "}")

    # -- edges ----------------------------------------------------------------------

    def anchored(self, container: str) -> bool:
        """Whether the container's edges attach to an invisible anchor: with several
        regions (which it leaves side by side), or with no initial state (SC402), whose
        bullet they would attach to otherwise."""
        regions = self.diagram.regions[container]
        return len(regions) > 1 or not regions[0].initial_declared

    def endpoint(self, usr: str) -> tuple[str, str | None]:
        """The node an edge to or from a state attaches to, and the cluster to clip at.

        A composite's edges attach to the bullet of its region, or to its anchor (see
        ``anchored``).
        """
        if self.diagram.node(usr).kind != "composite":
            return dot_id(usr), None
        node = self.anchor_id(usr) if self.anchored(usr) else self.bullet_id(usr, 0)
        return node, f"cluster.{dot_id(usr)}"

    def cluster_of(self, usr: str) -> str | None:
        """The cluster an edge to or from a state clips at: a composite's."""
        return f"cluster.{dot_id(usr)}" if self.diagram.node(usr).kind == "composite" else None

    def inside(self, owner: str, composite: str) -> bool:
        """Whether a node owned by ``owner`` (a state, or the machine) lies in ``composite``'s cluster."""
        if owner not in self.diagram.states:
            return False
        return owner == composite or composite in self.diagram.ancestors(owner)

    def framed_from_inside(self, edge: Edge) -> str | None:
        """The composite whose frame the edge meets from inside it, if any."""
        if edge.target_kind != "state":
            return None
        if edge.target_composite and self.inside(edge.source, edge.target):
            return edge.target  # a self-transition, or an inner state's to its composite
        if edge.source_composite and self.inside(edge.target, edge.source):
            return edge.source  # to one of its inner states
        return None

    def draw_edges(self, source: str, shared: dict[tuple, list[Edge]]) -> None:
        """A state's edges; edges with the same ends and style share one dot edge whose
        label lists their events (as the 2013 viewer's figures do), so a machine with many
        parallel transitions stays legible."""
        for key, group in shared.items():
            tail, ltail, head, lhead, custom, shadowed, change = key
            tooltips = [
                f"{'custom reaction' if custom else edge.kind}: {self.display(source)} --{edge.label}--> "
                f"{self.target_description(edge)} ({edge.reaction.location.file}:{edge.reaction.location.line})"
                + (f"\n{SHADOWED}" if shadowed else "")
                for edge in group
            ]
            first = group[0].reaction
            ident = self.group_id(source, key, group)
            style = "dashed" if custom or shadowed or change == "removed" else None
            color = {"added": ADDED, "removed": REMOVED}.get(change, GREY if shadowed else None)
            link = {"href": self.link(first.location, "")["href"], "tooltip": "\n".join(tooltips)}
            point = self.detour.get(key)
            if point:  # out to the point beside the composite, and from there onto the frame
                ltail = self.cluster_of(source)
                self.edge(tail, point, style=style, color=color, dir="none", ltail=ltail, id=f"{ident}.out", **link)
                tail, ltail, lhead = point, None, self.cluster_of(group[0].target)
            self.edge(
                tail,
                head,
                label="\n".join(edge.label for edge in group),
                style=style,
                color=color,
                fontcolor=color,
                ltail=ltail,
                lhead=lhead,
                id=ident,
                penwidth=2 if change == "added" else None,
                **link,
            )

    def group_id(self, source: str, key: tuple, group: list[Edge]) -> str:
        """The id of a group's dot edge (``.out`` added for the half to a detour point):
        what a page that shows the SVG finds the reactions of an edge by."""
        head, change = key[2], key[6]
        return f"{dot_id(source)}.reaction{group[0].reaction.index}.{head}" + (f".{change}" if change else "")

    def target_description(self, edge: Edge) -> str:
        if edge.target_kind == "final":
            return "terminate"
        if edge.target_kind == "history":
            return f"{edge.history} history of {self.display(edge.target)}"
        return self.display(edge.target)

    def edge_ends(self, edge: Edge) -> tuple[str, str | None, str, str | None]:
        """(tail, ltail, head, lhead) of one edge."""
        tail, ltail = self.endpoint(edge.source)
        if edge.target_kind == "final":
            head, lhead = self.final_id(edge.target), None
        elif edge.target_kind == "history":
            head, lhead = self.history_id(edge.target, edge.history), None
        else:
            head, lhead = self.endpoint(edge.target)
        # dot refuses to clip at a cluster that contains the other end; such an edge
        # (leaving to an inner state, re-entering the own container) is drawn through a
        # detour point outside the cluster (see MachineDrawing.detours).
        if ltail and self.inside(edge.target, edge.source):
            ltail = None
        if lhead and self.inside(edge.source, edge.target):
            lhead = None
        return tail, ltail, head, lhead

    def draw_history_defaults(self) -> None:
        """A dotted edge from each history pseudo-state to the defaults given for it."""
        for container, pseudo_states in sorted(self.diagram.pseudo_states.items()):
            location = self.diagram.container_location(container)
            for history in (p for p in pseudo_states if p.kind == "history"):
                node = self.history_id(container, history.history)
                for default in history.defaults:
                    head, lhead = self.endpoint(default)
                    what = f"default of the {history.history} history of {self.display(container)}"
                    what += f": {self.display(default)}"
                    attrs = {"style": "dotted", "lhead": lhead, "arrowsize": 0.7, "id": f"{node}.default.{head}"}
                    self.edge(node, head, **attrs, **self.link(location, what))


LEGEND_ROWS = (
    ('<TD BORDER="1" STYLE="rounded">state</TD>', "click: its source"),
    (
        '<TD BORDER="1" STYLE="rounded"><TABLE BORDER="1" STYLE="rounded" CELLBORDER="0" CELLPADDING="0">'
        "<TR><TD>initial</TD></TR></TABLE></TD>",
        "\u25cf initial pseudo-state",
    ),
    ("<TD>\u2192</TD>", "transition: event / action"),
    ("<TD>\u21e2</TD>", "custom reaction, per transit&lt;&gt;"),
    (f'<TD><FONT COLOR="{GREY}">\u21e2</FONT></TD>', SHADOWED),
    ("<TD>H, H*</TD>", "shallow, deep history"),
    ("<TD>\u25c9</TD>", "final: termination"),
    ("<TD>E / defer</TD>", "deferral, in-state reaction"),
    (
        f'<TD BORDER="1" STYLE="rounded,dashed" COLOR="{GREY}"><FONT COLOR="{GREY}">state</FONT></TD>',
        f"unreachable ({UNREACHABLE})",
    ),
    (f'<TD BORDER="1" STYLE="rounded" BGCOLOR="{DEAD_END_FILL}">state</TD>', f"dead end ({DEAD_END})"),
    ('<TD BORDER="1" STYLE="rounded" COLOR="red">state</TD>', f"no reactions ({NO_REACTIONS})"),
)


#: The legend's rows for a diff's drawing (sclint diff).
CHANGE_LEGEND_ROWS = (
    (f'<TD BORDER="1" STYLE="rounded" COLOR="{ADDED}"><FONT COLOR="{ADDED}">state</FONT></TD>', "added"),
    (f'<TD BORDER="1" STYLE="rounded,dashed" COLOR="{REMOVED}"><FONT COLOR="{REMOVED}">state</FONT></TD>', "removed"),
)


def legend(extra_rows: tuple[tuple[str, str], ...] = ()) -> list[str]:
    rows = "".join(f'<TR>{symbol}<TD ALIGN="LEFT">{text}</TD></TR>' for symbol, text in LEGEND_ROWS + extra_rows)
    heading = '<TR><TD COLSPAN="2"><B>legend</B></TD></TR>'
    table = f'<<TABLE BORDER="0" CELLSPACING="2" CELLPADDING="1">{heading}{rows}</TABLE>>'
    return [
        f"  subgraph {quote('cluster.legend')} {{",
        f"    graph {attributes(label='', style='solid', color=GREY)};",
        f"    {quote('legend')} {attributes(shape='plain', label=table, fontsize=8, tooltip='legend')};",
        "  }",
    ]


def to_dot(
    model: Model,
    findings: list[Finding],
    *,
    machines: list[str] | None = None,
    link_from: str = ".",
    show_legend: bool = True,
) -> str:
    """The dot text of the machines named by USR (default: all), each in its own frame.

    ``link_from`` is the folder the drawing will be written to: links to the sources
    are relative to it, so clicking a state in the SVG opens its file.
    """
    return dot_of(diagram(model, findings, machines), link_from=link_from, show_legend=show_legend)


def dot_of(diagrams: list[MachineDiagram], *, link_from: str = ".", show_legend: bool = True) -> str:
    """The dot text of these machine diagrams (the diagram model's, perhaps marked by a diff)."""
    lines = [
        "digraph statechart {",
        "  graph "
        + attributes(compound="true", fontname=FONT, nodesep=0.4, ranksep=0.45, newrank="true", tooltip="statechart")
        + ";",
        f"  node {attributes(fontname=FONT, fontsize=11)};",
        f"  edge {attributes(fontname=FONT, fontsize=SMALL, arrowsize=0.8)};",
    ]
    for machine in diagrams:
        lines += MachineDrawing(machine, link_from).draw()
    if show_legend:
        parts = [node for d in diagrams for node in d.states.values()] + [edge for d in diagrams for edge in d.edges]
        changed = any(part.change for part in parts)
        lines += legend(CHANGE_LEGEND_ROWS if changed else ())
    lines.append("}")
    return "\n".join(lines) + "\n"
