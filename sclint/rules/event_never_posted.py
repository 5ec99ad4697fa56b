from __future__ import annotations

from sclint.findings import Related
from sclint.model import Handoff, Reaction
from sclint.rules import rule


@rule("SC302", "event-never-posted", "note")
def check(model):
    """An event that states react to but that the analysed code never sends.

    ## What it does
    Reports an event defined in the project that some reaction names (a catch-all for
    `sc::event_base` does not count) but that no analysed code posts, processes, queues
    or hands to a timer (`post_event`, `process_event`, `queue_event`, and `runTimer` of
    the timer states of the 2013 thesis on timers for Boost.Statechart and the Boost
    Statechart viewer), either directly or through a project function that hands its
    argument on to one of those. An event handed to any other call, such as the event
    a `react()` passes to `transit< S >( &M::log, e )`, is not sent by it. The notes
    point at the reactions waiting for it.

    It is a note: the event may come from code that was not analysed (another library,
    a test), or be constructed where sclint cannot see which event it is. An event the
    analysed code hands only to a function sclint cannot see into (declared, defined in
    no analysed file: perhaps a timer library's) is not said to be never posted: the
    note names that function and where the event is handed to it. When some file gave
    no facts, the rule says nothing.

    ## Why is this bad?
    The reactions to it never fire, so the transitions they describe never happen. Often
    the code sends a similar event instead, or the sending code was removed.

    ## Example
    ```cpp
    struct EvTimeout : sc::event< EvTimeout > {};
    struct Waiting : sc::simple_state< Waiting, Link > {
      typedef sc::transition< EvTimeout, Retrying > reactions;
    };
    // ... nothing calls process_event( EvTimeout() ) or starts a timer with it
    ```

    ## Use instead
    Send the event where it happens:
    ```cpp
    void Link::onTimer() { process_event( EvTimeout() ); }
    ```
    """
    if model.failures:
        return  # the file that gave no facts may be the one that posts
    reactions_by_event: dict[str, list[Reaction]] = {}
    for reaction in model.reactions():
        reactions_by_event.setdefault(reaction.event, []).append(reaction)
    handed: dict[str, list[Handoff]] = {}
    for handoff in model.handoffs:
        for usr in handoff.events:
            handed.setdefault(usr, []).append(handoff)
    for event in model.events.values():
        reactions = reactions_by_event.get(event.usr)
        if not reactions or event.posted_at:
            continue
        reacting = tuple(
            Related(reaction.location, f"'{model.name(reaction.state)}' reacts to it here")
            for reaction in sorted(reactions, key=lambda r: r.location)
        )
        handoffs = handed.get(event.usr)
        if handoffs:
            callees = " and ".join(dict.fromkeys(f"'{h.callee}'" for h in handoffs))
            yield check.RULE.about(
                event,
                f"event '{event.name}' is reacted to, but the analysed code only hands it to {callees}, "
                "which sclint cannot see into: that may post it, or not",
                related=tuple(Related(h.location, f"handed to '{h.callee}' here") for h in handoffs) + reacting,
            )
            continue
        yield check.RULE.about(
            event, f"event '{event.name}' is reacted to but never posted, processed or queued", related=reacting
        )
