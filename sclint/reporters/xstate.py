"""A machine as an XState v5 machine config (JSON), which ``createMachine`` takes and the
Stately visualizer and inspector read.

The content is the SCXML export's (``sclint.reporters.scxml.chart_of``): the same states,
regions, history and final nodes and transitions.  XState's own words for them: a
``"type": "parallel"`` state per state with several regions, ``"type": "history"``
nodes, ``"type": "final"`` nodes and ``onDone`` for a parallel whose regions all
terminated; a custom reaction's results are transitions guarded by
``{"type": "reactReturns", "params": {"result": ...}}`` (the event's ``result`` says
which one ``react()`` returns: implement the guard with ``machine.provide``); actions
are named by their C++ name (``{"type": "ns::Machine::on_event"}``), to provide too.

Names: every state node's ``id`` is its qualified C++ name (``#ns::Running`` targets
it: XState splits targets at ``.`` only, which no C++ name holds); keys are names as
the machine's namespace sees them, and the nodes that are no Boost state have keys
in parentheses, which no C++ name has: ``(region 0)``, ``(H) Idle``, ``(final)``.
What XState cannot say (deferral, Boost's dispatch to one region) is in ``meta``.
"""

from __future__ import annotations

import json

from sclint.findings import Finding
from sclint.model import Model
from sclint.reporters.diagram import NO_MARK, marks_by_usr
from sclint.reporters.names import Namer, distinct_ids
from sclint.reporters.scxml import EXTENSIONS, Chart, ChartNode, ChartTransition, chart_of, result_value

#: The guard a custom reaction's results are told apart by.
RESULT_GUARD = "reactReturns"


def xstate_name(name: str) -> str:
    """A name as an XState id or key: ``.`` is XState's path separator and a leading
    ``#`` marks an id, so neither may appear (no C++ name holds them)."""
    return name.replace(".", "_").lstrip("#") or "_"


class XstateWriter:
    def __init__(self, model: Model, chart: Chart, findings: list[Finding] | None):
        self.model = model
        self.chart = chart
        machine = chart.machine
        self.namer = Namer(model, machine)
        self.marks = marks_by_usr(findings) if findings is not None else {}
        self.ids = distinct_ids(
            [(machine.usr, machine.name)] + [(s.usr, s.name) for s in machine.states.values()], xstate_name
        )
        self.keys = distinct_ids([(s.usr, self.namer.name(s.usr)) for s in machine.states.values()], xstate_name)
        self.events = distinct_ids([(e, self.namer.name(e)) for e in chart.events], xstate_name)
        self.parallels = {n.usr for n in chart.nodes() if n.kind == "parallel"}

    def key(self, node: ChartNode) -> str:
        if node.kind in ("state", "parallel"):
            return self.keys[node.usr]
        if node.kind == "region":
            return f"(region {node.region})"
        if node.kind == "history":
            assert node.default is not None
            mode = "H" if node.history == "shallow" else "H*"
            return f"({mode}) {self.key(node.default)}"
        return "(final)"

    def node_id(self, node: ChartNode) -> str:
        owner = self.ids[node.usr]
        if node.kind in ("state", "parallel"):
            return owner
        holder = owner if node.region is None or node.usr not in self.parallels else f"{owner}(region {node.region})"
        if node.kind == "region":
            return holder
        return f"{holder}{self.key(node)}"

    def config(self) -> dict:
        machine, root = self.chart.machine, self.chart.root
        meta = {
            "name": machine.name,
            "location": f"{machine.location.file}:{machine.location.line}",
            "exported": {name: EXTENSIONS[name] for name in self.chart.extensions},
        }
        findings = self.marks.get(machine.usr, NO_MARK).messages
        if findings:
            meta["findings"] = list(findings)
        if root.initial is not None and root.initial.usr == machine.usr:
            # a machine of several regions is a parallel root, done when they all are
            config = self.node(root.initial)
            config.pop("onDone", None)
        else:
            config = {"initial": self.key(root.initial)} if root.initial is not None else {}
            config["states"] = {self.key(child): self.node(child) for child in root.children}
        config["id"] = self.ids[machine.usr]
        config["meta"] = {"sclint": meta}
        return dict(sorted(config.items(), key=lambda item: item[0] != "id"))

    def node(self, node: ChartNode) -> dict:
        config: dict = {"id": self.node_id(node)}
        if node.kind == "final":
            config["type"] = "final"
            return config
        if node.kind == "history":
            assert node.default is not None
            config.update(type="history", history=node.history, target="#" + self.node_id(node.default))
            return config
        if node.kind == "parallel":
            config["type"] = "parallel"
        if node.initial is not None:
            config["initial"] = self.key(node.initial)
        elif node.kind != "parallel" and node.children:  # none declared (a finding): SCXML's default
            config["initial"] = self.key(node.children[0])
        ends = [t for t in node.transitions if t.reaction is None]
        on: dict[str, list] = {}
        for transition in node.transitions:
            if transition.reaction is not None:
                for event in transition.events:
                    on.setdefault(self.events[event], []).append(self.transition(transition))
        if ends:
            assert ends[0].target is not None
            config["onDone"] = {"target": "#" + self.node_id(ends[0].target)}
        if on:
            config["on"] = on
        if node.children:
            config["states"] = {self.key(child): self.node(child) for child in node.children}
        if node.usr in self.chart.machine.states and node.kind != "region":
            state = self.chart.machine.states[node.usr]
            meta: dict = {"name": state.name, "location": f"{state.location.file}:{state.location.line}"}
            if node.one_region:
                meta["dispatch"] = {"events": [self.events[e] for e in node.one_region], "why": EXTENSIONS["dispatch"]}
            findings = self.marks.get(node.usr, NO_MARK).messages
            if findings:
                meta["findings"] = list(findings)
            config["description"] = state.name
            config["meta"] = {"sclint": meta}
        return config

    def transition(self, transition: ChartTransition) -> dict:
        reaction = transition.reaction
        assert reaction is not None
        found: dict = {}
        if transition.target is not None:
            # Boost exits the reacting state even when the target is inside it or is it
            # (as SCXML's external transitions do); XState v5 does so only when told
            found.update(target="#" + self.node_id(transition.target), reenter=True)
        if transition.result:
            found["guard"] = {"type": RESULT_GUARD, "params": {"result": result_value(self, transition)}}
        if reaction.action:
            found["actions"] = [{"type": self.model.name(reaction.action)}]
        meta: dict = {"location": f"{reaction.location.file}:{reaction.location.line}", "kind": reaction.kind}
        if transition.defer:
            meta["defer"] = EXTENSIONS["defer"]
        if transition.react_unread:
            meta["react"] = EXTENSIONS["react"]
        if transition.catch_all:
            meta["catch-all"] = EXTENSIONS["catch-all"]
        found["meta"] = {"sclint": meta}
        return found


def xstate_config(model: Model, machine: str, findings: list[Finding] | None = None) -> dict:
    """The XState v5 machine config of one machine (by USR), findings in ``meta`` when given."""
    return XstateWriter(model, chart_of(model, model.machines[machine]), findings).config()


def to_xstate(model: Model, machine: str, findings: list[Finding] | None = None) -> str:
    return json.dumps(xstate_config(model, machine, findings), indent=2, ensure_ascii=False) + "\n"
