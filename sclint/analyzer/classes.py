"""Facts of the classes a project defines: machines, states, events, and the
reactions lists and react() declarations of states."""

from __future__ import annotations

from collections import deque
from dataclasses import replace

from clang import cindex as ci

from sclint.analyzer.facts import (
    EventFact,
    MachineFact,
    ReactDecl,
    ReactionFact,
    ReactionsTypedef,
    StateFact,
    TUFacts,
    TypeArg,
)
from sclint.analyzer.libclang import location
from sclint.analyzer.recover import Code, Recovery
from sclint.analyzer.statechart import (
    ACTION_ARITY,
    EVENT_TEMPLATE,
    HISTORY_MODE_VALUES,
    HISTORY_TEMPLATES,
    MACHINE_BASES,
    MPL_LIST_ITEM,
    NO_ACTION_CONTEXT,
    ORTHOGONAL_TEMPLATE,
    REACTION_TEMPLATES,
    SC,
    STATE_BASES,
    is_list_template,
)
from sclint.analyzer.templates import (
    CLASS_KINDS,
    TEMPLATE_PARAMETER_KINDS,
    Names,
    TemplateResolver,
    is_templated,
    primary,
    qualname,
    refs_in,
    strip_sugar,
)
from sclint.analyzer.tokens import split_template_args

K = ci.CursorKind
TYPEDEF_KINDS = {K.TYPEDEF_DECL, K.TYPE_ALIAS_DECL}


def with_templates(arg: TypeArg, named: dict[str, tuple[str, str]]) -> TypeArg:
    """A written type whose class templates known only by their names as written
    (``written_type``) are the ones ``named`` has."""
    args = tuple(with_templates(a, named) for a in arg.args)
    found = named.get(arg.name.rsplit("::", 1)[-1]) if arg.usr is None and arg.template == arg.name else None
    if found is not None:
        return replace(arg, usr=found[0], name=found[1], template=found[1], args=args, unresolved=None)
    return replace(arg, args=args) if args != arg.args else arg


class ClassVisitor:
    def __init__(self, facts: TUFacts, names: Names, resolver: TemplateResolver, recovery: Recovery | None):
        self.facts = facts
        self.names = names
        self.resolver = resolver
        #: Set in a TU with errors: what clang's types lack is read from tokens.
        self.recovery = recovery

    def visit_class(self, cls: ci.Cursor) -> None:
        found = self.resolver.statechart_base(cls, {}) or self.rejected_state_base(cls)
        if found is None:
            if self.recovery is not None:
                recovered = self.recovery.base_clause(cls)
                if isinstance(recovered, StateFact):
                    self.recovery.reactions(cls, recovered)
            return
        template, args, base = found
        if args and (args[0].unresolved or "").startswith("template parameter"):
            # A wrapper template's own pattern, whose MostDerived is its own parameter
            # (the 2013 thesis's TimedSimpleState, a project's StateMachine< MostDerived,
            # Initial > or Event< MostDerived >): a base for machines, states or events,
            # none itself; the classes deriving from it with their own name are.
            return
        usr, name = self.names.name_of(primary(cls))
        where = location(cls)
        if template == EVENT_TEMPLATE:
            self.facts.events.append(EventFact(usr, name, where))
        elif template in MACHINE_BASES:
            initial = args[1] if len(args) > 1 else TypeArg(unresolved="no initial state")
            machine = MachineFact(usr, name, where, MACHINE_BASES[template], initial.usr)
            machine.initial_arg = initial if is_templated(initial) else None
            self.facts.machines.append(machine)
        else:
            state = self.visit_state(cls, usr, name, where, STATE_BASES[template], args)
            if self.recovery is not None:
                if base is None:  # rejected_state_base() read it as far as its context
                    self.recovery.rejected_base(cls, state)
                self.recovery.reactions(cls, state)

    def rejected_state_base(self, cls: ci.Cursor):
        """A simple_state/state base clause that clang dropped, read from its tokens.

        Boost's static assertions reject some bases outright (``Outer::orthogonal<N>``
        past Outer's regions, an outer state without inner initial state); clang then
        drops the base, and the state would vanish from the model with the very
        mistake a rule should name.  The context is resolved by name among the classes
        seen so far (it must be complete, so defined above); nothing else is guessed.
        """
        if any(c.kind == K.CXX_BASE_SPECIFIER for c in cls.get_children()):
            return None
        tokens = Code(cls).spellings
        tokens = tokens[: tokens.index("{")] if "{" in tokens else tokens
        starts = [i for i, t in enumerate(tokens[:-1]) if t in ("simple_state", "state") and tokens[i + 1] == "<"]
        if ":" not in tokens or not starts:
            return None
        args = split_template_args(tokens[starts[0] + 2 :])
        if len(args) < 2:
            return None
        context = args[1]
        region = None
        if len(context) >= 5 and context[-4:-2] == ["orthogonal", "<"] and context[-2].isdigit():
            region, context = int(context[-2]), context[: -5 if context[-5] == "::" else -4]
        outer = self.lookup("".join(context).removeprefix("::"), qualname(cls))
        if outer is None:
            return None
        usr, name = self.names.name_of(primary(cls))
        context_arg = TypeArg(usr=outer, name=self.facts.names[outer])
        if region is not None:
            context_arg = TypeArg(usr=outer, name=context_arg.name, template=ORTHOGONAL_TEMPLATE, value=region)
        # the arguments after the context: read from tokens by the recovery, if any
        rest = 0 if self.recovery is not None else len(args) - 2
        unread = [TypeArg(unresolved="an argument of a base clause clang rejected")] * rest
        template = SC + ("state" if tokens[starts[0]] == "state" else "simple_state")
        return template, [TypeArg(usr=usr, name=name), context_arg, *unread], None

    def lookup(self, written: str, scope: str) -> str | None:
        """The USR of a class seen so far that ``written`` names from within ``scope``."""
        by_name = {name: usr for usr, name in self.facts.names.items()}
        parts = scope.split("::")[:-1]
        for depth in range(len(parts), -1, -1):
            candidate = "::".join(parts[:depth] + [written])
            if candidate in by_name:
                return by_name[candidate]
        return None

    def visit_state(self, cls, usr, name, where, base, args) -> StateFact:
        most_derived = args[0] if args else TypeArg(unresolved="no arguments")
        # a state templated on its machine or its outer state: made for each use, in merge.py
        named = self.templates_named(cls)
        context = with_templates(args[1], named) if len(args) > 1 else TypeArg(unresolved="no context")
        context_arg = context if is_templated(context) else None
        unresolved = [f"context: {context.unresolved}"] if context.unresolved and context_arg is None else []
        inner_initial: list[str | None] = []
        inner_initial_history: list[str | None] = []
        inner_args: list[TypeArg] = []
        if len(args) > 2:
            inner = args[2]
            members = inner.args if inner.template and is_list_template(inner.template) else (inner,)
            # sc::shallow_history< J > / sc::deep_history< N >: J and N, entered through history
            entered = [HISTORY_TEMPLATES.get(m.template or "") for m in members]
            members = [
                with_templates(m.args[0] if h and m.args else m, named) for m, h in zip(members, entered, strict=True)
            ]
            inner_initial = [m.usr for m in members]
            inner_initial_history = entered if any(entered) else []
            inner_args = members if any(is_templated(m) for m in members) else []
            unresolved += [
                f"inner initial state: {m.unresolved}" for m in members if m.unresolved and not is_templated(m)
            ]
        history = "none"
        if len(args) > 3:
            history = HISTORY_MODE_VALUES.get(args[3].value, "none")
            if args[3].value is None:
                unresolved.append("history mode")
        fact = StateFact(
            usr=usr,
            name=name,
            location=where,
            base=base,
            most_derived=most_derived.usr,
            context=context.usr,
            declared_region=context.value if context.template == ORTHOGONAL_TEMPLATE else None,
            inner_initial=inner_initial,
            inner_initial_history=inner_initial_history,
            history=history,
            unresolved=unresolved,
            parameters=[c.spelling for c in cls.get_children() if c.kind in TEMPLATE_PARAMETER_KINDS],
            context_arg=context_arg,
            inner_args=inner_args,
        )
        for member in cls.get_children():
            if member.kind in TYPEDEF_KINDS:
                typedef = self.reactions_typedef(member)
                if typedef is not None:
                    fact.reactions_typedefs.append(typedef)
            elif member.kind in (K.CXX_METHOD, K.FUNCTION_TEMPLATE) and member.spelling == "react":
                fact.react_decls.append(ReactDecl(self.resolver.react_event(member), location(member)))
        if not any(t.member == "reactions" for t in fact.reactions_typedefs):
            inherited = self.inherited_reactions(cls, {})
            if inherited is not None:
                fact.reactions_typedefs.append(inherited)
        self.facts.states.append(fact)
        return fact

    def templates_named(self, cls: ci.Cursor) -> dict[str, tuple[str, str]]:
        """(USR, qualified name) of each class template a class's base clause names, by
        its name: what a dependent type names only in its spelling (``typename Outer<
        M >::template orthogonal< 1 >``) is found among them."""
        named: dict[str, tuple[str, str]] = {}
        for base in cls.get_children():
            if base.kind == K.CXX_BASE_SPECIFIER:
                for ref in refs_in(base, {K.CLASS_TEMPLATE}):
                    named.setdefault(ref.spelling, self.names.name_of(primary(ref.referenced)))
        return named

    def inherited_reactions(self, cls: ci.Cursor, subst: dict, depth: int = 0) -> ReactionsTypedef | None:
        """The reactions typedef of a project class template the class derives from:
        Boost reads ``MostDerived::reactions``, which C++ looks up in the bases too.
        The template's parameters stand for the arguments the class gave them."""
        if depth > 8:
            return None
        for _, t, decl, nontype in self.resolver.bases(cls):
            wrapper = self.resolver.wrapper(t, decl, subst, nontype)
            if wrapper is None:
                continue
            pattern, inner = wrapper
            for member in pattern.get_children():
                if member.kind in TYPEDEF_KINDS and member.spelling == "reactions":
                    return self.reactions_typedef(member, inner)
            found = self.inherited_reactions(pattern, inner, depth + 1)
            if found is not None:
                return found
        return None

    def reactions_typedef(self, member: ci.Cursor, subst: dict | None = None) -> ReactionsTypedef | None:
        """The reactions a member typedef lists, or None when it is no reaction list;
        ``subst``: the arguments for the parameters of the class template it is in."""
        written, innermost = strip_sugar(member.underlying_typedef_type)
        source = innermost or member  # where the list is written, for actions and locations
        top = self.resolver.type_arg(written, subst or {})
        # built by Boost (mpl::copy into a front_inserter): its elements are not written
        # in source's order, and each holds its action itself
        computed = top.name == MPL_LIST_ITEM
        is_list = top.template is not None and is_list_template(top.template)
        elements = top.args if is_list else (top,)
        if not any(e.template in REACTION_TEMPLATES for e in elements):
            if member.spelling == "reactions":
                why = f"reactions is '{written.spelling}', which is no reaction list sclint can read"
                return ReactionsTypedef("reactions", location(member), [], why)
            return None
        actions = self.actions_in(source) if not computed else deque()
        element_refs = deque(
            ref
            for ref in refs_in(source, {K.CLASS_TEMPLATE})
            if not computed and self.names.qualname(ref.referenced) in REACTION_TEMPLATES
        )
        helpers = self.helper_typedefs(written, len(elements)) if is_list and not computed else [None] * len(elements)
        typedef = ReactionsTypedef(member.spelling, location(member))
        for element, helper in zip(elements, helpers, strict=False):
            ref = element_refs.popleft() if element_refs else None
            where = location(ref) if ref is not None else location(member)
            kind = REACTION_TEMPLATES.get(element.template or "")
            if kind is None:
                typedef.unresolved = f"'{element.name or '?'}' in the reactions list is not a reaction"
                continue
            event = element.args[0] if element.args else TypeArg(unresolved="no event")
            if event.unresolved:
                typedef.unresolved = f"event of a {kind}: {event.unresolved}"
            reaction = ReactionFact(kind, event.usr, where)
            if kind == "transition" and len(element.args) > 1:
                target = element.args[1]
                if target.template in HISTORY_TEMPLATES:
                    reaction.history = HISTORY_TEMPLATES[target.template]
                    target = target.args[0] if target.args else TypeArg(unresolved="history default")
                reaction.target = target.usr
                reaction.target_arg = target if is_templated(target) else None
                if target.unresolved and reaction.target_arg is None:
                    typedef.unresolved = f"transition target: {target.unresolved}"
            if len(element.args) >= ACTION_ARITY.get(kind, 99) and computed:
                context, action = element.args[ACTION_ARITY[kind] - 2 : ACTION_ARITY[kind]]
                if context.name != NO_ACTION_CONTEXT:  # Boost's default: no action
                    reaction.action = action.name or None
                    if action.unresolved:
                        typedef.unresolved = f"action of a {kind}: {action.unresolved}"
            elif len(element.args) >= ACTION_ARITY.get(kind, 99):
                # a helper's member typedef (``BackToIdle< EvStop >::reaction``) holds its own action
                own = self.actions_in(helper) if helper is not None else actions
                reaction.action, unread = own.popleft() if own else (None, None)
                if unread is not None:
                    typedef.unresolved = f"action of a {kind}: {unread}"
            typedef.reactions.append(reaction)
        return typedef

    def actions_in(self, source: ci.Cursor) -> deque[tuple[str | None, str | None]]:
        """The member functions a reactions list gives as actions, in source order, each
        as (qualified name, None), or (None, why not) for one whose class sclint cannot
        tell. In a class template clang leaves ``&S0< M >::Transit`` dependent, naming
        no method: its class template is the one written, its name the last token."""
        found: deque[tuple[str | None, str | None]] = deque()
        for node in source.walk_preorder():
            if node.kind != K.DECL_REF_EXPR:
                continue
            ref = node.referenced
            if ref is not None:
                if ref.kind == K.CXX_METHOD:
                    found.append((qualname(ref), None))
                continue
            owner = next((c.referenced for c in node.get_children() if c.kind in (K.TEMPLATE_REF, K.TYPE_REF)), None)
            tokens = [t.spelling for t in node.get_tokens()]
            if owner is not None and owner.kind in CLASS_KINDS and len(tokens) > 1 and tokens[-2] == "::":
                found.append((f"{self.names.qualname(primary(owner))}::{tokens[-1]}", None))
            else:
                found.append((None, f"'&{''.join(tokens)}' names a member of a class sclint cannot tell"))
        return found

    @staticmethod
    def helper_typedefs(written, count: int) -> list:
        """For each element of a reactions list, the member typedef of a helper class
        template it names (Contrail's ``TransitToIdle< Ev >::reaction``), else None."""
        if written.get_num_template_arguments() != count:
            return [None] * count
        found = []
        for i in range(count):
            _, typedef = strip_sugar(written.get_template_argument_type(i))
            owner = typedef.semantic_parent if typedef is not None else None
            is_member = owner is not None and owner.kind in CLASS_KINDS
            found.append(typedef if is_member else None)
        return found
