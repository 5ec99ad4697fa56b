"""The diagram model: what a drawing of a machine shows, computed once, as plain data.

A pure function of (model, findings).  Writers (dot, Mermaid; later a diff and the
HTML report) only turn it into syntax: which nodes exist (states, composites, history
pseudo-states, final states), in which region of which container they sit, which
reactions become edges and to what, how names and labels read, and which findings
mark which state, by USR.  Everything is in model order (sorted by name, see ``natural_key``), so the same
model always gives the same diagram.

States are identified by USR.  Pseudo-states are listed by their container (the
machine or a composite state): a ``history`` node per mode the container enables or a
transition targets, a ``final`` node in each container holding a state that may
terminate.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from sclint.findings import Finding
from sclint.model import EVENT_BASE_USR, Location, Machine, Model, Reaction, State, natural_key
from sclint.reporters.names import Namer
from sclint.rules import (
    Rule,
    custom_reaction_without_react,
    dead_end_state,
    duplicate_reaction,
    misnamed_reactions_typedef,
    missing_reactions_typedef,
    unreachable_state,
)

#: The rules whose findings the writers draw on states (each in its own way).
UNREACHABLE = unreachable_state.check.RULE
DEAD_END = dead_end_state.check.RULE
#: The rules that say Boost runs none of a state's reactions, or not one of them, as the
#: source lists it: no ``reactions`` typedef, a misnamed one, a custom reaction without
#: ``react()``.  Drawn alike (a red outline); the last two also name what they found
#: under the state's name.
NO_REACTIONS = missing_reactions_typedef.check.RULE
MISNAMED = misnamed_reactions_typedef.check.RULE
NO_REACT = custom_reaction_without_react.check.RULE
NOT_AS_LISTED = (NO_REACTIONS, MISNAMED, NO_REACT)
#: The rule of reactions Boost never uses, which the writers draw as shadowed edges.
DUPLICATE = duplicate_reaction.check.RULE

NODE_KINDS = ("state", "composite", "history", "final")
TARGET_KINDS = ("state", "history", "final")
#: What a diff marks on a head diagram: its own new parts, and the base's parts it lost.
CHANGES = ("added", "removed")
HISTORY_MODES_OF = {"shallow": ("shallow",), "deep": ("deep",), "full": ("shallow", "deep")}


@dataclass(frozen=True)
class Mark:
    """The findings drawn on one state."""

    rule_ids: frozenset[str]  # ask has(rule), not for an id
    messages: tuple[str, ...]  # "SC101: message", in location order

    def has(self, rule: Rule) -> bool:
        """Whether a finding of ``rule`` is drawn here."""
        return rule.id in self.rule_ids


NO_MARK = Mark(frozenset(), ())


def marks_by_usr(findings: list[Finding]) -> dict[str, Mark]:
    """The findings about each state or machine, by its USR."""
    rules: dict[str, set[str]] = {}
    messages: dict[str, list[str]] = {}
    for finding in sorted(findings, key=Finding.sort_key):
        if finding.subject.kind in ("state", "machine"):
            rules.setdefault(finding.subject.usr, set()).add(finding.rule)
            messages.setdefault(finding.subject.usr, []).append(f"{finding.rule}: {finding.message}")
    return {usr: Mark(frozenset(rules[usr]), tuple(messages[usr])) for usr in rules}


@dataclass(frozen=True)
class Node:
    """A state or pseudo-state (initial, history) as a diagram draws it."""

    kind: str  # one of NODE_KINDS
    #: States: the state's USR.  Pseudo-states: the USR of their container.
    usr: str
    name: str  # display name (the history mode's H / H* for history nodes)
    qualified: str  # the model's name of the state (of the container for pseudo-states)
    parent: str  # USR of the container the node is drawn in (the machine or a composite)
    region: int  # region of the parent; pseudo-states sit outside the regions (0)
    location: Location
    initial: bool = False  # the initial state of its region
    history: str | None = None  # history nodes: "shallow" or "deep"
    #: Reactions listed in the state rather than drawn: ``E / defer``, ``E / in state``.
    listed: tuple[str, ...] = ()
    mark: Mark = NO_MARK
    #: History nodes: the states a history transition gives as its default, by name.
    defaults: tuple[str, ...] = ()
    change: str | None = None  # in a diff: one of CHANGES


@dataclass(frozen=True)
class Region:
    """One orthogonal region of a machine or composite state, as a diagram draws it."""

    container: str  # USR of the machine or composite state
    index: int
    initial_declared: bool  # the container names an initial state for this region
    initial: str | None  # its USR when it is a state of the machine
    states: tuple[str, ...]  # USRs of the states in the region, in model order
    #: "shallow"/"deep": the initial state is sc::shallow_history< J > / deep_history< N >,
    #: entered through the container's history node (whose default it is)
    entered_through: str | None = None


@dataclass(frozen=True)
class Edge:
    """One reaction drawn towards one target."""

    source: str  # USR of the state whose reaction it is
    #: "state": the target state's USR; "history": the container whose history pseudo-state
    #: it enters; "final": the container whose final state it ends in.
    target: str
    target_kind: str  # one of TARGET_KINDS
    kind: str  # the reaction's kind: "transition", "custom" or "termination"
    event: str  # USR of the event
    event_name: str  # by the naming rule
    label: str  # "event / action"
    reaction: Reaction
    history: str | None = None  # history targets: the mode
    default: str | None = None  # history targets: the default state the transition names
    #: A reaction Boost never uses (a later reaction to an event the state already
    #: reacts to, or after a catch-all): what SC201 reports.
    shadowed: bool = False
    source_composite: bool = False
    target_composite: bool = False  # a "state" target that is a composite
    change: str | None = None  # in a diff: one of CHANGES


@dataclass(frozen=True)
class Arrow:
    """Edges drawn as one arrow: the reactions of one state that lead to the same place
    with the same line (custom, shadowed, changed in a diff).  Its label lists theirs, one
    a line (as the 2013 viewer's figures do), so that a machine with many parallel
    reactions stays legible and no two labels of one pair of states overlap."""

    edges: tuple[Edge, ...]  # in the state's list order; a shared arrow's, in state order

    @property
    def first(self) -> Edge:
        return self.edges[0]

    @property
    def sources(self) -> tuple[str, ...]:
        """The states it leaves: one, or for a shared arrow (see MachineDiagram.arrows) each
        state that shares its reaction."""
        return tuple(dict.fromkeys(edge.source for edge in self.edges))

    @property
    def custom(self) -> bool:
        return self.first.kind == "custom"

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(edge.label for edge in self.edges))


def arrow_key(edge: Edge) -> tuple:
    """What edges drawn as one arrow share."""
    return (
        edge.source,
        edge.target_kind,
        edge.target,
        edge.history,
        edge.default,
        edge.kind == "custom",
        edge.shadowed,
        edge.change,
    )


@dataclass
class MachineDiagram:
    """A machine as every diagram format draws it: its nodes, regions and edges."""

    usr: str
    name: str  # qualified
    display: str  # by the naming rule, as inner names are shown
    kind: str  # "sync" or "async"
    location: Location
    mark: Mark
    states: dict[str, Node] = field(default_factory=dict)  # "state" and "composite" nodes by USR, model order
    #: By container: its history nodes (deep before shallow), then its final node.
    pseudo_states: dict[str, list[Node]] = field(default_factory=dict)
    #: By container (the machine, a composite, or a state with inner states but no inner
    #: initial state), index order.
    regions: dict[str, list[Region]] = field(default_factory=dict)
    edges: list[Edge] = field(default_factory=list)  # in state order, then list order
    #: Draw a reaction that this many states or more share as one arrow (see arrows).
    shared_from: int | None = None

    def node(self, usr: str) -> Node:
        """The node of a state."""
        return self.states[usr]

    def container_location(self, usr: str) -> Location:
        return self.location if usr == self.usr else self.node(usr).location

    def ancestors(self, usr: str) -> list[str]:
        """The composites around a state, innermost first."""
        chain = []
        parent = self.node(usr).parent
        while parent in self.states and parent not in chain:
            chain.append(parent)
            parent = self.node(parent).parent
        return chain

    def display_of(self, usr: str) -> str:
        """The display name of the machine or one of its states."""
        return self.display if usr == self.usr else self.node(usr).name

    def arrows(self) -> list[Arrow]:
        """The edges as drawn: those with the same ends and line as one arrow, in the
        order of their first edge.

        With ``shared_from`` N, a reaction (same event and action, same target and line)
        of N or more states of one region, to a state of that region, is one shared arrow
        from all of them, through a junction, as statechart editors group them: GPS's
        eleven ``Ev_gps_word_invalid`` transitions back to ``S0`` were a thicket.
        """
        shared: dict[tuple, list[Edge]] = {}
        if self.shared_from:
            for edge in self.edges:
                if edge.target_kind == "state" and edge.target in self.states:
                    source, target = self.node(edge.source), self.node(edge.target)
                    if (source.parent, source.region) == (target.parent, target.region):
                        shared.setdefault((*arrow_key(edge)[1:], edge.label, source.parent, source.region), []).append(
                            edge
                        )
            shared = {key: edges for key, edges in shared.items() if len({e.source for e in edges}) >= self.shared_from}
        in_shared = {id(edge) for edges in shared.values() for edge in edges}
        grouped: dict[tuple, list[Edge]] = {}
        for edge in self.edges:
            if id(edge) not in in_shared:
                grouped.setdefault(arrow_key(edge), []).append(edge)
        return [Arrow(tuple(edges)) for edges in [*grouped.values(), *shared.values()]]


class _Builder:
    def __init__(self, model: Model, machine: Machine, marks: dict[str, Mark], flagged: set[tuple[str, Location]]):
        self.model = model
        self.machine = machine
        self.marks = marks
        #: (rule id, location) of each finding: which reaction or list a finding is about
        self.flagged = flagged
        self.namer = Namer(model, machine)
        #: States drawn as composites: those with inner initial states, and those holding
        #: states without one (SC402), so that their states are drawn inside them.
        parents = {s.parent for s in machine.states.values()}
        self.composites = {s.usr for s in machine.states.values() if s.is_composite or s.usr in parents}

    def display(self, usr: str) -> str:
        """The naming rule's name; diagrams call the catch-all event plain ``event_base``."""
        return "event_base" if usr == EVENT_BASE_USR else self.namer.name(usr)

    def label(self, reaction: Reaction) -> str:
        """``event``, then its timeout (``after`` a duration) when a timer its state arms
        delivers it, and `` / action``."""
        after = self.machine.after(reaction.state, reaction.event)
        event = self.display(reaction.event) + (f" {after}" if after else "")
        return event + (f" / {self.display(reaction.action)}" if reaction.action else "")

    def build(self) -> MachineDiagram:
        machine = self.machine
        diagram = MachineDiagram(
            machine.usr,
            machine.name,
            self.display(machine.usr),
            machine.kind,
            machine.location,
            self.marks.get(machine.usr, NO_MARK),
        )
        edges = [edge for state in machine.states.values() for edge in self.edges(state)]
        self.add_pseudo_states(diagram, edges)
        for state in machine.states.values():
            kind = "composite" if state.usr in self.composites else "state"
            diagram.states[state.usr] = Node(
                kind,
                state.usr,
                self.display(state.usr),
                state.name,
                state.parent,
                state.region,
                state.location,
                initial=state.usr in self.initial_of(state.parent),
                listed=self.listed(state, edges),
                mark=self.marks.get(state.usr, NO_MARK),
            )
        # A state with inner states but no inner initial state (SC402) has regions too,
        # none declared.
        for container, initial in [(machine.usr, machine.initial)] + [
            (s.usr, s.initial) for s in machine.states.values() if s.usr in self.composites
        ]:
            diagram.regions[container] = self.regions(container, initial)
        diagram.edges = edges
        return diagram

    def initial_of(self, container: str) -> list[str]:
        if container == self.machine.usr:
            return self.machine.initial
        return self.machine.states[container].initial if container in self.machine.states else []

    def location_of(self, container: str) -> Location:
        return self.machine.location if container == self.machine.usr else self.machine.states[container].location

    def regions(self, container: str, initial: list[str]) -> list[Region]:
        """A container's regions: its initial states, or more when an inner state names a
        region beyond them (a finding, drawn anyway)."""
        children = self.machine.children(container)
        count = max([len(initial)] + [child.region + 1 for child in children])
        state = self.machine.states.get(container)
        entered = list(state.initial_history) if state is not None else []
        return [
            Region(
                container,
                index,
                index < len(initial),
                initial[index] if index < len(initial) and initial[index] in self.machine.states else None,
                tuple(child.usr for child in children if child.region == index),
                entered[index] if index < len(entered) and index < len(initial) else None,
            )
            for index in range(count)
        ]

    def add_pseudo_states(self, diagram: MachineDiagram, edges: list[Edge]) -> None:
        """History nodes that the container's mode enables or a transition targets (even
        when not enabled: that is a finding worth seeing), final nodes where some state
        may terminate."""
        defaults: dict[tuple[str, str], set[str]] = {}
        for state in self.machine.states.values():
            for mode in HISTORY_MODES_OF.get(state.history, ()):
                defaults.setdefault((state.usr, mode), set())
            for inner, entered in zip(state.initial, state.initial_history, strict=False):
                if entered and inner in self.machine.states:  # history as inner initial state
                    defaults.setdefault((state.usr, entered), set()).add(inner)
        for edge in edges:
            if edge.target_kind == "history":
                assert edge.history and edge.default, "an edge to a history pseudo-state has both (edges())"
                defaults.setdefault((edge.target, edge.history), set()).add(edge.default)
        for (container, mode), chosen in sorted(defaults.items()):
            history = Node(
                "history",
                container,
                "H" if mode == "shallow" else "H*",
                self.model.name(container),
                container,
                0,
                self.location_of(container),
                history=mode,
                defaults=tuple(sorted(chosen, key=lambda usr: natural_key(self.display(usr)))),
            )
            diagram.pseudo_states.setdefault(container, []).append(history)
        for container in sorted({edge.target for edge in edges if edge.target_kind == "final"}):
            final = Node("final", container, "", self.model.name(container), container, 0, self.location_of(container))
            diagram.pseudo_states.setdefault(container, []).append(final)

    def edges(self, state: State) -> list[Edge]:
        """The state's reactions that move somewhere: transitions to each target inside the
        machine, terminations, and each transit<> target (and terminate()) of a custom
        reaction's react(); targets in name order."""
        effective = {id(reaction) for reaction in state.effective_reactions()}
        found = []
        for reaction in state.reactions:
            if reaction.kind not in ("transition", "termination", "custom"):
                continue
            inside = [
                t
                for t in sorted(reaction.targets, key=lambda usr: natural_key(self.display(usr)))
                if t in self.machine.states
            ]
            ends: list[tuple[str, str, str | None]] = []  # (target kind, target, default)
            if reaction.kind == "termination":
                ends.append(("final", state.parent, None))
            elif reaction.history and reaction.kind == "transition":
                ends += [("history", self.machine.states[t].parent, t) for t in inside]
            else:
                ends += [("state", t, None) for t in inside]
                if reaction.kind == "custom" and "terminate" in reaction.results:
                    ends.append(("final", state.parent, None))
            found += [
                Edge(
                    state.usr,
                    target,
                    target_kind,
                    reaction.kind,
                    reaction.event,
                    self.display(reaction.event),
                    self.label(reaction),
                    reaction,
                    history=reaction.history if target_kind == "history" else None,
                    default=default,
                    shadowed=id(reaction) not in effective,
                    source_composite=state.usr in self.composites,
                    target_composite=target_kind == "state" and target in self.composites,
                )
                for target_kind, target, default in ends
            ]
        return found

    def listed(self, state: State, edges: list[Edge]) -> tuple[str, ...]:
        """The reactions a diagram lists in the state rather than draws as edges, as the
        2013 viewer wrote them: ``E / defer``, ``E / in state``, and custom reactions that
        give no edge (they only discard, forward or defer); and what the findings of
        NO_REACT and MISNAMED are about, as they say it."""
        drawn = {id(edge.reaction) for edge in edges if edge.source == state.usr}
        lines = []
        for reaction in state.reactions:
            event = self.display(reaction.event)
            if reaction.kind == "deferral":
                lines.append(f"{event} / defer")
            elif reaction.kind == "in_state":
                lines.append(f"{event} / in state" + (f": {self.display(reaction.action)}" if reaction.action else ""))
            elif reaction.kind == "custom" and (NO_REACT.id, reaction.location) in self.flagged:
                lines.append(f"{event} / no react() ({NO_REACT.id})")
            elif reaction.kind == "custom" and id(reaction) not in drawn:
                lines.append(f"{event} / {', '.join(sorted(reaction.results)) or 'react()'}")
        for member in state.misnamed_reactions:
            if (MISNAMED.id, member.location) in self.flagged:
                lines.append(f"{member.member}: not read ({MISNAMED.id})")
        return tuple(lines)


def diagram(
    model: Model, findings: list[Finding], machines: list[str] | None = None, *, shared_from: int | None = None
) -> list[MachineDiagram]:
    """The diagram of each machine named by USR (default: all), in model order;
    ``shared_from``: see MachineDiagram.arrows."""
    marks = marks_by_usr(findings)
    flagged = {(finding.rule, finding.location) for finding in findings}
    return [
        replace(_Builder(model, machine, marks, flagged).build(), shared_from=shared_from)
        for usr, machine in model.machines.items()
        if machines is None or usr in machines
    ]


def edge_identity(edge: Edge, name_of) -> tuple:
    """What an edge is across revisions: its reaction (state, kind, event and where it
    leads), by the names ``name_of`` gives; not its action or place in the list."""
    return (name_of(edge.source), edge.kind, edge.event_name, edge.target_kind, name_of(edge.target), edge.history)


def with_changes(head: MachineDiagram | None, base: MachineDiagram | None) -> MachineDiagram:
    """The head machine's diagram (the base's for a removed machine) with its states and
    edges that the base did not have marked "added", and the base's that it lost put
    back in, marked "removed".  States match by qualified name, as ``sclint diff`` does."""
    if head is None:
        assert base is not None
        return _all_marked(base, "removed")
    if base is None:
        return _all_marked(head, "added")
    by_name = {node.qualified: usr for usr, node in head.states.items()} | {base.name: head.usr}

    def qualified(diagram: MachineDiagram, usr: str) -> str:
        return diagram.name if usr == diagram.usr else diagram.node(usr).qualified

    def head_usr(usr: str) -> str:  # a base state's USR in the head diagram
        return by_name.get(qualified(base, usr), usr)

    marked = replace(head, states=dict(head.states), regions=dict(head.regions), edges=[], pseudo_states={})
    base_names = {node.qualified for node in base.states.values()}
    for usr, node in head.states.items():
        if node.qualified not in base_names:
            marked.states[usr] = replace(node, change="added")
    pending = [node for node in base.states.values() if node.qualified not in by_name]
    while pending:  # outer states first: a removed state is drawn in its (perhaps removed) parent
        placed = [node for node in pending if head_usr(node.parent) in marked.regions]
        if not placed:
            break
        for node in placed:
            parent = head_usr(node.parent)
            regions = marked.regions[parent]
            index = min(node.region, len(regions) - 1)
            regions = list(regions)
            regions[index] = replace(regions[index], states=regions[index].states + (node.usr,))
            marked.regions[parent] = regions
            marked.states[node.usr] = replace(node, parent=parent, region=index, initial=False, change="removed")
            if node.kind == "composite":
                marked.regions[node.usr] = [
                    replace(region, initial=None, states=()) for region in base.regions.get(node.usr, [])
                ]
            pending.remove(node)
    for container, nodes in head.pseudo_states.items():
        marked.pseudo_states[container] = list(nodes)
    old_edges = {edge_identity(edge, lambda usr: qualified(base, usr)) for edge in base.edges}
    new_edges = {edge_identity(edge, lambda usr: qualified(head, usr)) for edge in head.edges}
    for edge in head.edges:
        if edge_identity(edge, lambda usr: qualified(head, usr)) in old_edges:
            marked.edges.append(edge)
        else:
            marked.edges.append(replace(edge, change="added"))
    for edge in base.edges:
        if edge_identity(edge, lambda usr: qualified(base, usr)) in new_edges:
            continue
        source, target = head_usr(edge.source), head_usr(edge.target)
        default = head_usr(edge.default) if edge.default else None
        ends = [source, *([target] if target != marked.usr else []), *([default] if default else [])]
        if not all(end in marked.states for end in ends):
            continue  # inside a removed composite that could not be placed: listed in the diff anyway
        if edge.target_kind != "state":
            kinds = {(n.kind, n.history) for n in marked.pseudo_states.get(target, [])}
            for node in base.pseudo_states.get(edge.target, []):
                if (node.kind, node.history) not in kinds and (node.kind, node.history) == _pseudo_kind(edge):
                    defaults = tuple(head_usr(d) for d in node.defaults if head_usr(d) in marked.states)
                    copy = replace(node, usr=target, parent=target, defaults=defaults, change="removed")
                    marked.pseudo_states.setdefault(target, []).append(copy)
        marked.edges.append(replace(edge, source=source, target=target, default=default, change="removed"))
    return marked


def _pseudo_kind(edge: Edge) -> tuple[str, str | None]:
    return ("history", edge.history) if edge.target_kind == "history" else ("final", None)


def _all_marked(diagram: MachineDiagram, change: str) -> MachineDiagram:
    return replace(
        diagram,
        states={usr: replace(node, change=change) for usr, node in diagram.states.items()},
        edges=[replace(edge, change=change) for edge in diagram.edges],
    )


def diff_diagrams(
    base: tuple[Model, list[Finding]], head: tuple[Model, list[Finding]], names: list[str]
) -> list[MachineDiagram]:
    """The head diagram of each machine named (qualified names, as a diff lists them)
    with the diff's changes marked; a removed machine's is the base's."""
    old = {d.name: d for d in diagram(*base)}
    new = {d.name: d for d in diagram(*head)}
    return [with_changes(new.get(name), old.get(name)) for name in names if name in old or name in new]
