"""The statechart model as a Mermaid ``stateDiagram-v2``, which GitHub renders in Markdown.

Composite states are ``state ... { }`` blocks, orthogonal regions are separated by
``--``, termination goes to ``[*]``; a composite's deferrals and in-state reactions are an
unframed text inside it.  Mermaid has no history pseudo-states and no dashed
transitions: a history transition points at its default state with ``(H)``/``(H*)`` after
the event, a custom reaction's transitions say ``(custom)``, and a ``%%`` comment says
so.  A transition is written in the innermost block holding both its ends (and in the
region of its states), since Mermaid resolves ``[*]`` per block and puts a state where it
is named last; an arrow that would name a state nested deeper than that block meets the
outermost composite it enters or leaves instead, its label saying ``(to S)``/``(from S)``.
What is drawn is the diagram model's (``sclint.reporters.diagram``); this module only
writes it.  Order follows the model (sorted by name).  A front matter before the diagram
sets Mermaid's options (FRONT_MATTER).
"""

from __future__ import annotations

import re
import string

from sclint.findings import Finding
from sclint.model import Model
from sclint.reporters.diagram import (
    DEAD_END,
    DUPLICATE,
    MISNAMED,
    NO_REACT,
    NO_REACTIONS,
    UNREACHABLE,
    Arrow,
    MachineDiagram,
    Node,
    diagram,
)

_ID_CHARS = frozenset(string.ascii_letters + string.digits)
#: After the label of a reaction Boost never uses (SC201), with a ``%%`` comment: Mermaid
#: cannot draw one transition dashed or grey.
SHADOWED = f" (shadowed, {DUPLICATE.id})"
INDENT = "    "

#: Mermaid classes for the findings drawn on states (as in the dot drawing: the rules of
#: diagram.NOT_AS_LISTED share one).
CLASSES = {
    UNREACHABLE: ("unreachable", "fill:#f4f4f4,stroke:#999,stroke-dasharray:5 5,color:#999"),
    DEAD_END: ("deadEnd", "fill:#fde8cf"),
    NO_REACTIONS: ("noReactions", "stroke:red,stroke-width:2px"),
    MISNAMED: ("noReactions", "stroke:red,stroke-width:2px"),
    NO_REACT: ("noReactions", "stroke:red,stroke-width:2px"),
}

#: Mermaid classes for a diff's changes on leaf states; Mermaid can style neither
#: composites nor transitions, so those say "(added)" or "(removed)" after their name.
CHANGE_CLASSES = {
    "added": ("added", "fill:#e6f4e6,stroke:green,stroke-width:3px"),
    "removed": ("removed", "stroke:red,stroke-width:3px,color:red,text-decoration:line-through"),
}


#: The class of a composite's listed reactions (deferrals, in-state reactions): text alone.
LISTED = ("listed", "fill:none,stroke:none,font-size:12px")


def listed(composite: str) -> str:
    """The key in ``mermaid_ids`` of a composite's listed reactions."""
    return f"{composite} listed"


#: Words Mermaid's state grammar reserves; an id spelled like one gets a ``_`` appended.
KEYWORDS = frozenset(
    {"state", "end", "note", "direction", "class", "classDef", "click", "style", "as", "left", "right", "of"}
)


def mermaid_ids(diagrams: list[MachineDiagram]) -> dict[str, str]:
    """Readable Mermaid ids from qualified names (``a::B`` -> ``a__B``), made unique in
    model order with a numeric suffix, so the same model always gives the same ids."""
    ids: dict[str, str] = {}
    taken: set[str] = set()
    qualified = [(d.usr, d.name) for d in diagrams]
    qualified += [(n.usr, n.qualified) for d in diagrams for n in d.states.values()]
    qualified += [
        (listed(n.usr), f"{n.qualified}_listed")
        for d in diagrams
        for n in d.states.values()
        if n.kind == "composite" and n.listed
    ]
    for usr, name in qualified:
        base = "".join(ch if ch in _ID_CHARS or ch == "_" else "_" for ch in name) or "state"
        base += "_" if base in KEYWORDS else ""
        ident, n = base, 1
        while ident in taken:
            n += 1
            ident = f"{base}_{n}"
        ids[usr] = ident
        taken.add(ident)
    return ids


def text(value: str) -> str:
    """Text in a state's quoted name, as Mermaid's entity codes where its grammar
    would read the character: ``;`` ends a statement, ``"`` a string, and ``<``/``>`` would
    be taken for markup."""
    return value.translate(_ENTITIES)


def label(value: str) -> str:
    """Text after ``:`` (a transition's label, a state's description) and in notes: a second ``:`` there
    is a Mermaid parse error, so colons are entity codes too."""
    return text(value).replace(":", "#58;")


#: Where a reaction's timeout begins in its label (the event, then ``after`` and the
#: duration: Model.after).  The label of a transition of one reaction has it on a line
#: of its own, so that it stays narrow (dagre drew the long ones over their neighbours':
#: bench/RESULTS.md); a label of several reactions keeps a line per reaction.
_TIMEOUT = re.compile(r" (?=after (?:\d|timeout\b))")


def lines_of(labels: tuple[str, ...], after: str) -> list[str]:
    """The lines of a transition's label (Mermaid breaks them at ``<br/>``), ``after``
    ending the last."""
    if len(labels) == 1:
        return [label(line) for line in _TIMEOUT.split(labels[0] + after)]
    return [label(text) for text in (*labels[:-1], labels[-1] + after)]


_ENTITIES = str.maketrans({"#": "#35;", ";": "#59;", '"': "#quot;", "<": "#lt;", ">": "#gt;"})


class MachineWriter:
    def __init__(self, diagram: MachineDiagram, ids: dict[str, str]):
        self.diagram = diagram
        self.display = diagram.display_of
        self.ids = ids
        self.lines: list[str] = []
        self.history_notes: list[str] = []
        self.junctions: dict[str, int] = {}  # shared arrows by the id of their target
        #: A leaf's self-transitions, listed in it: "↺ event / action", by its USR.
        self.loops: dict[str, list[str]] = {}
        #: Transitions by the block (machine or composite) and region they are written in.
        self.transitions: dict[tuple[str, int], list[str]] = {}
        self.collect_transitions()

    def block_of(self, source: str, target: str) -> tuple[str, int]:
        """The innermost block that holds both states (the machine at the outermost), and
        the region of it to write the transition in.  Mermaid puts a state where it is
        named last, so the transition stands in its states' region; one between two
        regions stands in the earlier, and the later region's declarations that follow
        keep its state there."""
        around_target = self.diagram.ancestors(target)
        container = next((usr for usr in self.diagram.ancestors(source) if usr in around_target), self.diagram.usr)
        ends = (self.child_towards(container, source), self.child_towards(container, target))
        return container, min(self.diagram.node(end).region for end in ends)

    def child_towards(self, container: str, usr: str) -> str:
        """The state directly in ``container`` that is ``usr`` or holds it."""
        return next((a for a in [usr, *self.diagram.ancestors(usr)] if self.diagram.node(a).parent == container), usr)

    def collect_transitions(self) -> None:
        """One transition per pair of states drawn: the arrows of the diagram model from
        one to the other share it, its label listing their reactions a line each (Mermaid
        draws each transition's label on its own, parallel ones over each other, and can
        tell no line from another: a custom or shadowed one says so in its label)."""
        #: (block, source id, target id) -> the label's lines, in the order first seen
        drawn: dict[tuple[tuple[str, int], str, str], list[str]] = {}
        for arrow in self.diagram.arrows():
            edge = arrow.first
            shadowed = SHADOWED if edge.shadowed else ""
            if len(arrow.sources) > 1:
                self.shared(arrow)
                continue
            change = f" ({edge.change})" if edge.change else ""  # a diff's (Mermaid cannot style an arrow)
            if edge.target_kind == "final":
                block = (edge.target, self.diagram.node(edge.source).region)
                words = lines_of(arrow.labels, (" (custom)" if arrow.custom else "") + shadowed + change)
                drawn.setdefault((block, self.ids[edge.source], "[*]"), []).extend(words)
                continue
            target = edge.default if edge.target_kind == "history" else edge.target
            assert target is not None, "an edge to a history pseudo-state names its default (edges())"
            after = (" (custom)" if arrow.custom else "") + shadowed
            if edge.target_kind == "history":
                after = (" (H)" if edge.history == "shallow" else " (H*)") + shadowed
                for each in arrow.edges:
                    self.history_notes.append(
                        f"%% {self.display(each.source)} --{each.event_name}--> {each.history} "
                        f"history of {self.display(each.target)} (default {self.display(target)}): "
                        "Mermaid has no history pseudo-state, the arrow points at the default"
                    )
            block = self.block_of(edge.source, target)
            # Mermaid moves a state named in a block into that block, out of its own
            # composite: the arrow joins the outermost composite it leaves or enters, and
            # the label names the state inside.
            source, drawn_target = self.child_towards(block[0], edge.source), self.child_towards(block[0], target)
            if source != edge.source:
                after += f" (from {self.display(edge.source)})"
            if drawn_target != target:
                after += f" (to {self.display(target)})"
            if source == drawn_target and source not in self.diagram.regions:
                # Mermaid puts a leaf's self-transition label over its other labels: the
                # loop is drawn bare and the state lists it (a composite has no list)
                self.loops.setdefault(source, []).extend(f"\u21ba {text}{after}{change}" for text in arrow.labels)
                drawn.setdefault((block, self.ids[source], self.ids[source]), [])
                continue
            drawn.setdefault((block, self.ids[source], self.ids[drawn_target]), []).extend(
                lines_of(arrow.labels, after + change)
            )
        for (block, source_id, target_id), words in drawn.items():
            line = f"{source_id} --> {target_id}" + (f" : {'<br/>'.join(words)}" if words else "")
            self.transitions.setdefault(block, []).append(line)

    def shared(self, arrow: Arrow) -> None:
        """A shared arrow (its states and target in one region): each state to a
        junction, a choice pseudo-state (Mermaid has no junction), one labelled
        transition from it."""
        edge = arrow.first
        node = self.diagram.node(edge.source)
        block = (node.parent, node.region)
        target = self.ids[edge.target]
        self.junctions[target] = self.junctions.get(target, 0) + 1
        junction = f"{target}_shared{self.junctions[target]}"
        lines = self.transitions.setdefault(block, [])
        lines.append(f"state {junction} <<choice>>")
        lines += [f"{self.ids[source]} --> {junction}" for source in arrow.sources]
        after = (" (custom)" if arrow.custom else "") + (SHADOWED if edge.shadowed else "")
        lines.append(f"{junction} --> {self.ids[edge.target]} : {'<br/>'.join(lines_of(arrow.labels, after))}")

    def emit(self, depth: int, line: str) -> None:
        self.lines.append(INDENT * depth + line)

    def draw_block(self, container: str, depth: int) -> None:
        for region in self.diagram.regions[container]:
            if region.index:
                self.emit(depth, "--")
            if region.initial:
                # no history pseudo-states in Mermaid: (H)/(H*) as on history transitions
                mark = {"shallow": " : (H)", "deep": " : (H*)"}.get(region.entered_through or "", "")
                self.emit(depth, f"[*] --> {self.ids[region.initial]}{mark}")
            for usr in region.states:
                self.draw_state(self.diagram.node(usr), depth)
            for line in self.transitions.get((container, region.index), []):
                self.emit(depth, line)

    def draw_state(self, node: Node, depth: int) -> None:
        ident = self.ids[node.usr]
        name = text(node.name)
        for message in node.mark.messages:
            self.emit(depth, f"%% {message}")
        if node.usr not in self.diagram.regions:  # a composite, or a state holding states (SC402)
            self.emit(depth, f'state "{name}" as {ident}')
            for line in [*node.listed, *self.loops.get(node.usr, ())]:
                self.emit(depth, f"{ident} : {label(line)}")
            return
        if node.change:
            name += f" ({node.change})"
        self.emit(depth, f'state "{name}" as {ident} {{')
        if node.listed:
            # Mermaid shows no description on a composite, and puts a note beside it
            # anywhere, even outside the machine's frame: the lines stand inside it, as an
            # unframed text (class listed) that no transition joins
            self.emit(
                depth + 1, f'state "{"<br/>".join(text(line) for line in node.listed)}" as {self.ids[listed(node.usr)]}'
            )
        self.draw_block(node.usr, depth + 1)
        self.emit(depth, "}")

    def draw(self, framed: bool) -> list[str]:
        location = self.diagram.location
        self.emit(1, f"%% machine {self.diagram.name} ({location.file}:{location.line})")
        for note in self.history_notes:
            self.emit(1, note)
        if any(edge.shadowed for edge in self.diagram.edges):
            why = "a reaction Boost never uses (Mermaid cannot draw one transition grey)"
            self.emit(1, f"%% {SHADOWED.strip()}: {why}")
        depth = 1
        if framed:  # several machines: each one a block of its own
            self.emit(1, f'state "{text(self.diagram.name)}" as {self.ids[self.diagram.usr]} {{')
            depth = 2
        self.draw_block(self.diagram.usr, depth)
        if framed:
            self.emit(1, "}")
        return self.lines

    def classes(self) -> dict[str, list[str]]:
        """Leaf states by finding class (Mermaid cannot style composite states), and the
        composites' listed lines."""
        found: dict[str, list[str]] = {}
        for node in self.diagram.states.values():
            if node.kind == "composite" and node.listed:
                found.setdefault(LISTED[0], []).append(self.ids[listed(node.usr)])
            if node.kind == "state":
                for name in sorted({name for rule, (name, _) in CLASSES.items() if node.mark.has(rule)}):
                    found.setdefault(name, []).append(self.ids[node.usr])
                if node.change:
                    found.setdefault(CHANGE_CLASSES[node.change][0], []).append(self.ids[node.usr])
        return found


#: Mermaid's options for sclint's diagrams, as a front matter (Mermaid 10.5 and later read
#: it, GitHub's too).  Mermaid 11 leaves a transition's label where its layout (dagre)
#: made room for it only if the line drawn passes through that point, and draws state
#: transitions with the flowchart's curve: its default (basis) passes near its points, not
#: through them, so Mermaid moved labels to the middle of their lines, over each other and
#: off their bent lines.  A curve through the points (catmullRom) keeps every label in its
#: place: bench/RESULTS.md.
FRONT_MATTER = "---\nconfig:\n  flowchart:\n    curve: catmullRom\n---\n"
#: The front matter of each layout a diagram may ask Mermaid for.  ``elk`` (Mermaid's
#: ELK layout) puts every label clear of the others and of frames too, but only a Mermaid
#: that has it registered draws it (mermaid-cli, editors' previews, the live editor):
#: GitHub's draws "Unknown layout algorithm: elk" instead (bench/RESULTS.md).
LAYOUTS = {"dagre": FRONT_MATTER, "elk": "---\nconfig:\n  layout: elk\n---\n"}


def to_mermaid(
    model: Model,
    findings: list[Finding],
    *,
    machines: list[str] | None = None,
    shared_from: int | None = None,
    layout: str = "dagre",
) -> str:
    """``shared_from``: see diagram.MachineDiagram.arrows; ``layout``: one of LAYOUTS."""
    return mermaid_of(diagram(model, findings, machines, shared_from=shared_from), layout)


def mermaid_of(chosen: list[MachineDiagram], layout: str = "dagre") -> str:
    """The ``stateDiagram-v2`` of these machine diagrams (perhaps marked by a diff), after
    the front matter of ``layout``."""
    lines = [LAYOUTS[layout] + "stateDiagram-v2"]
    classes: dict[str, list[str]] = {}
    ids = mermaid_ids(chosen)
    for machine in chosen:
        writer = MachineWriter(machine, ids)
        lines += writer.draw(framed=len(chosen) > 1)
        for name, states in writer.classes().items():
            classes.setdefault(name, []).extend(states)
    for name, style in sorted(set(CLASSES.values())) + list(CHANGE_CLASSES.values()) + [LISTED]:
        if name in classes:
            lines.append(f"{INDENT}classDef {name} {style}")
            lines.append(f"{INDENT}class {','.join(classes[name])} {name}")
    return "\n".join(lines) + "\n"
