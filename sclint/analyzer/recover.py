"""Facts read from tokens where clang could not type-check the code.

A partial build (no build tree, a project header missing) leaves clang with classes
whose bases it dropped and reactions typedefs it turned into ``int`` or dropped.
In a translation unit with errors, such classes are read again from their tokens:
base clauses of machines and states, reactions lists, react() bodies.  Every name
written there is resolved by C++ name lookup among the classes the TU declares, from
the scope of the class that wrote it; a class no file declares gets a name qualified
as far as the TU shows (a namespace it opens, a macro that declared it) and a USR of
its own (``RECOVERED_USR``) that merge.py matches with the other TUs.  Every fact
made here says ``recovered``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial

from clang import cindex as ci

from sclint.analyzer import libclang
from sclint.analyzer.facts import (
    RECOVERED_USR,
    MachineFact,
    PostFact,
    ReactBody,
    ReactDecl,
    ReactionFact,
    ReactionsTypedef,
    StateFact,
    Transit,
    TUFacts,
    TypeArg,
)
from sclint.analyzer.libclang import location
from sclint.analyzer.statechart import (
    ACTION_ARITY,
    BOOST_EVENT_CLASSES,
    HISTORY_TEMPLATES,
    MACHINE_BASES,
    POSTING_CALLS,
    REACTION_TEMPLATES,
    RESULT_CALLS,
    SC,
    STATE_BASES,
    TIMER_CALLS,
)
from sclint.analyzer.templates import CLASS_KINDS, Names, is_templated, primary, qualname
from sclint.analyzer.tokens import (
    declared_by_macros,
    directive_end_offset,
    functions_named,
    is_identifier,
    member_types,
    parameter_lists,
    parameter_type,
    spelled_name,
    split_template_args,
    template_use,
    top_level,
)
from sclint.model import Location

K = ci.CursorKind


def unqualified(templates: dict[str, str]) -> dict[str, str]:
    """Boost.Statechart's names as tokens spell them after any namespace alias."""
    return {name.removeprefix(SC): meaning for name, meaning in templates.items()}


MACHINE_NAMES = unqualified(MACHINE_BASES)
STATE_NAMES = unqualified(STATE_BASES)
REACTION_NAMES = unqualified(REACTION_TEMPLATES)
HISTORY_NAMES = unqualified(HISTORY_TEMPLATES)
#: sc::has_deep_history and its siblings: a state's history mode.
HISTORY_MODE_NAMES = {"has_no_history": "none"} | {f"has_{m}_history": m for m in ("shallow", "deep", "full")}


def is_list_name(name: str) -> bool:
    return name.rstrip("0123456789") in ("list", "vector")


def class_written(tokens: list[str]) -> str:
    """The class a template argument names, without its own template arguments."""
    head = tokens[: tokens.index("<")] if "<" in tokens else tokens
    return spelled_name(head)


def history_default(tokens: list[str]) -> list[str]:
    """``sc::deep_history< S >`` -> the tokens of S."""
    use = template_use(tokens)
    return use[1][0] if use is not None and use[1] else tokens


def history_target(tokens: list[str]) -> tuple[str | None, str]:
    """A transition's target as written: (history mode, the state) for
    ``sc::deep_history< S >``, else (None, the state)."""
    target = template_use(tokens)
    if target is not None and target[0] in HISTORY_NAMES and target[1]:
        return HISTORY_NAMES[target[0]], class_written(target[1][0])
    return None, class_written(tokens)


#: The directives that open a conditional group, and those that go on to its next part.
OPENING_DIRECTIVES = ("if", "ifdef", "ifndef")
NEXT_PART_DIRECTIVES = ("elif", "elifdef", "elifndef", "else")


class Code:
    """A cursor's tokens as the compiler reads them: without comments and without
    preprocessor directive lines (with their ``\\`` continuations).  A token between an
    ``#if`` and its ``#endif`` (or ``#else``) is ``conditional``: whether the compiler
    reads it depends on macros, which a partial build may not all see."""

    def __init__(self, cursor: ci.Cursor):
        self.tokens: list[ci.Token] = []
        self.spellings: list[str] = []
        self.conditional: list[bool] = []
        raw = [(t, t.spelling) for t in cursor.get_tokens() if t.kind != ci.TokenKind.COMMENT]
        depth, text, n = 0, None, 0
        while n < len(raw):
            token, spelling = raw[n]
            if spelling == "#" and (n == 0 or raw[n - 1][0].location.line != token.location.line):
                if text is None:  # a directive: first on its line
                    text = libclang.file_text(cursor._tu, token.location)
                end = directive_end_offset(text, token.extent.start.offset)
                name = raw[n + 1][1] if n + 1 < len(raw) else ""
                if name in OPENING_DIRECTIVES:
                    depth += 1
                elif name in NEXT_PART_DIRECTIVES:
                    depth = max(depth, 1)  # of a group opened before the cursor, too
                elif name == "endif":
                    depth = max(depth - 1, 0)
                n += 1
                while n < len(raw) and raw[n][0].extent.start.offset < end:
                    n += 1
                continue
            self.tokens.append(token)
            self.spellings.append(spelling)
            self.conditional.append(depth > 0)
            n += 1

    def part(self, start: int, end: int) -> Code:
        """The tokens from ``start`` up to ``end``, as a Code of their own."""
        code = Code.__new__(Code)
        code.tokens, code.spellings = self.tokens[start:end], self.spellings[start:end]
        code.conditional = self.conditional[start:end]
        return code


@dataclass
class View:
    """A class as sclint reads it from tokens: its code, the arguments its template
    parameters stand for (as token lists), its qualified name (the scope its names are
    looked up from) and its own name, as its code spells it."""

    code: Code
    subst: dict[str, list[list[str]]]
    scope: str
    name: str


@dataclass
class Entry:
    """An entry of a reactions list: its tokens, the scope they were written in, where."""

    tokens: list[str]
    scope: str
    where: Location


def is_written_list(tokens: list[str]) -> bool:
    """Whether a member type is a reactions list as written (``mpl::list< ... >``, one
    reaction), not one computed or named."""
    use, close = template_use(tokens), closing(tokens)
    return use is not None and close == len(tokens) - 1 and (is_list_name(use[0]) or use[0] in REACTION_NAMES)


#: What, before a call in the same statement, makes it run only sometimes.
BRANCHING_TOKENS = {"if", "else", "for", "while", "do", "switch", "case", "?", "&&", "||", "[", "catch"}


def constructed(argument: list[str]) -> str | None:
    """The class an argument constructs, as written: ``X()``, ``X{}``, ``new X``,
    ``intrusive_ptr< X >( ... )``; None for anything else (a variable, a call)."""
    words = argument[1:] if argument[:1] == ["new"] else argument
    end = 0
    while end < len(words) and (is_identifier(words[end]) or words[end] == "::"):
        end += 1
    if end == 0 or words[end - 1] == "::":
        return None
    rest = words[end:]
    if rest[:1] == ["<"] and spelled_name(words[:end]).rpartition("::")[2] == "intrusive_ptr":
        inner = split_template_args(rest[1:])
        return constructed(inner[0] + ["("]) if len(inner) == 1 else None
    if argument[:1] == ["new"] or rest[:1] in (["("], ["{"]):
        return spelled_name(words[:end])
    return None


def call_arguments(tokens: list[str], open_at: int) -> list[list[str]]:
    """The comma-separated arguments of the call whose ``(`` is at ``open_at``."""
    args: list[list[str]] = []
    current: list[str] = []
    depth = 0
    for token in tokens[open_at + 1 :]:
        if token in ("(", "[", "{"):
            depth += 1
        elif token in (")", "]", "}"):
            if depth == 0:
                break
            depth -= 1
        if token == "," and depth == 0:
            args.append(current)
            current = []
        else:
            current.append(token)
    return args + [current] if current else args


def runs_always(tokens: list[str], body_at: int, call_at: int) -> bool:
    """Whether the call at ``call_at`` runs whenever the body opened at ``body_at``
    does: directly in it, no branch before it in its statement, no return before it."""
    depth, statement = 0, body_at + 1
    for n in range(body_at + 1, call_at):
        token = tokens[n]
        depth += {"{": 1, "}": -1}.get(token, 0)
        if token in ("return", "throw", "goto"):
            return False
        if token in ("{", "}", ";"):
            statement = n + 1
    return depth == 0 and not BRANCHING_TOKENS.intersection(tokens[statement:call_at])


def tokens_of(cursor: ci.Cursor) -> list[str]:
    return Code(cursor).spellings


def parameters(tokens: list[str], args: list[list[str]]) -> dict[str, list[list[str]]]:
    """A template's parameters (``template < class S , class ... T >``) bound to the
    written arguments: each to one argument, a pack to the remaining ones."""
    if tokens[:2] != ["template", "<"]:
        return {}
    bound = {}
    declared = split_template_args(tokens[2:])
    for n, param in enumerate(declared):
        names = [t for t in param if is_identifier(t) and t not in ("class", "typename")]
        if not names:
            continue
        if "..." in param:
            bound[names[0]] = args[n:]
        elif n < len(args):
            bound[names[0]] = [args[n]]
    return bound


def closing(tokens: list[str]) -> int | None:
    """The index of the ``>`` closing the first template argument list."""
    depth = 0
    for i, token in enumerate(tokens):
        if token == "<":
            depth += 1
        elif set(token) == {">"} and depth:
            depth -= len(token)
            if depth <= 0:
                return i
    return None


def substituted(args: list[list[str]], subst: dict[str, list[list[str]]]) -> list[list[str]]:
    """Arguments with a wrapper's parameters replaced (``T ...`` by all of its pack)."""
    result = []
    for arg in args:
        name = arg[0] if arg and len(arg) <= 2 and arg[1:] in ([], ["..."]) else None
        if name in subst:
            result += subst[name]
        else:
            result.append(arg)
    return result


def replaced(tokens: list[str], subst: dict[str, list[list[str]]]) -> list[str]:
    """Tokens with a template's parameters replaced by the arguments written for them
    (a pack, ``T ...``, by all of its arguments)."""
    found: list[str] = []
    for n, token in enumerate(tokens):
        if token == "..." and n and tokens[n - 1] in subst:
            continue
        args = subst.get(token)
        if args is None:
            found.append(token)
            continue
        for i, arg in enumerate(args):
            found += ([","] if i else []) + arg
    return found


def spelled(tokens: list[str]) -> str:
    """Tokens as a person writes them: ``mpl :: copy < A , B >`` -> ``mpl::copy< A, B >``."""
    return " ".join(tokens).replace(" :: ", "::").replace(":: ", "::").replace(" <", "<").replace(" ,", ",")


#: What a base specifier may say besides the class.
BASE_SPECIFIERS = ("public", "protected", "private", "virtual")


class Recovery:
    def __init__(self, facts: TUFacts, names: Names):
        self.facts = facts
        self.names = names
        self.known: dict[str, str] = {}  # qualified name -> USR of every project class seen
        self.namespaces: set[str] = set()
        self.functions: dict[tuple[str, str], list[ci.Cursor]] = {}  # (scope, name) -> definitions
        self.aliases: dict[str, str] = {}  # ``namespace sc = boost::statechart;``: "sc" -> its namespace
        self.definitions: dict[str, ci.Cursor] = {}  # qualified name -> class (template) definition
        self.codes: dict[str, Code] = {}  # USR -> the code of a class definition, read once
        #: qualified name -> (arguments as written, code) of explicit specialisations
        self.specializations: dict[str, list[tuple[list[list[str]], Code]]] = {}
        self.macro_declared: dict[str, set[str]] = {}  # scope -> names its macros declare
        self.pending: list[Callable[[], None]] = []  # run once every class is known

    # -- what the TU declares ---------------------------------------------------------

    def saw(self, cursor: ci.Cursor, kind: ci.CursorKind) -> None:
        """A namespace or class of a project file (declaration or definition)."""
        name = qualname(cursor)
        if kind in CLASS_KINDS:
            self.known.setdefault(name, cursor.get_usr())
            if not cursor.is_definition():
                return
            self.definitions.setdefault(name, cursor)
        else:
            self.namespaces.add(name)
        code = Code(cursor)
        located, tokens = code.tokens, code.spellings
        if "{" in tokens:
            self.macro_declared.setdefault(name, set()).update(declared_by_macros(tokens, tokens.index("{")))
            self.read_specializations(code, name)
            if kind not in CLASS_KINDS:
                self.read_machines_of_unknown_classes(located, tokens, name)

    def saw_function(self, definition: ci.Cursor) -> None:
        """A function defined in a project file, by its scope and name: a react() may
        return what it returns."""
        owner = definition.semantic_parent
        self.functions.setdefault((qualname(owner) if owner else "", definition.spelling), []).append(definition)

    def saw_alias(self, alias: ci.Cursor) -> None:
        """A namespace alias of a project file, as clang resolved it (the namespaces
        it names, in order); an alias of a namespace clang does not know is dropped."""
        named = [c.referenced for c in alias.get_children() if c.kind == K.NAMESPACE_REF]
        if named and named[-1] is not None:
            scope = qualname(alias.semantic_parent)
            self.aliases[f"{scope}::{alias.spelling}" if scope else alias.spelling] = qualname(named[-1])

    def dealiased(self, written: str, scope: str) -> str:
        """``written`` with a leading namespace alias replaced by its namespace, looked
        up from ``scope`` outwards.  An alias sclint never saw (declared in a missing
        header) that prefixes one of Boost.Statechart's own event classes
        (``sc::exception_thrown``) stands for boost::statechart: no project names its
        own namespace's classes so."""
        head, _, rest = written.partition("::")
        if not rest:
            return written
        parts = scope.split("::") if scope else []
        for depth in range(len(parts), -1, -1):
            inside = "::".join(parts[:depth] + [head])
            if inside in self.aliases:
                return f"{self.aliases[inside]}::{rest}"
            if inside in self.namespaces or inside in self.known:
                return written
        if SC + rest in BOOST_EVENT_CLASSES:
            return SC + rest
        return written

    def read_specializations(self, code: Code, scope: str) -> None:
        """``template<> struct H< A > { ... }`` directly in a scope's body, from tokens:
        clang drops an explicit specialisation whose arguments it does not know."""
        tokens = code.spellings
        body = top_level(tokens, tokens.index("{"))
        for n in range(len(body) - 5):
            if [t for _, t in body[n : n + 4]] != ["template", "<", ">", body[n + 3][1]]:
                continue
            if body[n + 3][1] not in ("struct", "class") or body[n + 5][1] != "<":
                continue
            start = body[n][0]
            opening = next((i for i in range(start, len(tokens)) if tokens[i] in ("{", ";")), None)
            if opening is None or tokens[opening] != "{":
                continue
            depth, end = 0, opening
            for end in range(opening, len(tokens)):
                depth += {"{": 1, "}": -1}.get(tokens[end], 0)
                if depth == 0:
                    break
            name = f"{scope}::{body[n + 4][1]}" if scope else body[n + 4][1]
            args = split_template_args(tokens[body[n + 5][0] + 1 : opening])
            self.specializations.setdefault(name, []).append((args, code.part(start, end + 1)))

    def read_machines_of_unknown_classes(self, located: list, tokens: list[str], scope: str) -> None:
        """Machines defined in a namespace as a nested class of a class clang does not
        know (``class Engine::Impl : public sc::state_machine< Engine::Impl, Idle >``,
        Engine declared in a missing header): clang drops the whole definition, and no
        cursor is left.  Read from the namespace's tokens; the states find the machine
        by its name."""
        body = top_level(tokens, tokens.index("{"))
        for n, (at, token) in enumerate(body[:-1]):
            if token not in ("class", "struct"):
                continue
            end = n + 1  # the class's name: words and ::, in a row
            while (
                end < len(body)
                and body[end][0] == at + end - n
                and (is_identifier(body[end][1]) or body[end][1] == "::")
            ):
                end += 1
            written = [t for _, t in body[n + 1 : end]]
            if "::" not in written or end >= len(body) or body[end][1] != ":":
                continue
            colon = body[end][0]
            opening = next((i for i in range(colon + 1, len(tokens)) if tokens[i] in ("{", ";")), None)
            if opening is None or tokens[opening] != "{":
                continue  # a declaration, not a definition
            qualified = f"{scope}::{spelled_name(written)}" if scope else spelled_name(written)
            found = self.base_in_clause(tokens[colon + 1 : opening], {}, qualified, 0)
            if qualified in self.known or found is None or found[0] not in MACHINE_NAMES:
                continue
            usr = RECOVERED_USR + qualified
            self.known[qualified] = usr
            self.facts.names[usr] = qualified
            self.facts.written_names[usr] = [scope, spelled_name(written)]
            self.add_machine(usr, qualified, location(located[body[n + 1][0]]), MACHINE_NAMES[found[0]], found[1])

    def lookup(self, written: str, scope: str) -> str | None:
        """The USR of the class ``written`` names from inside ``scope`` (C++ lookup:
        the scope's own members first, then each enclosing scope's)."""
        parts = scope.split("::") if scope else []
        for depth in range(len(parts), -1, -1):
            usr = self.known.get("::".join(parts[:depth] + [written]))
            if usr is not None:
                return usr
        return None

    def qualify(self, written: str, scope: str) -> str:
        """The qualified name of a class no file declares, as far as the TU shows: in
        the enclosing scope that opens its leading namespace or whose macro declared
        it, else in the innermost namespace around ``scope``."""
        parts = scope.split("::") if scope else []
        head = written.split("::")[0]
        for depth in range(len(parts), -1, -1):
            prefix = "::".join(parts[:depth])
            inside = f"{prefix}::{head}" if prefix else head
            if ("::" in written and inside in self.namespaces | set(self.known)) or (
                "::" not in written and written in self.macro_declared.get(prefix, ())
            ):
                return f"{prefix}::{written}" if prefix else written
        for depth in range(len(parts), 0, -1):
            prefix = "::".join(parts[:depth])
            if prefix in self.namespaces:
                return f"{prefix}::{written}"
        return written

    def name_posted(self, post: PostFact, written: str, scope: str) -> None:
        """A recovered post's event, once every class is known."""
        post.event = self.class_usr(written, scope)

    def class_usr(self, written: str, scope: str) -> str:
        """A class's USR, declared or not (events): see ``qualify``."""
        written = self.dealiased(written, scope)
        if written in BOOST_EVENT_CLASSES:  # as clang names it, to be one event in every TU
            usr = BOOST_EVENT_CLASSES[written]
            self.facts.names[usr] = written
            return usr
        declared = self.lookup(written, scope)
        if declared is not None:
            self.facts.names[declared] = next(n for n, u in self.known.items() if u == declared)
            return declared
        guess = self.qualify(written, scope)
        usr = RECOVERED_USR + guess
        self.facts.names[usr] = guess
        self.facts.written_names[usr] = [scope, written]
        return usr

    def state_usr(self, written: str, scope: str) -> str | None:
        """A state or machine's USR: only a class the TU declares."""
        usr = self.lookup(written, scope)
        if usr is not None:
            self.facts.names[usr] = next(n for n, u in self.known.items() if u == usr)
        return usr

    def resolve(self) -> None:
        for task in self.pending:
            task()
        self.pending.clear()

    # -- base clauses -----------------------------------------------------------------

    def base_clause(self, cls: ci.Cursor) -> MachineFact | StateFact | None:
        """A machine or a state whose base clause clang dropped, read from its tokens,
        through the project's wrapper templates (``Stage< S, P, T... > : sc::state<
        S, P, T... >``) with their parameters replaced by the arguments as written."""
        code = Code(cls)
        found = self.statechart_base(code.spellings, cls.spelling, {}, qualname(cls), 0)
        if found is None:
            return None
        template, args = found
        if template in MACHINE_NAMES:
            return self.recover_machine(cls, MACHINE_NAMES[template], args)
        state = self.recover_state(cls, STATE_NAMES[template], args)
        self.say_if_conditional(code, state)
        return state

    @staticmethod
    def say_if_conditional(code: Code, state: StateFact) -> None:
        """A base clause read from tokens that has #if lines in it is no sure reading."""
        head = code.spellings.index("{") if "{" in code.spellings else len(code.spellings)
        if any(code.conditional[:head]):
            state.unresolved.append(
                "its base clause has #if lines: which of its arguments the compiler reads depends on macros"
            )

    def statechart_base(self, code: list[str], name: str, subst: dict, scope: str, depth: int):
        """(Boost template, arguments as token lists) of the base clause of the class
        ``name`` whose code tokens are given."""
        tokens = code[: code.index("{")] if "{" in code else code
        if name not in tokens or depth > 4:
            return None
        head = tokens[tokens.index(name) + 1 :]
        if not head or head[0] != ":":
            return None
        return self.base_in_clause(head[1:], subst, scope, depth)

    def base_in_clause(self, clause: list[str], subst: dict, scope: str, depth: int):
        """(Boost template, arguments as token lists) of a base clause's tokens (those
        after its ``:``), through the project's wrapper templates."""
        for base in split_template_args(clause + [">"]):
            base = [t for t in base if t not in BASE_SPECIFIERS]
            use = template_use(base)
            if use is None:
                continue
            template, args = use[0], substituted(use[1], subst)
            if (template in MACHINE_NAMES or template in STATE_NAMES) and len(args) >= 2:
                return template, args
            wrapper = self.definition(spelled_name(base[: base.index("<")]) if "<" in base else "", scope)
            if wrapper is not None:
                code = tokens_of(wrapper)
                found = self.statechart_base(code, wrapper.spelling, parameters(code, args), scope, depth + 1)
                if found is not None:
                    return found
        return None

    def definition(self, written: str, scope: str) -> ci.Cursor | None:
        """The definition of the class ``written`` names from inside ``scope``."""
        parts = scope.split("::") if scope else []
        for depth in range(len(parts), -1, -1):
            found = self.definitions.get("::".join(parts[:depth] + [written]))
            if found is not None:
                return found
        return None

    def recover_machine(self, cls, kind, args) -> MachineFact:
        usr, name = self.names.name_of(primary(cls))
        return self.add_machine(usr, name, location(cls), kind, args)

    def add_machine(self, usr: str, name: str, where, kind: str, args: list[list[str]]) -> MachineFact:
        fact = MachineFact(usr, name, where, kind, None, recovered=True)

        def resolve():
            fact.initial = self.state_usr(class_written(args[1]), name)

        self.pending.append(resolve)
        self.facts.machines.append(fact)
        return fact

    def recover_state(self, cls, base, args) -> StateFact:
        usr, name = self.names.name_of(primary(cls))
        fact = StateFact(usr, name, location(cls), base, usr, None, None, [], "none", recovered=True)
        context = args[1]
        if len(context) >= 4 and context[-4:-2] == ["orthogonal", "<"] and context[-2].isdigit():
            fact.declared_region = int(context[-2])
            context = context[: -5 if len(context) > 4 and context[-5] == "::" else -4]

        def resolve():
            written = class_written(context)
            fact.context = self.state_usr(written, name)
            if fact.context is None:
                fact.unresolved.append(f"context: '{written}' names no class sclint knows")

        self.pending.append(resolve)
        self.inner_states(fact, args)
        self.facts.states.append(fact)
        return fact

    def rejected_base(self, cls: ci.Cursor, fact: StateFact) -> None:
        """The inner initial states and history mode of a state whose base clause clang
        rejected (its context named through a class of a missing header) and that
        classes.py read only as far as its context."""
        code = Code(cls)
        found = self.statechart_base(code.spellings, cls.spelling, {}, fact.name, 0)
        if found is not None:
            self.inner_states(fact, found[1])
            self.say_if_conditional(code, fact)
        else:
            fact.unresolved.append("inner initial state: an argument of a base clause clang rejected")

    def inner_states(self, fact: StateFact, args: list[list[str]]) -> None:
        """A state's inner initial states (resolved once every class is known) and
        history mode, from its base's written arguments after the context."""
        inner = []
        if len(args) > 2:
            use = template_use(args[2])
            inner = use[1] if use is not None and is_list_name(use[0]) else [args[2]]
        if len(args) > 3:
            use = template_use(args[3])
            fact.history = HISTORY_MODE_NAMES.get(use[0] if use else "", "none")

        def resolve():
            for member in inner:
                use = template_use(member)
                entered = HISTORY_NAMES.get(use[0]) if use is not None else None
                written = class_written(use[1][0]) if use is not None and entered and use[1] else class_written(member)
                fact.inner_initial.append(self.state_usr(written, fact.name))
                fact.inner_initial_history.append(entered)

        self.pending.append(resolve)

    # -- reactions lists and react() --------------------------------------------------

    def reactions(self, cls: ci.Cursor, fact: StateFact) -> None:
        """Reactions lists clang turned into ``int`` or dropped, read from the state's
        body, or from the base class template it inherits ``reactions`` from."""
        readable = {t.member for t in fact.reactions_typedefs if t.reactions and not t.unresolved}
        code = self.code_of(cls)
        tokens = code.spellings
        view = View(code, {}, fact.name, cls.spelling)
        own = member_types(tokens)
        for member, start, written in own:
            if member in readable:
                continue
            typedef = self.typedef_read(member, written, view, location(code.tokens[start]), fact.parameters)
            if typedef is None:
                continue
            if is_written_list(written):  # each entry where it is written
                starts = [
                    i
                    for i in range(start, start + len(written))
                    if tokens[i] in REACTION_NAMES and i + 1 < len(tokens) and tokens[i + 1] == "<"
                ]
                if len(starts) == len(typedef.reactions):
                    for reaction, at in zip(typedef.reactions, starts, strict=True):
                        reaction.location = location(code.tokens[at])
            first = start - 1 if tokens[start - 1] == "typedef" else start - 3  # typedef T x; / using x = T;
            if any(code.conditional[first : start + len(written) + 2]):
                typedef.unresolved = (
                    f"{member} is written with #if lines: which reactions the compiler reads depends on macros"
                )
            fact.reactions_typedefs = [t for t in fact.reactions_typedefs if t.member != member] + [typedef]
        if "reactions" not in readable and all(member != "reactions" for member, _, _ in own):
            inherited = self.base_member(view, "reactions", 0)
            if inherited is not None:
                written, owner, where = inherited
                typedef = self.typedef_read("reactions", written, owner, where or fact.location, fact.parameters)
                if typedef is not None:
                    fact.reactions_typedefs = [t for t in fact.reactions_typedefs if t.member != "reactions"]
                    fact.reactions_typedefs.append(typedef)
        for params in parameter_lists(tokens, "react"):
            event = spelled_name(parameter_type(params))
            if any(d.event is None for d in fact.react_decls) and event:
                decl = next(d for d in fact.react_decls if d.event is None)
                fact.react_decls.remove(decl)
                self.pending.append(partial(self.declare_react, fact, event, decl.location))

    def declare_react(self, fact: StateFact, event: str, where: Location) -> None:
        """A react() whose event clang did not resolve, as its tokens name it (once every class is known)."""
        fact.react_decls.append(ReactDecl(self.class_usr(event, fact.name), where))

    def typedef_read(
        self, member: str, written: list[str], view: View, where, parameters: list[str]
    ) -> ReactionsTypedef | None:
        """The reactions a member type lists, read from tokens; None when it lists none
        (another member type), but ``reactions`` itself is always one: when sclint
        cannot read it, it says so.  ``parameters``: the state's template parameters."""
        entries = self.entries(written, view, where, 0)
        uses = [(template_use(e.tokens), e) for e in entries or []]
        if not any(use is not None and use[0] in REACTION_NAMES for use, _ in uses):
            if member != "reactions":
                return None
            why = f"reactions is '{spelled(written)}', which is no reaction list sclint can read"
            return ReactionsTypedef(member, where, [], why)
        typedef = ReactionsTypedef(member, where)
        for use, entry in uses:
            self.reaction(typedef, use, entry.where, entry.scope, parameters)
        return typedef

    def reaction(self, typedef: ReactionsTypedef, element, where, scope: str, parameters: list[str]) -> None:
        if element is None or element[0] not in REACTION_NAMES:
            typedef.unresolved = "an element of the reactions list is not a reaction sclint can read"
            return
        kind, args = REACTION_NAMES[element[0]], element[1]
        reaction = ReactionFact(kind, None, where, recovered=True)
        typedef.reactions.append(reaction)

        def resolve():
            if args:
                reaction.event = self.class_usr(class_written(args[0]), scope)
            if kind == "transition" and len(args) > 1:
                reaction.history, written = history_target(args[1])
                reaction.target = self.state_usr(written, scope)
                target = history_default(args[1]) if reaction.history else args[1]
                arg = self.written_arg(target, scope, parameters)
                reaction.target_arg = arg if arg is not None and is_templated(arg) else None
                if reaction.target is None and reaction.target_arg is None:
                    typedef.unresolved = f"transition target '{written}' names no state sclint knows"
            if len(args) >= ACTION_ARITY.get(kind, 99):
                reaction.action = self.action(args[-1], scope)

        self.pending.append(resolve)

    def written_arg(self, tokens: list[str], scope: str, parameters: list[str]) -> TypeArg | None:
        """A type as written (``Spare< Outer< M > >``, ``M``) as a TypeArg: a template
        parameter of the state, or a class sclint knows with its arguments; None: neither."""
        words = [t for t in tokens if t not in ("typename", "template", "struct", "class")]
        if len(words) == 1 and words[0] in parameters:
            return TypeArg(name=words[0], unresolved=f"template parameter '{words[0]}'")
        use = template_use(words)
        usr = self.state_usr(class_written(words), scope) if use is not None else None
        if use is None or usr is None:
            return None
        args = [self.written_arg(a, scope, parameters) for a in use[1]]
        read = [a for a in args if a is not None]
        if len(read) < len(args):
            return None
        name = self.facts.names[usr]
        return TypeArg(usr=usr, name=name, template=name if read else None, args=tuple(read))

    def entries(self, written: list[str], view: View, where, depth: int) -> list[Entry] | None:
        """The entries of the reactions list a member type names, in the order Boost
        sees them: an ``mpl::list`` (or vector) of them, one reaction, the name of
        another member type (the class's own, a base's, ``Base::common`` or a helper's
        ``BackToIdle< EvStop >::reaction``), or ``mpl::copy< A, mpl::front_inserter< B >
        >::type``, A's entries last first in front of B's (``back_inserter``: after
        them).  None: something else, which sclint cannot read."""
        written = [t for t in replaced(written, view.subst) if t not in ("typename", "template")]
        use = template_use(written)
        if use is None or depth > 8:
            return None
        name, args = use
        close = closing(written)
        after = written[close + 1 :] if close is not None else []
        if close is None:  # a name, maybe qualified: a member type
            *owner, member = spelled_name(written).split("::")
            found = self.member_of(view, owner, member, depth)
        elif after[:1] == ["::"] and len(after) == 2 and name != "copy":  # Helper< A >::member
            helper = self.class_view(written[: close + 1], view.scope)
            found = self.member(helper, after[1], depth) if helper is not None else None
        elif after:
            return self.copied(name, args, after, view, where, depth)
        elif is_list_name(name):
            return [self.entry(arg, view, where, depth) for arg in args]
        else:
            return [Entry(written, view.scope, where)]
        if found is None:
            return None
        member_written, owner_view, member_where = found
        return self.entries(member_written, owner_view, member_where or where, depth + 1)

    def entry(self, written: list[str], view: View, where, depth: int) -> Entry:
        """An element of a list: a reaction, or a member type naming one (a helper's
        ``BackToIdle< EvStop >::reaction``); as written when it is neither."""
        use = template_use(written)
        if use is None or use[0] not in REACTION_NAMES:
            found = self.entries(written, view, where, depth + 1)
            if found is not None and len(found) == 1:
                return Entry(found[0].tokens, found[0].scope, where)  # where the list names it
        return Entry(written, view.scope, where)

    def copied(self, name: str, args: list[list[str]], after: list[str], view: View, where, depth: int):
        """``mpl::copy< A, mpl::front_inserter< B > >::type``: what Boost's copy puts in B."""
        inserter = template_use(args[1]) if len(args) == 2 else None
        if name != "copy" or after != ["::", "type"] or inserter is None or len(inserter[1]) != 1:
            return None
        if inserter[0] not in ("front_inserter", "back_inserter"):
            return None
        own = self.entries(args[0], view, where, depth + 1)
        into = self.entries(inserter[1][0], view, where, depth + 1)
        if own is None or into is None:
            return None
        return own[::-1] + into if inserter[0] == "front_inserter" else into + own

    def member_of(self, view: View, owner: list[str], member: str, depth: int):
        """(type tokens, view of its class, where) of ``Owner::member`` or ``member``
        seen from inside ``view``: Owner a member type naming a class, or a class."""
        if not owner:
            return self.member(view, member, depth)
        named = self.member(view, owner[0], depth) if len(owner) == 1 else None
        if named is not None:
            owner_view = self.class_view(named[0], named[1].scope)
        else:
            owner_view = self.class_view("::".join(owner).split(), view.scope)
        return self.member(owner_view, member, depth) if owner_view is not None else None

    def member(self, view: View, name: str, depth: int):
        """(type tokens, view of its class, where) of the member type ``name`` of a
        class or of its bases, as C++ looks it up."""
        for member, start, written in member_types(view.code.spellings):
            if member == name:
                where = location(view.code.tokens[start]) if view.code.tokens else None
                return written, view, where
        return self.base_member(view, name, depth)

    def base_member(self, view: View, name: str, depth: int):
        """The member type ``name`` of one of a class's project bases, the first first."""
        if depth > 8:
            return None
        tokens = view.code.spellings
        head = tokens[: tokens.index("{")] if "{" in tokens else tokens
        if view.name not in head:
            return None
        clause = head[head.index(view.name) + 1 :]
        if clause[:1] != [":"]:
            return None
        for base in split_template_args(replaced(clause[1:], view.subst) + [">"]):
            base_view = self.class_view([t for t in base if t not in BASE_SPECIFIERS], view.scope)
            found = self.member(base_view, name, depth + 1) if base_view is not None else None
            if found is not None:
                return found
        return None

    def class_view(self, written: list[str], scope: str) -> View | None:
        """A project class (``Common``) or class template (``Stage< A, B >``, its
        explicit specialisation for these arguments if there is one), as its tokens
        show it, its parameters bound to the arguments written."""
        written = [t for t in written if t not in ("typename", "template", "struct", "class")]
        head = written[: written.index("<")] if "<" in written else written
        args = split_template_args(written[len(head) + 1 :]) if "<" in written else []
        definition = self.definition(spelled_name(head), scope)
        if definition is None:
            return None
        name = qualname(definition)
        given = [class_written(a) for a in args]
        for written_args, tokens in self.specializations.get(name, []):
            if args and [class_written(a) for a in written_args] == given:
                return View(tokens, {}, name, definition.spelling)
        code = self.code_of(definition)
        return View(code, parameters(code.spellings, args), name, definition.spelling)

    def code_of(self, cursor: ci.Cursor) -> Code:
        usr = cursor.get_usr()
        if usr not in self.codes:
            self.codes[usr] = Code(cursor)
        return self.codes[usr]

    def action(self, tokens: list[str], scope: str) -> str | None:
        """``& Class :: member`` -> the member's qualified name, its class looked up; its
        template arguments (``& S0< M > :: Transit``, in a class template) left out."""
        outside, depth = [], 0
        for token in tokens:
            if token == "<":
                depth += 1
            elif token in (">", ">>"):
                depth = max(0, depth - len(token))
            elif depth == 0 and token != "&":
                outside.append(token)
        written = spelled_name(outside)
        owner, _, member = written.rpartition("::")
        if not owner or not is_identifier(member):
            return None
        usr = self.lookup(owner, scope)
        known = next((n for n, u in self.known.items() if u == usr), owner)
        return f"{known}::{member}"

    def react_body(self, function: ci.Cursor, body: ReactBody, scope: str) -> None:
        """A react() body clang could not type-check (its results) or whose event it
        does not know, read from its tokens."""
        code = Code(function)
        found = functions_named(code.spellings, "react")
        if not found:
            return
        params, statements = found[0]
        written_event = spelled_name(parameter_type(params))
        if body.event is None and written_event:
            body.recovered = True
            self.pending.append(lambda: setattr(body, "event", self.class_usr(written_event, scope)))
        if body.results and not body.unresolved:
            return  # clang read the body: only its event was unknown
        body.recovered = True
        body.unresolved = None
        if any(code.conditional):
            body.unresolved = "react() is written with #if lines: which results the compiler reads depends on macros"
        self.results(statements, body, scope, {"react"})

    def results(self, statements: list[str], body: ReactBody, scope: str, followed: set[str]) -> None:
        """What a body may return, from its tokens: Boost's result calls, and a member
        function of the state it returns the result of (``return callAndTransit( ...
        )``, whose body does ``return transit< X >()``), followed once every function
        of the TU is known."""
        for i, token in enumerate(statements[:-1]):
            result = RESULT_CALLS.get(token)
            if result is None and token == "return" and statements[i + 1 : i + 3][-1:] == ["("]:
                helper = statements[i + 1]
                if is_identifier(helper) and helper not in followed:
                    self.pending.append(partial(self.follow_helper, helper, body, scope, followed | {helper}))
                continue
            if result is None or statements[i + 1] not in ("(", "<"):
                continue
            body.results.add(result)
            if result == "transit" and statements[i + 1] == "<":
                args = split_template_args(statements[i + 2 :])
                transit = Transit(None, None, None, body.location)
                body.transits.append(transit)
                self.pending.append(partial(self.transit, transit, args, scope))

    def follow_helper(self, name: str, body: ReactBody, scope: str, followed: set[str]) -> None:
        parts = scope.split("::") if scope else []
        scopes = ("::".join(parts[:depth]) for depth in range(len(parts), -1, -1))
        definitions = next((found for outer in scopes if (found := self.functions.get((outer, name)))), [])
        for definition in definitions:
            for _, statements in functions_named(tokens_of(definition), name):
                self.results(statements, body, scope, followed)
        if not definitions and name not in RESULT_CALLS:
            body.unresolved = f"react() returns the result of '{name}( ... )', which sclint cannot follow"

    # -- posts ------------------------------------------------------------------------

    def posts(self, function: ci.Cursor, site: PostFact, seen: set[int], scope: str) -> None:
        """The sending calls of a function that clang did not type (on lines where it
        saw none), read from its tokens: each class an argument constructs is sent."""
        code = Code(function)
        located, tokens = code.tokens, code.spellings
        if "{" not in tokens:
            return
        body = tokens.index("{")
        for n in range(body + 1, len(tokens) - 1):
            if tokens[n] not in POSTING_CALLS | TIMER_CALLS or tokens[n + 1] != "(":
                continue
            where = location(located[n])
            if where.line in seen:
                continue
            always = runs_always(tokens, body, n)
            for argument in call_arguments(tokens, n + 1):
                written = constructed(argument)
                if written is None:
                    continue
                post = replace(site, location=where, call=tokens[n], always=always, recovered=True)
                self.facts.posts.append(post)
                self.pending.append(partial(self.name_posted, post, written, scope))

    def transit(self, transit: Transit, args: list[list[str]], scope: str) -> None:
        if not args:
            return
        transit.history, written = history_target(args[0])
        transit.target = self.state_usr(written, scope)
        if len(args) > 1:
            transit.action = self.action(args[1], scope)
