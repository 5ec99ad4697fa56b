"""The statechart model: machines, states, regions, events and reactions.

Everything downstream of the analyzer (rules, reporters, the ``model`` command) reads
this module's objects and nothing else.  Identity is clang's USR, so that the same
state seen from several translation units is one state and same-named classes in
different namespaces stay two; ``name`` is the qualified display name.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import networkx as nx

SCHEMA = "sclint-model/3"  # the README's "Model schema changes" says what changed

#: The event every Boost.Statechart event derives from; a reaction to it is a catch-all.
EVENT_BASE_USR = "c:@N@boost@N@statechart@S@event_base"
EVENT_BASE_NAME = "boost::statechart::event_base"

HISTORY_MODES = ("none", "shallow", "deep", "full")
REACTION_KINDS = ("transition", "custom", "deferral", "in_state", "termination")
#: What a custom reaction's react() body can return (Boost's result-producing calls).
RESULT_KINDS = ("transit", "discard", "forward", "defer", "terminate")
#: How a timer is armed: the thesis' runTimer, or an asio timer's async_wait, by its type.
TIMER_APIS = ("runTimer", "deadline_timer", "steady_timer", "system_timer", "waitable_timer")
#: The calls that stop a timer: the thesis' stopTimer, an asio timer's cancel and cancel_one.
TIMER_STOP_CALLS = ("stopTimer", "cancel", "cancel_one")
#: The code a timer is armed or stopped in: a state's constructor (its entry), its
#: destructor (its exit), its react(), or any other function (an action, a machine's).
TIMER_CONTEXTS = ("entry", "exit", "react", "function")
#: What becomes of a running timer when the state that armed it is exited: "stopped"
#: (stopTimer or cancel in its destructor), "wrapper" (runTimer's own timers, which the
#: thesis' TimedSimpleState/TimedState stop in their destructor), "destroyed" (a member
#: of the state: destroying it cancels the wait, whose handler then runs with
#: operation_aborted), "runs" (nothing stops it), None (armed in no state).
TIMER_EXITS = ("stopped", "wrapper", "destroyed", "runs")
#: How a duration is shown, largest unit first: the largest that divides it exactly.
SHOWN_UNITS = (
    ("h", 3_600_000_000_000),
    ("min", 60_000_000_000),
    ("s", 1_000_000_000),
    ("ms", 1_000_000),
    ("us", 1_000),
)
#: The calls that send an event: simple_state's and state_machine's post_event and
#: process_event, fifo_scheduler's queue_event, and the timer states' runTimer.
SENDING_CALLS = ("post_event", "process_event", "queue_event", "runTimer")
#: When a post runs: in a state's constructor (its entry), its destructor or exit()
#: (its exit), its react(), or in any other function (an action is one, by its name).
POST_CONTEXTS = TIMER_CONTEXTS


def natural_key(name: str) -> tuple:
    """The order of names in the model and so in every listing: runs of digits by their
    value (S2 before S10, as a person reads them), the rest character by character."""
    parts = re.split(r"(\d+)", name)
    return (tuple(int(part) if index % 2 else part for index, part in enumerate(parts)), name)


@dataclass(frozen=True, order=True)
class Location:
    """A place in a source file: 1-based line and column, as clang counts them."""

    file: str
    line: int
    column: int

    def to_json(self) -> dict:
        return {"file": self.file, "line": self.line, "column": self.column}


@dataclass(frozen=True)
class Transit:
    """One ``transit<>()`` a custom reaction's react() may return."""

    target: str  # USR
    history: str | None = None  # "shallow"/"deep": transit< sc::shallow_history< T > >()
    action: str | None = None  # transit< T >( &C::action, evt ): the action's qualified name

    def to_json(self, name) -> dict:
        return {"target": name(self.target), "history": self.history, "action": self.action}

    def sort_key(self) -> tuple[str, str, str]:
        return (self.target, self.history or "", self.action or "")


@dataclass
class Reaction:
    """One entry of a state's ``reactions`` list, in list order (``index``)."""

    state: str  # USR of the state whose list holds it
    kind: str  # one of REACTION_KINDS
    event: str  # USR of the event type (EVENT_BASE_USR for a catch-all)
    location: Location
    index: int = 0
    targets: tuple[str, ...] = ()  # USRs; for custom reactions the transit<> targets of react()
    history: str | None = None  # "shallow"/"deep": the target is that history of the named default
    action: str | None = None  # qualified name of the transition or in-state action
    #: custom reactions: what react() may return (subset of RESULT_KINDS); empty if unknown.
    results: frozenset[str] = frozenset()
    #: custom reactions: the transit<>() calls of react(), each once, sorted.
    transits: tuple[Transit, ...] = ()
    #: Read from tokens where clang could not type-check the code (a partial build):
    #: a best reading, which rules do not rest a finding on alone.
    recovered: bool = False


@dataclass
class ReactMethod:
    """A ``react( const E & )`` member of a state."""

    event: str | None  # USR of E; None when its parameter is no type sclint resolved
    location: Location
    defined: bool  # a body was seen in some analysed file


@dataclass
class MisnamedReactions:
    """A member type whose type is a reaction (list) but whose name is not ``reactions``."""

    member: str
    location: Location


@dataclass
class State:
    """A state class of a machine, with its place in the hierarchy and its reactions."""

    usr: str
    name: str
    machine: str  # USR of the machine
    parent: str  # USR of the outer state, or of the machine for outermost states
    location: Location
    region: int = 0  # index of the region in the parent's inner initial list
    #: ``Outer::orthogonal<N>`` as written (None when the context is Outer or the machine).
    declared_region: int | None = None
    initial: list[str] = field(default_factory=list)  # inner initial states, region order
    #: Aligned with ``initial``: "shallow"/"deep" when that inner initial state is entered
    #: through sc::shallow_history< J > / sc::deep_history< N > (its history, else J/N).
    initial_history: list[str | None] = field(default_factory=list)
    history: str = "none"
    has_reactions_typedef: bool = False
    reactions: list[Reaction] = field(default_factory=list)
    react_methods: list[ReactMethod] = field(default_factory=list)
    misnamed_reactions: list[MisnamedReactions] = field(default_factory=list)
    #: The MostDerived argument given to simple_state/state when it is not this class.
    crtp_argument: str | None = None
    base: str = "simple_state"  # "simple_state" or "state"
    #: Why some facts about this state are missing (rules stay silent about it then).
    unresolved: list[str] = field(default_factory=list)
    recovered: bool = False  # its base clause read from tokens (see Reaction.recovered)

    @property
    def is_composite(self) -> bool:
        return bool(self.initial)

    def effective_reactions(self) -> list[Reaction]:
        """The reactions Boost can use, in list order: the first one listed for each event,
        and nothing after a catch-all for ``sc::event_base`` (which takes every event).
        The others are shadowed: Boost never uses them."""
        taken: list[Reaction] = []
        seen: set[str] = set()
        for reaction in sorted(self.reactions, key=lambda r: r.index):
            if reaction.event in seen:
                continue
            seen.add(reaction.event)
            taken.append(reaction)
            if reaction.event == EVENT_BASE_USR:
                break
        return taken


@dataclass
class Machine:
    """A state_machine or asynchronous_state_machine class and the states in it."""

    usr: str
    name: str
    kind: str  # "sync" or "async"
    location: Location
    initial: list[str] = field(default_factory=list)
    states: dict[str, State] = field(default_factory=dict)  # by USR, sorted by name
    recovered: bool = False  # its base clause read from tokens (see Reaction.recovered)
    #: The translation units whose parse saw its class: naming one chooses the machine.
    units: list[str] = field(default_factory=list)
    #: The timers its states (or its own code) arm, in source order.
    timers: list[Timer] = field(default_factory=list)

    def timers_of(self, state_usr: str) -> list[Timer]:
        return [t for t in self.timers if t.state == state_usr]

    def after(self, state_usr: str, event_usr: str) -> str | None:
        """How diagrams and the table say that a state's reaction is taken by a timeout it
        arms itself: ``after`` the duration (each, when its timers differ), or ``after
        timeout`` without a constant one; None when none of its timers delivers the event
        to this machine."""
        shown = [
            t.after
            for t in self.timers_of(state_usr)
            if any(d.event == event_usr and d.machine == self.usr for d in t.deliveries)
        ]
        if not shown:
            return None
        return "after " + " or ".join(dict.fromkeys(after.removeprefix("after ") for after in shown))

    def children(self, parent_usr: str) -> list[State]:
        return [s for s in self.states.values() if s.parent == parent_usr]

    def reactions(self) -> list[Reaction]:
        return [r for s in self.states.values() for r in s.reactions]

    def ancestors(self, state_usr: str) -> list[str]:
        """Outer states of a state, innermost first (the machine itself excluded)."""
        chain = []
        current = self.states[state_usr].parent
        while current in self.states and current not in chain:
            chain.append(current)
            current = self.states[current].parent
        return chain

    @cached_property
    def graph(self) -> nx.MultiDiGraph:
        """Containment, initial-inner and transition edges over the machine and its states.

        Edge attribute ``kind`` is "contains", "initial" or the reaction kind that may
        enter the target ("transition" or "custom"); reaction edges carry the Reaction.
        Targets outside the machine are left out (they are a finding, not an edge).
        """
        import networkx as nx  # here, when a rule asks: its import is most of a start's (bench/RESULTS.md)

        graph: nx.MultiDiGraph[str] = nx.MultiDiGraph()
        graph.add_node(self.usr)
        graph.add_nodes_from(self.states)
        for state in self.states.values():
            if state.parent in graph:
                graph.add_edge(state.parent, state.usr, kind="contains")
        graph.add_edges_from((self.usr, usr, {"kind": "initial"}) for usr in self.initial if usr in self.states)
        for state in self.states.values():
            graph.add_edges_from((state.usr, usr, {"kind": "initial"}) for usr in state.initial if usr in self.states)
            for reaction in state.reactions:
                for target in reaction.targets:
                    if target in self.states:
                        graph.add_edge(state.usr, target, kind=reaction.kind, reaction=reaction)
        return graph


def shown_duration(ns: int) -> str:
    """A duration in the largest unit that divides it exactly (``ms``, ``s``, ``min``...);
    none is zero milliseconds."""
    for unit, size in SHOWN_UNITS:
        if ns % size == 0 and (ns or unit == "ms"):
            return f"{ns // size} {unit}"
    return f"{ns} ns"


@dataclass(frozen=True)
class TimerDelivery:
    """An event a timer's expiry sends, and the machine that receives it."""

    event: str  # USR
    machine: str | None  # USR of the receiving machine; None when sclint cannot tell
    location: Location  # the sending call (runTimer's own)


@dataclass(frozen=True)
class TimerStop:
    """A call that stops or cancels a timer (``stopTimer``, ``cancel``, ``cancel_one``)."""

    location: Location
    call: str
    context: str  # one of TIMER_CONTEXTS
    state: str | None = None  # the state whose code it is in, if any
    function: str = ""  # the qualified name of the function it is in
    react_event: str | None = None  # in a react( const E & ): E's USR


@dataclass
class Timer:
    """A timer armed in a machine's code: where, for what, after how long, and where it
    is stopped."""

    timer: str  # which timer: the member's, variable's or enumerator's USR, else as written
    name: str  # as shown: its qualified name, else the text
    api: str  # one of TIMER_APIS
    location: Location  # the arming call (runTimer, async_wait, a project function's)
    context: str  # one of TIMER_CONTEXTS
    state: str | None = None  # USR of the state whose code arms it (None: no state's)
    react_event: str | None = None  # armed in a react( const E & ): E's USR
    function: str = ""  # the qualified name of the function that arms it
    deliveries: tuple[TimerDelivery, ...] = ()
    duration_ns: int | None = None  # when the code gives a constant
    duration: str = ""  # as written ("" when nothing gives it)
    #: Every call that stops this timer, anywhere in the machine's code.
    stops: tuple[TimerStop, ...] = ()
    on_exit: str | None = None  # one of TIMER_EXITS
    checks_error: bool = False  # asio: its handler tests the error code before it sends
    uses_this: bool = False  # its handler holds the `this` of the code that armed it
    in_handler: bool = False  # armed inside a handler (a lambda): once another wait ended
    unresolved: str | None = None  # why sclint cannot say all it delivers
    recovered: bool = False  # read from tokens (see Reaction.recovered)

    @property
    def ends_with_state(self) -> bool:
        """Whether its event can arrive only while the state that armed it is active: it is
        stopped when that state is exited (stopTimer or cancel in the state's destructor,
        or the thesis' wrappers, which stop the state's own runTimer timers), or it is the
        state's member, destroyed with it, and its asio handler checks for
        ``operation_aborted`` (with which asio calls the handler of a cancelled wait)."""
        if self.on_exit in ("stopped", "wrapper"):
            return self.api == "runTimer" or self.checks_error
        return self.on_exit == "destroyed" and self.checks_error

    @property
    def events(self) -> list[str]:
        """The events it delivers, each once, in order."""
        return list(dict.fromkeys(d.event for d in self.deliveries))

    @property
    def after(self) -> str:
        """How diagrams label its event: ``after`` and its duration, or ``after timeout`` when the
        code gives no constant duration."""
        return f"after {shown_duration(self.duration_ns)}" if self.duration_ns is not None else "after timeout"

    @property
    def wait(self) -> str:
        """How a step that waits for its expiry is said: ``wait`` and its duration, or
        ``wait for timeout`` when the code gives no constant duration."""
        return f"wait {shown_duration(self.duration_ns)}" if self.duration_ns is not None else "wait for timeout"

    def to_json(self, name) -> dict:
        return {
            "timer": self.name,
            "api": self.api,
            "state": self.state and name(self.state),
            "context": self.context,
            "react_event": self.react_event and name(self.react_event),
            "function": self.function,
            "location": self.location.to_json(),
            "deliveries": [
                {
                    "event": name(d.event),
                    "machine": d.machine and name(d.machine),
                    "location": d.location.to_json(),
                }
                for d in self.deliveries
            ],
            "duration_ns": self.duration_ns,
            "duration": shown_duration(self.duration_ns) if self.duration_ns is not None else None,
            "written": self.duration,
            "stops": [
                {
                    "call": stop.call,
                    "context": stop.context,
                    "state": stop.state and name(stop.state),
                    "react_event": stop.react_event and name(stop.react_event),
                    "function": stop.function,
                    "location": stop.location.to_json(),
                }
                for stop in self.stops
            ],
            "on_exit": self.on_exit,
            "checks_error": self.checks_error,
            "uses_this": self.uses_this,
            "in_handler": self.in_handler,
            "unresolved": self.unresolved,
            "recovered": self.recovered,
        }


@dataclass(frozen=True, order=True)
class Handoff:
    """An event, or a handler that sends one, handed to a function sclint cannot see
    into or does not know as a timer: it may be one, and ``check -v`` says so."""

    location: Location
    callee: str
    how: str  # "the event" or "a handler that sends"
    events: tuple[str, ...]  # USRs

    def to_json(self, name) -> dict:
        return {
            "callee": self.callee,
            "how": self.how,
            "events": [name(e) for e in self.events],
            "location": self.location.to_json(),
        }


@dataclass(frozen=True)
class Post:
    """A call that sends an event, and when it runs: the code it is in."""

    location: Location
    event: str  # USR
    call: str  # one of SENDING_CALLS (through a project function: the call that one makes)
    context: str  # one of POST_CONTEXTS
    state: str | None = None  # entry, exit, react: the state's USR
    react_event: str | None = None  # react: the event that react() takes
    function: str = ""  # the qualified name of the function the call is in
    #: The call runs whenever that code does; False: only sometimes (a condition, a loop).
    always: bool = True
    recovered: bool = False  # read from tokens (see Reaction.recovered)
    #: In a react(), a call that runs only sometimes: the results the returns that may
    #: follow it give, and their transit<>s; empty: whatever react() returns.
    results: frozenset[str] = frozenset()
    transits: tuple[Transit, ...] = ()

    def sort_key(self) -> tuple[Location, str, str]:
        return (self.location, self.event, self.call)

    def to_json(self, name) -> dict:
        return {
            "location": self.location.to_json(),
            "call": self.call,
            "context": self.context,
            "state": self.state and name(self.state),
            "react_event": self.react_event and name(self.react_event),
            "function": self.function,
            "always": self.always,
            "recovered": self.recovered,
            "results": sorted(self.results),
            "transits": [t.to_json(name) for t in self.transits],
        }


@dataclass
class Event:
    """An event class defined in a project file, and where it is posted."""

    usr: str
    name: str
    location: Location
    posts: list[Post] = field(default_factory=list)  # sorted

    @property
    def posted_at(self) -> list[Location]:
        """Where it is sent, each place once, in order."""
        return sorted({post.location for post in self.posts})


#: clang's words for an #include it could not find ("'x.hpp' file not found", also
#: "... with <angled> include; use \"quotes\" instead").
MISSING_HEADER = re.compile(r"^'(?P<header>[^']+)' file not found")


#: "note" is sclint's own word on the parse (a flag left out, a file with no machine).
DIAGNOSTIC_SEVERITIES = ("note", "warning", "error", "fatal")


@dataclass(frozen=True, order=True)
class Diagnostic:
    """One of clang's own diagnostics, kept as data."""

    file: str
    line: int
    column: int
    severity: str  # one of DIAGNOSTIC_SEVERITIES
    message: str
    in_project: bool = True  # located in a project file (not a system or Boost header)
    #: For an error in a Boost or system header: the project line whose code made clang
    #: instantiate the template that failed (the same error from several lines is one).
    instantiated_at: Location | None = field(default=None, compare=False)
    #: clang had already missed a header of this translation unit: most likely an error
    #: that the missing declarations caused, not one of the code's own.
    after_missing_header: bool = False

    @property
    def missing_header(self) -> str | None:
        """The header an include could not find, when that is what this diagnostic says."""
        found = MISSING_HEADER.match(self.message)
        return found["header"] if found else None

    def to_json(self) -> dict:
        shown = {
            "file": self.file,
            "line": self.line,
            "column": self.column,
            "severity": self.severity,
            "message": self.message,
            "in_project": self.in_project,
            "after_missing_header": self.after_missing_header,
        }
        if self.instantiated_at is not None:
            shown["instantiated_at"] = self.instantiated_at.to_json()
        return shown


@dataclass(frozen=True, order=True)
class Failure:
    """A translation unit that gave no facts (unreadable, crashed the parser, timed out)."""

    file: str
    message: str


@dataclass(frozen=True, order=True)
class Unplaced:
    """A state sclint saw but could not place in any machine, and why."""

    location: Location
    name: str
    reason: str

    def to_json(self) -> dict:
        return {"name": self.name, "reason": self.reason, "location": self.location.to_json()}


@dataclass
class Model:
    """What the analysis saw of the project: its machines and events, and what it could not see."""

    machines: dict[str, Machine] = field(default_factory=dict)  # by USR, sorted by name
    events: dict[str, Event] = field(default_factory=dict)  # event types defined in project files
    #: Display names of every USR the model mentions, including targets that are no state.
    names: dict[str, str] = field(default_factory=dict)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    failures: list[Failure] = field(default_factory=list)
    files: list[str] = field(default_factory=list)  # translation units analysed
    from_cache: list[str] = field(default_factory=list)  # of those, the ones not parsed again
    #: Of those, the ones not parsed: no file they include names Boost.Statechart (prefilter.py).
    skipped: list[str] = field(default_factory=list)
    #: (TU, why): parsed though no Boost.Statechart was found, as something was not followed.
    in_doubt: list[tuple[str, str]] = field(default_factory=list)
    #: (header, the TUs that analysed it): named headers no TU of the compile database
    #: includes, analysed as without one (through includers of their tree, else alone).
    outside_database: list[tuple[str, list[str]]] = field(default_factory=list)
    database: str | None = None  # the compile database the run used, if any
    #: Each translation unit's project headers: those it includes below the working
    #: directory, Boost's own aside (display paths).  Naming a source reports on them too.
    project_includes: dict[str, list[str]] = field(default_factory=dict)
    #: Sources of the folders named that git ignores, or does not track (``--tracked``).
    left_out: list[str] = field(default_factory=list)
    #: (TU, which precompiled header it was parsed with, or why none): for -v (pch.py).
    precompiled: list[tuple[str, str]] = field(default_factory=list)
    unplaced: list[Unplaced] = field(default_factory=list)  # states in no machine (shown by -v)
    #: Events handed to functions that may be timers sclint does not know (shown by -v).
    handoffs: list[Handoff] = field(default_factory=list)
    #: Every file the model was built from (absolute paths): each TU's source, the files it
    #: includes and those its facts name, and the files the pre-filter read to skip TUs.
    inputs: list[str] = field(default_factory=list)

    def name(self, usr: str) -> str:
        return self.names.get(usr, usr)

    def states(self) -> list[State]:
        return [s for m in self.machines.values() for s in m.states.values()]

    def state(self, usr: str) -> State | None:
        for machine in self.machines.values():
            if usr in machine.states:
                return machine.states[usr]
        return None

    def reactions(self) -> list[Reaction]:
        return [r for m in self.machines.values() for r in m.reactions()]

    def with_machines(self, usrs: Iterable[str]) -> Model:
        """The same model showing only the machines ``usrs`` (events, diagnostics and the
        rest as they are): what a command shows when it is asked for some machines."""
        kept = set(usrs)
        return replace(self, machines={usr: m for usr, m in self.machines.items() if usr in kept})

    def to_json(self) -> dict:
        """The public ``sclint model`` shape (schema ``SCHEMA``)."""
        name = self.name
        return {
            "schema": SCHEMA,
            "machines": [
                {
                    "name": m.name,
                    "kind": m.kind,
                    "initial": [name(u) for u in m.initial],
                    "location": m.location.to_json(),
                    "recovered": m.recovered,
                    "states": [
                        {
                            "name": s.name,
                            "parent": name(s.parent),
                            "region": s.region,
                            "initial": [name(u) for u in s.initial],
                            "initial_history": [
                                s.initial_history[i] if i < len(s.initial_history) else None
                                for i in range(len(s.initial))
                            ],
                            "history": s.history,
                            "has_reactions_typedef": s.has_reactions_typedef,
                            "location": s.location.to_json(),
                            "unresolved": list(s.unresolved),
                            "recovered": s.recovered,
                        }
                        for s in m.states.values()
                    ],
                    "reactions": [
                        {
                            "state": s.name,
                            "kind": r.kind,
                            "event": name(r.event),
                            "targets": sorted(name(u) for u in r.targets),
                            "history": r.history,
                            "action": r.action,
                            "results": sorted(r.results),
                            "transits": [t.to_json(name) for t in r.transits],
                            "location": r.location.to_json(),
                            "recovered": r.recovered,
                        }
                        for s in m.states.values()
                        for r in s.reactions
                    ],
                    "timers": [t.to_json(name) for t in m.timers],
                }
                for m in self.machines.values()
            ],
            "events": [
                {
                    "name": e.name,
                    "location": e.location.to_json(),
                    "posted_at": [loc.to_json() for loc in e.posted_at],
                    "posts": [post.to_json(name) for post in e.posts],
                }
                for e in self.events.values()
            ],
            "diagnostics": [d.to_json() for d in self.diagnostics],
            "failures": [{"file": f.file, "message": f.message} for f in self.failures],
            "unplaced": [u.to_json() for u in self.unplaced],
            "handoffs": [h.to_json(name) for h in self.handoffs],
        }


def project_errors(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """clang's errors located in project files, each once: a header included by several
    translation units gives the same error in each.  An error counts as following a
    missing header only when it did so in every unit that reported it."""
    merged: dict[tuple, Diagnostic] = {}
    for diagnostic in diagnostics:
        if not diagnostic.in_project or diagnostic.severity not in ("error", "fatal"):
            continue
        key = (diagnostic.file, diagnostic.line, diagnostic.column, diagnostic.message)
        known = merged.get(key)
        if known is None or known.after_missing_header and not diagnostic.after_missing_header:
            merged[key] = diagnostic
    return list(merged.values())
