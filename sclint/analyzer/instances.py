"""The states C++ makes of class templates: one for each set of arguments they are given.

A state that is a class template whose context names its parameters (``template< class
M > struct S0 : sc::state< S0< M >, M, ... >``, or a spare state ``Default0< Outer >``
in a region of ``Outer``, as Boost.Statechart's own tests write them) is no state
itself: each use of it (a machine's initial state, an outer state's inner initial
state, a transition's target) with its arguments is one.  Only the arguments that are
states make its identity and its name: every instantiation of a class-template machine
is one machine, with these same states, and a template of states given other classes
(a policy, a number) is one state, as sclint names class templates elsewhere.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from sclint.analyzer.facts import ReactionsTypedef, StateFact, TypeArg
from sclint.analyzer.statechart import ORTHOGONAL_TEMPLATE

if TYPE_CHECKING:
    from sclint.analyzer.merge import Merger

#: At most this many states made of templates: a template whose uses name it with
#: ever longer arguments (``Grow< Grow< M > >``) would make states without end.
LIMIT = 1000


def is_template_of_states(fact: StateFact) -> bool:
    """Whether a state is a class template whose context depends on its parameters."""

    def mentions(arg: TypeArg) -> bool:
        return (arg.usr is None and arg.name in fact.parameters) or any(mentions(a) for a in arg.args)

    return fact.context_arg is not None and mentions(fact.context_arg)


def written(arg: TypeArg) -> str:
    """A type as it was written, for a person: ``Spare1<Outer>``."""
    name = arg.name or "?"
    return f"{name}<{', '.join(written(a) for a in arg.args)}>" if arg.args else name


class Instances:
    def __init__(self, merger: Merger, patterns: dict[str, StateFact]):
        self.merger = merger
        self.patterns = patterns
        self.states: dict[str, StateFact] = {}  # USR -> a state made of a template
        self.arguments: dict[str, list[str]] = {}  # USR -> the USRs of its arguments
        self.template_of: dict[str, str] = {}  # USR -> its template, when they differ
        self.instantiated: set[str] = set()  # the templates a state was made of

    def value(self, arg: TypeArg, env: dict[str, str], machine: str | None = None) -> str | None:
        """The USR of the class a written type names, its template parameters standing
        for the USRs ``env`` gives them, or in a class-template machine's base clause
        for the ``machine`` itself (``Off< Tag >`` of ``Switch< Tag >``: every
        instantiation of the machine is one); None when it names none sclint knows."""
        if arg.usr is None:
            if arg.args or arg.template == ORTHOGONAL_TEMPLATE:
                return None
            return env.get(arg.name, machine)
        if arg.usr not in self.patterns:
            return arg.usr
        args = [self.value(a, env, machine) for a in arg.args]
        known = [a for a in args if a is not None]
        return self.instance(arg.usr, known) if known and len(known) == len(args) else None

    def instance(self, template: str, args: list[str]) -> str | None:
        """The state ``template< args >``, made once."""
        # the states among them: a machine, a policy, a number (Boost's Performance
        # example: BitState< uint0, ... >) is no part of the state's identity
        own = [a for a in args if a in self.merger.states or a in self.states]
        usr = f"{template}<{','.join(own)}>" if own else template
        if usr in self.states:
            return usr
        if len(self.states) >= LIMIT:
            return None
        pattern = self.patterns[template]
        name = f"{pattern.name}<{', '.join(self.merger.names.get(a, a) for a in own)}>" if own else pattern.name
        self.merger.names[usr] = name
        self.instantiated.add(template)
        self.arguments[usr] = args
        if usr != template:
            self.template_of[usr] = template
        self.states[usr] = pattern  # while it is made: one of its inner states may name it
        made = replace(pattern, usr=usr, name=name, most_derived=usr)
        self.states[usr] = self.placed(made, dict(zip(pattern.parameters, args, strict=False)))
        return usr

    def placed(self, fact: StateFact, env: dict[str, str]) -> StateFact:
        """A state with the context, inner initial states and transition targets it
        writes as templates' named by USR, its parameters standing for ``env``'s."""
        changes: dict = {}
        unresolved = list(fact.unresolved)
        context = fact.context_arg
        if context is not None and context.template == ORTHOGONAL_TEMPLATE:  # Outer< M >::orthogonal< 1 >
            outer = self.value(context.args[0], env) if context.args else None
            changes.update(context=outer, declared_region=context.value)
        elif context is not None:
            changes["context"] = self.value(context, env)
        if context is not None and changes["context"] is None:
            unresolved.append(f"context: '{written(context)}' names no class sclint knows")
        if fact.inner_args:
            changes["inner_initial"] = [self.value(a, env) for a in fact.inner_args]
        changes["reactions_typedefs"] = [self.targets(t, env, unresolved) for t in fact.reactions_typedefs]
        return replace(fact, unresolved=unresolved, **changes)

    def targets(self, typedef: ReactionsTypedef, env: dict[str, str], unresolved: list[str]) -> ReactionsTypedef:
        reactions = []
        for reaction in typedef.reactions:
            target_arg = reaction.target_arg
            if target_arg is not None:
                reaction = replace(reaction, target=self.value(target_arg, env))
                if reaction.target is None:
                    unresolved.append(f"transition target '{written(target_arg)}' names no state sclint knows")
            reactions.append(reaction)
        return replace(typedef, reactions=reactions)

    def enter_through_bodies(self) -> None:
        """A template of one parameter, the machine, that only a react() enters: the
        body's ``transit< Odd< M > >()`` names the template alone, so the state is made
        for the machine of the state whose body it is."""
        pending = list(self.states)
        while pending:
            usr = pending.pop()
            machine = next((a for a in self.arguments[usr] if a in self.merger.machines), None)
            for _, bodies in self.merger.bodies_of(self.template_of.get(usr, usr)):
                for target in {t.target for b in bodies for t in b.transits}:
                    pattern = self.patterns.get(target or "")
                    if machine is None or target is None or pattern is None or target in self.instantiated:
                        continue
                    context = pattern.context_arg
                    if len(pattern.parameters) == 1 and context is not None and context.name == pattern.parameters[0]:
                        made = self.instance(target, [machine])
                        pending += [made] if made is not None else []

    def settled(self, fact: StateFact, bare: set[str]) -> StateFact:
        """A state whose context, inner initial states or transition targets name a
        template of states by the template alone (a react()'s ``transit< Spare< Outer >
        >()``, a reading from tokens): which of its states is meant sclint cannot tell,
        and says so.  ``bare``: the templates that are no state, made of none with
        the machine's arguments alone."""
        if not bare:
            return fact
        unresolved = list(fact.unresolved)
        for _, bodies in self.merger.bodies_of(self.template_of.get(fact.usr, fact.usr)):
            for body in bodies:
                named = sorted(self.merger.names.get(t.target, "?") for t in body.transits if t.target in bare)
                if named:
                    why = f"the class template '{named[0]}' alone: which of its states is unknown"
                    body.unresolved = f"react()'s transit<> names {why}"
                    body.transits = [t for t in body.transits if t.target not in bare]

        def known(usr: str | None) -> str | None:
            if usr in bare:
                name = self.merger.names.get(usr, usr)
                unresolved.append(f"the class template '{name}' is named alone: which of its states is unknown")
                return None
            return usr

        typedefs = [
            replace(t, reactions=[replace(r, target=known(r.target)) for r in t.reactions])
            for t in fact.reactions_typedefs
        ]
        inner = [known(u) for u in fact.inner_initial]
        context = known(fact.context)
        return replace(fact, context=context, inner_initial=inner, reactions_typedefs=typedefs, unresolved=unresolved)
