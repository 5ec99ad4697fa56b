"""A machine as a PlantUML state diagram, which Doxygen, Sphinx, Confluence and most C++
documentation tools draw.

What is drawn is the diagram model's (``sclint.reporters.diagram``), in UML's words as
PlantUML has them: composite states are ``state ... { }`` blocks, orthogonal regions
are separated by ``--``, ``[*]`` is an initial or final state, ``[H]``/``[H*]`` a
history; transitions read ``event / action``, custom reactions are dashed (one arrow
per ``transit<>`` target), and deferrals and in-state reactions are listed inside the
state.  Every state links to its source line.  Findings, when asked for, colour the
states as the dot drawing does and add a note beside each.

PlantUML lets a state of an orthogonal region be named only inside its own region's
block, and in such a block names no other state (it says "The state X cannot be used
here" for a region after the first, and draws the regions as one for the first): each
transition is written in the innermost block holding
both its ends, and an end PlantUML would not let it name there is drawn at the
innermost state around it that it does let it name, the label saying which state is
meant (``EvPower (to Stopped)``), as the Mermaid drawing does.
"""

from __future__ import annotations

import re

from sclint.findings import Finding
from sclint.model import Model
from sclint.reporters.diagram import DEAD_END, NO_MARK, NO_REACTIONS, UNREACHABLE, Edge, MachineDiagram, Node, diagram
from sclint.reporters.dot import source_href
from sclint.reporters.names import distinct_ids

INDENT = "  "
#: The fill of a dead end (SC102), as in the dot drawing.
DEAD_END_FILL = "FDE8CF"
_NOT_ID = re.compile(r"[^A-Za-z0-9_]")


def plantuml_name(name: str) -> str:
    """A C++ name as a PlantUML alias: letters, digits and ``_`` (``ns::Name`` -> ``ns_Name``)."""
    return _NOT_ID.sub("_", name.replace("::", "_")) or "_"


def text(value: str) -> str:
    """Text in a quoted name or after ``:``: PlantUML reads ``\\n`` as a new line, and a
    quote would end the name."""
    return value.replace("\\", "\\\\").replace('"', "'")


Block = tuple[str, int]  # (machine or composite USR, region)


class MachineWriter:
    def __init__(self, diagram: MachineDiagram, findings: bool, link_from: str):
        self.diagram = diagram
        self.findings = findings
        self.link_from = link_from
        self.display = diagram.display_of
        self.ids = distinct_ids(
            [(diagram.usr, diagram.name)] + [(n.usr, n.qualified) for n in diagram.states.values()], plantuml_name
        )
        self.lines: list[str] = []
        #: the lines written in each block, after its states
        self.transitions: dict[Block, list[str]] = {}
        for edge in diagram.edges:
            block, line = self.transition(edge)
            self.transitions.setdefault(block, []).append(line)

    # -- where PlantUML lets a state be named -----------------------------------------

    def block_of(self, usr: str) -> Block:
        """The block a state is declared in."""
        node = self.diagram.node(usr)
        return node.parent, node.region

    def sealed(self, block: Block) -> bool:
        """A region of an orthogonal state, or a block inside one: PlantUML names in it
        only the states declared in it, and names those nowhere else (naming one from
        outside, even of the first region, makes it draw the regions as one)."""
        container = block[0]
        while container != self.diagram.usr:
            if len(self.diagram.regions[container]) > 1:
                return True
            container = self.block_of(container)[0]
        return len(self.diagram.regions[container]) > 1

    def nameable(self, usr: str, block: Block) -> bool:
        own = self.block_of(usr)
        return own == block if self.sealed(block) or self.sealed(own) else True

    def blocks_around(self, usr: str) -> list[Block]:
        """The blocks around a state, innermost first (its own first), up to the machine's."""
        chain = [self.block_of(usr)]
        while chain[-1][0] != self.diagram.usr:
            chain.append(self.block_of(chain[-1][0]))
        return chain

    def common_block(self, a: str, b: str) -> Block:
        """The innermost block holding both states (or containers)."""
        around_b = set(self.blocks_around(b)) if b != self.diagram.usr else set()
        for block in self.blocks_around(a) if a != self.diagram.usr else []:
            if block in around_b:
                return block
        return (self.diagram.usr, 0)

    def named_in(self, usr: str, block: Block) -> str:
        """``usr`` itself, else the innermost state around it that can be named in ``block``."""
        for candidate in [usr, *self.diagram.ancestors(usr)]:
            if self.nameable(candidate, block):
                return candidate
        return usr  # not reached: a state declared in the block is nameable there

    # -- transitions ----------------------------------------------------------------

    def arrow(self, edge: Edge) -> str:
        if edge.shadowed:
            return "-[#gray,dashed]->"
        return "-[dashed]->" if edge.kind == "custom" else "-->"

    def transition(self, edge: Edge) -> tuple[Block, str]:
        words = edge.label + (" (shadowed)" if edge.shadowed else "")
        source = edge.source
        if edge.target_kind == "final":
            block = (edge.target, self.diagram.node(self.named_towards(edge.target, source)).region)
            drawn = self.named_in(source, block)
            if drawn != source:
                words += f" (from {self.display(source)})"
            return block, f"{self.ids[drawn]} {self.arrow(edge)} [*] : {text(words)}"
        target = edge.target
        block = self.common_block(source, target)
        drawn_source, drawn_target = self.named_in(source, block), self.named_in(target, block)
        if drawn_source != source:
            words += f" (from {self.display(source)})"
        head = self.ids[drawn_target]
        if edge.target_kind == "history":
            mark = "[H]" if edge.history == "shallow" else "[H*]"
            if drawn_target == target:
                head += mark
            else:
                words += f" (to {mark} of {self.display(target)})"
        elif drawn_target != target:
            words += f" (to {self.display(target)})"
        return block, f"{self.ids[drawn_source]} {self.arrow(edge)} {head} : {text(words)}"

    def named_towards(self, container: str, usr: str) -> str:
        """The state directly in ``container`` that is ``usr`` or holds it."""
        return next(a for a in [usr, *self.diagram.ancestors(usr)] if self.diagram.node(a).parent == container)

    # -- states ---------------------------------------------------------------------

    def emit(self, depth: int, line: str) -> None:
        self.lines.append(INDENT * depth + line)

    def declaration(self, node: Node) -> str:
        location = node.location
        tooltip = text(f"{node.qualified} ({location.file}:{location.line})").replace("}", ")")
        link = f"[[{source_href(location, self.link_from)}{{{tooltip}}}]]"
        return f'state "{text(node.qualified)}" as {self.ids[node.usr]} {link}{self.style(node)}'

    def style(self, node: Node) -> str:
        """The findings' colours, as the dot drawing has them: ``#fill##[line]colour``,
        which PlantUML takes on composites too."""
        mark = node.mark if self.findings else NO_MARK
        fill = f"#{DEAD_END_FILL}" if mark.has(DEAD_END) else ""
        border = ""
        if mark.has(UNREACHABLE) or mark.has(NO_REACTIONS):
            line = "dashed" if mark.has(UNREACHABLE) else "bold"
            border = f"##[{line}]{'red' if mark.has(NO_REACTIONS) else 'gray'}"
        return f" {fill}{border}" if fill or border else ""

    def draw_state(self, node: Node, depth: int) -> None:
        ident = self.ids[node.usr]
        if node.usr in self.diagram.regions:
            self.emit(depth, self.declaration(node) + " {")
            self.draw_block(node.usr, depth + 1)
            self.emit(depth, "}")
        else:
            self.emit(depth, self.declaration(node))
        for line in node.listed:
            self.emit(depth, f"{ident} : {text(line)}")
        if self.findings and node.mark.messages:
            self.emit(depth, f"note right of {ident}")
            for message in node.mark.messages:
                self.emit(depth + 1, text(message))
            self.emit(depth, "end note")

    def draw_block(self, container: str, depth: int) -> None:
        histories = {p.history: p for p in self.diagram.pseudo_states.get(container, ()) if p.kind == "history"}
        regions = self.diagram.regions[container]
        for region in regions:
            if region.index:
                self.emit(depth, "--")
            if region.initial and region.entered_through:
                self.emit(depth, f"[*] --> {'[H]' if region.entered_through == 'shallow' else '[H*]'}")
            elif region.initial:
                self.emit(depth, f"[*] --> {self.ids[region.initial]}")
            for usr in region.states:
                self.draw_state(self.diagram.node(usr), depth)
            for mode, history in histories.items():  # a history's defaults, where they are declared
                for default in history.defaults:
                    if default in region.states:
                        self.emit(depth, f"{'[H]' if mode == 'shallow' else '[H*]'} --> {self.ids[default]}")
            for line in self.transitions.get((container, region.index), []):
                self.emit(depth, line)

    def draw(self) -> list[str]:
        location = self.diagram.location
        self.emit(0, "@startuml")
        self.emit(0, f"' the {self.diagram.kind} machine {self.diagram.name} ({location.file}:{location.line})")
        self.emit(0, "hide empty description")
        self.emit(0, f"title {text(self.diagram.name)}")
        if self.findings and self.diagram.mark.messages:
            self.emit(0, "caption " + text("; ".join(self.diagram.mark.messages)))
        if len(self.diagram.regions[self.diagram.usr]) > 1:  # PlantUML draws regions in a state only
            self.emit(0, f'state "{text(self.diagram.name)}" as {self.ids[self.diagram.usr]} {{')
            self.draw_block(self.diagram.usr, 1)
            self.emit(0, "}")
        else:
            self.draw_block(self.diagram.usr, 0)
        self.emit(0, "@enduml")
        return self.lines


def to_plantuml(model: Model, machine: str, findings: list[Finding] | None = None, *, link_from: str = ".") -> str:
    """The PlantUML state diagram of one machine (by USR); findings drawn when given.
    Links to source lines are relative to the folder ``link_from``."""
    (drawn,) = diagram(model, findings or [], [machine])
    return "\n".join(MachineWriter(drawn, findings is not None, link_from).draw()) + "\n"
