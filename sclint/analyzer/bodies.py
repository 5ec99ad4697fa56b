"""Facts of function bodies: what react() may return, and the events calls send."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from clang import cindex as ci

from sclint.analyzer import libclang
from sclint.analyzer.facts import PostFact, ReactBody, Transit, TUFacts, TypeArg
from sclint.analyzer.libclang import location
from sclint.analyzer.recover import Recovery
from sclint.analyzer.statechart import HISTORY_TEMPLATES, POSTING_CALLS, RESULT_CALLS, TIMER_CALLS
from sclint.analyzer.templates import CLASS_KINDS, Names, TemplateResolver, primary, qualname, refs_in
from sclint.analyzer.timers import TimerVisitor
from sclint.model import Location

K = ci.CursorKind
T = ci.TypeKind

SENDING_CALLS = POSTING_CALLS | TIMER_CALLS
#: Callees whose definition sclint reads for what they send of their arguments.
SENDING_FUNCTION_KINDS = {K.FUNCTION_DECL, K.CXX_METHOD, K.FUNCTION_TEMPLATE}
#: What an argument of a sending call may be wrapped in around the event it carries.
PASSED_THROUGH = {
    K.UNEXPOSED_EXPR,
    K.PAREN_EXPR,
    K.CXX_FUNCTIONAL_CAST_EXPR,
    K.CSTYLE_CAST_EXPR,
    K.CXX_STATIC_CAST_EXPR,
    K.CXX_NEW_EXPR,
}
NAME_REFS = {K.TYPE_REF, K.TEMPLATE_REF, K.NAMESPACE_REF}
#: What a call inside runs only sometimes, or not when its function runs: branches,
#: loops, handlers, lambdas (and the right operand of && and ||, see runs_sometimes).
CONDITIONAL_KINDS = {
    K.IF_STMT,
    K.SWITCH_STMT,
    K.WHILE_STMT,
    K.DO_STMT,
    K.FOR_STMT,
    K.CXX_FOR_RANGE_STMT,
    K.CONDITIONAL_OPERATOR,
    K.CXX_CATCH_STMT,
    K.LAMBDA_EXPR,
    K.RETURN_STMT,
}
#: After one of these (anywhere in the body), a call may not run.
LEAVING_KINDS = {K.RETURN_STMT, K.GOTO_STMT, K.CXX_THROW_EXPR}


def names_a_sending_call(argument: ci.Cursor) -> bool:
    """Whether an argument is a pointer to a sending member function (``&S::post_event``)."""
    if argument.kind == K.UNEXPOSED_EXPR:
        argument = next(iter(argument.get_children()), argument)
    if argument.kind != K.UNARY_OPERATOR:
        return False
    return any(
        node.kind in (K.DECL_REF_EXPR, K.OVERLOADED_DECL_REF) and node.spelling in SENDING_CALLS
        for node in argument.walk_preorder()
    )


def bound_call(argument: ci.Cursor) -> str:
    """The sending call a pointer to a member names (``&Scheduler::queue_event``)."""
    for node in argument.walk_preorder():
        if node.kind in (K.DECL_REF_EXPR, K.OVERLOADED_DECL_REF) and node.spelling in SENDING_CALLS:
            return node.spelling
    return "queue_event"  # not reached: names_a_sending_call found one


def runs_sometimes(node: ci.Cursor, kind: ci.CursorKind) -> bool:
    """Whether the operands of an expression run only sometimes: ``a && b``, ``a || b``
    (clang does not say which operand is which, so both count)."""
    return kind == K.BINARY_OPERATOR and node.binary_operator in (
        ci.BinaryOperator.LAnd,
        ci.BinaryOperator.LOr,
    )


def callee_name(call: ci.Cursor) -> str:
    """The name a call is made by; for a call clang could not resolve (in a template,
    ``this->post_event( e )``), the last name written before its arguments."""
    if call.spelling:
        return call.spelling
    callee = next(iter(call.get_children()), None)
    if callee is None:
        return ""
    name, depth = "", 0
    for token in callee.get_tokens():
        if token.spelling == "<":
            depth += 1
        elif token.spelling in (">", ">>"):
            depth -= len(token.spelling)
        elif depth == 0 and token.kind == ci.TokenKind.IDENTIFIER:
            name = token.spelling
    return name


class BodyVisitor:
    def __init__(
        self,
        facts: TUFacts,
        names: Names,
        resolver: TemplateResolver,
        is_project: Callable[[ci.Cursor], bool],
        recovery: Recovery | None,
    ):
        self.facts = facts
        self.names = names
        self.resolver = resolver
        self.is_project = is_project
        self.recovery = recovery  # see ClassVisitor.recovery
        #: USR of a project function's definition -> sending_parameters() of it.
        self.sending: dict[str, tuple[dict[int, str], int]] = {}
        self.timers = TimerVisitor(callee_name, self.classes_sent, self.classes_sent_by, is_project, recovery)
        #: The function being walked, as its posts' facts say it (see site()), and
        #: whether the walk has passed something that leaves it (a return, a throw).
        self.posting = PostFact("", Location("", 0, 0))
        self.left = False
        self.function_usr = ""
        #: (parent, its children, index) from the function walked down to the node visited
        self.stack: list[tuple[ci.Cursor, list[ci.Cursor], int]] = []

    def visit_function(self, function: ci.Cursor) -> None:
        owner = function.semantic_parent
        if owner is not None and owner.kind not in CLASS_KINDS | {K.CLASS_TEMPLATE_PARTIAL_SPECIALIZATION}:
            owner = None
        if function.spelling == "react" and owner is not None:
            self.visit_react(function, owner)
        site = self.site(function, owner)
        self.posting = PostFact("", Location("", 0, 0), **site)
        self.left = False
        self.function_usr = function.get_usr()
        self.stack.clear()
        before = len(self.facts.posts)
        self.visit_calls(function, sometimes=False)
        seen = {post.location.line for post in self.facts.posts[before:]}
        scope = qualname(owner if owner is not None else function.semantic_parent)
        if self.recovery is not None:
            self.recovery.posts(function, self.posting, seen, scope)
        timers, stops, handoffs = self.timers.visit_function(function, site, scope)
        self.facts.timers += timers
        self.facts.timer_stops += stops
        self.facts.handoffs += handoffs

    def site(self, function: ci.Cursor, owner: ci.Cursor | None) -> dict:
        """What a fact says of the function it is in (see TimerFact.function, PostFact.function)."""
        if owner is None:
            return {"function": "function", "owner": None, "name": qualname(function), "react_event": None}
        role = {K.CONSTRUCTOR: "constructor", K.DESTRUCTOR: "destructor"}.get(function.kind, "method")
        react_event = self.resolver.react_event(function) if function.spelling == "react" else None
        # qualname() leaves out constructors and destructors, which are no scope
        name = qualname(function) if role == "method" else f"{qualname(owner)}::{function.spelling}"
        return {"function": role, "owner": primary(owner).get_usr(), "name": name, "react_event": react_event}

    def visit_calls(self, node: ci.Cursor, sometimes: bool) -> None:
        """Every call under ``node``, in source order, knowing whether it runs only
        sometimes when its function runs (see PostFact.always)."""
        children = libclang.children(node)
        for index, child in enumerate(children):
            kind = libclang.kind_of(child)
            self.stack.append((node, children, index))
            if kind == K.CALL_EXPR:
                self.visit_call(child, always=not (sometimes or self.left))
            inner = sometimes or kind in CONDITIONAL_KINDS or runs_sometimes(child, kind)
            if kind == K.LAMBDA_EXPR:  # its returns leave the lambda, not the function
                left, self.left = self.left, False
                self.visit_calls(child, inner)
                self.left = left
            else:
                self.visit_calls(child, inner)
            if kind in LEAVING_KINDS:
                self.left = True
            self.stack.pop()

    def visit_react(self, function: ci.Cursor, owner: ci.Cursor) -> None:
        state_usr, _ = self.names.name_of(primary(owner))
        body = ReactBody(state_usr, self.resolver.react_event(function), location(function))
        self.follow_returns(function, body, set())
        if self.recovery is not None and (body.unresolved or not body.results or body.event is None):
            self.recovery.react_body(function, body, self.names.qualname(primary(owner)))
        self.facts.react_bodies.append(body)

    def follow_returns(self, function: ci.Cursor, body: ReactBody, visited: set[str]) -> None:
        """What ``function`` may return, following helpers that return an sc::result
        (PingPong's ``return DestroyMyself();``) when their body is in a project file."""
        visited.add(function.get_usr())
        for node in function.walk_preorder():
            if node.kind == K.RETURN_STMT:
                self.follow_return(node, body, visited)

    def follow_return(self, node: ci.Cursor, body: ReactBody, visited: set[str]) -> None:
        """What one return statement of a react() (or of a helper it returns through) gives."""
        calls = [c for c in node.walk_preorder() if c.kind == K.CALL_EXPR]
        results = [c for c in calls if c.spelling in RESULT_CALLS]
        for call in results:
            result = RESULT_CALLS[call.spelling]
            body.results.add(result)
            if result == "transit":
                body.transits.append(self.transit(call))
        if results:
            return
        helper = calls[0].referenced if calls else None
        definition = helper.get_definition() if helper is not None else None
        if definition is not None and self.is_project(definition) and len(visited) < 8:
            if definition.get_usr() not in visited:
                self.follow_returns(definition, body, visited)
            return
        text = " ".join(tok.spelling for tok in node.get_tokens())[:80]
        body.unresolved = f"react() returns '{text}', which sclint cannot follow"

    def following_returns(self) -> list[ci.Cursor]:
        """The return statements that may run after the call being visited: those later
        in its block and in each enclosing block, up to one that returns for sure."""
        found: list[ci.Cursor] = []
        for parent, siblings, index in reversed(self.stack):
            kind = libclang.kind_of(parent)
            if kind == K.RETURN_STMT:  # the call is in what it returns
                return found + [parent]
            if kind == K.LAMBDA_EXPR:
                return []  # the lambda's returns are not the function's: no restriction
            if kind != K.COMPOUND_STMT:
                continue
            for sibling in siblings[index + 1 :]:
                found += [n for n in sibling.walk_preorder() if n.kind == K.RETURN_STMT]
                if libclang.kind_of(sibling) == K.RETURN_STMT:
                    return found
        return found

    def transit(self, call: ci.Cursor) -> Transit:
        target = None
        history = None
        ref = call.referenced
        if ref is not None and ref.kind != K.FUNCTION_TEMPLATE and ref.get_num_template_arguments() > 0:
            target = self.resolver.type_arg(ref.get_template_argument_type(0), {})
        else:  # dependent call in a class template: read the written template argument
            for node in call.walk_preorder():
                if node.kind in (K.TYPE_REF, K.TEMPLATE_REF) and node.referenced is not None:
                    referenced = node.referenced
                    if node.kind == K.TEMPLATE_REF and self.names.qualname(referenced) in HISTORY_TEMPLATES:
                        history = HISTORY_TEMPLATES[self.names.qualname(referenced)]
                        continue
                    usr, name = self.names.name_of(primary(referenced))
                    target = TypeArg(usr=usr, name=name)
                    break
        if target is not None and target.template in HISTORY_TEMPLATES:
            history = HISTORY_TEMPLATES[target.template]
            target = target.args[0] if target.args else None
        action = None
        arguments = list(call.get_arguments())
        if arguments:
            methods = refs_in(arguments[0], {K.CXX_METHOD})
            action = qualname(methods[0]) if methods else None
        return Transit(target.usr if target else None, history, action, location(call))

    def visit_call(self, call: ci.Cursor, always: bool) -> None:
        """Record the classes a call sends: every class handed to post_event,
        process_event, queue_event or a timer (also inside smart pointers,
        ``intrusive_ptr< E >( new E )``), and the arguments a project function hands on
        to one of those (``template< class E > void send( const E & e ) { post_event( e );
        }``).  A class handed to any other call (``transit< S >( &M::log, e )``) is not
        sent.  One fact per class and call, with the function it is in; merge.py keeps
        the events."""
        for sending_call, arguments in self.sent_arguments(call).items():
            seen: set[str] = set()
            for argument in arguments:
                self.sent_classes(argument, seen)
            if not seen:
                continue
            site = replace(self.posting, location=location(call), call=sending_call, always=always)
            if not always and site.react_event is not None:  # in a react(): which results may follow it
                follows = ReactBody("", None, site.location)
                for node in self.following_returns():
                    self.follow_return(node, follows, {self.function_usr})
                site = replace(site, results=follows.results, transits=follows.transits)
            self.facts.posts += [replace(site, event=usr) for usr in sorted(seen)]

    def classes_sent(self, argument: ci.Cursor) -> list[str]:
        """The classes one argument of a sending call carries (see sent_classes)."""
        seen: set[str] = set()
        self.sent_classes(argument, seen)
        return sorted(seen)

    def classes_sent_by(self, call: ci.Cursor) -> list[str]:
        """The classes a call sends, itself or through a project function's parameters."""
        seen: set[str] = set()
        for arguments in self.sent_arguments(call).values():
            for argument in arguments:
                self.sent_classes(argument, seen)
        return sorted(seen)

    def sent_arguments(self, call: ci.Cursor) -> dict[str, list[ci.Cursor]]:
        """The arguments of a call that it sends, by the sending call they reach."""
        arguments = list(call.get_arguments())
        name = callee_name(call)
        if name in SENDING_CALLS:
            return {name: arguments}
        bound = [a for a in arguments if names_a_sending_call(a)]
        if bound:  # boost::bind( &Scheduler::queue_event, &scheduler, handle, event )
            return {bound_call(bound[0]): [a for a in arguments if a not in bound]}
        sending, count = self.sending_parameters(call.referenced)
        sent: dict[str, list[ci.Cursor]] = {}
        for n, argument in enumerate(arguments):
            reached = sending.get(min(n, count - 1))
            if reached is not None:
                sent.setdefault(reached, []).append(argument)
        return sent

    def sending_parameters(self, callee: ci.Cursor | None) -> tuple[dict[int, str], int]:
        """(the positions of the parameters a project function sends, each with the
        sending call it reaches; its number of parameters): those its definition, as
        written, hands to a sending call or to a project function that sends them in
        turn.  A parameter pack is the last position, whatever the number of arguments
        it takes."""
        if callee is None or callee.kind not in SENDING_FUNCTION_KINDS:
            return {}, 0
        definition = (libclang.specialized_template(callee) or callee).get_definition()
        if definition is None or not self.is_project(definition):
            return {}, 0
        usr = definition.get_usr()
        if usr in self.sending:
            return self.sending[usr]
        parameters = [c.get_usr() for c in definition.get_children() if c.kind == K.PARM_DECL]
        self.sending[usr] = {}, len(parameters)  # a recursive call sends nothing more
        position = {p: n for n, p in enumerate(parameters) if p}
        sent: dict[int, str] = {}
        if position:
            for node in definition.walk_preorder():
                if node.kind == K.CALL_EXPR:
                    for sending_call, arguments in self.sent_arguments(node).items():
                        for argument in arguments:
                            for ref in argument.walk_preorder():
                                if (
                                    ref.kind == K.DECL_REF_EXPR
                                    and ref.referenced is not None
                                    and ref.referenced.get_usr() in position
                                ):
                                    sent.setdefault(position[ref.referenced.get_usr()], sending_call)
        self.sending[usr] = sent, len(parameters)
        return self.sending[usr]

    def sent_classes(self, node: ci.Cursor, seen: set[str]) -> None:
        """The classes an argument of a sending call carries: its type's, through the
        implicit conversions and casts it is wrapped in (EvX() handed to a ``const
        event_base &``) and the smart pointers built around a ``new E``; never the
        arguments of an event's own constructor (``EvX( other )`` sends EvX only)."""
        for _ in range(16):
            self.classes_in(node.type, seen)
            if node.kind == K.CALL_EXPR:
                constructor = node.referenced
                if constructor is None or constructor.kind != K.CONSTRUCTOR or self.is_project(constructor):
                    return
                inner = list(node.get_arguments())[:1]  # the pointer a smart pointer takes
            elif node.kind in PASSED_THROUGH:
                inner = [c for c in node.get_children() if c.kind not in NAME_REFS]
            else:
                return
            if len(inner) != 1:
                return
            node = inner[0]

    def classes_in(self, t: ci.Type, seen: set[str], depth: int = 0) -> None:
        """USRs of the class a type names and of its template arguments (intrusive_ptr<E>)."""
        t = t.get_canonical()
        while t.kind in (T.POINTER, T.LVALUEREFERENCE, T.RVALUEREFERENCE):
            t = t.get_pointee().get_canonical()
        if t.kind != T.RECORD:
            return
        decl = t.get_declaration()
        seen.add(primary(decl).get_usr())
        if depth < 2:
            for i in range(max(t.get_num_template_arguments(), 0)):
                self.classes_in(t.get_template_argument_type(i), seen, depth + 1)
