from __future__ import annotations

from sclint.rules import rule


@rule("SC301", "unused-event", "warning")
def check(model):
    """An event type defined in the project that no reaction names.

    ## What it does
    Reports an event defined in the analysed files (not in a library header) that no
    `reactions` list of any state names, after merging every translation unit. A reaction
    to `sc::event_base` does not count as naming it. When some state's reactions could
    not be resolved, some state is in no machine sclint saw, or some file gave no facts,
    the rule says nothing, since what it did not see might name the event.

    ## Why is this bad?
    Posting the event does nothing but reach the outer states' catch-all, if any, and be
    discarded. Either the event is left over from a removed reaction, or the reaction
    meant for it was forgotten (or names another event by mistake).

    ## Example
    ```cpp
    struct EvStart : sc::event< EvStart > {};
    struct EvPause : sc::event< EvPause > {};  // no state reacts to it
    struct Idle : sc::simple_state< Idle, Player > {
      typedef sc::transition< EvStart, Playing > reactions;
    };
    ```

    ## Use instead
    React to it where it matters, or delete it:
    ```cpp
    struct Playing : sc::simple_state< Playing, Player > {
      typedef sc::transition< EvPause, Paused > reactions;
    };
    ```
    """
    if model.failures or model.unplaced or any(state.unresolved for state in model.states()):
        return  # what sclint did not see (a state in no machine it saw, too) may name it
    named = {reaction.event for reaction in model.reactions()}
    for event in model.events.values():
        if event.usr not in named:
            yield check.RULE.about(event, f"event '{event.name}' is defined but no state reacts to it")
