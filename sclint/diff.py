"""What changed in the machines between two revisions: a pure function of both sides'
models and findings, giving plain data (the ``sclint-diff/1`` JSON).

Identity does not depend on files: a machine and a state are who their qualified name
says (a machine moved to another file is unchanged); a reaction is its state, kind,
event and targets, and a changed action, history or place in its state's list is a
change of that reaction.  Findings are new or fixed by the fingerprints ``--baseline``
uses (sclint/fingerprint.py).
"""

from __future__ import annotations

from dataclasses import dataclass

from sclint.findings import Finding
from sclint.fingerprint import Fingerprint
from sclint.model import Machine, Model, Reaction, State, natural_key

SCHEMA = "sclint-diff/2"  # the README's sclint diff section says what changed
#: What a state is, apart from its reactions: compared by name across revisions.
STATE_ASPECTS = ("parent", "region", "initial", "history")


@dataclass
class Side:
    """One revision: its model, its findings and their fingerprints (in the same order)."""

    model: Model
    findings: list[Finding]
    fingerprints: list[Fingerprint]


ReactionKey = tuple[str, str, str, tuple[str, ...]]  # (state, kind, event, targets), by name


def reaction_key(model: Model, reaction: Reaction, renamed: dict[str, str] | None = None) -> ReactionKey:
    """``renamed``: the base's names of renamed states -> the head's, for a base reaction."""
    named = (lambda usr: (renamed or {}).get(model.name(usr), model.name(usr))) if renamed else model.name
    targets = tuple(sorted((named(t) for t in reaction.targets), key=natural_key))
    return (named(reaction.state), reaction.kind, model.name(reaction.event), targets)


def reaction_json(model: Model, reaction: Reaction) -> dict:
    state, kind, event, targets = reaction_key(model, reaction)
    return {"state": state, "kind": kind, "event": event, "targets": list(targets), "action": reaction.action}


def state_aspects(model: Model, state: State, renamed: dict[str, str] | None = None) -> dict:
    """``renamed``: the base's names of renamed states -> the head's, for a base state."""
    names = renamed or {}
    return {
        "parent": names.get(model.name(state.parent), model.name(state.parent)),
        "region": state.region,
        "initial": [names.get(model.name(usr), model.name(usr)) for usr in state.initial],
        "history": state.history,
    }


def machine_of_finding(model: Model, finding: Finding) -> str | None:
    """The qualified name of the machine a finding is about (None: about no machine)."""
    subject = finding.subject
    if subject.kind == "machine" and subject.usr in model.machines:
        return model.machines[subject.usr].name
    if subject.kind == "state":
        state = model.state(subject.usr)
        if state is not None and state.machine in model.machines:
            return model.machines[state.machine].name
    return None


def finding_json(finding: Finding, fingerprint: Fingerprint) -> dict:
    return {
        "rule": finding.rule,
        "severity": finding.severity,
        "message": finding.message,
        "file": fingerprint[0],  # relative to the checkout's root: the same on both sides
        "line": finding.location.line,
        "subject": finding.subject.name,
    }


def changed_findings(base: Side, head: Side) -> dict[str | None, dict[str, list[dict]]]:
    """By machine name (None: about no machine): the findings new in head and fixed since base."""
    by_machine: dict[str | None, dict[str, list[dict]]] = {}
    for side, other, change in ((head, base, "new"), (base, head, "fixed")):
        known = set(other.fingerprints)
        for finding, fingerprint in zip(side.findings, side.fingerprints, strict=True):
            if fingerprint not in known:
                entry = by_machine.setdefault(machine_of_finding(side.model, finding), {"new": [], "fixed": []})
                entry[change].append(finding_json(finding, fingerprint))
    return by_machine


def reactions_diff(
    base: Model, old: State | None, head: Model, new: State | None, renamed: dict[str, str]
) -> dict[str, list[dict]]:
    """The reactions of one state (by name, or renamed) added, removed and changed;
    ``renamed`` maps the base's names of renamed states to the head's."""

    def keyed(model: Model, state: State | None, names: dict[str, str]) -> dict[tuple[ReactionKey, int], Reaction]:
        found: dict[tuple[ReactionKey, int], Reaction] = {}
        for reaction in state.reactions if state else []:
            key = reaction_key(model, reaction, names)
            nth = sum(1 for k, _ in found if k == key)  # the same reaction twice: each its own
            found[key, nth] = reaction
        return found

    before, after = keyed(base, old, renamed), keyed(head, new, {})
    common_before = [k for k in before if k in after]
    common_after = [k for k in after if k in before]
    changed = []
    for key in common_after:
        was, now = before[key], after[key]
        moved = common_before.index(key) != common_after.index(key)
        if moved or (was.action, was.history) != (now.action, now.history):
            entry = reaction_json(head, now)
            entry["base"] = {"action": was.action, "history": was.history, "position": common_before.index(key)}
            entry["history"] = now.history
            entry["position"] = common_after.index(key)
            changed.append(entry)
    return {
        "added": [reaction_json(head, after[k]) for k in after if k not in before],
        "removed": [reaction_json(base, before[k]) for k in before if k not in after],
        "changed": changed,
    }


def renamed_states(base: Model, old: Machine, head: Model, new: Machine) -> dict[str, str]:
    """The base's name -> the head's of each state that is on one side only and matches
    exactly one state on the other side only: the same place (parent, region), history
    and initial states, and the same reactions (kind, event, targets, action), its own
    name aside.  Anything less certain stays a removed and an added state."""
    gone = {s.name for s in old.states.values()} - {s.name for s in new.states.values()}
    came = {s.name for s in new.states.values()} - {s.name for s in old.states.values()}

    def shape(model: Model, machine: Machine, name: str) -> tuple:
        state = next(s for s in machine.states.values() if s.name == name)
        own = {name: ""}
        reactions = sorted(
            (
                r.kind,
                model.name(r.event),
                tuple(sorted(own.get(model.name(t), model.name(t)) for t in r.targets)),
                r.action or "",  # None (no action) sorts with the names
            )
            for r in state.reactions
        )
        aspects = state_aspects(model, state)
        return (aspects["parent"], aspects["region"], tuple(aspects["initial"]), aspects["history"], tuple(reactions))

    before: dict[tuple, list[str]] = {}
    for name in sorted(gone):
        before.setdefault(shape(base, old, name), []).append(name)
    after: dict[tuple, list[str]] = {}
    for name in sorted(came):
        after.setdefault(shape(head, new, name), []).append(name)
    return {
        names[0]: after[key][0] for key, names in before.items() if len(names) == 1 and len(after.get(key, ())) == 1
    }


def machine_diff(base: Side, old: Machine | None, head: Side, new: Machine | None) -> dict:
    old_states = {s.name: s for s in old.states.values()} if old else {}
    new_states = {s.name: s for s in new.states.values()} if new else {}
    renamed = renamed_states(base.model, old, head.model, new) if old and new else {}
    states: dict[str, list] = {"added": [], "removed": [], "renamed": [], "changed": []}
    reactions: dict[str, list] = {"added": [], "removed": [], "changed": []}
    for name in sorted(old_states.keys() | new_states.keys(), key=natural_key):
        if name in renamed.values():
            continue  # with its base name
        was, now = old_states.get(name), new_states.get(name)
        if name in renamed:
            now = new_states[renamed[name]]
            states["renamed"].append({"base": name, "head": now.name})
        elif was is None:
            states["added"].append(name)
        elif now is None:
            states["removed"].append(name)
        else:
            before, after = state_aspects(base.model, was, renamed), state_aspects(head.model, now)
            differs = {
                aspect: {"base": before[aspect], "head": after[aspect]}
                for aspect in STATE_ASPECTS
                if before[aspect] != after[aspect]
            }
            if differs:
                states["changed"].append({"name": name, **differs})
        for change, found in reactions_diff(base.model, was, head.model, now, renamed).items():
            reactions[change] += found
    initial = {}
    if old and new:
        was_initial = [renamed.get(base.model.name(usr), base.model.name(usr)) for usr in old.initial]
        now_initial = [head.model.name(usr) for usr in new.initial]
        if was_initial != now_initial:
            initial = {"initial": {"base": was_initial, "head": now_initial}}
    shown = new or old
    assert shown is not None, "a machine of the base, of the head or of both"
    return {
        "name": shown.name,
        "change": "added" if old is None else "removed" if new is None else "changed",
        **initial,
        "states": states,
        "reactions": reactions,
    }


def is_empty(entry: dict) -> bool:
    return (
        entry["change"] == "changed"
        and "initial" not in entry
        and not any(entry[part][change] for part in ("states", "reactions", "findings") for change in entry[part])
    )


def compare(base: Side, head: Side, base_name: str, head_name: str) -> dict:
    """The ``sclint-diff/1`` data: each machine added, removed or changed, by name order;
    ``findings`` holds the new and fixed findings about no machine (files, events)."""
    old = {m.name: m for m in base.model.machines.values()}
    new = {m.name: m for m in head.model.machines.values()}
    findings = changed_findings(base, head)
    machines = []
    for name in sorted(old.keys() | new.keys(), key=natural_key):
        entry = machine_diff(base, old.get(name), head, new.get(name))
        entry["findings"] = findings.get(name, {"new": [], "fixed": []})
        if not is_empty(entry):
            machines.append(entry)
    return {
        "schema": SCHEMA,
        "base": base_name,
        "head": head_name,
        "machines": machines,
        "findings": findings.get(None, {"new": [], "fixed": []}),
    }
