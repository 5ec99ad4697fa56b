"""The statechart model as a Graphviz dot drawing.

UML conventions, as the Boost Statechart viewer (2013) drew them and as far as dot can: a composite
state is a cluster (never also a node), each orthogonal region a dashed sub-cluster, a
filled bullet points to each initial state, initial states are double-outlined, history
pseudo-states (H, H*) sit inside their composite, and termination ends in a bullseye.
Transitions to and from composites are clipped at the cluster border (``lhead`` /
``ltail``, which need an endpoint node inside the cluster: the bullet of its first
region).  A transition's label is a node of its own that its line runs through (see
``MachineDrawing.label_home``), so that dot keeps it near its line and off every frame;
one that meets a composite's frame from inside (a self-transition of the composite) goes
out to its label beside the composite and back onto the frame.  What is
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
from sclint.reporters.diagram import (
    DEAD_END,
    DUPLICATE,
    MISNAMED,
    NO_REACT,
    NO_REACTIONS,
    NOT_AS_LISTED,
    UNREACHABLE,
    Arrow,
    Edge,
    MachineDiagram,
    Node,
    diagram,
)

GREY = "gray55"
ADDED, REMOVED = "green4", "red"  # a diff's changes (sclint diff)
DEAD_END_FILL = "#fde8cf"
FONT = "Helvetica"
#: Why a grey dashed edge is drawn: the reaction is listed but Boost never uses it.
SHADOWED = f"shadowed ({DUPLICATE.id}): Boost never uses it"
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
        #: The arrows (see diagram.Arrow), each with where its label is declared.
        self.arrows = diagram.arrows()
        self.label_homes = [self.label_home(arrow.first) for arrow in self.arrows]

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

    def history_id(self, container: str, mode: str | None) -> str:  # mode: a history node's or edge's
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
        for arrow in self.arrows:
            self.draw_arrow(arrow)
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
            if len(regions) > 1:
                self.draw_labels(container, region.index, inner)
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
        self.draw_labels(container, None, depth)
        if len(regions) > 1:
            # dot lays sibling clusters out in an order of its own (Keyboard's regions came
            # out last first; invisible edges between them in one rank do not hold them):
            # the container's anchor points at each region's bullet in turn, and the graph
            # keeps every node's out-edges in the order they are written (ordering=out)
            # (a region named beyond the initial states, SC402, has no bullet: its first state)
            for region in regions:
                first = self.bullet_id(container, region.index) if region.initial_declared else None
                if first is None and region.states:
                    first = self.endpoint(region.states[0])[0]
                if first:
                    self.edge(self.anchor_id(container), first, style="invis")

    def label(self, node: Node) -> str:
        name = html.escape(node.name)
        rows = [f"<B><S>{name}</S></B>" if node.change == "removed" else f"<B>{name}</B>"]
        rows += [f'<FONT POINT-SIZE="{SMALL}">{html.escape(line)}</FONT>' for line in node.listed]
        if node.mark.has(DEAD_END):
            rows.append(f'<FONT POINT-SIZE="{SMALL}"><I>dead end</I></FONT>')
        return "<" + "<BR/>".join(rows) + ">"

    def style(self, node: Node) -> dict[str, str]:
        """Outline and fill from the findings about the state."""
        styles = ["rounded"]
        attrs: dict[str, str] = {}
        if node.mark.has(UNREACHABLE):
            styles.append("dashed")
            attrs.update(color=GREY, fontcolor=GREY)
        if node.mark.has(DEAD_END):
            styles.append("filled")
            attrs["fillcolor"] = DEAD_END_FILL
        if any(node.mark.has(rule) for rule in NOT_AS_LISTED):
            attrs.update(color="red", penwidth="1.5")
        if node.change == "added":
            attrs.update(color=ADDED, fontcolor=ADDED, penwidth="2")
        elif node.change == "removed":  # struck through, not dashed: dashed is unreachable
            attrs.update(color=REMOVED, fontcolor=REMOVED, penwidth="2")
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

    def place(self, usr: str, kind: str = "state") -> list[tuple[str, int | None]]:
        """Where an end of an edge is drawn, innermost first: (container, region) of each
        container around it, region None for a container of one region or for a node
        outside its regions.  A composite counts as the node it is in its parent (its
        edges meet its frame from outside); a history or final node (``kind``) sits in
        the container ``usr`` itself, outside its regions."""
        chain: list[tuple[str, int | None]] = []
        if kind != "state":
            chain.append((usr, None))
            if usr == self.diagram.usr:
                return chain
        node = self.diagram.node(usr)
        while True:
            several = len(self.diagram.regions[node.parent]) > 1
            chain.append((node.parent, node.region if several else None))
            if node.parent not in self.diagram.states:
                return chain
            node = self.diagram.node(node.parent)

    def label_home(self, edge: Edge) -> tuple[str, int | None]:
        """Where an arrow's label is declared: in the innermost container (and region)
        around both its ends.

        Every label is a node of its own that the arrow runs through, not dot's edge
        label: dot places an edge label beside the middle of the line it routes between
        the edge's nodes, before it clips that line at a composite's frame (``lhead``,
        ``ltail``) and without regard to frames, so the label of an edge to or from a
        composite sat inside the composite by its initial bullet, and labels of other
        edges on or over frames (bench/RESULTS.md measures both ways).  A node, dot keeps
        inside its own container and out of every other frame; and an arrow that meets a
        composite's frame from inside (a self-transition, an inner state's to it) goes out
        to its label and back.
        """
        tail = self.place(edge.source)
        head = self.place(edge.target, edge.target_kind)
        containers = [container for container, _ in head]
        for container, region in tail:
            if container in containers:
                other = head[containers.index(container)][1]
                return container, region if region == other else None
        return self.diagram.usr, None  # not reached: the machine holds both ends

    def draw_labels(self, container: str, region: int | None, depth: int) -> None:
        """The labels declared in a container (outside its regions when ``region`` is
        None): text only, the line of its arrow running through it."""
        for arrow, home in zip(self.arrows, self.label_homes, strict=True):
            if home == (container, region):
                ident = self.arrow_id(arrow)
                attrs = {"shape": "plaintext", "fontsize": SMALL, "width": 0, "height": 0, "margin": "0.03,0.02"}
                attrs |= {"label": "\n".join(arrow.labels), "fontcolor": self.color(arrow), "id": f"{ident}.label"}
                self.node(depth, f"{ident}.label", **attrs, **self.arrow_link(arrow))
                if len(arrow.sources) > 1:  # where a shared arrow's lines meet
                    junction = {"shape": "diamond", "style": "filled", "fillcolor": "black", "width": 0.14}
                    junction |= {"height": 0.14, "label": "", "id": f"{ident}.junction"}
                    self.node(depth, f"{ident}.junction", **junction, **self.arrow_link(arrow))

    def color(self, arrow: Arrow) -> str | None:
        shadowed = GREY if arrow.first.shadowed else None
        return {"added": ADDED, "removed": REMOVED}.get(arrow.first.change or "", shadowed)

    def arrow_link(self, arrow: Arrow) -> dict[str, str]:
        """The source line of the arrow's first reaction; the tooltip names each."""
        tooltips = [
            f"{'custom reaction' if arrow.custom else edge.kind}: {self.display(edge.source)} --{edge.label}--> "
            f"{self.target_description(edge)} ({edge.reaction.location.file}:{edge.reaction.location.line})"
            + (f"\n{SHADOWED}" if edge.shadowed else "")
            for edge in arrow.edges
        ]
        return {"href": self.link(arrow.first.reaction.location, "")["href"], "tooltip": "\n".join(tooltips)}

    def draw_arrow(self, arrow: Arrow) -> None:
        """Two dot edges: from the state to the arrow's label, and on to its target; a shared
        arrow's states each join a junction first."""
        edge = arrow.first
        tail, _ = self.endpoint(edge.source)
        head = self.head(edge)
        ident = self.arrow_id(arrow)
        style = "dashed" if arrow.custom or edge.shadowed else None
        line = {"style": style, "color": self.color(arrow), "penwidth": 2 if edge.change else None}
        link = self.arrow_link(arrow)
        label = f"{ident}.label"
        if len(arrow.sources) > 1:  # each state to the junction, and from it one line on
            for index, source in enumerate(arrow.sources):
                start, _ = self.endpoint(source)
                ltail = self.cluster_of(source)
                self.edge(
                    start, f"{ident}.junction", dir="none", ltail=ltail, id=f"{ident}.from{index}", **line, **link
                )
            self.edge(f"{ident}.junction", label, dir="none", id=f"{ident}.out", **line, **link)
        else:
            self.edge(tail, label, dir="none", ltail=self.cluster_of(edge.source), id=f"{ident}.out", **line, **link)
        lhead = self.cluster_of(edge.target) if edge.target_kind == "state" else None
        self.edge(label, head, lhead=lhead, id=ident, **line, **link)

    def head(self, edge: Edge) -> str:
        """The node an edge points at."""
        if edge.target_kind == "final":
            return self.final_id(edge.target)
        if edge.target_kind == "history":
            return self.history_id(edge.target, edge.history)
        return self.endpoint(edge.target)[0]

    def arrow_id(self, arrow: Arrow) -> str:
        """The id of an arrow's dot edge into its target (``.out`` added for the edge to
        its label, ``.label`` for the label): what a page that shows the SVG finds the
        reactions of an arrow by."""
        edge = arrow.first
        change = f".{edge.change}" if edge.change else ""
        return f"{dot_id(edge.source)}.reaction{edge.reaction.index}.{self.head(edge)}{change}"

    def target_description(self, edge: Edge) -> str:
        if edge.target_kind == "final":
            return "terminate"
        if edge.target_kind == "history":
            return f"{edge.history} history of {self.display(edge.target)}"
        return self.display(edge.target)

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
    ('<TD BORDER="1" STYLE="rounded">state</TD>', "state (a composite frames its states)"),
    (
        '<TD BORDER="1" STYLE="rounded"><TABLE BORDER="1" STYLE="rounded" CELLBORDER="0" CELLPADDING="0">'
        "<TR><TD>initial</TD></TR></TABLE></TD>",
        "\u25cf initial pseudo-state",
    ),
    ("<TD>\u2192</TD>", "transition: event / action"),
    ("<TD>\u21e2</TD>", "custom reaction, per transit&lt;&gt;"),
    (f'<TD><FONT COLOR="{GREY}">\u21e2</FONT></TD>', SHADOWED),
    ("<TD>H, H*</TD>", "shallow, deep history"),
    ("<TD>H \u00b7\u00b7\u00b7&gt;</TD>", "history's default: entered when none is stored"),
    ("<TD>\u25c9</TD>", "final: termination"),
    ("<TD>E / defer</TD>", "deferral, in-state reaction"),
    (
        f'<TD BORDER="1" STYLE="rounded,dashed" COLOR="{GREY}"><FONT COLOR="{GREY}">state</FONT></TD>',
        f"unreachable ({UNREACHABLE.id})",
    ),
    (f'<TD BORDER="1" STYLE="rounded" BGCOLOR="{DEAD_END_FILL}">state</TD>', f"dead end ({DEAD_END.id})"),
    (
        '<TD BORDER="1" STYLE="rounded" COLOR="red">state</TD>',
        f"no reactions ({NO_REACTIONS.id}), misnamed ({MISNAMED.id}), no react() ({NO_REACT.id})",
    ),
)


#: The legend's row for a drawing whose parts link to the source (an SVG; not a PNG or PDF,
#: nor the HTML report's, where a click selects).
CLICK_ROW = ("<TD>click</TD>", "a state or an arrow: its source line")

#: The legend's rows for a diff's drawing (sclint diff).
CHANGE_LEGEND_ROWS = (
    (f'<TD BORDER="1" STYLE="rounded" COLOR="{ADDED}"><FONT COLOR="{ADDED}">state</FONT></TD>', "added"),
    (f'<TD BORDER="1" STYLE="rounded" COLOR="{REMOVED}"><FONT COLOR="{REMOVED}"><S>state</S></FONT></TD>', "removed"),
)


#: The legend's row for a drawing with shared arrows (diagram --group-shared).
SHARED_ROW = ("<TD>\u25c6</TD>", "junction: the reaction each state joined to it has")


def legend(*, clickable: bool, changed: bool, shared: bool = False) -> list[str]:
    """The legend's cluster: CLICK_ROW for a drawing whose parts link, SHARED_ROW for one
    with shared arrows, the changes' rows for a diff's."""
    chosen = ((CLICK_ROW,) if clickable else ()) + LEGEND_ROWS + ((SHARED_ROW,) if shared else ())
    chosen += CHANGE_LEGEND_ROWS if changed else ()
    rows = "".join(f'<TR>{symbol}<TD ALIGN="LEFT">{text}</TD></TR>' for symbol, text in chosen)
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
    clickable: bool = True,
    shared_from: int | None = None,
) -> str:
    """The dot text of the machines named by USR (default: all), each in its own frame.

    ``link_from`` is the folder the drawing will be written to: links to the sources
    are relative to it, so clicking a state in the SVG opens its file.  ``clickable``:
    the legend says so (not for a PNG or a PDF).  ``shared_from``: see
    diagram.MachineDiagram.arrows.
    """
    drawn = diagram(model, findings, machines, shared_from=shared_from)
    return dot_of(drawn, link_from=link_from, show_legend=show_legend, clickable=clickable)


def dot_of(
    diagrams: list[MachineDiagram], *, link_from: str = ".", show_legend: bool = True, clickable: bool = True
) -> str:
    """The dot text of these machine diagrams (the diagram model's, perhaps marked by a diff)."""
    lines = [
        "digraph statechart {",
        "  graph "
        + attributes(
            compound="true",
            fontname=FONT,
            nodesep=0.4,
            ranksep=0.45,
            newrank="true",
            ordering="out",
            tooltip="statechart",
        )
        + ";",
        f"  node {attributes(fontname=FONT, fontsize=11)};",
        f"  edge {attributes(fontname=FONT, fontsize=SMALL, arrowsize=0.8)};",
    ]
    for machine in diagrams:
        lines += MachineDrawing(machine, link_from).draw()
    if show_legend:
        parts = [node for d in diagrams for node in d.states.values()] + [edge for d in diagrams for edge in d.edges]
        changed = any(part.change for part in parts)
        shared = any(len(arrow.sources) > 1 for d in diagrams for arrow in d.arrows())
        lines += legend(clickable=clickable, changed=changed, shared=shared)
    lines.append("}")
    return "\n".join(lines) + "\n"
