from __future__ import annotations

from sclint.rules import rule


@rule("SC401", "crtp-mismatch", "error")
def check(model):
    """A state passes another class as the first argument of `simple_state<>` or `state<>`.

    ## What it does
    Reports `struct A : sc::simple_state< B, ... >` (or `sc::state< B, ... >`) where `B`
    is not `A`. The first argument is the curiously recurring template parameter: the
    state class itself.

    ## Why is this bad?
    Boost casts the state to the class it is given, so every reaction, `react()` and
    entry action runs on an object of the wrong type; usually it is a copied state whose
    first argument was not renamed, and the copy behaves as the original.

    ## Example
    ```cpp
    struct Green : sc::simple_state< Red, Running > {
      typedef sc::transition< EvTimeout, Orange > reactions;
    };
    ```

    ## Use instead
    ```cpp
    struct Green : sc::simple_state< Green, Running > {
      typedef sc::transition< EvTimeout, Orange > reactions;
    };
    ```
    """
    for state in model.states():
        if state.crtp_argument is not None:
            yield check.RULE.about(
                state,
                f"state '{state.name}' passes '{state.crtp_argument}' to {state.base}<>: "
                f"the first argument must be '{state.name}' itself",
            )
