from __future__ import annotations

from sclint.rules import rule


@rule("SC204", "custom-reaction-without-react", "error")
def check(model):
    """A state lists `custom_reaction< E >` but declares no `react( const E & )`.

    ## What it does
    Reports a custom reaction whose state has no `react()` member taking its event.
    (A `react()` that is declared but defined in no analysed file is not reported: it
    may live in a file sclint was not given.)

    ## Why is this bad?
    Boost calls `react( const E & )` when the event arrives; without it the state does
    not compile as soon as the machine is instantiated (and the compiler's message
    points deep into Boost's headers). The Boost.Statechart viewer reported this as an
    error.

    ## Example
    ```cpp
    struct Orange : sc::state< Orange, Running > {
      typedef sc::custom_reaction< EvTimeout > reactions;
      Orange( my_context ctx ) : my_base( ctx ) {}
    };
    ```

    ## Use instead
    ```cpp
    struct Orange : sc::state< Orange, Running > {
      typedef sc::custom_reaction< EvTimeout > reactions;
      Orange( my_context ctx ) : my_base( ctx ) {}
      sc::result react( const EvTimeout & ) { return transit< Red >(); }
    };
    ```
    """
    for state in model.states():
        if state.unresolved:
            continue
        handled = {method.event for method in state.react_methods}
        for reaction in state.reactions:
            if reaction.kind == "custom" and reaction.event and reaction.event not in handled:
                event = model.name(reaction.event)
                yield check.RULE.about(
                    state,
                    f"state '{state.name}' lists custom_reaction< {event} > but has no react( const {event} & )",
                    at=reaction.location,
                )
