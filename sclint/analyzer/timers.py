"""Facts of timers: where code arms one, what it delivers and to whom, after how long,
and where it is stopped.

Boost.Statechart has no timers, so projects build them, and sclint reads three kinds:

- the 2013 thesis' ``runTimer( timer, ms, event [, machine] )`` and
  ``stopTimer( timer )`` of its TimedSimpleState/TimedState wrappers, by name (the
  wrappers' bodies are the project's, often in a file sclint is not given);
- Boost.Asio's timers (``deadline_timer``, ``steady_timer``, ``system_timer``, any
  ``basic_waitable_timer``), by their type: ``expires_after``, ``expires_from_now`` or
  ``expires_at`` gives the duration, ``async_wait`` arms it with a handler (a lambda, a
  ``bind`` of a member function, a function) whose sending calls deliver the event,
  ``cancel``/``cancel_one`` stop it;
- a project function (or function template) that does one of those with its
  arguments (``arm_timeout( timer, after, receiver, event )``): its body is summarised
  once, in terms of its parameters, and each call arms the timer it is handed.

A handler sclint cannot read (a function object, a ``std::function``) leaves the
timer's event unknown, said in the fact; a lambda or an event handed to a function
sclint cannot see into is recorded as a hand-off, which ``check -v`` names: it may be
a timer sclint does not know, and is never guessed to be one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

from clang import cindex as ci

from sclint.analyzer import libclang
from sclint.analyzer.durations import duration_ns
from sclint.analyzer.facts import Delivery, HandoffFact, TimerFact, TimerStopFact
from sclint.analyzer.libclang import location
from sclint.analyzer.recover import Recovery
from sclint.analyzer.statechart import MACHINE_BASES, POSTING_CALLS, STATE_BASES, TIMER_CALLS
from sclint.analyzer.templates import CLASS_KINDS, primary, qualname
from sclint.model import TIMER_STOP_CALLS, Location

K = ci.CursorKind
T = ci.TypeKind

RUN_TIMER, STOP_TIMER = "runTimer", "stopTimer"
EXPIRING = frozenset({"expires_after", "expires_from_now", "expires_at"})
WAITING = "async_wait"
CANCELLING = frozenset(TIMER_STOP_CALLS) - {STOP_TIMER}
ASIO_NAMESPACES = ("boost::asio::", "asio::")
#: basic_waitable_timer< Clock > by its clock, as asio's typedefs name it.
CLOCK_TIMERS = {"steady_clock": "steady_timer", "system_clock": "system_timer"}
#: The number of milliseconds runTimer takes, in nanoseconds.
MILLISECOND = 1_000_000
#: What a handler's error code is checked in: a branch's condition, a loop's.
CONDITION_KINDS = {K.IF_STMT, K.WHILE_STMT, K.DO_STMT, K.SWITCH_STMT, K.CONDITIONAL_OPERATOR}
ERROR_CODE_TYPES = ("boost::system::error_code", "std::error_code")
#: How deep sclint follows project functions from a handler or a wrapper's call.
MAX_DEPTH = 4
NAME_REFS = {K.TYPE_REF, K.TEMPLATE_REF, K.NAMESPACE_REF}
#: An event known only as written (clang gave its argument no type): see events_of.
WRITTEN = "sclint:written:"


@dataclass(frozen=True)
class Param:
    """A value a function's parameter gives: known only at each call."""

    index: int


@dataclass(frozen=True)
class TimerRef:
    """Which timer a call is on: a member, a variable, or the text written."""

    key: str  # USR of the member, variable or enumerator; else the text as written
    name: str
    holder: str | None = None  # USR of the class the member belongs to


@dataclass(frozen=True)
class Duration:
    ns: int | None
    written: str


@dataclass(frozen=True)
class Send:
    """A sending call a handler (or runTimer) makes: the classes it sends, to whom."""

    events: tuple[str, ...] | Param
    receiver: str | Param  # USR of the class whose machine receives; "" unknown
    location: Location


@dataclass
class Arm:
    """One arming call, with what may still depend on its function's parameters."""

    api: str
    timer: TimerRef | Param
    duration: Duration | Param
    sends: list[Send]
    location: Location
    checks_error: bool = False
    uses_this: bool = False
    in_handler: bool = False
    unresolved: str | None = None
    recovered: bool = False

    def depends(self) -> bool:
        values = [self.timer, self.duration, *(s.events for s in self.sends), *(s.receiver for s in self.sends)]
        return any(isinstance(value, Param) for value in values)


@dataclass
class Stop:
    call: str
    timer: TimerRef | Param
    location: Location


@dataclass
class Summary:
    """What a function arms and stops, in terms of its parameters."""

    arms: list[Arm] = field(default_factory=list)
    stops: list[Stop] = field(default_factory=list)


@dataclass(frozen=True)
class Handler:
    sends: tuple[Send, ...] = ()
    checks_error: bool = False
    uses_this: bool = False
    unresolved: str | None = None


def spelled(tokens: list[str]) -> str:
    """Tokens as code reads: ``std::chrono::milliseconds( 60 )``."""
    out = ""
    for token in tokens:
        if out and (out[-1].isalnum() or out[-1] == "_") and (token[:1].isalnum() or token[:1] == "_"):
            out += " "
        elif out.endswith(","):
            out += " "
        out += token
    return out


def tokens_of(cursor: ci.Cursor) -> list[str]:
    return [token.spelling for token in cursor.get_tokens()]


def stripped(node: ci.Cursor) -> ci.Cursor:
    """The expression under implicit conversions (a converting constructor's call
    spans exactly its argument) and parentheses."""
    for _ in range(16):
        if node.kind not in (K.UNEXPOSED_EXPR, K.PAREN_EXPR, K.CALL_EXPR):
            return node
        inner = [c for c in node.get_children() if c.kind not in NAME_REFS]
        if len(inner) != 1:
            return node
        if node.kind == K.CALL_EXPR and (node.referenced is None or node.referenced.kind != K.CONSTRUCTOR):
            return node
        if node.kind == K.CALL_EXPR and not same_extent(node, inner[0]):
            return node  # written: EvX( other ), seconds( n )
        node = inner[0]
    return node


def same_extent(a: ci.Cursor, b: ci.Cursor) -> bool:
    return (a.extent.start.offset, a.extent.end.offset) == (b.extent.start.offset, b.extent.end.offset)


def record_of(t: ci.Type) -> ci.Cursor | None:
    """The class a type names, through references and pointers."""
    t = t.get_canonical()
    while t.kind in (T.POINTER, T.LVALUEREFERENCE, T.RVALUEREFERENCE):
        t = t.get_pointee().get_canonical()
    return t.get_declaration() if t.kind == T.RECORD else None


def asio_timer_api(t: ci.Type) -> str | None:
    """ "steady_timer", "deadline_timer", ...: the asio timer a type is, or None."""
    record = record_of(t)
    if record is None:
        return None
    spelling = record.type.get_canonical().spelling
    for namespace in ASIO_NAMESPACES:
        if spelling.startswith(namespace + "basic_deadline_timer"):
            return "deadline_timer"
        if spelling.startswith(namespace + "basic_waitable_timer"):
            clock = spelling.partition("<")[2].split(",")[0].rstrip(">").strip().rpartition("::")[2]
            return CLOCK_TIMERS.get(clock, "waitable_timer")
    return None


def is_error_code(t: ci.Type) -> bool:
    record = record_of(t)
    return record is not None and qualname(record) in ERROR_CODE_TYPES


class TimerVisitor:
    """Timer facts of the functions BodyVisitor walks (see the module's doc)."""

    def __init__(
        self,
        callee_name: Callable[[ci.Cursor], str],
        sent_classes: Callable[[ci.Cursor], list[str]],
        sent_by: Callable[[ci.Cursor], list[str]],
        is_project: Callable[[ci.Cursor], bool],
        recovery: Recovery | None,
    ):
        self.callee_name = callee_name  # bodies.callee_name
        self.recovery = recovery  # in a TU with errors: names written are looked up there
        #: The classes an argument of a sending call carries (BodyVisitor.classes_sent).
        self.sent_classes = sent_classes
        #: The classes a call sends, itself or through a project function's parameters.
        self.sent_by = sent_by
        self.is_project = is_project
        self.summaries: dict[str, Summary] = {}  # by the USR of a project function's definition
        self.handlers: dict[str, Handler] = {}  # by the USR of a function a handler names

    # -- a function's timers -----------------------------------------------------------

    def visit_function(self, function: ci.Cursor, site: dict, scope: str) -> tuple[list, list, list]:
        """(TimerFacts, TimerStopFacts, HandoffFacts) of a function definition: the
        timers it arms and stops itself and those its calls arm with its own values.
        ``site``: the fields a fact takes from the function it is in; ``scope``: where
        names written in it are looked up from."""
        summary, handoffs = self.summarise(function, 0, handoffs=[])
        arms = [arm for arm in summary.arms if not arm.depends()]
        stops = [stop for stop in summary.stops if not isinstance(stop.timer, Param)]
        timers = [timer_fact(arm, site) for arm in arms]
        for timer in timers:
            self.recover_written(timer, scope)
        return timers, [stop_fact(stop, site) for stop in stops], handoffs

    def recover_written(self, timer: TimerFact, scope: str) -> None:
        """Events known only as written: looked up by the recovery once the TU's classes
        are all known (the fact says ``recovered``); without one, clang typed the code
        and the argument is no event."""
        written = [d for d in timer.deliveries if d.event.startswith(WRITTEN)]
        if not written:
            return
        if self.recovery is None:
            timer.deliveries = [d for d in timer.deliveries if d not in written]
            return
        timer.recovered = True
        recovery = self.recovery

        def resolve() -> None:
            for delivery in written:
                delivery.event = recovery.class_usr(delivery.event.removeprefix(WRITTEN), scope)

        recovery.pending.append(resolve)

    def summary_of(self, callee: ci.Cursor | None, depth: int) -> Summary | None:
        """A project function's summary, computed once; None when it has no definition
        in a project file."""
        if callee is None or callee.kind not in (K.FUNCTION_DECL, K.CXX_METHOD, K.FUNCTION_TEMPLATE):
            return None
        definition = (libclang.specialized_template(callee) or callee).get_definition()
        if definition is None or not self.is_project(definition) or depth >= MAX_DEPTH:
            return None
        usr = definition.get_usr()
        if usr not in self.summaries:
            self.summaries[usr] = Summary()  # a recursive call arms nothing more
            self.summaries[usr], _ = self.summarise(definition, depth + 1, handoffs=None)
        return self.summaries[usr]

    def summarise(self, function: ci.Cursor, depth: int, handoffs: list | None) -> tuple[Summary, list]:
        parameters = [c for c in function.get_children() if c.kind == K.PARM_DECL]
        walk = _Walk(self, {p.get_usr(): n for n, p in enumerate(parameters) if p.get_usr()}, owner_of(function), depth)
        walk.handoffs = handoffs
        walk.visit(function, in_lambda=False)
        return Summary(walk.arms, walk.stops), handoffs or []

    # -- handlers ----------------------------------------------------------------------

    def function_handler(self, function: ci.Cursor, depth: int, receiver: str) -> Handler:
        """What a function named as a handler (``bind( &M::on_timeout, ... )``) sends,
        to ``receiver`` when it posts through its own ``this``."""
        definition = (libclang.specialized_template(function) or function).get_definition()
        if definition is None or not self.is_project(definition):
            return Handler(unresolved=f"the handler '{qualname(function)}' is defined in no file sclint read")
        key = f"{definition.get_usr()}|{receiver}"
        if key not in self.handlers:
            self.handlers[key] = Handler()  # recursion sends nothing more
            walk = _Walk(self, {}, receiver, depth + 1)
            self.handlers[key] = walk.handler_body(definition, uses_this=False)
        return self.handlers[key]


def owner_of(function: ci.Cursor) -> str:
    """The USR of the class a member function belongs to (its primary template); ""."""
    parent = function.semantic_parent
    if parent is not None and parent.kind in CLASS_KINDS | {K.CLASS_TEMPLATE_PARTIAL_SPECIALIZATION}:
        return primary(parent).get_usr()
    return ""


def timer_fact(arm: Arm, site: dict) -> TimerFact:
    timer, duration = arm.timer, arm.duration
    assert isinstance(timer, TimerRef) and isinstance(duration, Duration)
    # the function's own arms: every value is its own, none a parameter's (see depends)
    deliveries = [
        Delivery(event, send.receiver, send.location)
        for send in arm.sends
        if not isinstance(send.events, Param) and not isinstance(send.receiver, Param)
        for event in send.events
    ]
    return TimerFact(
        api=arm.api,
        timer=timer.key,
        timer_name=timer.name,
        holder=timer.holder,
        location=arm.location,
        deliveries=deliveries,
        duration_ns=duration.ns,
        duration=duration.written,
        checks_error=arm.checks_error,
        uses_this=arm.uses_this,
        in_handler=arm.in_handler,
        unresolved=arm.unresolved,
        recovered=arm.recovered,
        **site,
    )


def stop_fact(stop: Stop, site: dict) -> TimerStopFact:
    assert isinstance(stop.timer, TimerRef)
    return TimerStopFact(call=stop.call, timer=stop.timer.key, location=stop.location, **site)


class _Walk:
    """One walk over a function's body, in source order."""

    def __init__(self, visitor: TimerVisitor, params: dict[str, int], owner: str, depth: int):
        self.visitor = visitor
        self.params = params  # USR of a parameter -> its position
        self.owner = owner  # the class whose `this` the code has ("" none)
        self.depth = depth
        self.arms: list[Arm] = []
        self.stops: list[Stop] = []
        self.handoffs: list | None = None  # HandoffFacts, when the walk is a definition's own
        #: The duration last given to each timer (by key, or parameter position).
        self.expiry: dict[str | int, Duration | Param] = {}
        self.declarations: dict[str, ci.Cursor] = {}  # timer variables, by USR

    def visit(self, node: ci.Cursor, in_lambda: bool) -> None:
        for child in libclang.children(node):
            kind = libclang.kind_of(child)
            if kind == K.CALL_EXPR:
                self.visit_call(child, in_lambda)
            self.visit(child, in_lambda or kind == K.LAMBDA_EXPR)

    # -- calls ---------------------------------------------------------------------------

    def visit_call(self, call: ci.Cursor, in_lambda: bool) -> None:
        name = self.visitor.callee_name(call)
        arguments = list(call.get_arguments())
        if name == RUN_TIMER and len(arguments) >= 3:
            self.run_timer(call, arguments, in_lambda)
        elif name == STOP_TIMER and arguments:
            self.stops.append(Stop(STOP_TIMER, self.thesis_timer(arguments[0]), called_at(call)))
        elif name in EXPIRING | CANCELLING | {WAITING}:
            obj = member_object(call)
            api = asio_timer_api(obj.type) if obj is not None else None
            if api is not None and obj is not None:
                self.asio_call(call, name, api, self.timer_of(obj), arguments, in_lambda)
        else:
            summary = self.visitor.summary_of(call.referenced, self.depth)
            if summary is not None and (summary.arms or summary.stops):
                self.instantiate(summary, call, arguments, in_lambda)
            elif self.handoffs is not None and name not in POSTING_CALLS | TIMER_CALLS:
                self.handoff(call, name, arguments)

    def run_timer(self, call: ci.Cursor, arguments: list[ci.Cursor], in_lambda: bool) -> None:
        events = self.events_of(arguments[2])
        receiver = self.receiver_of_value(arguments[3]) if len(arguments) > 3 else self.owner
        self.arms.append(
            Arm(
                RUN_TIMER,
                self.thesis_timer(arguments[0]),
                self.duration_of(arguments[1], MILLISECOND),
                [Send(events, receiver, called_at(call))],
                called_at(call),
                in_handler=in_lambda,
            )
        )

    def asio_call(
        self, call: ci.Cursor, name: str, api: str, timer: TimerRef | Param, arguments: list, in_lambda: bool
    ) -> None:
        key = timer.index if isinstance(timer, Param) else timer.key
        if name in EXPIRING:
            if arguments:
                self.expiry[key] = self.duration_of(arguments[-1], None)
            return
        if name in CANCELLING:
            self.stops.append(Stop(name, timer, called_at(call)))
            return
        if not arguments:
            return
        duration = self.expiry.get(key) or self.constructed_duration(timer)
        handler = self.handler_of(arguments[-1])
        if not handler.sends and handler.unresolved is None:
            return  # a handler that sends no event: a timer of no machine
        self.arms.append(
            Arm(
                api,
                timer,
                duration,
                list(handler.sends),
                called_at(call),
                checks_error=handler.checks_error,
                uses_this=handler.uses_this,
                in_handler=in_lambda,
                unresolved=handler.unresolved,
            )
        )

    def instantiate(self, summary: Summary, call: ci.Cursor, arguments: list[ci.Cursor], in_lambda: bool) -> None:
        """The timers a project function arms and stops with this call's arguments."""
        where = called_at(call)

        def value(param: Param, evaluate):
            if param.index >= len(arguments):
                return None
            return evaluate(arguments[param.index])

        for arm in summary.arms:
            if not arm.depends():
                continue  # the function's own timers are facts of its own
            timer = value(arm.timer, self.timer_of) if isinstance(arm.timer, Param) else arm.timer
            duration = arm.duration
            if isinstance(duration, Param):
                duration = value(duration, lambda a: self.duration_of(a, None)) or Duration(None, "")
            sends = []
            for send in arm.sends:
                events = value(send.events, self.events_of) if isinstance(send.events, Param) else send.events
                receiver = (
                    value(send.receiver, self.receiver_of_value) if isinstance(send.receiver, Param) else send.receiver
                )
                sends.append(
                    Send(events if events is not None else (), receiver if receiver is not None else "", send.location)
                )
            if timer is None:
                continue
            self.arms.append(
                replace(
                    arm,
                    timer=timer,
                    duration=duration,
                    sends=sends,
                    location=where,
                    in_handler=in_lambda or arm.in_handler,
                )
            )
        for stop in summary.stops:
            if isinstance(stop.timer, Param):
                timer = value(stop.timer, self.timer_of)
                if timer is not None:
                    self.stops.append(Stop(stop.call, timer, where))

    def handoff(self, call: ci.Cursor, name: str, arguments: list[ci.Cursor]) -> None:
        """An event handed to a function sclint cannot see into, or a lambda that sends
        one handed to any function it does not know as a timer: named under -v."""
        callee = call.referenced
        if callee is not None and (callee.kind == K.CONSTRUCTOR or qualname(callee).startswith("std::")):
            return  # a conversion (to std::function) or the standard library's: no timer
        definition = callee.get_definition() if callee is not None else None
        unseen = callee is not None and self.visitor.is_project(callee) and definition is None
        for argument in arguments:
            inner = stripped(argument)
            if inner.kind == K.LAMBDA_EXPR:
                handler = self.lambda_handler(inner)
                events = sorted({e for s in handler.sends if isinstance(s.events, tuple) for e in s.events})
                how = "a handler that sends"
            elif unseen and not self.visitor.sent_by(call):
                events, how = self.visitor.sent_classes(argument), "the event"
            else:
                continue
            if events and self.handoffs is not None:
                shown = qualname(callee) if callee is not None else name
                self.handoffs.append(HandoffFact(shown or name, how, events, location(argument)))

    # -- values --------------------------------------------------------------------------

    def param_of(self, node: ci.Cursor) -> Param | None:
        inner = stripped(node)
        if inner.kind == K.DECL_REF_EXPR and inner.referenced is not None:
            position = self.params.get(inner.referenced.get_usr())
            if position is not None:
                return Param(position)
        return None

    def timer_of(self, node: ci.Cursor) -> TimerRef | Param:
        """The timer an expression names: a member (``outermost_context().limit``), a
        variable, a parameter, an accessor's result; else the expression as written."""
        param = self.param_of(node)
        if param is not None:
            return param
        inner = stripped(node)
        if inner.kind == K.UNARY_OPERATOR:  # *timer_
            operands = list(inner.get_children())
            inner = stripped(operands[0]) if len(operands) == 1 else inner
        ref = inner.referenced if inner.kind in (K.MEMBER_REF_EXPR, K.DECL_REF_EXPR, K.CALL_EXPR) else None
        if ref is not None and ref.kind in (K.FIELD_DECL, K.VAR_DECL, K.CXX_METHOD):
            if ref.kind == K.VAR_DECL:
                self.declarations[ref.get_usr()] = ref
            return TimerRef(ref.get_usr(), member_name(ref), owner_of(ref) or None)
        text = spelled(tokens_of(inner))
        return TimerRef(text, text)

    def thesis_timer(self, node: ci.Cursor) -> TimerRef | Param:
        """runTimer's number: an enumerator or constant by its name, a literal as written."""
        param = self.param_of(node)
        if param is not None:
            return param
        inner = stripped(node)
        ref = inner.referenced if inner.kind == K.DECL_REF_EXPR else None
        if ref is not None and ref.kind == K.ENUM_CONSTANT_DECL:
            enum = ref.semantic_parent
            scope = (
                qualname(enum) if enum is not None and enum.spelling and "(unnamed" not in enum.type.spelling else ""
            )
            outer = qualname(enum.semantic_parent) if enum is not None and enum.semantic_parent is not None else ""
            prefix = scope if scope and "(anonymous" not in enum.spelling else outer
            return TimerRef(ref.get_usr(), f"{prefix}::{ref.spelling}" if prefix else ref.spelling)
        if ref is not None and ref.kind == K.VAR_DECL:
            return TimerRef(ref.get_usr(), member_name(ref))
        text = spelled(tokens_of(inner))
        return TimerRef(text, text)

    def duration_of(self, node: ci.Cursor, unit_ns: int | None) -> Duration | Param:
        param = self.param_of(node)
        if param is not None:
            return param
        written = tokens_of(node)
        ns = duration_ns(written, unit_ns)
        inner = stripped(node)
        if ns is None and inner.kind == K.DECL_REF_EXPR and inner.referenced is not None:
            constant = inner.referenced  # a constant's initializer: constexpr auto kLimit = 5s;
            if constant.kind == K.VAR_DECL and constant.type.is_const_qualified():
                initializer = [c for c in constant.get_children() if c.kind not in (K.TYPE_REF, K.NAMESPACE_REF)]
                if initializer:
                    ns = duration_ns(tokens_of(initializer[-1]), unit_ns)
            elif constant.kind == K.ENUM_CONSTANT_DECL and unit_ns is not None:
                ns = constant.enum_value * unit_ns
        return Duration(ns, spelled(written))

    def constructed_duration(self, timer: TimerRef | Param) -> Duration:
        """A variable's duration given at its construction: ``steady_timer t( io, limit )``."""
        declaration = self.declarations.get(timer.key) if isinstance(timer, TimerRef) else None
        for node in declaration.get_children() if declaration is not None else ():
            construct = stripped(node)  # a constructor's call: its arguments are its children
            arguments = [c for c in construct.get_children() if c.kind not in NAME_REFS]
            arguments = arguments if construct.kind == K.CALL_EXPR else []
            if len(arguments) >= 2:  # ( executor or context, duration or time [, defaulted] )
                found = self.duration_of(arguments[1], None)
                if isinstance(found, Duration):
                    return found
        return Duration(None, "")

    def events_of(self, node: ci.Cursor) -> tuple[str, ...] | Param:
        """The classes an event argument carries; when clang gave it no type (a partial
        build), the class as written (``WRITTEN`` + name), for the recovery to look up."""
        param = self.param_of(node)
        if param is not None:
            return param
        found = tuple(self.visitor.sent_classes(node))
        written = written_class(tokens_of(node)) if not found else ""
        return (WRITTEN + written,) if written else found

    def receiver_of_value(self, node: ci.Cursor) -> str | Param:
        """The class whose machine an expression is (``outermost_context()``, ``*peer``)."""
        param = self.param_of(node)
        if param is not None:
            return param
        return receiver_class(node.type) or ""

    # -- handlers --------------------------------------------------------------------------

    def handler_of(self, node: ci.Cursor) -> Handler:
        inner = stripped(node)
        if inner.kind == K.LAMBDA_EXPR:
            return self.lambda_handler(inner)
        if inner.kind == K.CALL_EXPR and self.visitor.callee_name(inner) == "bind":
            return self.bound_handler(inner)
        if inner.kind == K.DECL_REF_EXPR and inner.referenced is not None and inner.referenced.kind == K.FUNCTION_DECL:
            return self.visitor.function_handler(inner.referenced, self.depth, "")
        written = spelled(tokens_of(node))[:80]
        return Handler(unresolved=f"its handler '{written}' is not a lambda, a bind or a function sclint can read")

    def lambda_handler(self, node: ci.Cursor) -> Handler:
        words = tokens_of(node)
        captures = words[1 : words.index("]")] if "]" in words else []
        explicit_this = any(w == "this" and (n == 0 or captures[n - 1] != "*") for n, w in enumerate(captures))
        by_default = captures[:1] in (["="], ["&"]) and captures[1:2] in ([], [","])
        body = [c for c in node.get_children() if c.kind == K.COMPOUND_STMT]
        implicit = by_default and any(self.uses_this_inside(b) for b in body)
        return self.handler_body(node, uses_this=explicit_this or implicit)

    def bound_handler(self, call: ci.Cursor) -> Handler:
        """``boost::bind( &M::on_timeout, object, _1 )``: what M::on_timeout sends, to
        the object's machine when it posts through its own this."""
        arguments = list(call.get_arguments())
        if not arguments:
            return Handler(unresolved="its handler is a bind of nothing sclint can read")
        target = stripped(arguments[0])
        function = next(
            (n.referenced for n in target.walk_preorder() if n.kind == K.DECL_REF_EXPR and n.referenced is not None),
            None,
        )
        if function is None or function.kind not in (K.CXX_METHOD, K.FUNCTION_DECL, K.FUNCTION_TEMPLATE):
            return Handler(
                unresolved=f"its handler binds '{spelled(tokens_of(target))[:60]}', which sclint cannot read"
            )
        receiver = ""
        uses_this = False
        if function.kind == K.CXX_METHOD and len(arguments) > 1:
            receiver = receiver_class(arguments[1].type) or ""
            uses_this = any(n.kind == K.CXX_THIS_EXPR for n in arguments[1].walk_preorder())
        handler = self.visitor.function_handler(function, self.depth, receiver)
        return replace(handler, uses_this=uses_this or handler.uses_this)

    def handler_body(self, node: ci.Cursor, uses_this: bool) -> Handler:
        """What a handler's code sends, following the project functions it calls, and
        whether it checks its error code in a condition."""
        sends: list[Send] = []
        checks = False
        unresolved = None
        for inner in node.walk_preorder():
            kind = inner.kind
            if kind in CONDITION_KINDS or kind == K.BINARY_OPERATOR and is_logical(inner):
                condition = next(iter(inner.get_children()), None) if kind != K.BINARY_OPERATOR else inner
                checks = checks or (condition is not None and mentions_error(condition))
            if kind != K.CALL_EXPR:
                continue
            name = self.visitor.callee_name(inner)
            arguments = list(inner.get_arguments())
            if name in POSTING_CALLS and arguments:
                events = self.events_of(arguments[-1])
                sends.append(Send(events, self.posting_receiver(inner, name), location(inner)))
            elif self.visitor.sent_by(inner):
                events = tuple(self.visitor.sent_by(inner))
                if events:
                    sends.append(Send(events, "", location(inner)))
            elif inner.referenced is not None and inner.referenced.kind in (K.CXX_METHOD, K.FUNCTION_DECL):
                callee = inner.referenced
                obj = member_object(inner)
                receiver = self.owner if obj is None else receiver_class(obj.type) or ""
                followed = self.visitor.function_handler(callee, self.depth, receiver)
                if followed.sends and self.depth < MAX_DEPTH:
                    sends += followed.sends
                    checks = checks or followed.checks_error
        return Handler(tuple(sends), checks, uses_this, unresolved)

    def posting_receiver(self, call: ci.Cursor, name: str) -> str | Param:
        if name == "queue_event":
            return ""  # a processor handle: which machine is the scheduler's to know
        obj = member_object(call)
        if obj is None:
            return self.owner  # post_event( e ) through this
        param = self.param_of(obj)
        if param is not None:
            return param
        return receiver_class(obj.type) or ""

    def uses_this_inside(self, node: ci.Cursor) -> bool:
        for inner in node.walk_preorder():
            if inner.kind == K.CXX_THIS_EXPR:
                return True
            if inner.kind == K.MEMBER_REF_EXPR and not list(inner.get_children()):
                return True  # a member named alone: this->member
        return False


def written_class(tokens: list[str]) -> str:
    """``EvX``, ``ns::EvX``: the class an expression such as ``EvX()``, ``ns::EvX{ 1 }``
    or ``new EvX`` constructs, as written; "" when it is no such expression."""
    tokens = tokens[1:] if tokens[:1] == ["new"] else tokens
    end = next((n for n, t in enumerate(tokens) if t in ("(", "{")), len(tokens))
    name = tokens[:end]
    if not name or not all(t == "::" or t.isidentifier() for t in name) or name[-1] == "::":
        return ""
    return "".join(name)


def member_name(declaration: ci.Cursor) -> str:
    """``dial::Modem::limit``: a member or namespace variable by its qualified name, a
    local variable by its own."""
    parent = declaration.semantic_parent
    if parent is None or parent.kind in (
        K.FUNCTION_DECL,
        K.CXX_METHOD,
        K.CONSTRUCTOR,
        K.DESTRUCTOR,
        K.FUNCTION_TEMPLATE,
    ):
        return declaration.spelling
    scope = qualname(parent)
    return f"{scope}::{declaration.spelling}" if scope else declaration.spelling


def called_at(call: ci.Cursor) -> Location:
    """Where a call names its function (``async_wait`` of ``t.async_wait( h )``), as
    compilers point at a member call."""
    callee = next(iter(call.get_children()), None)
    if callee is not None and stripped(callee).kind == K.MEMBER_REF_EXPR:
        return location(stripped(callee))
    return location(call)


def member_object(call: ci.Cursor) -> ci.Cursor | None:
    """The object a member call is made on (``t`` of ``t.async_wait( h )``); None when
    the call goes through ``this`` or is no member call."""
    callee = next(iter(call.get_children()), None)
    if callee is None:
        return None
    callee = stripped(callee)
    if callee.kind != K.MEMBER_REF_EXPR:
        return None
    objects = [c for c in callee.get_children() if c.kind not in (K.OVERLOADED_DECL_REF, K.TEMPLATE_REF)]
    if not objects or objects[0].kind == K.CXX_THIS_EXPR:
        return None
    return objects[0]


def receiver_class(t: ci.Type) -> str | None:
    """The USR of the machine or state class an object of type ``t`` is: the class
    itself, or the first argument of the state_machine/simple_state base it converts to."""
    record = record_of(t)
    if record is None:
        return None
    base = primary(record)
    if qualname(base) in MACHINE_BASES or qualname(base) in STATE_BASES:
        canonical = record.type.get_canonical()
        if canonical.get_num_template_arguments() > 0:
            first = record_of(canonical.get_template_argument_type(0))
            return primary(first).get_usr() if first is not None else None
        return None
    return base.get_usr()


def is_logical(node: ci.Cursor) -> bool:
    return node.binary_operator in (ci.BinaryOperator.LAnd, ci.BinaryOperator.LOr)


def mentions_error(node: ci.Cursor) -> bool:
    """Whether an expression reads an error code or names operation_aborted."""
    for inner in node.walk_preorder():
        if inner.kind == K.DECL_REF_EXPR and (inner.spelling == "operation_aborted" or is_error_code(inner.type)):
            return True
        if inner.kind == K.MEMBER_REF_EXPR and is_error_code(inner.type):
            return True
    return False
