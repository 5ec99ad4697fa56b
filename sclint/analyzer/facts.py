"""Plain, picklable facts that one translation unit yields.

The extractor turns cursors into these; merge.py turns the facts of all translation
units into the model.  Nothing here refers to libclang, so facts can cross process
boundaries and be cached on disk.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from sclint.model import Diagnostic, Location


@dataclass(frozen=True)
class TypeArg:
    """A template argument as the extractor understood it.

    ``usr`` names a class (a class template for any of its specializations);
    ``template`` is the qualified name of the template when the argument is a
    specialization that matters structurally (``boost::mpl::list``,
    ``boost::statechart::shallow_history``, ``...::orthogonal``); ``value`` holds an
    integral argument; ``unresolved`` says why nothing better could be found.
    """

    usr: str | None = None
    name: str = ""
    template: str | None = None
    args: tuple[TypeArg, ...] = ()
    value: int | None = None
    unresolved: str | None = None


@dataclass
class ReactionFact:
    """One entry of a state's ``reactions`` list, as the types say it."""

    kind: str
    event: str | None  # USR
    location: Location
    target: str | None = None  # USR, transitions only
    history: str | None = None
    action: str | None = None
    recovered: bool = False  # read from tokens, not from clang's types
    target_arg: TypeArg | None = None  # the target as written, when it is a template's (see StateFact)


@dataclass
class ReactionsTypedef:
    """A state's ``reactions`` typedef (or a misspelling of it) and what it lists."""

    member: str  # the member's name: "reactions", or a misspelling of it
    location: Location
    reactions: list[ReactionFact] = field(default_factory=list)
    unresolved: str | None = None


@dataclass
class ReactDecl:
    """A react() member a state declares, by the event it takes."""

    event: str | None  # USR of the parameter's event type
    location: Location


@dataclass
class StateFact:
    """A state class as one TU sees it: its base, context, initial states and reactions."""

    usr: str
    name: str
    location: Location
    base: str  # "simple_state" or "state"
    most_derived: str | None  # USR of simple_state's first argument
    context: str | None  # USR of the context (machine or outer state)
    declared_region: int | None  # N of Outer::orthogonal<N>
    inner_initial: list[str | None]
    history: str
    #: Aligned with inner_initial: "shallow"/"deep" for an inner initial state entered
    #: through sc::shallow_history< J > / sc::deep_history< N >, else None (empty: none).
    inner_initial_history: list[str | None] = field(default_factory=list)
    reactions_typedefs: list[ReactionsTypedef] = field(default_factory=list)
    react_decls: list[ReactDecl] = field(default_factory=list)
    unresolved: list[str] = field(default_factory=list)
    recovered: bool = False  # its base clause read from tokens, not from clang's types
    #: A class template's parameters, in order. One whose context names them (``template<
    #: class M > struct S : sc::simple_state< S< M >, M >``, Boost's own tests) is a
    #: state for each set of arguments the machines give it: merge.py makes them.
    parameters: list[str] = field(default_factory=list)
    #: The context, and the inner initial states, as written, when they are templates'
    #: (``Outer< M >::orthogonal< 1 >``, ``Spare< Self< M > >``); None, empty: they are not.
    context_arg: TypeArg | None = None
    inner_args: list[TypeArg] = field(default_factory=list)


@dataclass
class MachineFact:
    """A machine class as one TU sees it."""

    usr: str
    name: str
    location: Location
    kind: str  # "sync" or "async"
    initial: str | None  # USR
    recovered: bool = False  # its base clause read from tokens, not from clang's types
    initial_arg: TypeArg | None = None  # the initial state as written, when it is a template's


@dataclass
class EventFact:
    """An event class one TU defines in a project file."""

    usr: str
    name: str
    location: Location


@dataclass
class Transit:
    """One ``transit<>()`` call in a react() body."""

    target: str | None  # USR
    history: str | None
    action: str | None
    location: Location


@dataclass
class ReactBody:
    """A react() definition: what it may return."""

    state: str  # USR of the state class
    event: str | None
    location: Location
    results: set[str] = field(default_factory=set)
    transits: list[Transit] = field(default_factory=list)
    unresolved: str | None = None
    recovered: bool = False  # its results read from tokens: clang could not type-check it


@dataclass
class PostFact:
    """A class handed to a call that sends events (post_event(), a timer...), where, and
    in which function: merge.py tells a state's entry, exit and react() from the rest."""

    event: str  # USR of a class handed to a call; merge keeps those that are events
    location: Location
    #: The sending call (one of sclint.model.SENDING_CALLS); through a project function
    #: that hands its argument on, the call that function makes.
    call: str = "post_event"
    #: What the call is in: "constructor", "destructor", "method" or "function".
    function: str = "function"
    owner: str | None = None  # a member's class (USR of its primary template)
    name: str = ""  # the function's qualified name, as a reaction names its action
    react_event: str | None = None  # in a react( const E & ): E's USR
    #: The call runs whenever its function does: no condition, loop or lambda around
    #: it, and no return before it.
    always: bool = True
    recovered: bool = False  # read from tokens: clang could not type-check the call
    #: In a react(), a call that runs only sometimes: what the returns that may follow it
    #: give (empty: any result).
    results: set[str] = field(default_factory=set)
    transits: list[Transit] = field(default_factory=list)


@dataclass
class Delivery:
    """A class a timer's handler (or runTimer) sends, to whom, by which call."""

    event: str  # USR of the class sent; merge keeps those that are events
    receiver: str  # USR of the class whose machine receives it (a machine or state); "" unknown
    location: Location  # the sending call (runTimer's own call)


@dataclass
class TimerFact:
    """A timer armed: ``runTimer( timer, ms, event )``, an asio timer's ``async_wait``, or
    a project function that does one of those with the arguments of this call."""

    api: str  # one of sclint.model.TIMER_APIS
    timer: str  # which timer: USR of the member, variable or enumerator, else as written
    timer_name: str  # as shown: its qualified name, or the text
    holder: str | None  # the class the timer is a member of (USR), if any
    location: Location  # the arming call
    deliveries: list[Delivery]
    duration_ns: int | None  # when the code gives a constant
    duration: str  # as written ("" when nothing gives it)
    #: The function the call is in, as PostFact says it: "constructor", "destructor",
    #: "method" or "function", the class it is a member of (USR), its qualified name,
    #: and for a react( const E & ) E's USR.
    function: str
    owner: str | None
    name: str
    react_event: str | None
    checks_error: bool = False  # asio: the handler tests its error code (operation_aborted)
    uses_this: bool = False  # the handler holds the `this` of the function that arms it
    in_handler: bool = False  # armed inside a lambda (another timer's handler, for one)
    unresolved: str | None = None  # why sclint cannot say what the timer delivers
    recovered: bool = False  # read from tokens: clang could not type-check the call


@dataclass
class TimerStopFact:
    """A timer stopped: ``stopTimer( timer )``, an asio timer's ``cancel()``."""

    call: str  # stopTimer, cancel, cancel_one
    timer: str  # as TimerFact.timer
    location: Location
    function: str  # as TimerFact's
    owner: str | None
    name: str
    react_event: str | None
    recovered: bool = False


@dataclass
class HandoffFact:
    """An event, or a lambda that sends one, handed to a function sclint cannot see into
    or does not know as a timer: ``check -v`` names it (it may be a timer)."""

    callee: str  # its qualified name, as written when unresolved
    how: str  # "the event" or "a handler that sends"
    events: list[str]  # USRs; merge keeps those that are events
    location: Location


@dataclass(frozen=True)
class HeaderUse:
    """Whether the TU was parsed with a precompiled header (pch.py), for ``-v``: ``said``
    says which, or why none; when that is where its leading directives end, ``ended_at``
    and ``ended_by`` say where and what is there.  Kept with the facts, so that a run
    that takes them from the cache or a shard says what the run that parsed them did."""

    said: str
    ended_at: Location | None = None  # line 0: the file as a whole
    ended_by: str = ""


@dataclass
class TUFacts:
    """Everything one translation unit gave, as plain data: what merge.py joins by USR."""

    file: str
    machines: list[MachineFact] = field(default_factory=list)
    states: list[StateFact] = field(default_factory=list)
    events: list[EventFact] = field(default_factory=list)
    react_bodies: list[ReactBody] = field(default_factory=list)
    posts: list[PostFact] = field(default_factory=list)
    timers: list[TimerFact] = field(default_factory=list)
    timer_stops: list[TimerStopFact] = field(default_factory=list)
    handoffs: list[HandoffFact] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    includes: list[str] = field(default_factory=list)  # real paths of every included file
    names: dict[str, str] = field(default_factory=dict)  # USR -> qualified name
    #: Classes named in recovered facts that no file declares: their USR (RECOVERED_USR
    #: and the guessed name) -> [scope, name as written], so that merge.py can find
    #: them in another TU by C++ name lookup.
    written_names: dict[str, list[str]] = field(default_factory=dict)
    #: Whether it was parsed with a precompiled header; None: not asked (--no-pch, the
    #: editor's kept units) or not parsed (the pre-filter skipped it).
    precompiled: HeaderUse | None = None

    def classes(self) -> list[MachineFact | StateFact | EventFact]:
        """The machine, state and event classes the TU saw, in that order."""
        return [*self.machines, *self.states, *self.events]


#: The USR prefix of a class known only by a name written in tokens.
RECOVERED_USR = "sclint:recovered:"
