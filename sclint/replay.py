"""A recording replayed through the model: which steps the model explains, and what the
run covered of the machine.

Each record of a recording (``sclint.recording``) is one step of the machine, and the
simulator (``sclint.simulator``) gives every way the model lets that step go.  A replay
keeps, for each recorded machine instance, the ways that explain every record so far (a
step may end in configurations that look alike but differ in what they hide: stored
histories, deferred events); a record none of them explains is an ``Unexplained`` step,
and the replay goes on from the states the run recorded.  With queue ``recorded`` each
event taken from the machine's queue is a record of its own, matched against the
model's dispatches one by one; with queue ``folded`` a record is the configuration after
the call and its queue.

Coverage counts, of each machine, the states entered and the reactions taken by the
explained steps: where two ways explain a step but differ in the reactions they take,
only what every way takes is counted, so that a figure is never more than the run did.

The replay is a function of the model and the records, which the caller reads; a
recording that is not one (``RecordingError``), a machine or a state the model does not
have, is one sentence in ``Replay.errors``, and the other recordings, and the other
machines of the same recording, are replayed all the same.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field

from sclint.model import EVENT_BASE_USR, Machine, Model, Reaction
from sclint.recording import Record, RecordingError
from sclint.simulator import ANY_OTHER_EVENT, Configuration, Dispatch, Outcome, Simulator

#: The most configurations a replay keeps for one instance as explaining the run so far:
#: beyond it the replay goes on from the states recorded, and says so.
MAX_WAYS = 64

#: What a recorded ``result`` is, by the simulator's result of the dispatch.
RESULTS = {"transit": "consumed", "discard": "consumed", "terminate": "consumed", "defer": "deferred"}
RESULTS["unconsumed"] = "unconsumed"

ReactionKey = tuple[str, int, str]  # (state, index in its list, event): a reaction's identity


def reaction_key(reaction: Reaction) -> ReactionKey:
    return (reaction.state, reaction.index, reaction.event)


def usable_reactions(machine: Machine) -> list[Reaction]:
    """The reactions of a machine that Boost can take: those no earlier one of its
    state's list shadows (what coverage counts "of those that exist")."""
    return [r for state in machine.states.values() for r in state.effective_reactions()]


@dataclass
class Unexplained:
    """A step of a recording that no way of the model explains."""

    recording: str
    line: int
    machine: Machine
    message: str  # "after EvX, from {…}, the model allows {…}, the run reached {…}"
    #: The reactions that could take the step's event in the states before it, each
    #: with what it does in words.
    candidates: list[tuple[Reaction, str]] = field(default_factory=list)


@dataclass
class Coverage:
    """What the explained steps of the recordings did of one machine."""

    machine: Machine
    entered: Counter[str] = field(default_factory=Counter)  # state USR: times entered
    visited: set[str] = field(default_factory=set)  # states active in some record
    taken: Counter[ReactionKey] = field(default_factory=Counter)  # reaction: times taken
    #: (reaction, where it went): the target state of a transit, "terminate", or for a
    #: transit<> into a history the history's default (the reaction's target as listed)
    ends: Counter[tuple[ReactionKey, str]] = field(default_factory=Counter)
    records: int = 0  # records replayed (a "start" one too)
    recordings: set[str] = field(default_factory=set)

    def states_covered(self) -> set[str]:
        """The states the run entered, or had active when its recording began."""
        return self.visited | {usr for usr, times in self.entered.items() if times}

    def reactions_covered(self) -> list[Reaction]:
        return [r for r in usable_reactions(self.machine) if self.taken[reaction_key(r)]]


@dataclass
class Replay:
    """What replaying recordings through a model found."""

    unexplained: list[Unexplained] = field(default_factory=list)
    #: One sentence each: a recording that is not one, a machine or state the model does
    #: not have.  The records before it, and the recording's other machines, were replayed.
    errors: list[str] = field(default_factory=list)
    #: Steps the model could not follow to their end (a bound, a fact it lacks), each a
    #: sentence: neither explained nor unexplained.
    notes: list[str] = field(default_factory=list)
    coverage: dict[str, Coverage] = field(default_factory=dict)  # by machine USR
    recordings: int = 0
    records: int = 0


@dataclass(frozen=True)
class _Way:
    """One way the model explains an instance's records so far: the configuration after
    the last record, or, inside a call whose queue is recorded, the outcome of the call
    and how many of its dispatches the records have shown."""

    configuration: Configuration
    outcome: Outcome | None = None
    shown: int = 0

    @property
    def pending(self) -> int:
        return 0 if self.outcome is None else len(self.outcome.dispatches) - self.shown


class _Instance:
    """A recorded machine instance being replayed."""

    def __init__(self, machine: Machine, simulator: Simulator):
        self.machine = machine
        self.simulator = simulator
        self.ways: list[_Way] = [_Way(Configuration(()))]
        self.last_line = 0
        self.broken = False  # a record named a state the model does not have: skipped from there
        #: The replay went on from a call's record whose queue it could not follow: the
        #: events the call still takes from the queue are not checked, only followed.
        self.queue_lost = False
        #: Where the replay went on from recorded states, whose stored histories and
        #: deferred events it cannot know: said with each unexplained step after it.
        self.resumed_at: int | None = None


class Replayer:
    """Replays recordings of a model's machines, one after the other, into one Replay."""

    def __init__(self, model: Model):
        self.model = model
        self.result = Replay()
        self._machines = {machine.name: machine for machine in model.machines.values()}
        self._simulators: dict[str, Simulator] = {}
        self._state_usrs = {usr: {s.name: s.usr for s in m.states.values()} for usr, m in model.machines.items()}
        self._event_usrs = {self.model.name(r.event): r.event for r in model.reactions()}
        self._event_usrs.update({event.name: event.usr for event in model.events.values()})

    def replay(self, path: str, records: Iterable[Record]) -> None:
        """One recording: its records, which may raise RecordingError at a line that is
        not one (what came before it counts)."""
        self.result.recordings += 1
        instances: dict[int, _Instance | None] = {}
        try:
            for record in records:
                self._record(path, record, instances)
        except RecordingError as err:
            self.result.errors.append(str(err))
        for instance in instances.values():
            if instance is not None and not instance.broken and any(w.pending for w in instance.ways):
                if not any(w.pending == 0 for w in instance.ways):
                    self.result.notes.append(
                        f"{path}:{instance.last_line}: the recording ends before the events the model takes from"
                        f" the machine's queue after this record"
                    )

    def _record(self, path: str, record: Record, instances: dict[int, _Instance | None]) -> None:
        where = f"{path}:{record.line}"
        if record.kind == "start" or record.instance not in instances:
            instances[record.instance] = self._instance(record, where)
        instance = instances[record.instance]
        if instance is None or instance.broken:
            return
        coverage = self._coverage(instance.machine)
        coverage.recordings.add(path)
        leaves = self._leaves(instance, record, where)
        if leaves is None:
            instance.broken = True
            return
        self.result.records += 1
        coverage.records += 1
        coverage.visited |= instance.simulator.active(Configuration(leaves))
        previous, instance.last_line = instance.last_line, record.line
        if record.kind != "queued":
            instance.queue_lost = False
            self._finish_calls(path, instance, record, previous)
        if record.kind == "start":
            instance.ways = [_Way(Configuration(leaves))]
            if leaves:
                instance.resumed_at = record.line
            return
        if record.exception or record.kind == "terminate":
            # an exception terminates the machine, terminate() exits every state and
            # clears the histories: nothing the model could say otherwise
            instance.ways = [_Way(Configuration(()))]
            if leaves:
                self._unexplained(path, instance, record, f"after {record.kind}(), the run still had states active")
            return
        if record.kind == "queued":
            self._queued(path, instance, record, leaves, previous)
            return
        if record.kind == "initiate":  # Boost's initiate() terminates a running machine first
            outcomes = instance.simulator.initiate()
            before: list[Configuration] = []
        else:
            assert record.event is not None  # the reader gives an event record its event
            event = self._event_usrs.get(record.event, ANY_OTHER_EVENT)
            before = list(dict.fromkeys(way.configuration for way in instance.ways))
            outcomes = [o for configuration in before for o in instance.simulator.step(configuration, event)]
        self._match(path, instance, record, leaves, before, [_Way(o.configuration, o, 0) for o in outcomes])

    def _instance(self, record: Record, where: str) -> _Instance | None:
        machine = self._machines.get(record.machine)
        if machine is None:
            known = ", ".join(sorted(self._machines)) or "none"
            self.result.errors.append(
                f"{where}: the recording is of machine '{record.machine}', which the model does not have"
                f" (its machines: {known})"
            )
            return None
        simulator = self._simulators.get(machine.usr)
        if simulator is None:
            simulator = self._simulators[machine.usr] = Simulator(self.model, machine)
        return _Instance(machine, simulator)

    def _coverage(self, machine: Machine) -> Coverage:
        if machine.usr not in self.result.coverage:
            self.result.coverage[machine.usr] = Coverage(machine)
        return self.result.coverage[machine.usr]

    def _leaves(self, instance: _Instance, record: Record, where: str) -> tuple[str, ...] | None:
        """The record's innermost states as the model's USRs, in Boost's order; None (and
        the sentence said) when the model does not have them as recorded."""
        machine = instance.machine
        usrs = self._state_usrs[machine.usr]
        leaves = []
        for path in record.states:
            usr = usrs.get(path[-1])
            if usr is None:
                unplaced = next((u for u in self.model.unplaced if u.name == path[-1]), None)
                why = f" (sclint saw it but placed it in no machine: {unplaced.reason})" if unplaced else ""
                self.result.errors.append(
                    f"{where}: the run reached state '{path[-1]}', which machine '{machine.name}' of the model"
                    f" does not have{why}"
                )
                return None
            modelled = tuple(self.model.name(u) for u in reversed([usr, *machine.ancestors(usr)]))
            if modelled != path:
                self.result.errors.append(
                    f"{where}: the run had '{path[-1]}' inside {' > '.join(path[:-1]) or 'the machine'},"
                    f" the model has it inside {' > '.join(modelled[:-1]) or 'the machine'}"
                )
                return None
            if machine.states[usr].is_composite:
                self.result.errors.append(
                    f"{where}: the run had '{path[-1]}' as an innermost state, the model gives it inner states"
                )
                return None
            leaves.append(usr)
        return tuple(leaves)

    # -- matching -----------------------------------------------------------------------

    def _finish_calls(self, path: str, instance: _Instance, record: Record, previous: int) -> None:
        """Before a record of a new call: the ways in which the last call's queue is done.
        When the model has every way take more from the queue, the records of those
        events are missing: an unexplained step, and the model's ways go on."""
        done = [way for way in instance.ways if way.pending == 0]
        if done:
            instance.ways = done
            return
        waiting = sorted({self._event_name(w.outcome.dispatches[w.shown].event) for w in instance.ways if w.outcome})
        self._unexplained(
            path,
            instance,
            record,
            f"the model takes {' or '.join(waiting)} from the machine's queue after line {previous},"
            " the recording has no record of it",
        )
        instance.ways = [_Way(way.configuration) for way in instance.ways]

    def _queued(self, path: str, instance: _Instance, record: Record, leaves: tuple[str, ...], previous: int) -> None:
        """An event the machine took from its queue: the next dispatch of the ways whose
        next one is that event."""
        if instance.queue_lost:
            instance.ways = [_Way(Configuration(leaves))]
            return
        pending = [way for way in instance.ways if way.pending]
        next_events = {way: self._event_name(way.outcome.dispatches[way.shown].event) for way in pending if way.outcome}
        following = [way for way, event in next_events.items() if event == record.event]
        if not following:
            takes = " or ".join(sorted(set(next_events.values()))) or "nothing"
            self._unexplained(
                path,
                instance,
                record,
                f"after line {previous} the model takes {takes} from the machine's queue,"
                f" the run took {record.event} from it",
            )
            self._resume(instance, record, leaves)
            return
        before = [Configuration(leaves) for leaves in dict.fromkeys(self._after(way) for way in following)]
        self._match(path, instance, record, leaves, before, following)

    def _match(
        self,
        path: str,
        instance: _Instance,
        record: Record,
        leaves: tuple[str, ...],
        before: list[Configuration],
        ways: list[_Way],
    ) -> None:
        """Keep the ways (each about to show its next dispatch) that the record shows."""
        recorded = record.queue == "recorded"
        shown = []
        stopped = []
        for way in ways:
            assert way.outcome is not None
            if way.outcome.limit is not None:
                stopped.append(way.outcome.limit)
                continue
            following = _Way(way.configuration, way.outcome, way.shown + 1 if recorded else len(way.outcome.dispatches))
            if self._after(following) != leaves:
                continue
            if record.result is not None and RESULTS.get(way.outcome.dispatches[way.shown].result) != record.result:
                continue
            shown.append((way, following))
        if shown:
            self._count(instance.machine, [(way.outcome, way.shown, after.shown) for way, after in shown])
            kept = list(dict.fromkeys(after for _, after in shown))
            if len(kept) > MAX_WAYS:
                self.result.notes.append(
                    f"{path}:{record.line}: more than {MAX_WAYS} ways of the model explain the run so far: the"
                    " replay goes on from the states recorded, without the histories it cannot know"
                )
                self._resume(instance, record, leaves)
                return
            instance.ways = kept
            return
        if stopped:
            self.result.notes.append(
                f"{path}:{record.line}: the model cannot follow this step ({stopped[0]}): the replay goes on from"
                " the states recorded"
            )
        else:
            self._unexplained(
                path,
                instance,
                record,
                self._mismatch(instance, record, leaves, before, ways),
                self._candidates(instance, record, before),
            )
        self._resume(instance, record, leaves)

    def _resume(self, instance: _Instance, record: Record, leaves: tuple[str, ...]) -> None:
        """Go on from the states a record shows, the model's ways lost."""
        instance.ways = [_Way(Configuration(leaves))]
        instance.resumed_at = record.line
        instance.queue_lost = record.queue == "recorded"

    def _after(self, way: _Way) -> tuple[str, ...]:
        """The innermost states after the dispatches a way has shown."""
        if way.outcome is None or way.shown >= len(way.outcome.dispatches):
            return way.configuration.leaves
        return way.outcome.dispatches[way.shown].leaves

    def _count(self, machine: Machine, shown: list[tuple[Outcome | None, int, int]]) -> None:
        """The reactions taken and states entered by dispatches ``start`` to ``end`` of
        the outcomes that explain a step: what every one of them did."""
        coverage = self._coverage(machine)
        taken: Counter[ReactionKey] | None = None
        ends: Counter[tuple[ReactionKey, str]] | None = None
        entered: Counter[str] | None = None
        for outcome, start, end in shown:
            assert outcome is not None
            dispatches = outcome.dispatches[start:end]
            these = Counter(reaction_key(d.reaction) for d in dispatches if d.reaction is not None)
            went = Counter((reaction_key(d.reaction), _end(d)) for d in dispatches if d.reaction is not None)
            into = Counter(usr for d in dispatches for usr in d.entered)
            taken = these if taken is None else taken & these
            ends = went if ends is None else ends & went
            entered = into if entered is None else entered & into
        coverage.taken.update(taken or Counter())
        coverage.ends.update(ends or Counter())
        coverage.entered.update(entered or Counter())

    # -- what is said ---------------------------------------------------------------------

    def _event_name(self, usr: str | None) -> str:
        return "initiate()" if usr is None else self.model.name(usr)

    def _shown(self, leaves: Iterable[str]) -> str:
        return "{" + ", ".join(self.model.name(usr) for usr in leaves) + "}"

    def _mismatch(
        self,
        instance: _Instance,
        record: Record,
        leaves: tuple[str, ...],
        before: list[Configuration],
        ways: list[_Way],
    ) -> str:
        """after EvX, from {…}, the model allows {…}, the run reached {…}"""
        recorded = record.queue == "recorded"
        if record.kind == "initiate":
            step = "initiate()"
        elif record.kind == "queued":
            step = f"{record.event} taken from the machine's queue"
        else:
            step = f"{record.event}"
        allowed = []
        reordered = False
        for way in ways:
            assert way.outcome is not None
            after = self._after(
                _Way(way.configuration, way.outcome, way.shown + 1 if recorded else len(way.outcome.dispatches))
            )
            result = f" ({RESULTS.get(way.outcome.dispatches[way.shown].result, 'entered')})" if record.result else ""
            allowed.append(self._shown(after) + result)
            reordered |= after != leaves and sorted(after) == sorted(leaves)
        reached = self._shown(leaves) + (f" ({record.result})" if record.result else "")
        said = f"after {step}, "
        if before:
            said += f"from {' or '.join(dict.fromkeys(self._shown(c.leaves) for c in before))}, "
        said += f"the model allows {' or '.join(dict.fromkeys(allowed)) or 'no step'}, the run reached {reached}"
        if reordered:
            said += " (the same states in another order of Boost's list of innermost states)"
        if record.event is not None and record.event not in self._event_usrs:
            said += f" (the model knows no event '{record.event}')"
        if instance.resumed_at is not None:
            said += (
                f" (the replay went on from the states recorded at line {instance.resumed_at},"
                " without the histories and deferred events it cannot know)"
            )
        return said

    def _candidates(
        self, instance: _Instance, record: Record, before: list[Configuration]
    ) -> list[tuple[Reaction, str]]:
        """The reactions of the states active before the step that take its event."""
        if record.event is None:
            return []
        event = self._event_usrs.get(record.event)
        machine = instance.machine
        # in the order Boost offers the event: each innermost state, then its outer states
        offered = dict.fromkeys(
            usr for configuration in before for leaf in configuration.leaves for usr in [leaf, *machine.ancestors(leaf)]
        )
        return [
            (reaction, f"a candidate: {described(self.model, reaction)}")
            for usr in offered
            for reaction in machine.states[usr].effective_reactions()
            if reaction.event in (event, EVENT_BASE_USR)
        ]

    def _unexplained(
        self,
        path: str,
        instance: _Instance,
        record: Record,
        message: str,
        candidates: list[tuple[Reaction, str]] | None = None,
    ) -> None:
        self.result.unexplained.append(Unexplained(path, record.line, instance.machine, message, candidates or []))


def _end(dispatch: Dispatch) -> str:
    """Where a dispatch's reaction went: the target it entered (of those it lists), else
    what it did ("terminate", "discard", "defer", "transit" into a history)."""
    assert dispatch.reaction is not None
    if dispatch.result == "transit":
        return next((t for t in dispatch.reaction.targets if t in dispatch.entered), "transit")
    return dispatch.result


def described(model: Model, reaction: Reaction) -> str:
    """What a reaction does, in words: "'Idle' takes 'EvStart' to 'Running'"."""
    name = model.name
    state, event = f"'{name(reaction.state)}'", f"'{name(reaction.event)}'"
    targets = " or ".join(f"'{name(t)}'" for t in reaction.targets)
    if reaction.kind == "transition":
        return f"{state} takes {event} to {targets}"
    if reaction.kind == "custom":
        return f"{state} reacts to {event} (react(){', which may go to ' + targets if targets else ''})"
    if reaction.kind == "deferral":
        return f"{state} defers {event}"
    if reaction.kind == "termination":
        return f"{state} terminates on {event}"
    return f"{state} takes {event} in place"


def replay(model: Model, recordings: Iterable[tuple[str, Iterable[Record]]]) -> Replay:
    """Every recording (its path and its records) replayed through the model."""
    replayer = Replayer(model)
    for path, records in recordings:
        replayer.replay(path, records)
    return replayer.result
