"""An independent simulator of Boost.Statechart, to check the reachability rules against.

It runs a machine of the model as Boost 1.74 runs it (``state_machine.hpp``,
``simple_state.hpp``, ``detail/leaf_state.hpp``, ``detail/node_state.hpp``) and explores
every configuration breadth-first, sending every event in every stable configuration
and taking every result a custom reaction's react() may return.  It shares no code
with ``sclint/rules/_semantics.py``: it simulates where the rules reason about a graph.

What it follows, as Boost does:

- entering a state enters its inner initial states, region 0 first, depth first;
  a transition enters the path from the innermost common context down to the target
  and the initial states of the other regions of each state on it;
- an event goes to the innermost active states in the order of Boost's state list
  (appended when entered, the last one swapped into an exited one's place); each state
  tries its reactions in list order, the first one for the event (or for
  ``sc::event_base``) decides, and a state with none, or a react() returning
  ``forward_event()``, passes the event to its outer state, then to the next
  innermost state; an event nobody consumes is discarded;
- ``transit<>`` exits the state below the innermost common context of the reacting
  state and the target (innermost states first, the last region first) and enters
  the target; ``terminate()`` exits the state and its inner states, and every outer
  state left without an active inner state (the machine ends with its last state);
- history: a state exited whose outer state has shallow history is stored for that
  region; an innermost state exited below states with deep history is stored, as the
  path down to it, for each of them; ``shallow_history<S>``/``deep_history<S>``
  restore what is stored, else enter S;
- deferral: the event waits until the state that deferred it is exited, then it goes
  before anything else, before the machine is stable again.

The deferred queue is bounded (``MAX_DEFERRED``): a deferred event is processed as if
it were sent just after the state that deferred it left, which sending events can do
anyway, so the states reached and the states left do not depend on the bound.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field, replace

from sclint.model import EVENT_BASE_USR, Machine, Reaction

#: Stands for every event that no reaction of the machine names (only catch-alls take it).
OTHER_EVENT = "<any other event>"
MAX_DEFERRED = 2
MAX_CONFIGURATIONS = 200_000


class TooManyConfigurations(Exception):
    pass


@dataclass(frozen=True)
class Configuration:
    leaves: tuple[str, ...]  # active innermost states, in Boost's state-list order
    active: frozenset[str]
    shallow: frozenset  # ((outer, region), inner state)
    deep: frozenset  # ((outer, region), (inner state, ..., innermost state))
    deferring: frozenset[str]  # active states that deferred an event
    deferred: tuple[str, ...]  # events waiting for a deferring state to exit
    pending: tuple[str, ...]  # released events, processed before the machine is stable


@dataclass
class Exploration:
    reached: set[str] = field(default_factory=set)  # states active in some configuration
    exited: set[str] = field(default_factory=set)  # states some step exits
    #: states active in some configuration that some step leaves (exits a state from)
    moving: set[str] = field(default_factory=set)
    configurations: int = 0


class Step:
    """One event's effect on a configuration, worked on mutable copies."""

    def __init__(self, machine: Machine, config: Configuration):
        self.machine = machine
        self.states = machine.states
        self.leaves = list(config.leaves)
        self.active = set(config.active)
        self.shallow = dict(config.shallow)
        self.deep = dict(config.deep)
        self.deferring = set(config.deferring)
        self.deferred = list(config.deferred)
        self.pending = list(config.pending)
        self.exited: set[str] = set()

    def freeze(self) -> Configuration:
        return Configuration(
            tuple(self.leaves),
            frozenset(self.active),
            frozenset(self.shallow.items()),
            frozenset(self.deep.items()),
            frozenset(self.deferring),
            tuple(self.deferred),
            tuple(self.pending),
        )

    def parent(self, usr: str) -> str | None:
        return outer_state(self.machine, usr)

    # -- entering ---------------------------------------------------------------------

    def enter(self, usr: str) -> None:
        """Enter a state and, region by region, its initial inner states."""
        self.active.add(usr)
        state = self.states[usr]
        if not state.initial:
            self.leaves.append(usr)
        for initial in state.initial:
            self.enter(initial)

    def enter_path(self, path: list[str], history: str | None) -> None:
        """Enter ``path`` (outer first) down to its last state, which is entered through
        its outer state's history when ``history`` is given."""
        first = path[0]
        if len(path) == 1:
            if history:
                self.restore(first, history)
            else:
                self.enter(first)
            return
        self.active.add(first)
        below = self.states[path[1]]
        for region, initial in enumerate(self.states[first].initial):
            if region == below.region:
                self.enter_path(path[1:], history)
            else:
                self.enter(initial)

    def restore(self, default: str, history: str) -> None:
        key = (self.parent(default), self.states[default].region)
        if history == "shallow" and key in self.shallow:
            self.enter(self.shallow[key])
        elif history == "deep" and key in self.deep:
            self.enter_path(list(self.deep[key]), None)
        else:
            self.enter(default)

    # -- exiting ----------------------------------------------------------------------

    def exit_tree(self, usr: str) -> None:
        """Exit a state and its active inner states, innermost first, last region first."""
        state = self.states[usr]
        if not state.initial:
            position = self.leaves.index(usr)
            self.leaves[position] = self.leaves[-1]
            self.leaves.pop()
        else:
            for region in reversed(range(len(state.initial))):
                inner = [s for s in self.active if self.states[s].parent == usr and self.states[s].region == region]
                for child in inner:  # at most one
                    self.exit_tree(child)
        self.exit_one(usr)

    def exit_one(self, usr: str) -> None:
        self.active.discard(usr)
        self.exited.add(usr)
        state = self.states[usr]
        if usr in self.deferring:
            self.deferring.discard(usr)
            self.pending[:0] = self.deferred
            self.deferred.clear()
        outer = self.parent(usr)
        if outer is not None and self.states[outer].history in ("shallow", "full"):
            self.shallow[(outer, state.region)] = usr
        if not state.initial:
            path = [usr]
            while outer is not None:
                if self.states[outer].history in ("deep", "full"):
                    self.deep[(outer, self.states[path[0]].region)] = tuple(path)
                path.insert(0, outer)
                outer = self.parent(outer)

    # -- reactions --------------------------------------------------------------------

    def transit(self, source: str, target: str, history: str | None) -> None:
        source_chain = [source, *self.machine.ancestors(source), None]
        target_chain = [target, *self.machine.ancestors(target), None]
        common = next(c for c in source_chain[1:] if c in target_chain[1:])
        self.exit_tree(source_chain[source_chain.index(common) - 1])
        self.enter_path(list(reversed(target_chain[: target_chain.index(common)])), history)

    def terminate(self, usr: str) -> None:
        self.exit_tree(usr)
        outer = self.parent(usr)
        while outer is not None and not any(self.states[s].parent == outer for s in self.active):
            self.exit_one(outer)
            outer = self.parent(outer)

    def defer(self, usr: str, event: str) -> bool:
        if len(self.deferred) >= MAX_DEFERRED:
            return False
        self.deferring.add(usr)
        self.deferred.append(event)
        return True


def outer_state(machine: Machine, usr: str) -> str | None:
    """The state around ``usr``; None for an outermost state (its context is the machine)."""
    parent = machine.states[usr].parent
    return parent if parent in machine.states else None


def first_reaction(machine: Machine, usr: str, event: str) -> Reaction | None:
    for reaction in sorted(machine.states[usr].reactions, key=lambda r: r.index):
        if reaction.event in (event, EVENT_BASE_USR):
            return reaction
    return None


def successors(
    machine: Machine, config: Configuration, event: str, every_reaction_fires: bool = False
) -> list[tuple[Configuration, set[str]]]:
    """Every configuration processing ``event`` may lead to, with the states it exits.

    ``every_reaction_fires``: any active state may take the event, as if no inner state
    took it first (what the rules assume); otherwise Boost's order decides."""
    outcomes: list[tuple[Configuration, set[str]]] = []

    def done(effect=None) -> None:
        step = Step(machine, config)
        if effect is None or effect(step) is not False:
            outcomes.append((step.freeze(), step.exited))

    def offer(leaf: int, usr: str | None) -> None:
        if usr is None:  # passed the outermost state: the next innermost state's turn
            if leaf + 1 < len(config.leaves):
                offer(leaf + 1, config.leaves[leaf + 1])
            else:
                done()  # nobody consumed it: discarded
            return
        reaction = first_reaction(machine, usr, event)
        if reaction is None:
            offer(leaf, outer_state(machine, usr))
        else:
            react(usr, reaction, lambda: offer(leaf, outer_state(machine, usr)))

    def react(usr: str, reaction: Reaction, forward) -> None:
        kind = reaction.kind
        if kind == "transition":
            target = reaction.targets[0]
            done(lambda step: step.transit(usr, target, reaction.history))
            if reaction.history and every_reaction_fires:  # as if nothing were stored yet
                done(lambda step: step.transit(usr, target, None))
        elif kind == "termination":
            done(lambda step: step.terminate(usr))
        elif kind == "in_state":
            done()
        elif kind == "deferral":
            done(lambda step: step.defer(usr, event))
        elif kind == "custom":
            if not reaction.results:
                raise ValueError(f"{usr}: a custom reaction whose react() the model does not know")
            for target in reaction.targets if "transit" in reaction.results else ():
                done(lambda step, target=target: step.transit(usr, target, None))
            if "discard" in reaction.results:
                done()
            if "defer" in reaction.results:
                done(lambda step: step.defer(usr, event))
            if "terminate" in reaction.results:
                done(lambda step: step.terminate(usr))
            if "forward" in reaction.results:
                forward()

    if every_reaction_fires:
        for usr in sorted(config.active):
            reaction = first_reaction(machine, usr, event)
            if reaction is not None:
                react(usr, reaction, lambda: None)  # the outer states get their turn anyway
    elif config.leaves:
        offer(0, config.leaves[0])
    return outcomes


def events_of(machine: Machine) -> list[str]:
    named = {r.event for r in machine.reactions() if r.event != EVENT_BASE_USR}
    return sorted(named) + [OTHER_EVENT]


def initial_configuration(machine: Machine) -> Configuration:
    """What initiate() enters: the machine's initial state, depth first."""
    start = Step(machine, Configuration((), frozenset(), frozenset(), frozenset(), frozenset(), (), ()))
    start.enter(machine.initial[0])
    return start.freeze()


def explore(machine: Machine, every_reaction_fires: bool = False) -> Exploration:
    """Every configuration the machine can reach from initiate(), breadth first."""
    first = initial_configuration(machine)
    seen = {first}
    queue = deque([first])
    found = Exploration()
    events = events_of(machine)
    while queue:
        config = queue.popleft()
        found.reached |= config.active
        if config.pending:  # not stable yet: the released events go first
            steps = successors(
                machine, replace(config, pending=config.pending[1:]), config.pending[0], every_reaction_fires
            )
        else:
            steps = [
                outcome for event in events for outcome in successors(machine, config, event, every_reaction_fires)
            ]
        for following, exited in steps:
            found.exited |= exited
            if exited:
                found.moving |= config.active
            if following not in seen:
                seen.add(following)
                queue.append(following)
                if len(seen) > MAX_CONFIGURATIONS:
                    raise TooManyConfigurations(machine.name)
    found.configurations = len(seen)
    return found
