"""Boost.Statechart's templates as clang names them, and what each one means to sclint."""

from __future__ import annotations

import functools
import os
from collections.abc import Callable

from sclint.model import EVENT_BASE_USR

SC = "boost::statechart::"
STATE_BASES = {SC + "simple_state": "simple_state", SC + "state": "state"}
MACHINE_BASES = {SC + "state_machine": "sync", SC + "asynchronous_state_machine": "async"}
EVENT_TEMPLATE = SC + "event"
#: Boost.Statechart's own event classes, by the USR clang gives them: the catch-all,
#: and the event Boost posts when a reaction throws (exception_translator).
BOOST_EVENT_CLASSES = {
    SC + "event_base": EVENT_BASE_USR,
    SC + "exception_thrown": "c:@N@boost@N@statechart@S@exception_thrown",
}
REACTION_TEMPLATES = {
    SC + "transition": "transition",
    SC + "custom_reaction": "custom",
    SC + "deferral": "deferral",
    SC + "in_state_reaction": "in_state",
    SC + "termination": "termination",
}
#: Reaction kinds whose last optional template argument is an action (&Class::fn).
ACTION_ARITY = {"transition": 4, "in_state": 3}
#: The class whose member a reaction without an action names in its place, by default.
NO_ACTION_CONTEXT = SC + "detail::no_context"
HISTORY_TEMPLATES = {SC + "shallow_history": "shallow", SC + "deep_history": "deep"}
ORTHOGONAL_TEMPLATE = SC + "simple_state::orthogonal"
HISTORY_MODE_VALUES = {0: "none", 1: "shallow", 2: "deep", 3: "full"}
MPL_PADDING = "mpl_::na"
#: What mpl::push_front (and so mpl::copy into an mpl::front_inserter) makes of an
#: mpl::list: ``l_item< size, first, rest >`` down to ``l_end``, Boost's own list.
MPL_LIST_ITEM = "boost::mpl::l_item"
MPL_LIST_END = "boost::mpl::l_end"
RESULT_CALLS = {
    "transit": "transit",
    "discard_event": "discard",
    "forward_event": "forward",
    "defer_event": "defer",
    "terminate": "terminate",
}


#: The calls that send an event to a machine: simple_state's and state_machine's
#: post_event and process_event, and fifo_scheduler's queue_event (a processor_handle,
#: then the event).  A call by any other name sends nothing, whatever it is handed.
POSTING_CALLS = frozenset({"post_event", "process_event", "queue_event"})
#: The timer states of the 2013 thesis on timers for Boost.Statechart and the Boost
#: Statechart viewer: ``runTimer( timer, ms, event )`` keeps the event and posts it when
#: the timer expires, through a scheduler whose body sclint need not see.
TIMER_CALLS = frozenset({"runTimer"})


def is_list_template(name: str) -> bool:
    # mpl::list, mpl::vector and their numbered forms (list3, vector5, ...)
    return name.rstrip("0123456789") in ("boost::mpl::list", "boost::mpl::vector")


BOOST_FOLDER = f"{os.sep}boost{os.sep}"
#: The header whose presence says that an include folder holds Boost.Statechart.
BOOST_PROBE = os.path.join("boost", "statechart", "state_machine.hpp")


def holds_boost_statechart(folder: str, is_file: Callable[[str], bool] = os.path.isfile) -> bool:
    """Whether an include folder is Boost's: it holds Boost.Statechart.  The one test of
    it, for the flags (is Boost there at all?), the extractor (is this file Boost's?)
    and the pre-filter (which headers not to follow); ``is_file`` lets a caller cache."""
    return is_file(os.path.join(folder, BOOST_PROBE))


_holds_boost_statechart = functools.cache(holds_boost_statechart)  # a few folders, asked for every cursor


def is_boost_header(path: str) -> bool:
    """Whether ``path`` is one of Boost's own headers, found with -I rather than as a
    system header: below a ``boost/`` folder of an include folder that holds Boost's
    ``boost/statechart/``.  Never by the folder's name alone: a project may keep its
    own code in a folder named ``boost`` (``src/boost/StateChart/Nest.cpp``)."""
    at = path.find(BOOST_FOLDER)
    while at != -1:
        if _holds_boost_statechart(path[:at]):
            return True
        at = path.find(BOOST_FOLDER, at + 1)
    return False
