from __future__ import annotations

from sclint.findings import Related
from sclint.model import EVENT_BASE_USR, Reaction
from sclint.rules import rule


@rule("SC201", "duplicate-reaction", "warning")
def check(model):
    """A state lists a second reaction to an event, which Boost never uses.

    ## What it does
    Reports a reaction to an event that an earlier entry of the same `reactions` list
    already reacts to, and any reaction listed after a catch-all for
    `sc::event_base`. The note points at the reaction that takes the event.

    ## Why is this bad?
    Boost.Statechart tries a state's reactions in list order and stops at the first one
    whose event matches, so the later reaction is dead code. It usually means the list
    was edited in one place and not the other, and the machine does something else than
    the list seems to say.

    ## Example
    ```cpp
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef mpl::list<
        sc::transition< EvStop, Idle >,
        sc::transition< EvStop, Braking >  // never taken
      > reactions;
    };
    ```

    ## Use instead
    Keep one reaction per event; to choose between targets, use a
    `custom_reaction< EvStop >` whose `react()` decides:
    ```cpp
    struct Moving : sc::simple_state< Moving, Robot > {
      typedef sc::custom_reaction< EvStop > reactions;
      sc::result react( const EvStop & ) {
        return fast() ? transit< Braking >() : transit< Idle >();
      }
    };
    ```
    """
    for state in model.states():
        if state.unresolved:
            continue  # the list as seen may be incomplete
        first_by_event: dict[str, Reaction] = {}
        catch_all = None
        for reaction in state.reactions:
            if not reaction.event:
                continue
            event = model.name(reaction.event)
            if reaction.event in first_by_event:
                first = first_by_event[reaction.event]
                yield check.RULE.about(
                    state,
                    f"state '{state.name}' already reacts to '{event}': this reaction is never used",
                    at=reaction.location,
                    related=(Related(first.location, f"the reaction Boost uses for '{event}'"),),
                )
            elif catch_all is not None:
                yield check.RULE.about(
                    state,
                    f"reaction to '{event}' follows a catch-all for 'sc::event_base' in state "
                    f"'{state.name}': it is never used",
                    at=reaction.location,
                    related=(Related(catch_all.location, "the catch-all that takes every event"),),
                )
            else:
                first_by_event[reaction.event] = reaction
                if reaction.event == EVENT_BASE_USR:
                    catch_all = reaction
