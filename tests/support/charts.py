"""Random valid Boost.Statechart charts as plain data, their C++ and their expected model.

A ``Chart`` is one machine in a namespace of its own: states up to depth 4, orthogonal
regions, every history mode, every reaction kind (transitions with and without action
and to history, custom reactions whose react() returns several conditional results,
deferrals, in-state reactions, terminations), wrapper templates between some states
and ``simple_state``, history as inner initial state, events posted (``posting``: in
state constructors and destructors, actions and react() bodies, some under a
condition), and the states spread over the files of a ``Batch``.  A batch
puts many charts into one set of 1 to 3 files, so that one analysis run (which costs a
parse per translation unit) checks them all:

- 1 file:  ``chart.cpp`` holds everything;
- 2 or 3:  ``chart.hpp`` holds the events, the machines and the states of file 0, and
  each ``chart_<n>.cpp`` includes it and adds the states and react() bodies of file n.

Only charts that Boost accepts are drawn: a transition never joins two regions of the
same orthogonal state, a history target's outer state enables that history, deep
history is not used above a state with several regions (Boost's static assertion), and
every type a definition needs complete is defined in the header or in the same file
(each outermost state lives with all its inner states in one file).

``expected_model`` gives the sclint model the analyzer must extract (USRs are the
qualified names there; ``describe`` compares models by name).

What the C++ branches on (a react()'s result, a conditional post) it asks
``support::choose()``, and every post tells ``support::posted()``: by default a counter
decides, and a harness (tests/support/boost_run.py) decides and records instead.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from hypothesis import strategies as st

from sclint.model import (
    EVENT_BASE_NAME,
    EVENT_BASE_USR,
    Event,
    Location,
    Machine,
    Model,
    Post,
    Reaction,
    ReactMethod,
    State,
    Transit,
)

MAX_DEPTH = 4
HISTORY_FLAGS = {
    "none": "sc::has_no_history",
    "shallow": "sc::has_shallow_history",
    "deep": "sc::has_deep_history",
    "full": "sc::has_full_history",
}
#: History modes that let a transition target shallow_history<> / deep_history<> of an inner state.
ENABLES = {"shallow": ("shallow", "full"), "deep": ("deep", "full")}
CATCH_ALL = "sc::event_base"  # a catch-all reaction's event, spelled as the C++ names it


@dataclass(frozen=True)
class Result:
    """One alternative a react() body may return."""

    kind: str  # "transit", "discard", "forward", "defer", "terminate"
    target: str | None = None  # transit: state name
    with_action: bool = False  # transit< T >( &Machine::on_E, evt )
    history: str | None = None  # transit< sc::shallow_history< T > >(): "shallow" / "deep"


@dataclass(frozen=True)
class PostSpec:
    """A ``post_event( E() )`` in a state's constructor or destructor, an action or a react()."""

    event: str  # event name in the chart's namespace
    always: bool = True  # False: under ``if ( support::choose( 2, ... ) )``
    #: react() only: posted (under a condition) just before the return of that
    #: alternative of its results, when the react() chose it; None: before them all.
    branch: int | None = None


@dataclass(frozen=True)
class ReactionSpec:
    kind: str  # one of sclint.model.REACTION_KINDS
    event: str  # event name in the chart's namespace, or CATCH_ALL
    target: str | None = None  # transition
    history: str | None = None  # transition to "shallow"/"deep" history of target
    action_class: str | None = None  # transition / in_state: whose on_<event>() runs
    results: tuple[Result, ...] = ()  # custom
    body_file: int = 0  # custom: the file holding react()'s body
    out_of_line: bool = False  # custom: react() declared in the class, defined after it
    via_helper: bool = False  # custom: react() returns what a member decide_<event>() returns
    posts: tuple[PostSpec, ...] = ()  # custom: posted in react(), before it chooses a result


@dataclass
class StateSpec:
    name: str
    parent: str | None  # None: outermost (the machine is the context)
    region: int
    file: int
    base: str = "simple_state"  # or "state" (constructor taking my_context)
    wrapper: str | None = None  # None, "timed" (simple_state's parameters) or "traced" (Ctx, Derived)
    initial: list[str] = field(default_factory=list)  # per region
    #: Aligned with ``initial``: "shallow"/"deep" for sc::shallow_history< J > (its
    #: history enabled in this state) as the region's inner initial state, else None.
    initial_history: list[str | None] = field(default_factory=list)
    history: str = "none"
    orthogonal_context: bool = False  # context written Parent::orthogonal< N >
    reactions: list[ReactionSpec] = field(default_factory=list)
    typedef_form: str = "typedef"  # "typedef", "using", "list" (mpl::list of one), "vector"
    entry_posts: tuple[PostSpec, ...] = ()  # in its constructor (base "state" only)
    exit_posts: tuple[PostSpec, ...] = ()  # in its destructor


@dataclass
class Chart:
    namespace: str  # "n3" or "n3::detail"
    machine: str
    initial: str
    events: list[str]
    states: list[StateSpec]  # a parent before its inner states
    #: (class, event) -> what its on_<event>() action posts (the class: a state or the machine)
    action_posts: dict[tuple[str, str], tuple[PostSpec, ...]] = field(default_factory=dict)

    def state(self, name: str) -> StateSpec:
        return next(s for s in self.states if s.name == name)

    def chain(self, name: str | None) -> list[str | None]:
        """``name``, its outer states, then None (the machine)."""
        chain = [name]
        while name is not None:
            name = self.state(name).parent
            chain.append(name)
        return chain

    def common_context(self, source: str, target: str) -> str | None:
        """Boost's innermost common context: the innermost outer state of both (None:
        the machine); a state is not its own outer state."""
        outers = self.chain(target)[1:]
        return next(c for c in self.chain(source)[1:] if c in outers)

    def qual(self, name: str) -> str:
        return f"{self.namespace}::{name}"


@dataclass
class Batch:
    files: int  # 1 to 3
    charts: list[Chart]


# -- Boost's rules ----------------------------------------------------------------------


def transition_is_valid(chart: Chart, source: str, target: str) -> bool:
    """Boost's transit<>: the state below the innermost common context on the source's
    side (which is exited) and the one on the target's side (which is entered) must be
    in the same region of that context."""
    source_chain, target_chain = chart.chain(source), chart.chain(target)
    common = chart.common_context(source, target)
    exited = source_chain[source_chain.index(common) - 1]
    entered = target_chain[target_chain.index(common) - 1]
    return chart.state(exited).region == chart.state(entered).region


def visible_in(file: int) -> set[int]:
    """Files whose definitions are complete in a definition in ``file``."""
    return {0, file}


# -- the strategy -----------------------------------------------------------------------


@st.composite
def charts(draw, namespace: str, files: int, posting: bool = False, deferring: bool = True) -> Chart:
    """One chart; ``deferring=False``: without deferral (no ``sc::deferral<>``, no
    react() that returns ``defer_event()``)."""
    count = draw(st.integers(1, 10))
    depth: dict[str, int] = {}
    states: list[StateSpec] = []
    for number in range(count):
        name = f"S{number}"
        parents = [None] + [s.name for s in states if depth[s.name] < MAX_DEPTH]
        parent = draw(st.sampled_from(parents))
        # An outermost state and all its inner states share a file: entering a state
        # constructs its initial inner states, which must be complete there.
        file = draw(st.integers(0, files - 1)) if parent is None else next(s.file for s in states if s.name == parent)
        depth[name] = 1 if parent is None else depth[parent] + 1
        states.append(StateSpec(name, parent, 0, file))
    chart = Chart(namespace, "Machine", "", [f"Ev{n}" for n in range(draw(st.integers(1, 4)))], states)
    _draw_regions(draw, chart)
    outermost = [s.name for s in states if s.parent is None]
    chart.initial = draw(st.sampled_from(outermost))
    for state in states:
        _draw_class(draw, chart, state)
    for state in states:
        _draw_reactions(draw, chart, state, files, deferring)
    if posting:
        _draw_posts(draw, chart)
    return chart


def _react_posts(draw, reaction: ReactionSpec, some) -> tuple[PostSpec, ...]:
    """Posts before a react()'s returns, and some in the branch of one of its results:
    only one the model tells from the others, so that the post goes with that result."""
    posts = some()
    if reaction.via_helper:  # the helper chooses after react()'s posts: only those that always run
        return tuple(replace(post, always=True) for post in posts)
    if len(reaction.results) < 2:
        return posts  # one result: no branch of its own
    distinct = [n for n in range(len(reaction.results)) if not _alike(reaction.results, n)]
    for post in some():
        if distinct:
            posts += (replace(post, always=False, branch=draw(st.sampled_from(distinct))),)
    return posts


def _alike(results: tuple[Result, ...], n: int) -> bool:
    """Whether result ``n`` is, to the model, the same result as another one (it tells
    transits apart by target, history and whether they have an action, the rest by kind)."""
    key = _result_key(results[n])
    return any(_result_key(r) == key for m, r in enumerate(results) if m != n)


def _result_key(result: Result) -> tuple:
    return (result.kind, result.target, result.history, result.with_action)


def _draw_posts(draw, chart: Chart) -> None:
    """Posts, few enough that most steps end: each place posts with a chance of one in four."""
    posts = st.lists(st.builds(PostSpec, st.sampled_from(chart.events), st.booleans()), max_size=2)

    def some():
        return tuple(draw(posts)) if draw(st.integers(0, 3)) == 0 else ()

    for state in chart.states:
        if state.base == "state":
            state.entry_posts = some()
        state.exit_posts = some()
        state.reactions = [
            replace(r, posts=_react_posts(draw, r, some)) if r.kind == "custom" else r for r in state.reactions
        ]
    for cls, event in _actions(chart):
        chart.action_posts[(cls, event)] = some()


def _draw_regions(draw, chart: Chart) -> None:
    for state in chart.states:
        inner = [s for s in chart.states if s.parent == state.name]
        if not inner:
            continue
        regions = draw(st.integers(1, min(3, len(inner))))
        for number, child in enumerate(inner):
            child.region = number if number < regions else draw(st.integers(0, regions - 1))
        state.initial = [
            draw(st.sampled_from([c.name for c in inner if c.region == region])) for region in range(regions)
        ]
    for state in chart.states:
        if not state.initial:
            continue
        below = [s for s in chart.states if state.name in chart.chain(s.name)[1:]]
        # Boost has no deep history above a state with two or more regions.
        deep_allowed = all(len(s.initial) < 2 for s in below)
        modes = ["none", "shallow", "deep", "full"] if deep_allowed else ["none", "shallow"]
        state.history = draw(st.sampled_from(modes))
        # a region entered through this state's history, when it keeps the one named
        enabled = [mode for mode, enabling in ENABLES.items() if state.history in enabling]
        state.initial_history = [draw(st.sampled_from([None, None, *enabled])) for _ in state.initial]


def _draw_class(draw, chart: Chart, state: StateSpec) -> None:
    state.base = draw(st.sampled_from(["simple_state", "simple_state", "state"]))
    if state.base == "simple_state":
        wrappers = [None, "timed"] + (["traced"] if not state.initial else [])
        state.wrapper = draw(st.sampled_from(wrappers))
    parent_regions = len(chart.state(state.parent).initial) if state.parent else 0
    state.orthogonal_context = parent_regions > 1 or (parent_regions == 1 and draw(st.booleans()))
    state.typedef_form = draw(st.sampled_from(["typedef", "using", "list", "vector"]))


def _draw_reactions(draw, chart: Chart, state: StateSpec, files: int, deferring: bool) -> None:
    # An event may be listed twice (Boost takes the first); a custom reaction only once,
    # as its react( const E & ) can be defined only once.
    events = draw(st.lists(st.sampled_from(chart.events + [CATCH_ALL]), max_size=3))
    kinds = ["transition", "transition", "custom", "custom", "deferral", "in_state", "termination"]
    if not deferring:
        kinds.remove("deferral")
    for event in events:
        custom_listed = any(r.kind == "custom" and r.event == event for r in state.reactions)
        kind = draw(st.sampled_from([k for k in kinds if not (custom_listed and k == "custom")]))
        if kind == "transition":
            state.reactions.append(_draw_transition(draw, chart, state, event))
        elif kind == "custom":
            state.reactions.append(_draw_custom(draw, chart, state, event, files, deferring))
        elif kind == "in_state":
            action_class = draw(st.sampled_from([None, state.name, chart.machine]))
            state.reactions.append(ReactionSpec("in_state", event, action_class=action_class))
        else:
            state.reactions.append(ReactionSpec(kind, event))


def _targets(chart: Chart, source: StateSpec, file: int) -> list[str]:
    return [
        t.name for t in chart.states if t.file in visible_in(file) and transition_is_valid(chart, source.name, t.name)
    ]


def _history_modes(chart: Chart, target: str) -> list[str]:
    """The histories a transition may enter ``target`` through: those its outer state keeps."""
    outer = chart.state(target).parent
    return [mode for mode, enabling in ENABLES.items() if outer and chart.state(outer).history in enabling]


def _draw_transition(draw, chart: Chart, state: StateSpec, event: str) -> ReactionSpec:
    target = draw(st.sampled_from(_targets(chart, state, state.file)))
    history = draw(st.sampled_from([None, *_history_modes(chart, target)]))
    action_class = None
    if draw(st.booleans()):
        # The action runs on the innermost common context (or an outer one): Boost calls
        # it through context< TransitionContext >() of that state.
        common = chart.common_context(state.name, target)
        action_class = draw(st.sampled_from([c or chart.machine for c in chart.chain(common)]))
    return ReactionSpec("transition", event, target=target, history=history, action_class=action_class)


def _draw_custom(draw, chart: Chart, state: StateSpec, event: str, files: int, deferring: bool) -> ReactionSpec:
    out_of_line = draw(st.booleans())
    body_file = state.file
    if out_of_line and files > 1:
        body_file = draw(st.sampled_from([f for f in range(1, files) if state.file in visible_in(f)]))
    targets = _targets(chart, state, body_file)
    alternatives = st.one_of(
        st.builds(Result, st.just("transit"), st.sampled_from(targets), st.booleans()).flatmap(
            lambda result: st.sampled_from([None, *_history_modes(chart, result.target)]).map(
                lambda history: replace(result, history=history)
            )
        ),
        st.sampled_from(
            [Result(kind) for kind in ("discard", "forward", "defer", "terminate") if deferring or kind != "defer"]
        ),
    )
    results = tuple(draw(st.lists(alternatives, min_size=1, max_size=4)))
    return ReactionSpec(
        "custom", event, results=results, body_file=body_file, out_of_line=out_of_line, via_helper=draw(st.booleans())
    )


@st.composite
def batches(draw, size: int, files: int | None = None, posting: bool = False) -> Batch:
    """``size`` charts in 1 to 3 files (``files``: that many)."""
    files = files or draw(st.integers(1, 3))
    charts_ = []
    for number in range(size):
        namespace = f"n{number}" + ("::detail" if draw(st.booleans()) else "")
        charts_.append(draw(charts(namespace, files, posting)))
    return Batch(files, charts_)


# -- C++ --------------------------------------------------------------------------------

HEADER = "chart.hpp"

PRELUDE = """\
#include <boost/statechart/event.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/statechart/deferral.hpp>
#include <boost/statechart/in_state_reaction.hpp>
#include <boost/statechart/termination.hpp>
#include <boost/statechart/shallow_history.hpp>
#include <boost/statechart/deep_history.hpp>
#include <boost/mpl/list.hpp>
#include <boost/mpl/vector.hpp>

namespace sc = boost::statechart;
namespace mpl = boost::mpl;

namespace support
{
  // What a react() body's result and a conditional post depend on, and what is told of
  // every post: a harness decides and records them (tests/support/boost_run.py);
  // without one, a counter decides.
  struct Harness
  {
    virtual int choose( int alternatives, const char * what, int line ) = 0;
    virtual void posted() = 0;
    virtual ~Harness() {}
  };

  inline Harness *& harness()
  {
    static Harness * current = 0;
    return current;
  }

  inline int choose( int alternatives, const char * what, int line )
  {
    static int calls = 0;
    return harness() ? harness()->choose( alternatives, what, line ) : calls++ % alternatives;
  }

  inline void posted()
  {
    if ( harness() ) harness()->posted();
  }

  // Wrapper templates between states and simple_state, as the 2013 thesis's
  // TimedSimpleState (same parameters) and a helper with its parameters swapped.
  template< class MostDerived, class Context,
            class InnerInitial = mpl::list<>, sc::history_mode historyMode = sc::has_no_history >
  struct Timed : sc::simple_state< MostDerived, Context, InnerInitial, historyMode >
  {
    void runTimer( int timer, unsigned ms ) { timers += timer + ms; }
    unsigned timers = 0;
  };

  template< class Context, class MostDerived >
  struct Traced : sc::simple_state< MostDerived, Context >
  {
    void trace() const {}
  };
}
"""


def file_names(batch: Batch) -> list[str]:
    if batch.files == 1:
        return ["chart.cpp"]
    return [HEADER] + [f"chart_{n}.cpp" for n in range(1, batch.files)]


#: Where ``emit( ..., prelude_apart=True )`` writes PRELUDE, for a precompiled header.
PRELUDE_HEADER = "prelude.hpp"


def emit(batch: Batch, folder: Path, prelude_apart: bool = False) -> list[Path]:
    """Write the batch's files into ``folder``; the translation units come back.
    ``prelude_apart``: PRELUDE goes to PRELUDE_HEADER, which the files include."""
    names = file_names(batch)
    texts = []
    if prelude_apart:
        guarded = f"#ifndef GENERATED_PRELUDE_HPP\n#define GENERATED_PRELUDE_HPP\n{PRELUDE}#endif\n"
        (folder / PRELUDE_HEADER).write_text(guarded)
    for number, name in enumerate(names):
        opening = _open_file(batch, number)
        if prelude_apart:
            opening = opening.replace(PRELUDE, f'#include "{PRELUDE_HEADER}"\n')
        parts = [opening]
        parts += [_chart_part(chart, number) for chart in batch.charts]
        parts.append("#endif\n" if name == HEADER else "")
        texts.append("\n".join(parts))
    paths = []
    for name, text in zip(names, texts, strict=True):
        path = folder / name
        path.write_text(text)
        paths.append(path)
    return [p for p in paths if p.suffix == ".cpp"]


def emit_driver(batch: Batch, folder: Path) -> Path:
    """One TU that includes every file and runs every machine, so that the compiler
    instantiates all the templates (transit<>, constructors, history) of every chart."""
    lines = [f'#include "{name}"' for name in file_names(batch)]
    lines.append("\nint main()\n{")
    for number, chart in enumerate(batch.charts):
        lines.append(f"  {chart.qual(chart.machine)} machine{number};")
        lines.append(f"  machine{number}.initiate();")
        for event in chart.events:
            lines.append(f"  machine{number}.process_event( {chart.qual(event)}() );")
    lines.append("  return 0;\n}\n")
    path = folder / "driver.cpp"
    path.write_text("\n".join(lines))
    return path


def _open_file(batch: Batch, number: int) -> str:
    if batch.files == 1:
        return PRELUDE
    if number == 0:
        return "#ifndef GENERATED_CHART_HPP\n#define GENERATED_CHART_HPP\n\n" + PRELUDE
    return f'#include "{HEADER}"\n'


def _namespace(chart: Chart, body: list[str]) -> str:
    names = chart.namespace.split("::")
    opening = " ".join(f"namespace {n} {{" for n in names)
    return "\n".join([opening, *body, "}" * len(names), ""])


def _chart_part(chart: Chart, file: int) -> str:
    body = []
    if file == 0:
        body += [f"struct {e} : sc::event< {e} > {{}};" for e in chart.events]
        body += [f"struct {s.name};" for s in chart.states]
        body.append(_machine(chart))
    body += [_state(chart, s) for s in chart.states if s.file == file]
    body += [
        _react_body(chart, s, r, qualified=True)
        for s in chart.states
        for r in s.reactions
        if r.kind == "custom" and r.out_of_line and r.body_file == file
    ]
    return _namespace(chart, body)


def _action_name(event: str) -> str:
    return "on_" + _member_suffix(event)


def _member_suffix(event: str) -> str:
    return event if event != CATCH_ALL else "event_base"


def _actions(chart: Chart) -> list[tuple[str, str]]:
    """(class, event) of each on_<event>() member the reactions need (the class: a
    state or the machine), each once."""
    found = []
    for state in chart.states:
        for reaction in state.reactions:
            if reaction.action_class:
                found.append((reaction.action_class, reaction.event))
            if any(r.with_action for r in reaction.results):
                found.append((chart.machine, reaction.event))
    return list(dict.fromkeys(found))


def _actions_of(chart: Chart, cls: str) -> list[str]:
    """The on_<event>() members of class ``cls``, with what they post."""
    return [
        f"  void {_action_name(e)}( const {e} & ) {{{_posting(chart.action_posts.get((c, e), ()))} }}"
        for c, e in _actions(chart)
        if c == cls
    ]


def _posting(posts: tuple[PostSpec, ...]) -> str:
    """The statements that post ``posts``, each call on a line of its own (``__LINE__``
    is where the model locates the post)."""
    lines = []
    for post in posts:
        sent = f"support::posted(); post_event( {post.event}() );"
        if post.always:
            lines.append(sent)
        else:
            lines.append(f'if ( support::choose( 2, "post", __LINE__ ) ) {{ {sent} }}')
    return "".join(f"\n    {line}" for line in lines) + ("\n " if lines else "")


def _machine(chart: Chart) -> str:
    lines = [f"struct {chart.machine} : sc::state_machine< {chart.machine}, {chart.initial} >", "{"]
    lines += _actions_of(chart, chart.machine)
    lines.append("};")
    return "\n".join(lines)


def _base(chart: Chart, state: StateSpec) -> str:
    if state.parent is None:
        context = chart.machine
    elif state.orthogonal_context:
        context = f"{state.parent}::orthogonal< {state.region} >"
    else:
        context = state.parent
    if state.wrapper == "traced":
        return f"support::Traced< {context}, {state.name} >"
    args = [state.name, context]
    if state.initial:
        entries = [
            f"sc::{history}_history< {inner} >" if history else inner
            for inner, history in zip(state.initial, state.initial_history or [None] * len(state.initial), strict=True)
        ]
        inner = entries[0] if len(entries) == 1 and state.history == "none" else None
        args.append(inner or f"mpl::list< {', '.join(entries)} >")
        if state.history != "none":
            args.append(HISTORY_FLAGS[state.history])
    template = "support::Timed" if state.wrapper == "timed" else f"sc::{state.base}"
    return f"{template}< {', '.join(args)} >"


def _reaction(chart: Chart, state: StateSpec, reaction: ReactionSpec) -> str:
    event = reaction.event
    if reaction.kind == "transition":
        target = reaction.target
        if reaction.history:
            target = f"sc::{reaction.history}_history< {target} >"
        args = [event, target]
        if reaction.action_class:
            args += [reaction.action_class, f"&{reaction.action_class}::{_action_name(reaction.event)}"]
        return f"sc::transition< {', '.join(args)} >"
    if reaction.kind == "custom":
        return f"sc::custom_reaction< {event} >"
    if reaction.kind == "in_state" and reaction.action_class:
        cls = reaction.action_class
        return f"sc::in_state_reaction< {event}, {cls}, &{cls}::{_action_name(reaction.event)} >"
    template = {"deferral": "deferral", "in_state": "in_state_reaction", "termination": "termination"}
    return f"sc::{template[reaction.kind]}< {event} >"


def _reactions_typedef(chart: Chart, state: StateSpec) -> list[str]:
    if not state.reactions:
        return []
    listed = [_reaction(chart, state, r) for r in state.reactions]
    if len(listed) == 1 and state.typedef_form == "typedef":
        return [f"  typedef {listed[0]} reactions;"]
    if len(listed) == 1 and state.typedef_form == "using":
        return [f"  using reactions = {listed[0]};"]
    sequence = "mpl::vector" if state.typedef_form == "vector" else "mpl::list"
    inner = ",\n    ".join(listed)
    return [f"  typedef {sequence}<\n    {inner}\n  > reactions;"]


def _state(chart: Chart, state: StateSpec) -> str:
    lines = [f"struct {state.name} : {_base(chart, state)}", "{"]
    if state.base == "state":
        lines.append(f"  {state.name}( my_context context ) : my_base( context ) {{{_posting(state.entry_posts)} }}")
    if state.exit_posts:
        lines.append(f"  ~{state.name}() {{{_posting(state.exit_posts)} }}")
    lines += _actions_of(chart, state.name)
    lines += _reactions_typedef(chart, state)
    for reaction in state.reactions:
        if reaction.kind != "custom":
            continue
        if reaction.out_of_line:
            lines.append(f"  sc::result react( const {reaction.event} & );")
            if reaction.via_helper:
                lines.append(f"  sc::result decide_{_member_suffix(reaction.event)}( const {reaction.event} & );")
        else:
            lines.append(_react_body(chart, state, reaction, qualified=False))
    lines.append("};")
    return "\n".join(lines)


def _result(chart: Chart, result: Result) -> str:
    if result.kind == "transit":
        action = f" &{chart.machine}::{{action}}, evt " if result.with_action else ""
        target = f"sc::{result.history}_history< {result.target} >" if result.history else result.target
        return f"transit< {target} >({action})"
    return {
        "discard": "discard_event()",
        "forward": "forward_event()",
        "defer": "defer_event()",
        "terminate": "terminate()",
    }[result.kind]


def _react_body(chart: Chart, state: StateSpec, reaction: ReactionSpec, qualified: bool) -> str:
    """react() and, when it returns through one, its helper (as PingPong's DestroyMyself)."""
    scope = f"{state.name}::" if qualified else ""
    indent = "" if qualified else "  "
    returns = [_result(chart, r).replace("{action}", _action_name(reaction.event)) for r in reaction.results]
    functions = []
    if reaction.via_helper:
        helper = f"decide_{_member_suffix(reaction.event)}"
        functions.append((helper, returns))
        functions.append(("react", [f"{helper}( evt )"]))
    else:
        functions.append(("react", returns))
    lines = []
    what = f"{chart.qual(state.name)} {_member_suffix(reaction.event)}"  # the harness's name for the choice
    for name, returned in functions:
        lines += [f"{indent}sc::result {scope}{name}( const {reaction.event} & evt )", f"{indent}{{"]
        # The posts that always run come first, then the choice, then the others: the
        # simulator, which ties a post under a condition to the returns after it, takes
        # them in that order, and so makes its choices and counts its posts as Boost does.
        posts = reaction.posts if name == "react" else ()
        lines += [f"{indent}{line}" for line in _posting(tuple(p for p in posts if p.always)).splitlines()]
        if len(returned) > 1:
            lines.append(f'{indent}  const int chosen = support::choose( {len(returned)}, "{what}", __LINE__ );')
        top = tuple(p for p in posts if not p.always and p.branch is None)
        lines += [f"{indent}{line}" for line in _posting(top).splitlines()]
        for n, result in enumerate(returned):
            branch = _posting(tuple(p for p in posts if p.branch == n and len(returned) > 1)).strip()
            condition = f"if ( chosen == {n} ) " if n < len(returned) - 1 else ""
            lines.append(f"{indent}  {condition}{{ {branch} return {result}; }}".replace("{  return", "{ return"))
        lines.insert(-1, f"{indent}  (void) evt;")
        lines.append(f"{indent}}}")
    return "\n".join(line for line in lines if line.strip())


# -- the expected model -----------------------------------------------------------------


def expected_model(charts_: list[Chart]) -> Model:
    """The model sclint must extract from the charts' C++ (USRs are qualified names)."""
    model = Model()
    model.names[EVENT_BASE_USR] = EVENT_BASE_NAME
    for chart in charts_:
        _add_chart(model, chart)
    return model


def _event_usr(chart: Chart, event: str) -> str:
    return EVENT_BASE_USR if event == CATCH_ALL else chart.qual(event)


def _add_chart(model: Model, chart: Chart) -> None:
    nowhere = Location(chart.namespace, 0, 0)
    machine_usr = chart.qual(chart.machine)
    machine = Machine(machine_usr, machine_usr, "sync", nowhere, [chart.qual(chart.initial)])
    model.machines[machine_usr] = machine
    model.names[machine_usr] = machine_usr
    for event in chart.events:
        model.events[chart.qual(event)] = Event(chart.qual(event), chart.qual(event), nowhere)
        model.names[chart.qual(event)] = chart.qual(event)
    for spec in sorted(chart.states, key=lambda s: s.name):
        usr = chart.qual(spec.name)
        model.names[usr] = usr
        state = State(
            usr=usr,
            name=usr,
            machine=machine_usr,
            parent=chart.qual(spec.parent) if spec.parent else machine_usr,
            location=nowhere,
            region=spec.region,
            declared_region=spec.region if spec.orthogonal_context else None,
            initial=[chart.qual(i) for i in spec.initial],
            initial_history=list(spec.initial_history) or [None] * len(spec.initial),
            history=spec.history,
            has_reactions_typedef=bool(spec.reactions),
            base=spec.base,  # the wrappers derive from simple_state
        )
        for index, reaction in enumerate(spec.reactions):
            state.reactions.append(_expected_reaction(chart, usr, reaction, index, nowhere))
            if reaction.kind == "custom":
                state.react_methods.append(ReactMethod(_event_usr(chart, reaction.event), nowhere, True))
        machine.states[usr] = state
    for post, context, state_name, react_event, function, reaction in _posts_of(chart):
        event = chart.qual(post.event)
        where = Location(chart.namespace, 0, 0)
        state_usr = chart.qual(state_name) if state_name else None
        followed = ()  # what a react()'s conditional post may precede: all its results, or its branch's
        if reaction is not None and not post.always:
            followed = reaction.results if post.branch is None else (reaction.results[post.branch],)
        transits = _transits_of(chart, reaction.event, followed) if followed else ()
        model.events[event].posts.append(
            Post(
                where,
                event,
                "post_event",
                context,
                state_usr,
                react_event,
                function,
                post.always,
                results=frozenset(r.kind for r in followed),
                transits=transits,
            )
        )


def _posts_of(chart: Chart):
    """(post, context, state, react()'s event USR, function, the custom reaction of a
    react()) of each post the chart's C++ makes."""
    for spec in chart.states:
        qual = chart.qual(spec.name)
        for post in spec.entry_posts if spec.base == "state" else ():
            yield post, "entry", spec.name, None, f"{qual}::{spec.name}", None
        for post in spec.exit_posts:
            yield post, "exit", spec.name, None, f"{qual}::~{spec.name}", None
        for reaction in spec.reactions:
            for post in reaction.posts:
                yield post, "react", spec.name, _event_usr(chart, reaction.event), f"{qual}::react", reaction
    for (cls, event), posts in chart.action_posts.items():
        for post in posts:
            yield post, "function", None, None, f"{chart.qual(cls)}::{_action_name(event)}", None


def _expected_reaction(chart: Chart, state: str, reaction: ReactionSpec, index: int, where: Location) -> Reaction:
    built = Reaction(state, reaction.kind, _event_usr(chart, reaction.event), where, index)
    if reaction.kind == "transition":
        built.targets = (chart.qual(reaction.target),)
        built.history = reaction.history
    if reaction.action_class:
        owner = reaction.action_class
        built.action = f"{chart.qual(owner)}::{_action_name(reaction.event)}"
    if reaction.kind == "custom":
        built.targets = tuple(sorted({chart.qual(r.target) for r in reaction.results if r.target}))
        built.results = frozenset(r.kind for r in reaction.results)
        # the reaction's action when every transit<> of its react() names the same one
        with_action = {r.with_action for r in reaction.results if r.kind == "transit"}
        if with_action == {True}:
            built.action = f"{chart.qual(chart.machine)}::{_action_name(reaction.event)}"
        built.transits = _transits_of(chart, reaction.event, reaction.results)
    return built


def _transits_of(chart: Chart, event: str, results) -> tuple[Transit, ...]:
    """The model's transit<>s of some results of a react( const event & ), each once, sorted."""
    action = f"{chart.qual(chart.machine)}::{_action_name(event)}"
    found = {Transit(chart.qual(r.target), r.history, action if r.with_action else None) for r in results if r.target}
    return tuple(sorted(found, key=Transit.sort_key))


def describe(model: Model, machines: list[str] | None = None) -> dict:
    """What the round trip compares, by name: every machine's states and reactions."""
    name = model.name
    described = {}
    for machine in model.machines.values():
        if machines is not None and machine.name not in machines:
            continue
        described[machine.name] = {
            "kind": machine.kind,
            "initial": [name(u) for u in machine.initial],
            "states": {
                s.name: {
                    "parent": name(s.parent),
                    "region": s.region,
                    "declared_region": s.declared_region,
                    "initial": [name(u) for u in s.initial],
                    "initial_history": s.initial_history,
                    "history": s.history,
                    "base": s.base,
                    "crtp_argument": s.crtp_argument,
                    "has_reactions_typedef": s.has_reactions_typedef,
                    "unresolved": s.unresolved,
                    "misnamed_reactions": [m.member for m in s.misnamed_reactions],
                    "react_methods": sorted((name(m.event), m.defined) for m in s.react_methods),
                    "reactions": [
                        {
                            "index": r.index,
                            "kind": r.kind,
                            "event": name(r.event),
                            "targets": sorted(name(u) for u in r.targets),
                            "history": r.history,
                            "action": r.action,
                            "results": sorted(r.results),
                            "transits": [(name(t.target), t.history, t.action) for t in r.transits],
                        }
                        for r in s.reactions
                    ],
                }
                for s in machine.states.values()
            },
            "posts": _posts_in(model, machine),
        }
    return described


def _posts_in(model: Model, machine: Machine) -> list[tuple]:
    """The posts in a machine's code (its states' and its own), by name, sorted."""
    name = model.name
    classes = {machine.name} | {s.name for s in machine.states.values()}
    return sorted(
        (name(p.event), p.call, p.context, name(p.state or ""), name(p.react_event or ""), p.function, p.always)
        for event in model.events.values()
        for p in event.posts
        if p.state in machine.states or p.function.rpartition("::")[0] in classes
    )
