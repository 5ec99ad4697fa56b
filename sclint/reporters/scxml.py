"""A machine as SCXML (W3C State Chart XML), which Qt's SCXML tools, itemis and SCION read.

``chart_of`` turns a machine of the model into a chart as a W3C statechart says it,
which this module writes as SCXML and ``xstate.py`` as XState's machine config:

- a state with one region is a compound ``<state>``, one with several a ``<parallel>``
  holding a ``<state>`` per region; a machine with several regions is such a parallel;
- a transition to ``shallow_history< S >`` / ``deep_history< S >`` targets a
  ``<history>`` of S's region whose default is S (one per default: every history node of
  a region records when it is left), and so does a region whose inner initial state is
  given as a history;
- a termination enters a ``<final>`` of the region it empties: Boost exits a state's
  outer states that are left with no active inner state, so the final is in the nearest
  outer region holding other states (a parallel region, or the machine), and a parallel
  whose regions all terminated goes on to the final around it (``done.state.ID``);
- a catch-all reaction to ``sc::event_base`` lists every event the model knows: SCXML's
  ``*`` would also take the processor's own ``done.state`` and ``error`` events;
- a custom reaction whose ``react()`` may return several results becomes one
  transition per result, each with a ``cond`` naming it (the event's data says which
  one ``react()`` returns; ``forward`` is none of them, as the event then goes outward);
- reactions Boost never uses (after an earlier one for the same event, or after a
  catch-all) are left out, as SCXML would take the first that matches as Boost does.

What SCXML cannot say is kept in sclint's namespace (``EXTENSIONS``) and listed in a
comment at the top of each document: deferral, the one region Boost offers an event to,
actions by name, the C++ names and the source lines.
"""

from __future__ import annotations

import re
import textwrap
from dataclasses import dataclass, field
from typing import TYPE_CHECKING
from xml.sax.saxutils import escape

from sclint.findings import Finding
from sclint.model import EVENT_BASE_USR, Location, Machine, Model, Reaction, State
from sclint.reporters.diagram import NO_MARK, marks_by_usr
from sclint.reporters.names import Namer, distinct_ids

if TYPE_CHECKING:
    from sclint.reporters.xstate import XstateWriter

SCXML_NS = "http://www.w3.org/2005/07/scxml"
#: sclint's namespace for what SCXML cannot say (a URN: it names, it locates nothing).
SCLINT_NS = "urn:sclint:boost-statechart"

#: What the extension attributes say, as the comment at the top of a document lists them.
EXTENSIONS = {
    "name": "the qualified C++ name of the machine or state",
    "location": "where it is declared (file:line)",
    "action": "the action Boost runs on a transition or an in-state reaction (a member function)",
    "defer": "Boost.Statechart defers the event (keeps it until the state is exited, then "
    "processes it again); SCXML cannot, so here the transition only consumes it",
    "dispatch": "the events (on a parallel) that more than one of its regions, or a region and "
    "the states around them, react to: Boost.Statechart offers an event to the active innermost "
    "states one at a time, in the order they were entered, and the first reaction that does not "
    "forward ends it, so only one of those reactions runs, where SCXML runs each that does not "
    "conflict with another",
    "forward": "a custom reaction whose react() may forward the event, listed before a catch-all "
    "of the same state: Boost then offers the event to the outer states, SCXML to the catch-all",
    "result": "cond=\"_event.data == 'RESULT'\" (ECMAScript): a custom reaction whose react() may return "
    "several results, one transition each; the event's data names the one react() returns (when it "
    "forwards, none matches and the outer states take the event)",
    "react": "a custom reaction whose react() sclint did not read: what it returns is unknown",
    "terminated": "a region that terminated (its <final>) inside a state whose history is restored: "
    "Boost's history keeps the state that terminated, SCXML's the <final>",
    "history": "a transition to the deep history of a state from inside it, which it does not leave: "
    "Boost stores a history each time an inner state exits, and so restores the states the transition "
    "exits; SCXML stores it when the state itself exits, and restores what was active then",
    "shadowed": "reactions listed after the first one for the same event (or after a catch-all): "
    "Boost never uses them, and they are left out",
    "catch-all": "a reaction to sc::event_base, which takes every event: here the events the model knows",
}

#: The EXTENSIONS that say what a W3C statechart runs otherwise than Boost does.
BOOST_ONLY = ("defer", "dispatch", "forward", "terminated", "history")

#: The EXTENSIONS that are attributes in sclint's namespace (the others say how a thing is written).
ATTRIBUTES = ("name", "location", "action", "defer", "dispatch", "react")

#: The results of a custom reaction, as a transition's cond names them.
RESULT_ORDER = ("transit", "discard", "defer", "terminate")


@dataclass(eq=False)
class ChartNode:
    """A state of the exported chart: a Boost state, or what SCXML needs besides them."""

    kind: str  # "state", "parallel", "region", "history" or "final"
    #: states: the state's USR; region, history and final nodes: the USR of the state or
    #: machine they belong to
    usr: str
    location: Location
    region: int | None = None  # region nodes; history and final nodes of a region
    children: list[ChartNode] = field(default_factory=list)
    initial: ChartNode | None = None  # what a compound state enters first
    transitions: list[ChartTransition] = field(default_factory=list)
    history: str | None = None  # history nodes: "shallow" or "deep"
    default: ChartNode | None = None  # history nodes: entered when nothing was stored
    #: parallel nodes: the events Boost gives to one of several reactions (see "dispatch")
    one_region: tuple[str, ...] = ()


@dataclass(eq=False)
class ChartTransition:
    """One way a reaction may go, as a statechart transition."""

    events: tuple[str, ...]  # event USRs (several for a catch-all)
    target: ChartNode | None  # None: the state stays as it is (in-state, discard, defer)
    reaction: Reaction | None = None  # None: a parallel's end when all its regions terminated
    result: str | None = None  # custom reactions with several results: "transit", "discard", ...
    defer: bool = False
    catch_all: bool = False
    react_unread: bool = False
    #: a result's history target where the transition enters a state instead (see
    #: ``history_target``): what the cond names, as react() returns it
    named: ChartNode | None = None


@dataclass
class Chart:
    """A machine as a W3C statechart: its root nodes and what it needs said besides."""

    machine: Machine
    root: ChartNode  # kind "region": the machine's one region (a parallel inside when several)
    events: list[str]  # every event USR a transition names, in name order
    #: Which of EXTENSIONS the chart needs (in their order).
    extensions: list[str] = field(default_factory=list)

    @property
    def boost_only(self) -> list[str]:
        """What the chart has that a W3C statechart runs otherwise than Boost does:
        the EXTENSIONS in BOOST_ONLY."""
        return [name for name in BOOST_ONLY if name in self.extensions]

    def nodes(self) -> list[ChartNode]:
        """Every node, parents before their children, in document order."""
        return subtree(self.root)


class _ChartBuilder:
    def __init__(self, model: Model, machine: Machine):
        self.model = model
        self.machine = machine
        self.states = machine.states
        self.nodes: dict[str, ChartNode] = {}
        #: the node holding the states of each (container, region)
        self.holders: dict[tuple[str, int], ChartNode] = {}
        self.parallels: dict[str, ChartNode] = {}  # by container: the machine too, when it has regions
        self.finals: dict[tuple[str, int], ChartNode] = {}
        self.histories: dict[tuple[str, int, str, str], ChartNode] = {}
        self.used: set[str] = set()
        known = {r.event for r in machine.reactions()} | set(model.events)
        self.all_events = sorted(known - {EVENT_BASE_USR}, key=model.name)
        self.root = ChartNode("region", machine.usr, machine.location, region=0)

    def regions_of(self, container: str) -> int:
        """A machine's or state's regions: its inner initial states, or more when an inner
        state names a region beyond them (a finding, exported anyway)."""
        initial = self.machine.initial if container == self.machine.usr else self.states[container].initial
        children = self.machine.children(container)
        return max([len(initial)] + [child.region + 1 for child in children])

    def build(self) -> Chart:
        machine = self.machine
        if self.regions_of(machine.usr) > 1:
            whole = ChartNode("parallel", machine.usr, machine.location)
            self.root.children.append(whole)
            self.root.initial = whole
            self.fill_regions(whole, machine.initial, [])
        else:
            self.holders[(machine.usr, 0)] = self.root
            self.fill(self.root, machine.usr, 0, machine.initial[:1], [])
        for state in machine.states.values():
            if state.usr in self.nodes:  # placed in the tree (a state in a loop of contexts is not)
                self.add_reactions(state)
        for parallel in self.parallels.values():
            parallel.one_region = self.one_region(parallel)
            if parallel.one_region:
                self.used.add("dispatch")
        if self.history_keeps_a_final():
            self.used.add("terminated")
        events = sorted({e for n in self.nodes.values() for t in n.transitions for e in t.events}, key=self.model.name)
        extensions = [name for name in EXTENSIONS if name in self.used or name in ("name", "location")]
        return Chart(machine, self.root, events, extensions)

    def fill(self, holder: ChartNode, container: str, region: int, initial: list[str], entered: list) -> None:
        """The states of one region into ``holder``, and what it enters first."""
        self.holders[(container, region)] = holder
        for child in self.machine.children(container):
            if child.region == region:
                holder.children.append(self.state_node(child))
        if initial and initial[0] in self.nodes and self.nodes[initial[0]] in holder.children:
            mode = entered[0] if entered else None
            holder.initial = self.history(container, region, mode, initial[0]) if mode else self.nodes[initial[0]]

    def fill_regions(self, parallel: ChartNode, initial: list[str], entered: list) -> None:
        container = parallel.usr
        self.parallels[container] = parallel
        for index in range(self.regions_of(container)):
            region = ChartNode("region", container, parallel.location, region=index)
            parallel.children.append(region)
            self.fill(region, container, index, initial[index : index + 1], entered[index : index + 1])

    def state_node(self, state: State) -> ChartNode:
        count = self.regions_of(state.usr)
        node = ChartNode("parallel" if count > 1 else "state", state.usr, state.location)
        self.nodes[state.usr] = node
        if count > 1:
            self.fill_regions(node, state.initial, state.initial_history)
        elif count == 1:
            self.fill(node, state.usr, 0, state.initial, state.initial_history)
        return node

    def one_region(self, parallel: ChartNode) -> tuple[str, ...]:
        """The events that reactions in two of the parallel's regions, or in a region and
        around the parallel (itself and its outer states), react to: an event an innermost
        state of each region would give to a different reaction."""
        outer: set[str] = set()
        node: ChartNode | None = parallel
        parents = {id(child): n for n in self.all_nodes() for child in n.children}
        while node is not None:
            outer |= {e for t in node.transitions if t.reaction is not None for e in t.events}
            node = parents.get(id(node))
        seen: set[str] = set()
        found: set[str] = set()
        for region in parallel.children:
            events = {e for n in subtree(region) for t in n.transitions if t.reaction is not None for e in t.events}
            found |= events & (seen | outer)
            seen |= events
        return tuple(sorted(found, key=self.model.name))

    def history_keeps_a_final(self) -> bool:
        """Whether a history node records a region's final (shallow history: one of
        its region; deep history: one below it), which Boost's does not: it keeps the
        state that terminated."""
        for (_, region), final in self.finals.items():
            if region < 0:
                continue  # the machine's end: nothing is entered after it
            for history in self.histories.values():
                holder = self.holders[(history.usr, history.region or 0)]
                if final in holder.children or (history.history == "deep" and final in subtree(holder)):
                    return True
        return False

    def all_nodes(self) -> list[ChartNode]:
        return subtree(self.root)

    def region_of(self, usr: str) -> tuple[str, int]:
        """The (container, region) whose holder holds a state."""
        state = self.states[usr]
        return state.parent, state.region if state.parent in self.parallels else 0

    def history(self, container: str, region: int, mode: str, default: str) -> ChartNode:
        """The history node of a region with this default, made when first needed."""
        key = (container, region, mode, default)
        if key not in self.histories:
            holder = self.holders[(container, region)]
            node = ChartNode("history", container, holder.location, region=region, history=mode)
            node.default = self.nodes[default]
            holder.children.append(node)
            self.histories[key] = node
        return self.histories[key]

    def final(self, usr: str) -> ChartNode:
        """Where a termination of a state (or the end of a parallel) ends: the final node
        of the region it empties, made when first needed.  Boost exits the outer states
        that a termination leaves without an active inner state, so that region is the
        nearest outer one that holds other states: a region of a parallel (which ends
        in turn when all its regions did), or the machine's."""
        while usr in self.states and self.states[usr].parent not in self.parallels:
            usr = self.states[usr].parent
        key = self.region_of(usr) if usr in self.states else (usr, -1)  # -1: the machine's end
        if key not in self.finals:
            holder = self.root if key[1] == -1 else self.holders[key]
            node = ChartNode("final", key[0], holder.location, region=key[1] if key[1] >= 0 else None)
            holder.children.append(node)
            self.finals[key] = node
            parallel = self.parallels.get(key[0])
            if parallel is not None and key[1] >= 0 and not any(t.reaction is None for t in parallel.transitions):
                parallel.transitions.insert(0, ChartTransition((), self.final(parallel.usr)))
        return self.finals[key]

    def add_reactions(self, state: State) -> None:
        node = self.nodes[state.usr]
        effective = state.effective_reactions()
        if len(effective) < len(state.reactions):
            self.used.add("shadowed")
        forwarding = [r for r in effective if r.kind == "custom" and "forward" in r.results]
        if forwarding and effective[-1].event == EVENT_BASE_USR and effective[-1] not in forwarding:
            self.used.add("forward")
        for reaction in effective:
            node.transitions += self.transitions(state, reaction)

    def transitions(self, state: State, reaction: Reaction) -> list[ChartTransition]:
        catch_all = reaction.event == EVENT_BASE_USR
        events = tuple(self.all_events) if catch_all else (reaction.event,)
        if catch_all:
            self.used.add("catch-all")
        if reaction.action:
            self.used.add("action")

        def made(target: ChartNode | None, **how) -> ChartTransition:
            return ChartTransition(events, target, reaction, catch_all=catch_all, **how)

        inside = [t for t in sorted(reaction.targets, key=self.model.name) if t in self.nodes]
        if reaction.kind == "transition":
            if reaction.history:
                return [made(self.history_target(state.usr, t, reaction.history)[0]) for t in inside[:1]]
            return [made(self.nodes[t]) for t in inside[:1]]
        if reaction.kind == "termination":
            return [made(self.final(state.usr))]
        if reaction.kind == "in_state":
            return [made(None)]
        if reaction.kind == "deferral":
            self.used.add("defer")
            return [made(None, defer=True)]
        # a custom reaction: one transition per result react() may return
        if not reaction.results:
            self.used.add("react")
            return [made(None, react_unread=True)]
        # each transit<> by its target and history (transits that differ only in their
        # action go to the same place); the targets alone when the model has no transits
        places: list[tuple[str, str | None]] = [(t, None) for t in inside]
        if reaction.transits:
            kept = {(t.target, t.history) for t in reaction.transits if t.target in self.nodes}
            places = sorted(kept, key=lambda place: (self.model.name(place[0]), place[1] or ""))
        results: list[tuple[str, str | None, str | None]] = [("transit", t, history) for t, history in places]
        results += [(r, None, None) for r in RESULT_ORDER if r in reaction.results and r != "transit"]
        several = len(results) + ("forward" in reaction.results) > 1
        found = []
        for result, target, history in results:
            if result == "defer":
                self.used.add("defer")
            end: ChartNode | None
            named = None
            if target and history:
                end, named = self.history_target(state.usr, target, history)
            else:
                end = self.nodes[target] if target else self.final(state.usr) if result == "terminate" else None
            found.append(made(end, result=result if several else None, defer=result == "defer", named=named))
        if several:
            self.used.add("result")
        return found

    def history_target(self, source: str, target: str, mode: str) -> tuple[ChartNode, ChartNode | None]:
        """Where a transition of ``source`` to a history of ``target``'s region goes.

        Boost stores a history each time an inner state exits, SCXML only when the state
        that keeps it exits: so a transition from inside that state, which it does not
        leave, restores in Boost what the transition itself exits, the inner state on
        the source's side.  That state is the target, entered as shallow history enters
        it, and for deep history when it has no inner states; else what deep history
        restores depends on where the machine is ("history").  Then the history node
        it stands for comes second, unplaced: what a result's cond names."""
        container, region = self.region_of(target)
        if container in self.states and container in self.machine.ancestors(source):
            chain = [source, *self.machine.ancestors(source)]
            exited = next(usr for usr in chain if self.states[usr].parent == container)
            if mode == "shallow" or not self.machine.children(exited):
                location = self.holders[(container, region)].location
                named = ChartNode("history", container, location, region=region, history=mode)
                named.default = self.nodes[target]
                return self.nodes[exited], named
            self.used.add("history")
        return self.history(container, region, mode, target), None


def subtree(node: ChartNode) -> list[ChartNode]:
    """A node and every node inside it, parents first, in document order."""
    found, pending = [], [node]
    while pending:
        node = pending.pop()
        found.append(node)
        pending.extend(reversed(node.children))
    return found


def chart_of(model: Model, machine: Machine) -> Chart:
    """The machine as a W3C statechart (see the module's doc)."""
    return _ChartBuilder(model, machine).build()


# --- SCXML -------------------------------------------------------------------------

_NOT_ID = re.compile(r"[^A-Za-z0-9_]")
#: Event names a transition would match SCXML's own events by (descriptors match by
#: their leading tokens: ``done`` takes ``done.state.S``).
_PLATFORM_EVENTS = ("done", "error")


def scxml_name(name: str) -> str:
    """A C++ name as an SCXML identifier: an NCName without ``.`` (``done.state.ID`` is
    matched by leading tokens, so a dot would let one state's end pass for another's):
    ``ns::Name`` -> ``ns_Name``."""
    ident = _NOT_ID.sub("_", name.replace("::", "_")) or "_"
    return "_" + ident if ident[0].isdigit() else ident


def scxml_event(name: str) -> str:
    ident = scxml_name(name)
    return ident + "_" if ident in _PLATFORM_EVENTS else ident


def comment(text: str) -> str:
    """Text safe inside an XML comment, which may hold no ``--``."""
    return text.replace("--", "- -")


def attribute(value: str) -> str:
    return '"' + escape(value, {'"': "&quot;"}) + '"'


class ScxmlWriter:
    def __init__(self, model: Model, chart: Chart, findings: list[Finding] | None):
        self.model = model
        self.chart = chart
        machine = chart.machine
        self.marks = marks_by_usr(findings) if findings is not None else {}
        namer = Namer(model, machine)
        self.ids = distinct_ids(
            [(machine.usr, machine.name)] + [(s.usr, s.name) for s in machine.states.values()], scxml_name, "-"
        )
        self.events = distinct_ids([(e, namer.name(e)) for e in chart.events], scxml_event)
        self.lines: list[str] = []
        self.parallels = {n.usr for n in chart.nodes() if n.kind == "parallel"}

    def node_id(self, node: ChartNode) -> str:
        owner = self.ids[node.usr]
        holder = owner if node.region is None or node.usr not in self.parallels else f"{owner}-region{node.region}"
        if node.kind in ("state", "parallel"):
            return owner
        if node.kind == "region":
            return holder if node is not self.chart.root else owner
        if node.kind == "history":
            assert node.default is not None
            mode = "history" if node.history == "shallow" else "deep-history"
            return f"{holder}-{mode}-{self.ids[node.default.usr]}"
        return f"{holder}-final"

    def emit(self, depth: int, line: str) -> None:
        self.lines.append("  " * depth + line)

    def location(self, location: Location) -> str:
        return f"{location.file}:{location.line}"

    def write(self) -> str:
        machine, root = self.chart.machine, self.chart.root
        self.lines = ['<?xml version="1.0" encoding="UTF-8"?>']
        said = [
            f"The Boost.Statechart machine {machine.name} ({self.location(machine.location)}) as SCXML, "
            f"written by sclint. What SCXML cannot say is kept in sclint's namespace ({SCLINT_NS}):"
        ]
        for name in self.chart.extensions:
            label = f"sclint:{name}" if name in ATTRIBUTES else name
            said.append(f"- {label}: {EXTENSIONS[name]}")
        self.emit(0, "<!--")
        for paragraph in said:
            for line in textwrap.wrap(comment(paragraph), 96, subsequent_indent="  " if paragraph[0] == "-" else ""):
                self.emit(1, line)
        self.emit(0, "-->")
        for message in self.marks.get(machine.usr, NO_MARK).messages:
            self.emit(0, f"<!-- {comment(message)} -->")
        attrs = [
            f'xmlns="{SCXML_NS}"',
            f'xmlns:sclint="{SCLINT_NS}"',
            'version="1.0"',
            'datamodel="ecmascript"',
            f"name={attribute(self.ids[machine.usr])}",
        ]
        if root.initial is not None:
            attrs.append(f"initial={attribute(self.node_id(root.initial))}")
        attrs += [
            f"sclint:name={attribute(machine.name)}",
            f"sclint:location={attribute(self.location(machine.location))}",
        ]
        self.emit(0, "<scxml " + " ".join(attrs) + ">")
        for child in root.children:
            self.write_node(child, 1)
        self.emit(0, "</scxml>")
        return "\n".join(self.lines) + "\n"

    def write_node(self, node: ChartNode, depth: int) -> None:
        ident = attribute(self.node_id(node))
        if node.kind == "final":
            self.emit(depth, f"<final id={ident}/>")
            return
        if node.kind == "history":
            assert node.default is not None
            self.emit(depth, f'<history id={ident} type="{node.history}">')
            self.emit(depth + 1, f"<transition target={attribute(self.node_id(node.default))}/>")
            self.emit(depth, "</history>")
            return
        tag = "parallel" if node.kind == "parallel" else "state"
        attrs = [f"id={ident}"]
        through_history = node.initial is not None and node.initial.kind == "history"
        if node.initial is not None and not through_history:
            attrs.append(f"initial={attribute(self.node_id(node.initial))}")
        if node.kind != "region":
            state = self.chart.machine.states[node.usr]
            attrs += [
                f"sclint:name={attribute(state.name)}",
                f"sclint:location={attribute(self.location(state.location))}",
            ]
            for message in self.marks.get(node.usr, NO_MARK).messages:
                self.emit(depth, f"<!-- {comment(message)} -->")
        if node.one_region:
            attrs.append(f"sclint:dispatch={attribute(' '.join(self.events[e] for e in node.one_region))}")
        if not node.children and not node.transitions and not through_history:
            self.emit(depth, f"<{tag} {' '.join(attrs)}/>")
            return
        self.emit(depth, f"<{tag} {' '.join(attrs)}>")
        if through_history:
            assert node.initial is not None
            self.emit(depth + 1, f"<initial><transition target={attribute(self.node_id(node.initial))}/></initial>")
        for transition in node.transitions:
            self.write_transition(node, transition, depth + 1)
        for child in node.children:
            self.write_node(child, depth + 1)
        self.emit(depth, f"</{tag}>")

    def write_transition(self, node: ChartNode, transition: ChartTransition, depth: int) -> None:
        reaction = transition.reaction
        if reaction is None:  # a parallel whose regions all terminated ends as Boost's would
            events = f"done.state.{self.node_id(node)}"
        else:
            events = " ".join(self.events[e] for e in transition.events)
        attrs = [f"event={attribute(events)}"] if events else []
        if transition.result:
            attrs.append(f"cond={attribute(f'_event.data == {result_value(self, transition)!r}')}")
        if transition.target is not None:
            attrs.append(f"target={attribute(self.node_id(transition.target))}")
        if reaction is not None and reaction.action:
            attrs.append(f"sclint:action={attribute(self.model.name(reaction.action))}")
        if transition.defer:
            attrs.append('sclint:defer="true"')
        if transition.react_unread:
            attrs.append('sclint:react="unread"')
        if reaction is not None:
            attrs.append(f"sclint:location={attribute(self.location(reaction.location))}")
        self.emit(depth, f"<transition {' '.join(attrs)}/>")


def result_value(writer: ScxmlWriter | XstateWriter, transition: ChartTransition) -> str:
    """What the event's data is when react() returns a transition's result, in the
    writer's ids: ``discard``, ``transit:ID`` (the target, or the history it names)."""
    assert transition.result is not None
    named = transition.named or transition.target
    if named is None or transition.result != "transit":
        return transition.result
    return f"{transition.result}:{writer.node_id(named)}"


def to_scxml(model: Model, machine: str, findings: list[Finding] | None = None) -> str:
    """The SCXML document of one machine (by USR), with findings as comments when given."""
    writer = ScxmlWriter(model, chart_of(model, model.machines[machine]), findings)
    return writer.write()
