from __future__ import annotations

from sclint.rules import rule


@rule("SC205", "react-without-custom-reaction", "warning")
def check(model):
    """A state defines `react( const E & )` but its reactions list no `custom_reaction< E >`.

    ## What it does
    Reports a `react()` member of a state whose `reactions` typedef has no custom
    reaction for the event it takes.

    ## Why is this bad?
    Boost calls `react()` only for the events listed as custom reactions, so this one is
    never called: the method is dead, and the event is handled by an outer state or
    discarded, which is rarely what its author meant. The Boost.Statechart viewer
    reported this as a warning.

    ## Example
    ```cpp
    struct Focused : sc::simple_state< Focused, Shooting > {
      typedef sc::transition< EvShutterRelease, NotShooting > reactions;
      sc::result react( const EvShutterFull & ) { return transit< Storing >(); }
    };
    ```

    ## Use instead
    ```cpp
    struct Focused : sc::simple_state< Focused, Shooting > {
      typedef mpl::list<
        sc::transition< EvShutterRelease, NotShooting >,
        sc::custom_reaction< EvShutterFull >
      > reactions;
      sc::result react( const EvShutterFull & ) { return transit< Storing >(); }
    };
    ```
    """
    for state in model.states():
        if state.unresolved:
            continue  # the reactions list as seen may be incomplete
        listed = {r.event for r in state.reactions if r.kind == "custom"}
        for method in state.react_methods:
            if method.event and method.event not in listed:
                event = model.name(method.event)
                yield check.RULE.about(
                    state,
                    f"react( const {event} & ) of state '{state.name}' is never called: "
                    f"its reactions list no custom_reaction< {event} >",
                    at=method.location,
                )
