"""What a machine does with an event: Boost.Statechart's semantics executed on the model.

``Simulator(model, machine).step(configuration, event)`` gives every way Boost.Statechart
1.74's ``state_machine::process_event`` can take the machine from ``configuration``
through ``event`` and the events it posts, as far as the model can tell; ``explore``
searches the configurations that sequences of events reach.  Every rule of it is read
from Boost's sources (``state_machine.hpp``, ``simple_state.hpp``, ``state.hpp``,
``detail/leaf_state.hpp``, ``detail/node_state.hpp``, ``detail/constructor.hpp``,
``detail/reaction_dispatcher.hpp``) and proven against programs compiled with the real
Boost (``tests/integration/test_boost_differential.py``):

- **Dispatch.**  Boost keeps the active innermost states in a list (``currentStates_``):
  a state entered is appended, an exited state's place is taken by the last one, so the
  order depends on what happened before (``Configuration.leaves`` is that list).  An
  event is offered to each of them in that order, each passing it outward: a state tries
  its reactions in list order, and the first for the event's exact type, or a catch-all
  for ``sc::event_base``, takes it; with none the outer state tries.  The first reaction
  that does not forward ends the dispatch, so of two orthogonal regions that react to
  one event only the one whose state comes first reacts.  An event nobody takes is
  discarded (``unconsumed_event``).
- **Transitions** exit the state below the innermost common context of the reacting
  state and the target (inner states first, the last region first; each exiting state
  stores itself as its outer state's shallow history, and each innermost one as the
  deep history of every outer state with deep history), run the action, then enter
  from the common context down to the target (each state on the way with the initial
  states of its regions before the path's, then the path, then the later regions) and
  the target's initial inner states.  A ``shallow_history< S >`` or ``deep_history< S >``
  target, or inner initial state, restores what was stored for S's region, else enters S.
- **In-state reactions** run their action; **terminations** exit the state, its inner
  states, and each outer state left with no active inner state (the machine ends with
  its last state); **deferrals** queue the event until the deferring state is exited,
  when every deferred event goes before the events already posted.
- **Posts.**  An event the code posts (``post_event`` in a state's constructor or
  destructor, a transition's or in-state reaction's action, a ``react()``) is queued
  and processed after the current one, in order (``Model`` posts with their context).
- **Timers** (``Model`` timers, ``Timer``): Boost.Statechart has none; a timer's event
  arrives when the code that waits for it (the thesis' scheduler, an asio ``io_context``)
  runs it, between two events, never inside ``process_event``.  A timer armed in a
  state's constructor or in its ``react()`` is running from then on
  (``Configuration.timers``) until it expires (``expire()``, a step of its own that
  processes the events it delivers to this machine), or until its state is exited when
  that stops it (``Timer.ends_with_state``; a timer that outlives its state keeps
  running, as a thesis ``runTimer`` with a target machine does), or until a call stops
  it (``Timer.stops``: in a state's constructor, destructor or ``react()``, or in a
  reaction's action).  Armed again while
  running, it starts over (the thesis' ``TimerList`` and asio's ``expires_after`` replace
  the pending expiry).  Durations are not compared: any running timer may expire next.
  An event only such timers send to the machine is no event ``explore`` sends from
  outside (``external_events()``): it happens only as their expiry.
- **What the model cannot decide** is a branch: every result a custom reaction's
  ``react()`` may return, and a post that runs only sometimes, with and without it.
  Each outcome lists the ``Choice``\\ s it assumed ("may"); an outcome without choices
  is certain.  Where the model lacks a fact (a ``react()`` it did not read, a state it
  could not resolve) the outcome stops there and says why (``Outcome.limit``).

Bounds (each reached bound is said, never silent): one step processes at most
``max_posts`` posted events; once it has more than ``max_outcomes`` ways under way,
each stops there (``Outcome.limit``) or ends if it has no events left, and a post that
runs only sometimes no longer doubles a way with events queued (with the post or
without, it stops with the same dispatches); ``explore``
visits at most ``max_configurations`` configurations and expands none whose deferred
queue holds more than ``max_deferred`` events (the configurations are the active
states, the stored histories and the deferred events, so a machine that keeps
deferring has no end of them).
"""

from __future__ import annotations

from bisect import bisect_left
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace

from sclint.model import EVENT_BASE_USR, Location, Machine, Model, Post, Reaction, Timer, Transit

#: An event type that no reaction of the machine names: only its catch-alls take it.
ANY_OTHER_EVENT = "sclint:any-other-event"

MAX_POSTS = 1000
MAX_OUTCOMES = 256
MAX_CONFIGURATIONS = 100_000
MAX_DEFERRED = 3

#: The order a custom reaction's alternatives are tried in, after its transits.
OTHER_RESULTS = ("discard", "defer", "terminate", "forward")


@dataclass(frozen=True)
class Configuration:
    """A stable machine between two events: what decides what the next event does."""

    leaves: tuple[str, ...]  # the active innermost states, in Boost's list order
    #: (outer state, region, the inner state stored as its shallow history), sorted
    shallow: tuple[tuple[str, int, str], ...] = ()
    #: (outer state, region, the states from below it down to the innermost one), sorted
    deep: tuple[tuple[str, int, tuple[str, ...]], ...] = ()
    deferring: frozenset[str] = frozenset()  # active states that deferred an event
    deferred: tuple[str, ...] = ()  # the deferred events, in order
    #: The timers running (indices into the machine's ``timers``, sorted): those whose
    #: expiry ``Simulator.expire`` can process next.
    timers: tuple[int, ...] = ()

    @property
    def terminated(self) -> bool:
        """No state is active: not initiated yet, or terminated."""
        return not self.leaves


@dataclass(frozen=True)
class Choice:
    """What an outcome assumed where the model cannot decide."""

    location: Location  # the custom reaction's, or the post's
    result: str  # a react(): one of RESULT_KINDS; a post: "posted" or "not posted"
    transit: Transit | None = None  # result "transit": which


@dataclass(frozen=True)
class Dispatch:
    """One event processed: where it came from, what took it, what it exited and entered."""

    event: str | None  # None: initiate(), which enters the initial states
    #: "sent" (the step's event), "posted", "released" (deferred before), "initiate",
    #: "timer" (delivered by the expiry of ``timer``)
    origin: str
    #: "transit", "discard" (an in-state reaction too), "defer", "terminate", "unconsumed"
    #: (no state took it: Boost discards it), "initiate"
    result: str
    reaction: Reaction | None = field(default=None, compare=False)  # the reaction that took it
    state: str | None = None  # the state whose reaction took it
    post: Post | None = None  # origin "posted": the call that posted it
    leaves: tuple[str, ...] = ()  # Boost's list of innermost states when it was offered
    exited: tuple[str, ...] = ()  # in Boost's order
    entered: tuple[str, ...] = ()  # in Boost's order
    timer: Timer | None = field(default=None, compare=False)  # origin "timer": the one that expired


@dataclass(frozen=True)
class Outcome:
    """One way a step can end."""

    configuration: Configuration
    dispatches: tuple[Dispatch, ...]
    choices: tuple[Choice, ...] = ()  # empty: the model decides it; else what was assumed
    #: Why the outcome stops short of what Boost would do (a bound, a fact the model
    #: lacks); the configuration is where it stopped.  None: complete.
    limit: str | None = None


#: Whether to follow a way a step can go, told the choices it made so far.
Keep = Callable[[tuple[Choice, ...]], bool]


class _Run:
    """A step under way: mutable copies of a configuration's parts and what happened."""

    __slots__ = (
        *("leaves", "shallow", "deep", "deferring", "deferred", "queue", "dispatches", "choices"),
        *("posts", "made", "limit", "offered", "exited", "entered", "timers", "expired"),
    )

    def __init__(self, configuration: Configuration):
        self.leaves = list(configuration.leaves)
        # the histories in the configuration's shape, kept sorted as they change: every
        # outcome of a step that forks is a copy, so copying them and giving them to
        # the outcome's configuration are plain list copies, never a sort
        self.shallow = _histories(configuration.shallow)
        self.deep = _histories(configuration.deep)
        self.deferring = set(configuration.deferring)
        self.deferred = list(configuration.deferred)
        self.queue: deque[tuple[str, str, Post | None]] = deque()  # (event, origin, post)
        # only ever added to: tuples, which a copy shares
        self.dispatches: tuple[Dispatch, ...] = ()
        self.choices: tuple[Choice, ...] = ()
        self.posts = 0  # events posted so far in this step
        self.made: list[Post] = []  # posts made by the reaction being applied, in order
        self.limit: str | None = None
        self.offered: tuple[str, ...] = ()  # the list when the event being dispatched was offered
        self.exited: list[str] = []
        self.entered: list[str] = []
        self.timers = set(configuration.timers)
        self.expired: Timer | None = None  # the timer whose events are being delivered

    def copy(self) -> _Run:
        other = _Run.__new__(_Run)
        other.leaves, other.shallow, other.deep = list(self.leaves), list(self.shallow), list(self.deep)
        other.deferring, other.deferred, other.queue = set(self.deferring), list(self.deferred), deque(self.queue)
        other.dispatches, other.choices, other.made = self.dispatches, self.choices, list(self.made)
        other.posts, other.limit, other.offered = self.posts, self.limit, self.offered
        other.exited, other.entered = list(self.exited), list(self.entered)
        other.timers, other.expired = set(self.timers), self.expired
        return other

    def configuration(self) -> Configuration:
        return Configuration(
            tuple(self.leaves),
            tuple(self.shallow),
            tuple(self.deep),
            frozenset(self.deferring),
            tuple(self.deferred),
            tuple(sorted(self.timers)),
        )

    def outcome(self) -> Outcome:
        return Outcome(self.configuration(), self.dispatches, self.choices, self.limit)


def _histories(stored: Iterable[tuple]) -> list[tuple]:
    """(outer state, region, what is stored) entries, one per region (the last given),
    sorted by outer state and region."""
    by_region = {(outer, region): value for outer, region, value in stored}
    return [(outer, region, value) for (outer, region), value in sorted(by_region.items())]


def _position(histories: list[tuple], outer: str, region: int) -> tuple[int, bool]:
    """(where the region's entry is or would go in ``histories``, sorted as _histories
    makes them; whether it is there)."""
    at = bisect_left(histories, (outer, region))  # a pair sorts before its entries
    return at, at < len(histories) and histories[at][0] == outer and histories[at][1] == region


def _stored(histories: list[tuple], outer: str, region: int):
    """What ``histories`` hold for the region; None: nothing."""
    at, there = _position(histories, outer, region)
    return histories[at][2] if there else None


def _store(histories: list[tuple], outer: str, region: int, value) -> None:
    """``value`` stored for the region in ``histories``, which stay sorted."""
    at, there = _position(histories, outer, region)
    if there:
        histories[at] = (outer, region, value)
    else:
        histories.insert(at, (outer, region, value))


class Simulator:
    """One machine of a model, run as Boost.Statechart runs it."""

    def __init__(self, model: Model, machine: Machine, max_posts: int = MAX_POSTS, max_outcomes: int = MAX_OUTCOMES):
        self.model = model
        self.machine = machine
        self.states = machine.states
        self.max_posts = max_posts
        self.max_outcomes = max_outcomes
        self._reactions = {usr: sorted(s.reactions, key=lambda r: r.index) for usr, s in self.states.items()}
        self._inner: dict[str, list[str]] = {}  # each state's inner states, by name
        for usr, state in self.states.items():
            self._inner.setdefault(state.parent, []).append(usr)
        self._active: dict[tuple[str, ...], frozenset[str]] = {}
        #: What exiting a state stores, by state (see _stores), and what a transition
        #: exits and enters, by source and target (see _route): each the same every time.
        self._storing: dict[str, tuple[tuple[str, int] | None, list[tuple[str, int, tuple[str, ...]]]]] = {}
        self._routes: dict[tuple[str, str], tuple[str, list[str]]] = {}
        self._keep: Keep | None = None  # the step's, see step()
        #: The forks the dispatch under way may still make before its step is certain
        #: to end past ``max_outcomes`` (see _settle and _with_posts).
        self._spare = max_outcomes
        self.timers = machine.timers
        #: The timers it follows, by the code that arms them: (context, state, react event).
        self._arming: dict[tuple[str, str, str | None], list[int]] = {}
        #: The calls that stop them, by the code they are in: (context, state or function,
        #: react event) -> the timers (``Timer.timer``) they stop.
        self._stopping: dict[tuple[str, str, str | None], set[str]] = {}
        for index, timer in enumerate(self.timers):
            if _followed(machine, timer):
                assert timer.state is not None  # _followed: armed in a state's code
                self._arming.setdefault((timer.context, timer.state, timer.react_event), []).append(index)
                # asio calls the handler of a cancelled wait too: one that does not
                # check for operation_aborted still delivers
                for stop in timer.stops if timer.api == "runTimer" or timer.checks_error else ():
                    code = stop.function if stop.context == "function" else stop.state or ""
                    self._stopping.setdefault((stop.context, code, stop.react_event), set()).add(timer.timer)
        self._timed = bool(self._arming or self._stopping)  # some code arms or stops a timer followed
        self._timer_only = _timer_only_events(model, machine, [self.timers[i] for i in self._followed()])
        handlers = {d.location for m in model.machines.values() for t in m.timers for d in t.deliveries}
        # the posts each piece of code makes, in source order
        self._posts: dict[tuple[str | None, ...], list[Post]] = {}
        for event in model.events.values():
            for post in event.posts:
                if post.call != "post_event":
                    continue  # process_event() and queue_event() come from outside a reaction
                if post.location in handlers:
                    continue  # a timer's handler: it runs when the timer expires, not in that code
                key: tuple[str | None, ...]
                if post.context == "function":
                    key = ("function", post.function)
                else:
                    key = (post.context, post.state, post.react_event if post.context == "react" else None)
                self._posts.setdefault(key, []).append(post)
        for posts in self._posts.values():
            posts.sort(key=lambda p: p.location)

    # -- what a configuration holds -----------------------------------------------------

    def outer(self, usr: str) -> str | None:
        """The state around ``usr``; None for an outermost state."""
        parent = self.states[usr].parent
        return parent if parent in self.states else None

    def active(self, configuration: Configuration) -> frozenset[str]:
        """Every active state: the innermost ones and their outer states."""
        known = self._active.get(configuration.leaves)
        if known is None:
            found = set()
            for leaf in configuration.leaves:
                usr: str | None = leaf
                while usr is not None and usr not in found:
                    found.add(usr)
                    usr = self.outer(usr)
            known = self._active[configuration.leaves] = frozenset(found)
        return known

    def events(self) -> list[str]:
        """The events the machine's reactions name, sorted, and ANY_OTHER_EVENT when a
        catch-all reaction would take an event that no reaction names."""
        named = {r.event for r in self.machine.reactions()}
        listed = sorted(named - {EVENT_BASE_USR})
        return listed + [ANY_OTHER_EVENT] if EVENT_BASE_USR in named else listed

    def external_events(self) -> list[str]:
        """``events()`` but those only the timers it follows send to the machine: what
        may come from outside in any configuration."""
        return [event for event in self.events() if event not in self._timer_only]

    def running(self, configuration: Configuration) -> list[Timer]:
        """The timers running in ``configuration``, whose expiry ``expire`` processes."""
        return [self.timers[index] for index in configuration.timers]

    def _followed(self) -> list[int]:
        return sorted(index for indices in self._arming.values() for index in indices)

    # -- steps ----------------------------------------------------------------------------

    def initiate(self, keep: Keep | None = None) -> list[Outcome]:
        """What ``initiate()`` gives: the initial states entered, then the events their
        constructors posted processed (``keep``: see step)."""
        self._keep, self._spare = keep, self.max_outcomes
        run = _Run(Configuration(()))
        if not self.machine.initial or self.machine.initial[0] not in self.states:
            run.limit = f"the initial state of '{self.machine.name}' is not a state sclint knows"
            return [run.outcome()]
        self._enter(run, self.machine.initial[0])
        run.dispatches += (Dispatch(None, "initiate", "initiate", entered=tuple(run.entered)),)
        return self._settle(self._with_posts([run]))

    def step(self, configuration: Configuration, event: str, keep: Keep | None = None) -> list[Outcome]:
        """Every way ``process_event( event )`` can end, from ``configuration``.

        ``keep``: told the choices of a way each time it makes one, says whether to
        follow it further (a replay of a run whose choices are known follows only it)."""
        self._keep = keep
        run = _Run(configuration)
        run.queue.append((event, "sent", None))
        return self._settle([run])

    def expire(self, configuration: Configuration, timer: Timer, keep: Keep | None = None) -> list[Outcome]:
        """Every way the expiry of a running ``timer`` can end: it stops running, and
        the events it delivers to this machine are processed in order, as events sent
        from outside are (``keep``: see step)."""
        index = next(i for i in configuration.timers if self.timers[i] is timer)
        self._keep = keep
        run = _Run(configuration)
        run.timers.discard(index)
        run.expired = timer
        for delivery in timer.deliveries:
            if delivery.machine == self.machine.usr:
                run.queue.append((delivery.event, "timer", None))
        return self._settle([run])

    def fire(self, configuration: Configuration, state: str, reaction: Reaction, event: str) -> list[Outcome]:
        """What ``reaction`` of ``state`` does with ``event`` when the dispatch reaches it,
        then the events it posted: a forward result offers the event to no one else."""
        self._keep, self._spare = None, self.max_outcomes
        run = _Run(configuration)
        run.offered = configuration.leaves
        return self._settle(self._react(run, event, ("sent", None), 0, state, reaction, forwarding=False))

    def _settle(self, runs: list[_Run]) -> list[Outcome]:
        """Each run's queue processed to its end (Boost's process_queued_events).  Once
        the step has more than ``max_outcomes`` runs, none is dispatched again: each
        stops with its events left, or ends if it has none."""
        done: list[_Run] = []
        work = deque(runs)
        while work:
            run = work.popleft()
            if run.limit is not None or not run.queue:
                done.append(run)
                continue
            if len(done) + len(work) >= self.max_outcomes:
                run.limit = f"more than {self.max_outcomes} outcomes of one step"
                done.append(run)
                continue
            event, origin, post = run.queue.popleft()
            self._spare = self.max_outcomes - len(done) - len(work)
            work.extend(self._dispatch(run, event, (origin, post)))
        return [run.outcome() for run in done]

    # -- dispatch -----------------------------------------------------------------------

    def _dispatch(self, run: _Run, event: str, origin: tuple[str, Post | None]) -> list[_Run]:
        run.exited, run.entered, run.offered = [], [], tuple(run.leaves)
        if not run.leaves:
            return [self._done(run, event, origin, "unconsumed")]
        return self._offer(run, event, origin, 0, run.leaves[0])

    def _offer(self, run: _Run, event: str, origin, leaf: int, usr: str | None) -> list[_Run]:
        """The event offered from ``usr`` outward, then to the next innermost states."""
        while True:
            if usr is None:  # past the outermost state: the next innermost state's turn
                leaf += 1
                if leaf == len(run.leaves):
                    return [self._done(run, event, origin, "unconsumed")]
                usr = run.leaves[leaf]
            state = self.states[usr]
            if state.unresolved:
                run.limit = f"state '{state.name}': {state.unresolved[0]}"
                return [run]
            reaction = next((r for r in self._reactions[usr] if r.event in (event, EVENT_BASE_USR)), None)
            if reaction is not None:
                return self._react(run, event, origin, leaf, usr, reaction)
            usr = self.outer(usr)

    def _react(
        self, run: _Run, event: str, origin, leaf: int, usr: str, reaction: Reaction, forwarding: bool = True
    ) -> list[_Run]:
        kind = reaction.kind
        if kind == "transition":
            if not reaction.targets:
                run.limit = f"the target of a transition of '{self.states[usr].name}' is not a class sclint knows"
                return [run]
            self._transit(run, usr, Transit(reaction.targets[0], reaction.history, reaction.action))
            return self._finished(run, event, origin, "transit", reaction, usr)
        if kind == "in_state":
            self._run_action(run, reaction.action)
            return self._finished(run, event, origin, "discard", reaction, usr)
        if kind == "termination":
            self._terminate(run, usr)
            return self._finished(run, event, origin, "terminate", reaction, usr)
        if kind == "deferral":
            return self._finished(run, event, origin, "defer", reaction, usr)
        # a custom reaction: react() runs, posting what its body posts, and returns one
        # of the results the model gives it
        if not reaction.results:
            run.limit = (
                f"what react( const {self.model.name(reaction.event)} & ) of '{self.states[usr].name}' "
                "returns is not known"
            )
            return [run]
        alternatives: list[tuple[str, Transit | None]] = [("transit", t) for t in reaction.transits]
        alternatives += [(result, None) for result in OTHER_RESULTS if result in reaction.results]
        if "transit" in reaction.results and not reaction.transits:
            run.limit = f"react() of '{self.states[usr].name}' calls transit<> to a state sclint does not know"
            return [run]
        self._arm(run, ("react", usr, reaction.event))
        # what runs whatever react() returns runs before it chooses (the posts that
        # precede every return), then the posts that precede only some returns
        posts = self._posts.get(("react", usr, reaction.event), [])
        run.made += [post for post in posts if post.always]
        [run] = self._with_posts([run])  # posts that always run make no choice: one run
        if run.limit is not None:
            return [run]
        forked = []
        for number, (result, transit) in enumerate(alternatives, 1):
            chosen = self._fork(run) if number < len(alternatives) else run  # the last: no other needs it
            if len(alternatives) > 1:
                chosen.choices += (Choice(reaction.location, result, transit),)
                if not self._kept(chosen):
                    continue
            chosen.made += [post for post in posts if not post.always and _may_precede(post, result, transit)]
            for current in self._with_posts([chosen]):
                if current.limit is not None:
                    forked.append(current)
                elif result == "transit":
                    assert transit is not None  # a transit result comes with its transit<>
                    self._transit(current, usr, transit)
                    forked += self._finished(current, event, origin, "transit", reaction, usr)
                elif result == "terminate":
                    self._terminate(current, usr)
                    forked += self._finished(current, event, origin, "terminate", reaction, usr)
                elif result == "forward":
                    if forwarding:
                        forked += self._offer(current, event, origin, leaf, self.outer(usr))
                    else:
                        forked.append(current)
                else:
                    forked += self._finished(current, event, origin, result, reaction, usr)
        return forked

    def _finished(self, run: _Run, event: str, origin, result: str, reaction: Reaction, usr: str) -> list[_Run]:
        """A dispatch that a reaction ended: recorded, its posts queued."""
        return self._with_posts([self._done(run, event, origin, result, reaction, usr)])

    def _done(
        self, run: _Run, event: str, origin, result: str, reaction: Reaction | None = None, usr: str | None = None
    ) -> _Run:
        source, post = origin
        if result == "defer":  # after send_event() returns, as process_event() does
            assert usr is not None  # a state's reaction deferred it
            run.deferring.add(usr)
            run.deferred.append(event)
        timer = run.expired if source == "timer" else None
        exited, entered = tuple(run.exited), tuple(run.entered)
        run.dispatches += (Dispatch(event, source, result, reaction, usr, post, run.offered, exited, entered, timer),)
        return run

    def _with_posts(self, runs: list[_Run]) -> list[_Run]:
        """Each run with the posts its last reaction made queued; a post that runs only
        sometimes doubles the runs: with it and without it.

        Once the step is certain to end past its bound (this dispatch has forked
        ``_spare`` runs, and _settle dispatches none after it), a run with an event
        queued already does not double: with the post and without it, it would stop
        there with the same dispatches, the one without the post first, which stands
        for both."""
        done = []
        for run in runs:
            if not run.made:
                done.append(run)
                continue
            made, run.made = run.made, []
            forks = [run]
            for post in made:
                following = []
                for fork in forks:
                    if fork.limit is not None:  # a stopped run posts no more
                        following.append(fork)
                        continue
                    if not post.always and fork.queue and self._spare <= 0 and self._keep is None:
                        fork.choices += (Choice(post.location, "not posted"),)
                        following.append(fork)
                        continue
                    if not post.always:
                        skipped = self._fork(fork)
                        skipped.choices += (Choice(post.location, "not posted"),)
                        fork.choices += (Choice(post.location, "posted"),)
                        following += [skipped] if self._kept(skipped) else []
                        if not self._kept(fork):
                            continue
                    fork.posts += 1
                    if fork.posts > self.max_posts:
                        fork.limit = f"more than {self.max_posts} events posted while processing one event"
                    fork.queue.append((post.event, "posted", post))
                    following.append(fork)
                forks = following
            done += forks
        return done

    def _fork(self, run: _Run) -> _Run:
        """A copy of ``run`` to go another way, counted against the step's bound."""
        self._spare -= 1
        return run.copy()

    def _kept(self, run: _Run) -> bool:
        return self._keep is None or self._keep(run.choices)

    # -- entering and leaving -----------------------------------------------------------

    def _arm(self, run: _Run, code: tuple[str, str, str | None]) -> None:
        """The timers that code stops stop, then those it arms start running, each
        replacing the same timer's pending expiry."""
        if not self._timed:
            return
        stopped = self._stopping.get(code)
        if stopped and run.timers:
            run.timers = {i for i in run.timers if self.timers[i].timer not in stopped}
        for index in self._arming.get(code, ()):
            same = self.timers[index].timer
            run.timers = {i for i in run.timers if self.timers[i].timer != same}
            run.timers.add(index)

    def _run_action(self, run: _Run, action: str | None) -> None:
        if action is not None:
            run.made += self._posts.get(("function", action), [])
            self._arm(run, ("function", action, None))

    def _transit(self, run: _Run, source: str, transit: Transit) -> None:
        """transit<>: exit below the innermost common context, the action, then enter."""
        target = transit.target
        if target not in self.states:
            name = self.model.name(target)
            run.limit = f"a transition of '{self.states[source].name}' leaves the machine for '{name}'"
            return
        exiting, path = self._route(source, target)
        self._exit_tree(run, exiting)
        self._run_action(run, transit.action)
        self._enter_path(run, path, transit.history)

    def _route(self, source: str, target: str) -> tuple[str, list[str]]:
        """(the state a transition from ``source`` to ``target`` exits, the states it
        enters down to the target, outermost first)."""
        known = self._routes.get((source, target))
        if known is None:
            source_outers = self.machine.ancestors(source) + [None]
            target_chain = [target, *self.machine.ancestors(target), None]
            common = next(c for c in source_outers if c in target_chain[1:])
            exiting = ([source] + source_outers)[source_outers.index(common)]
            assert exiting is not None  # the source or an outer state of it, never the machine
            path = [usr for usr in reversed(target_chain[: target_chain.index(common)]) if usr is not None]
            known = self._routes[(source, target)] = (exiting, path)
        return known

    def _terminate(self, run: _Run, usr: str) -> None:
        """terminate(): the state and its inner states, then each outer state that is
        left without an active inner state."""
        self._exit_tree(run, usr)
        outer = self.outer(usr)
        while outer is not None and not self._active_below(run, outer):
            self._exit_one(run, outer)
            outer = self.outer(outer)

    def _exit_tree(self, run: _Run, usr: str) -> None:
        """A state and its active inner states, innermost first, the last region first
        (node_state::remove_from_state_list); an innermost state's place in the list
        is taken by the last one (leaf_state::remove_from_state_list)."""
        state = self.states[usr]
        if not state.initial:
            position = run.leaves.index(usr)
            run.leaves[position] = run.leaves[-1]
            run.leaves.pop()
        else:
            active = self._active_below(run, usr)
            for region in reversed(range(len(state.initial))):
                for inner in self._inner.get(usr, ()):
                    if self.states[inner].region == region and inner in active:
                        self._exit_tree(run, inner)
        self._exit_one(run, usr)

    def _active_below(self, run: _Run, usr: str) -> set[str]:
        """The active states directly inside ``usr``."""
        found = set()
        for leaf in run.leaves:
            inner: str | None = leaf
            while inner is not None and self.states[inner].parent != usr:
                inner = self.outer(inner)
            if inner is not None:
                found.add(inner)
        return found

    def _exit_one(self, run: _Run, usr: str) -> None:
        """exit(), the histories it stores, then the destructor, which posts the
        deferred events again when the state deferred one (~simple_state)."""
        run.exited.append(usr)
        run.made += self._posts.get(("exit", usr, None), [])
        self._arm(run, ("exit", usr, None))
        if run.timers:
            run.timers = {i for i in run.timers if not (self.timers[i].state == usr and self.timers[i].ends_with_state)}
        shallow, deep = self._stores(usr)
        if shallow is not None:
            _store(run.shallow, *shallow, usr)
        for outer, region, path in deep:
            _store(run.deep, outer, region, path)
        if usr in run.deferring:
            run.deferring.discard(usr)
            run.queue.extendleft((event, "released", None) for event in reversed(run.deferred))
            run.deferred.clear()

    def _stores(self, usr: str) -> tuple[tuple[str, int] | None, list[tuple[str, int, tuple[str, ...]]]]:
        """What exiting ``usr`` stores: (its outer state, region) when that keeps a shallow
        history, and for an innermost state (each outer state with deep history, the
        region, the states from below it down to ``usr``)."""
        known = self._storing.get(usr)
        if known is None:
            state = self.states[usr]
            outer = self.outer(usr)
            shallow = (
                (outer, state.region)
                if outer is not None and self.states[outer].history in ("shallow", "full")
                else None
            )
            deep = []
            if not state.initial:
                path = [usr]
                while outer is not None:
                    if self.states[outer].history in ("deep", "full"):
                        deep.append((outer, self.states[path[0]].region, tuple(path)))
                    path.insert(0, outer)
                    outer = self.outer(outer)
            known = self._storing[usr] = (shallow, deep)
        return known

    def _enter(self, run: _Run, usr: str) -> None:
        """deep_construct: the state, then its regions' initial states, in order."""
        self._construct(run, usr)
        for region in range(len(self.states[usr].initial)):
            self._enter_initial(run, usr, region)

    def _construct(self, run: _Run, usr: str) -> None:
        """shallow_construct: the constructor, then the innermost state is appended to
        the list (state_machine::add)."""
        state = self.states[usr]
        if state.unresolved and run.limit is None:
            run.limit = f"state '{state.name}': {state.unresolved[0]}"
        run.made += self._posts.get(("entry", usr, None), [])
        self._arm(run, ("entry", usr, None))
        run.entered.append(usr)
        if not state.initial:
            run.leaves.append(usr)

    def _enter_initial(self, run: _Run, usr: str, region: int) -> None:
        state = self.states[usr]
        inner = state.initial[region]
        if inner not in self.states:
            if run.limit is None:
                run.limit = f"an inner initial state of '{state.name}' is not a state sclint knows"
            return
        history = state.initial_history[region] if region < len(state.initial_history) else None
        if history:
            self._restore(run, inner, history)
        else:
            self._enter(run, inner)

    def _enter_path(self, run: _Run, path: list[str], history: str | None) -> None:
        """detail::constructor: each state of ``path`` (outermost first) with the initial
        states of its other regions, the last one through its history when given."""
        first = path[0]
        if len(path) == 1:
            if history:
                self._restore(run, first, history)
            else:
                self._enter(run, first)
            return
        self._construct(run, first)
        on_path = self.states[path[1]].region
        for region in range(len(self.states[first].initial)):
            if region == on_path:
                self._enter_path(run, path[1:], history)
            else:
                self._enter_initial(run, first, region)

    def _restore(self, run: _Run, default: str, history: str) -> None:
        """construct_with_shallow_history / _deep_history: what was stored, else ``default``."""
        outer, region = self.outer(default), self.states[default].region
        histories = run.shallow if history == "shallow" else run.deep if history == "deep" else []
        stored = None if outer is None else _stored(histories, outer, region)
        if stored is None:
            self._enter(run, default)
        elif history == "shallow":
            self._enter(run, stored)
        else:
            self._enter_path(run, list(stored), None)


def _followed(machine: Machine, timer: Timer) -> bool:
    """Whether the simulator knows when the timer runs: armed in a state's constructor or
    react() (not in a handler there), delivering to this machine, its facts complete."""
    return (
        timer.state in machine.states
        and timer.context in ("entry", "react")
        and not timer.in_handler  # armed when another wait ends: sclint does not follow which
        and not timer.recovered
        and timer.unresolved is None
        and any(d.machine == machine.usr for d in timer.deliveries)
    )


def _timer_only_events(model: Model, machine: Machine, followed: list[Timer]) -> frozenset[str]:
    """The events that reach the machine only from the expiry of ``followed`` timers:
    every call that sends one is such a timer's delivery to this machine, written in the
    state's own code (a project function that sends it may be called from anywhere),
    and nothing else may send it (no timer of unknown deliveries, no hand-off to code
    sclint cannot see into)."""
    timers = [t for m in model.machines.values() for t in m.timers]
    if any(t.unresolved is not None for t in timers):
        return frozenset()
    delivering: dict[str, set[Location]] = {}
    for timer in followed:
        for delivery in timer.deliveries:
            if delivery.machine == machine.usr:
                delivering.setdefault(delivery.event, set()).add(delivery.location)
    others = {
        d.location
        for t in timers
        if all(t is not f for f in followed)
        for d in t.deliveries
        if d.machine in (machine.usr, None)
    }
    handed = {event for handoff in model.handoffs for event in handoff.events}
    only = set()
    for usr, locations in delivering.items():
        event = model.events.get(usr)
        if event is None or usr in handed or not event.posts:
            continue
        if all(p.location in locations and p.location not in others and p.context != "function" for p in event.posts):
            only.add(usr)
    return frozenset(only)


def _may_precede(post: Post, result: str, transit: Transit | None) -> bool:
    """Whether a post in a react() may run before it returns ``result`` (a post under a
    condition runs only before the returns that follow it)."""
    if post.always or not post.results:
        return True
    if result not in post.results:
        return False
    return result != "transit" or not post.transits or transit in post.transits


# -- exploration ----------------------------------------------------------------------


@dataclass(frozen=True)
class Edge:
    """One step of an exploration: from a configuration, an event, one of its outcomes."""

    source: Configuration | None  # None: initiate()
    event: str | None  # a timer's expiry: the first event it delivers
    outcome: Outcome
    timer: Timer | None = field(default=None, compare=False)  # the step is this timer's expiry


@dataclass
class Exploration:
    """The configurations a machine reaches from initiate(), breadth first."""

    simulator: Simulator
    #: Each configuration reached, with the edge that first reached it (shortest).
    first: dict[Configuration, Edge] = field(default_factory=dict)
    edges: list[Edge] = field(default_factory=list)
    #: Outcomes that stopped short (Outcome.limit), with the edge that gave them.
    stopped: list[Edge] = field(default_factory=list)
    #: The exploration's bounds that were reached, each as a sentence; empty: complete.
    bounds: list[str] = field(default_factory=list)
    found: Configuration | None = None  # the first configuration ``until`` accepted

    def reached(self) -> set[str]:
        """The states active in some configuration reached, or entered on the way to
        one (a state whose constructor posts the event that leaves it)."""
        entered = {usr for edge in self.edges for dispatch in edge.outcome.dispatches for usr in dispatch.entered}
        return entered.union(*(self.simulator.active(c) for c in self.first))

    def path(self, configuration: Configuration) -> list[Edge]:
        """The edges of a shortest way from initiate() to ``configuration``."""
        edges = []
        edge = self.first[configuration]
        while True:
            edges.append(edge)
            if edge.source is None:
                return edges[::-1]
            edge = self.first[edge.source]


def explore(
    simulator: Simulator,
    events: Iterable[str] | Callable[[Configuration], Iterable[str]] | None = None,
    until: Callable[[Configuration], bool] | None = None,
    max_configurations: int = MAX_CONFIGURATIONS,
    max_deferred: int = MAX_DEFERRED,
    start: Configuration | None = None,
    timers: bool = True,
) -> Exploration:
    """Every configuration that sequences of ``events`` and, with ``timers``, the expiry
    of the timers running reach from initiate() (or from ``start``, reached by an edge
    with no event and no dispatch), breadth first (default: ``simulator.external_events()``
    with timers, else ``simulator.events()``; a function of the configuration gives the
    events possible there).  Stops at the first configuration ``until`` accepts, when
    given."""
    if events is None:
        offered: Iterable[str] | Callable[[Configuration], Iterable[str]]
        offered = simulator.external_events() if timers else simulator.events()
    else:
        offered = events
    events_in = offered if callable(offered) else (lambda _configuration, listed=list(offered): listed)
    found = Exploration(simulator)
    queue: deque[Configuration] = deque()

    def add(edge: Edge) -> bool:
        """Records an edge; True when the exploration is over."""
        found.edges.append(edge)
        outcome = edge.outcome
        if outcome.limit is not None:
            found.stopped.append(edge)
            return False
        configuration = outcome.configuration
        if configuration in found.first:
            return False
        if len(found.first) == max_configurations:
            found.bounds.append(f"more than {max_configurations:,} configurations")
            return True
        found.first[configuration] = edge
        if until is not None and until(configuration):
            found.found = configuration
            return True
        if len(configuration.deferred) > max_deferred:
            found.bounds.append(f"a configuration with more than {max_deferred} deferred events is not explored")
        else:
            queue.append(configuration)
        return False

    starts = simulator.initiate() if start is None else [Outcome(start, ())]
    if any(add(Edge(None, None, outcome)) for outcome in starts):
        return _bounds_once(found)
    while queue:
        configuration = queue.popleft()
        for event in events_in(configuration):
            for outcome in simulator.step(configuration, event):
                if add(Edge(configuration, event, outcome)):
                    return _bounds_once(found)
        for timer in simulator.running(configuration) if timers else ():
            for outcome in simulator.expire(configuration, timer):
                if add(Edge(configuration, outcome.dispatches[0].event, outcome, timer)):
                    return _bounds_once(found)
    return _bounds_once(found)


def _bounds_once(found: Exploration) -> Exploration:
    found.bounds = list(dict.fromkeys(found.bounds))
    return found


@dataclass
class Route:
    """The shortest event sequence to a configuration that holds a state (``route()``)."""

    #: From initiate() to the first configuration that holds the ``via`` state (empty
    #: without one): its first edge is initiate()'s.
    lead: list[Edge]
    #: On from there (from initiate() without ``via``: its first edge is initiate()'s)
    #: to the first configuration that holds the state; None: none was found.
    edges: list[Edge] | None
    #: The searches' bounds that were reached and the outcomes the model could not
    #: follow (``Outcome.limit``): where they are, "none was found" is not "none exists".
    bounds: list[str]
    stopped: list[Edge]
    searched: int  # configurations visited

    @property
    def complete(self) -> bool:
        return not self.bounds and not self.stopped


def route(
    simulator: Simulator, state: str, via: str | None = None, max_configurations: int = MAX_CONFIGURATIONS
) -> Route:
    """The shortest event sequence from initiate() to a configuration where ``state`` is
    active; with ``via``, from the first configuration (the shortest way there) where
    ``via`` is."""
    lead: list[Edge] = []
    start = None
    bounds: list[str] = []
    stopped: list[Edge] = []
    searched = 0
    if via is not None:
        first = explore(simulator, until=holding(simulator, via), max_configurations=max_configurations)
        searched, bounds, stopped = len(first.first), list(first.bounds), list(first.stopped)
        if first.found is None:
            return Route([], None, bounds, stopped, searched)
        lead, start = first.path(first.found), first.found
    found = explore(simulator, until=holding(simulator, state), max_configurations=max_configurations, start=start)
    edges = found.path(found.found) if found.found is not None else None
    bounds += [bound for bound in found.bounds if bound not in bounds]
    return Route(lead, edges, bounds, stopped + found.stopped, searched + len(found.first))


RESULT_CALLS = {"discard": "discard_event()", "forward": "forward_event()", "defer": "defer_event()"}
RESULT_CALLS["terminate"] = "terminate()"


def assumed(model: Model, choices: Iterable[Choice]) -> list[str]:
    """What each choice assumed where the model cannot decide, in words."""
    said = []
    for choice in choices:
        line = f"{choice.location.file}:{choice.location.line}"
        if choice.transit is not None:
            history = f"sc::{choice.transit.history}_history< " if choice.transit.history else ""
            target = f"{history}{model.name(choice.transit.target)}{' >' if history else ''}"
            said.append(f"the react() of the reaction at {line} returns transit< {target} >()")
        elif choice.result in ("posted", "not posted"):
            said.append(f"the post at {line} is {'made' if choice.result == 'posted' else 'skipped'}")
        else:
            said.append(f"the react() of the reaction at {line} returns {RESULT_CALLS[choice.result]}")
    return said


def holding(simulator: Simulator, state: str) -> Callable[[Configuration], bool]:
    """A test of configurations: ``state`` is active in it."""
    return lambda configuration: state in simulator.active(configuration)


def without_history(configuration: Configuration) -> Configuration:
    """The configuration as if no history were stored yet."""
    return replace(configuration, shallow=(), deep=())
