"""Merge the facts of all translation units by USR and build the model.

A state declared in a header that three TUs include is one state; a react() defined
out of line in one .cpp gives its transit<> targets to the state its header declares.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import replace

from sclint.analyzer import display_path
from sclint.analyzer.facts import (
    RECOVERED_USR,
    EventFact,
    HandoffFact,
    MachineFact,
    PostFact,
    ReactBody,
    ReactionFact,
    ReactionsTypedef,
    StateFact,
    TimerFact,
    TimerStopFact,
    TUFacts,
    TypeArg,
)
from sclint.analyzer.facts import Transit as TransitFact
from sclint.analyzer.instances import Instances, is_template_of_states
from sclint.model import (
    Diagnostic,
    Event,
    Failure,
    Handoff,
    Location,
    Machine,
    MisnamedReactions,
    Model,
    Post,
    Reaction,
    ReactMethod,
    State,
    Timer,
    TimerDelivery,
    TimerStop,
    Transit,
    Unplaced,
    natural_key,
)

#: The code a timer is armed or stopped in, or an event posted in, by the function's role
#: (TimerFact.function, PostFact.function).
CONTEXTS = {"constructor": "entry", "destructor": "exit"}


class Merger:
    def __init__(self, root: str | None = None):
        self.root = root or os.getcwd()
        self.names: dict[str, str] = {}
        self.machines: dict[str, MachineFact] = {}
        self.states: dict[str, StateFact] = {}
        self.events: dict[str, EventFact] = {}
        self.bodies: dict[tuple[str, str | None], list[ReactBody]] = {}
        self.posts: dict[str, dict[Location, PostFact]] = {}  # by event, then where
        #: Timer facts, each once (a header that several TUs include gives it in each).
        self.timers: dict[tuple[Location, str], TimerFact] = {}
        self.timer_stops: dict[tuple[Location, str], TimerStopFact] = {}
        self.handoffs: dict[tuple[Location, str], HandoffFact] = {}
        self.diagnostics: set[Diagnostic] = set()
        self.files: list[str] = []
        self.units: dict[str, set[str]] = {}  # machine USR -> the TUs that saw its class
        self.definitions: dict[str, Location] = {}  # USR -> where its class is defined
        self.written: dict[str, list[str]] = {}  # TUFacts.written_names of every TU
        self._bodies_by_state: dict[str, list] | None = None
        self.template_of: dict[str, str] = {}  # a state made of a class template -> the template

    def add(self, facts: TUFacts) -> None:
        self.files.append(facts.file)
        renamed = self.distinct_definitions(facts)
        if renamed:
            facts = rename_usrs(facts, renamed)
        self.names.update(facts.names)
        self.written.update(facts.written_names)
        for machine in facts.machines:
            self.machines.setdefault(machine.usr, machine)
            self.units.setdefault(machine.usr, set()).add(facts.file)
        for state in facts.states:
            self.states.setdefault(state.usr, state)
        for event in facts.events:
            self.events.setdefault(event.usr, event)
        for body in facts.react_bodies:
            same = self.bodies.setdefault((body.state, body.event), [])
            if all(b.location != body.location for b in same):
                same.append(body)
        for post in facts.posts:
            self.posts.setdefault(post.event, {}).setdefault(post.location, post)
        for timer in facts.timers:
            self.timers.setdefault((timer.location, timer.timer), timer)
        for stop in facts.timer_stops:
            self.timer_stops.setdefault((stop.location, stop.timer), stop)
        for handoff in facts.handoffs:
            self.handoffs.setdefault((handoff.location, handoff.callee), handoff)
        self.diagnostics.update(facts.diagnostics)

    def distinct_definitions(self, facts: TUFacts) -> dict[str, str]:
        """USRs this TU defines elsewhere than an earlier TU did, each with a new identity.

        One USR, two definitions: two programs of one project (the StopWatch and
        StopWatch2 examples, unit tests that each define ``struct Machine``). A class
        defined in a header that several TUs include is defined at one place: one class.
        """
        renamed = {}
        for fact in facts.classes():
            known = self.definitions.setdefault(fact.usr, fact.location)
            if known != fact.location:
                renamed[fact.usr] = f"{fact.usr}@{fact.location.file}:{fact.location.line}"
                self.definitions.setdefault(renamed[fact.usr], fact.location)
        return renamed

    # -- building the model -----------------------------------------------------------

    def display(self, path: str) -> str:
        return display_path(path, self.root)

    def loc(self, location: Location) -> Location:
        return replace(location, file=self.display(location.file))

    def machine_of(self, state: StateFact) -> str | None:
        seen = set()
        context = state.context
        while context is not None and context not in seen:
            if context in self.machines:
                return context
            seen.add(context)
            outer = self.states.get(context)
            context = outer.context if outer else None
        return None

    def declared_elsewhere(self) -> dict[str, str]:
        """Classes that a TU knew only by a name written in tokens, found declared by
        another TU: C++ name lookup of the written name from where it was written."""
        by_name = {name: usr for usr, name in self.names.items() if not usr.startswith(RECOVERED_USR)}
        found = {}
        for usr, (scope, written) in self.written.items():
            parts = scope.split("::") if scope else []
            for depth in range(len(parts), -1, -1):
                declared = by_name.get("::".join(parts[:depth] + [written]))
                if declared is not None:
                    found[usr] = declared
                    break
        return found

    def use_declared_names(self) -> None:
        renamed = self.declared_elsewhere()
        if not renamed:
            return
        bodies = [b for same in self.bodies.values() for b in same]
        facts = TUFacts(
            "",
            states=list(self.states.values()),
            react_bodies=bodies,
            posts=[p for same in self.posts.values() for p in same.values()],
            timers=list(self.timers.values()),
            timer_stops=list(self.timer_stops.values()),
        )
        facts = rename_usrs(facts, renamed)
        self.states = {s.usr: s for s in facts.states}
        self.timers = {(t.location, t.timer): t for t in facts.timers}
        self.timer_stops = {(t.location, t.timer): t for t in facts.timer_stops}
        self.bodies = {}
        for body in facts.react_bodies:
            self.bodies.setdefault((body.state, body.event), []).append(body)
        self._bodies_by_state = None
        self.posts = {}
        for post in facts.posts:
            self.posts.setdefault(post.event, {}).setdefault(post.location, post)

    def instantiate_templates(self) -> None:
        """States that are class templates whose context names their parameters (Boost's
        own tests: ``S0< M >`` of a machine ``TransitionTest< T >``, the spare state
        ``Default0< S1< M > >`` in a region of ``S1``) are, as C++ makes them, one state
        for each set of arguments that a machine, a state or a reaction gives the
        template; named with its arguments (``Default0<S1>``) but for the machine's, so
        that every instantiation of a class-template machine has these same states."""
        patterns = {usr: s for usr, s in self.states.items() if is_template_of_states(s)}
        made = Instances(self, patterns)
        for usr, machine in list(self.machines.items()):
            if machine.initial_arg is not None:
                self.machines[usr] = replace(machine, initial=made.value(machine.initial_arg, {}, usr))
        states = {usr: made.placed(s, {}) for usr, s in self.states.items() if usr not in patterns}
        made.enter_through_bodies()
        states |= {u: s for u, s in patterns.items() if u not in made.instantiated} | made.states
        bare = patterns.keys() - states.keys()
        self.states = {usr: made.settled(s, bare) for usr, s in states.items()}
        self.template_of = made.template_of
        self._bodies_by_state = None

    def unplaced(self) -> list[Unplaced]:
        found = []
        for fact in self.states.values():
            if self.machine_of(fact) is not None:
                continue
            if is_template_of_states(fact):
                written = fact.context_arg
                parameter = written.name if written is not None and written.name in fact.parameters else None
                context = f"its template parameter '{parameter}'" if parameter else "made of its template parameters"
                why = f"its context is {context}, and no machine sclint saw enters it"
            elif fact.context:
                why = "its context leads to no machine sclint saw"
            else:  # say why, when the facts do (a name no file declares, in a partial build)
                told = [u.removeprefix("context: ") for u in fact.unresolved if u.startswith("context: ")]
                why = f"its context is unknown: {told[0]}" if told else "its context is unknown"
            found.append(Unplaced(self.loc(fact.location), fact.name, why))
        return sorted(found)

    def build(self, failures: Sequence[Failure] = ()) -> Model:
        self.use_declared_names()
        self.instantiate_templates()
        model = Model(names=dict(self.names))
        for usr, fact in sorted(self.machines.items(), key=lambda item: natural_key(item[1].name)):
            model.machines[usr] = Machine(
                usr,
                fact.name,
                fact.kind,
                self.loc(fact.location),
                [fact.initial] if fact.initial else [],
                recovered=fact.recovered,
                units=sorted(self.display(f) for f in self.units.get(usr, ())),
            )
        for state in sorted(self.states.values(), key=lambda s: natural_key(s.name)):
            machine = self.machine_of(state)
            if machine is not None:
                model.machines[machine].states[state.usr] = self.state(state, machine)
        for usr, event in sorted(self.events.items(), key=lambda item: natural_key(item[1].name)):
            posts = sorted((self.post(post) for post in self.posts.get(usr, {}).values()), key=Post.sort_key)
            model.events[usr] = Event(usr, event.name, self.loc(event.location), posts)
        model.diagnostics = sorted(
            replace(d, file=self.display(d.file), instantiated_at=d.instantiated_at and self.loc(d.instantiated_at))
            for d in self.diagnostics
        )
        model.failures = sorted(replace(f, file=self.display(f.file)) for f in failures)
        model.files = sorted(self.display(f) for f in self.files)
        model.unplaced = self.unplaced()
        self.add_timers(model)
        return model

    def post(self, fact: PostFact) -> Post:
        """A post of the model: in a state's entry (its constructor), exit (its destructor
        or exit()) or react(), or in some other function, known by its name."""
        state = self.placed(fact.owner)[0]
        context = self.context(fact.function, fact.name, state)
        if context == "function" and state is not None and fact.name.rpartition("::")[2] == "exit":
            context = "exit"  # Boost calls a state's exit() as it exits it
        return Post(
            self.loc(fact.location),
            fact.event,
            fact.call,
            context,
            state=state if context != "function" else None,
            react_event=fact.react_event if context == "react" else None,
            function=fact.name,
            always=fact.always,
            recovered=fact.recovered,
            results=frozenset(fact.results) if context == "react" else frozenset(),
            transits=transits_of(fact.transits) if context == "react" else (),
        )

    # -- timers -----------------------------------------------------------------------

    def placed(self, owner: str | None) -> tuple[str | None, str | None]:
        """(the state, the machine) whose code a member of ``owner`` is: a state's, a
        machine's (no state), or neither."""
        if owner in self.machines:
            return None, owner
        fact = self.states.get(owner or "")
        machine = self.machine_of(fact) if fact is not None else None
        return (owner, machine) if machine is not None else (None, None)

    def receiving_machine(self, receiver: str) -> str | None:
        """The machine a delivery reaches: the receiver's own, or that of its state."""
        return self.placed(receiver)[1]

    def add_timers(self, model: Model) -> None:
        """Each timer in the machine of the state that arms it (armed in no state's code:
        in the machine its events reach); a timer whose machine sclint cannot tell, and
        every hand-off, in ``model.handoffs`` for ``check -v``."""
        stops: dict[str, list[tuple[str | None, TimerStop]]] = {}
        for stopping in sorted(self.timer_stops.values(), key=lambda f: f.location):
            state, machine = self.placed(stopping.owner)
            context = self.context(stopping.function, stopping.name, state)
            react_event = stopping.react_event if context == "react" else None
            stop = TimerStop(self.loc(stopping.location), stopping.call, context, state, stopping.name, react_event)
            stops.setdefault(stopping.timer, []).append((machine, stop))
        for fact in sorted(self.timers.values(), key=lambda f: f.location):
            state, machine = self.placed(fact.owner)
            deliveries = tuple(
                TimerDelivery(d.event, self.receiving_machine(d.receiver), self.loc(d.location))
                for d in fact.deliveries
                if d.event in self.events or d.event.startswith(RECOVERED_USR)  # named as written
            )
            if not deliveries and fact.unresolved is None:
                continue  # it sends no event of the project's
            if machine is None:
                machine = next((d.machine for d in deliveries if d.machine is not None), None)
            if machine not in model.machines:
                shown = f"{fact.api} '{fact.timer_name}'"
                events = tuple(d.event for d in deliveries)
                model.handoffs.append(Handoff(self.loc(fact.location), shown, "a timer of no machine", events))
                continue
            own = [stop for owner, stop in stops.get(fact.timer, []) if owner in (machine, None)]
            timer = Timer(
                timer=fact.timer,
                name=fact.timer_name,
                api=fact.api,
                location=self.loc(fact.location),
                context=self.context(fact.function, fact.name, state),
                state=state,
                react_event=fact.react_event if state is not None else None,
                function=fact.name,
                deliveries=deliveries,
                duration_ns=fact.duration_ns,
                duration=fact.duration,
                stops=tuple(own),
                checks_error=fact.checks_error,
                uses_this=fact.uses_this,
                in_handler=fact.in_handler,
                unresolved=fact.unresolved,
                recovered=fact.recovered,
            )
            timer.on_exit = self.on_exit(fact, timer)
            model.machines[machine].timers.append(timer)
        for handed in self.handoffs.values():
            events = tuple(e for e in handed.events if e in self.events)
            if events:
                model.handoffs.append(Handoff(self.loc(handed.location), handed.callee, handed.how, events))
        model.handoffs.sort()

    @staticmethod
    def context(role: str, function: str, state: str | None) -> str:
        if state is None:
            return "function"
        if role == "method" and function.rpartition("::")[2] == "react":
            return "react"
        return CONTEXTS.get(role, "function")

    @staticmethod
    def on_exit(fact: TimerFact, timer: Timer) -> str | None:
        """What becomes of the timer when its state is exited (see model.TIMER_EXITS)."""
        if timer.state is None:
            return None
        if any(stop.state == timer.state and stop.context == "exit" for stop in timer.stops):
            return "stopped"
        if fact.api == "runTimer" and all(d.receiver == fact.owner for d in fact.deliveries):
            return "wrapper"  # runTimer( timer, ms, event ): in the state's own list
        if fact.holder == fact.owner:
            return "destroyed"
        return "runs"

    def bodies_of(self, state: str) -> list[tuple[str | None, list[ReactBody]]]:
        """(event, react() bodies) of one state (of its class template, for a state made
        of one), in a stable order."""
        state = self.template_of.get(state, state)
        if self._bodies_by_state is None:  # indexed once: a scan per state was quadratic
            self._bodies_by_state = {}
            for (owner, event), bodies in sorted(self.bodies.items(), key=lambda item: str(item[0])):
                self._bodies_by_state.setdefault(owner, []).append((event, bodies))
        return self._bodies_by_state.get(state, [])

    def state(self, fact: StateFact, machine: str) -> State:
        assert fact.context is not None, "a state placed in a machine is placed through its context"
        unresolved = list(fact.unresolved)
        if None in fact.inner_initial:
            unresolved.append("an inner initial state is not a class sclint knows")
        state = State(
            usr=fact.usr,
            name=fact.name,
            machine=machine,
            parent=fact.context,
            location=self.loc(fact.location),
            region=fact.declared_region or 0,
            declared_region=fact.declared_region,
            initial=[u for u in fact.inner_initial if u is not None],
            initial_history=[
                h
                for u, h in zip(
                    fact.inner_initial, fact.inner_initial_history + [None] * len(fact.inner_initial), strict=False
                )
                if u is not None
            ],
            history=fact.history,
            base=fact.base,
            crtp_argument=(
                self.names.get(fact.most_derived, fact.most_derived)
                if fact.most_derived is not None and fact.most_derived != fact.usr
                else None
            ),
            unresolved=unresolved,
            recovered=fact.recovered,
        )
        declared_events = {d.event for d in fact.react_decls}
        for decl in fact.react_decls:
            defined = bool(self.bodies.get((self.template_of.get(fact.usr, fact.usr), decl.event)))
            state.react_methods.append(ReactMethod(decl.event, self.loc(decl.location), defined))
        for event, bodies in self.bodies_of(fact.usr):
            if event not in declared_events:  # defined, never declared in class
                state.react_methods.append(ReactMethod(event, self.loc(bodies[0].location), True))
        for typedef in fact.reactions_typedefs:
            if typedef.member != "reactions":
                state.misnamed_reactions.append(MisnamedReactions(typedef.member, self.loc(typedef.location)))
                continue
            state.has_reactions_typedef = True
            if typedef.unresolved:
                unresolved.append(typedef.unresolved)
            for index, reaction in enumerate(typedef.reactions):
                state.reactions.append(self.reaction(fact, reaction, index, unresolved))
                if reaction.event and reaction.event.startswith(RECOVERED_USR):
                    event = self.names.get(reaction.event, reaction.event)
                    unresolved.append(f"event '{event}' is declared in no file sclint could read: named as written")
        return state

    def reaction(self, fact: StateFact, reaction: ReactionFact, index: int, unresolved: list[str]) -> Reaction:
        built = Reaction(
            state=fact.usr,
            kind=reaction.kind,
            event=reaction.event or "",
            location=self.loc(reaction.location),
            index=index,
            history=reaction.history,
            action=reaction.action,
            targets=(reaction.target,) if reaction.target else (),
            recovered=reaction.recovered,
        )
        if reaction.kind != "custom":
            return built
        bodies = self.bodies.get((self.template_of.get(fact.usr, fact.usr), reaction.event), [])
        if not bodies:
            if any(d.event == reaction.event for d in fact.react_decls):
                event = self.names.get(reaction.event or "", "?")
                unresolved.append(f"react( const {event} & ) is defined in no analysed file")
            return built
        built.results = frozenset().union(*(b.results for b in bodies))
        built.recovered = built.recovered or any(b.recovered for b in bodies)
        built.targets = tuple(sorted({t.target for b in bodies for t in b.transits if t.target}))
        built.transits = transits_of([t for b in bodies for t in b.transits])
        # transit< X >( &S::action, event ): the reaction's action when every transit<>
        # of its react() has that one (a reaction holds one action: with several, or some
        # transits without, none is shown rather than one for transits that lack it)
        actions = {t.action for b in bodies for t in b.transits}
        built.action = actions.pop() if len(actions) == 1 else None
        unresolved += [b.unresolved for b in bodies if b.unresolved]
        return built


def transits_of(transits: list[TransitFact]) -> tuple[Transit, ...]:
    """The model's transit<>s of a react() (each once, sorted): those whose target is known."""
    return tuple(sorted({Transit(t.target, t.history, t.action) for t in transits if t.target}, key=Transit.sort_key))


def rename_usrs(facts: TUFacts, renamed: dict[str, str]) -> TUFacts:
    """A TU's facts with the given USRs replaced wherever they are named."""

    def new(usr):
        return renamed.get(usr, usr)

    def arg(a: TypeArg) -> TypeArg:
        return replace(a, usr=new(a.usr), args=tuple(arg(x) for x in a.args))

    def typedef(t: ReactionsTypedef) -> ReactionsTypedef:
        reactions = [
            replace(r, event=new(r.event), target=new(r.target), target_arg=r.target_arg and arg(r.target_arg))
            for r in t.reactions
        ]
        return replace(t, reactions=reactions)

    return replace(
        facts,
        machines=[
            replace(m, usr=new(m.usr), initial=new(m.initial), initial_arg=m.initial_arg and arg(m.initial_arg))
            for m in facts.machines
        ],
        states=[
            replace(
                s,
                usr=new(s.usr),
                most_derived=new(s.most_derived),
                context=new(s.context),
                inner_initial=[new(u) for u in s.inner_initial],
                context_arg=s.context_arg and arg(s.context_arg),
                inner_args=[arg(a) for a in s.inner_args],
                reactions_typedefs=[typedef(t) for t in s.reactions_typedefs],
                react_decls=[replace(d, event=new(d.event)) for d in s.react_decls],
            )
            for s in facts.states
        ],
        events=[replace(e, usr=new(e.usr)) for e in facts.events],
        react_bodies=[
            replace(
                b,
                state=new(b.state),
                event=new(b.event),
                transits=[replace(t, target=new(t.target)) for t in b.transits],
            )
            for b in facts.react_bodies
        ],
        posts=[
            replace(
                p,
                event=new(p.event),
                owner=new(p.owner),
                react_event=new(p.react_event),
                transits=[replace(t, target=new(t.target)) for t in p.transits],
            )
            for p in facts.posts
        ],
        timers=[
            replace(
                t,
                owner=t.owner and new(t.owner),
                holder=t.holder and new(t.holder),
                react_event=t.react_event and new(t.react_event),
                deliveries=[replace(d, event=new(d.event), receiver=new(d.receiver)) for d in t.deliveries],
            )
            for t in facts.timers
        ],
        timer_stops=[replace(t, owner=t.owner and new(t.owner)) for t in facts.timer_stops],
        handoffs=[replace(h, events=[new(e) for e in h.events]) for h in facts.handoffs],
        names={**facts.names, **{alias: facts.names.get(usr, usr) for usr, alias in renamed.items()}},
    )
