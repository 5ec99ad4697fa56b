from __future__ import annotations

from sclint.findings import Related
from sclint.rules import rule


@rule("SC404", "transition-to-foreign-state", "error")
def check(model):
    """A transition whose target is not a state of the same machine.

    ## What it does
    Reports a transition, or a `transit<>()` in a custom reaction's `react()`, whose
    target is a state of another machine or a class that is no state at all.

    ## Why is this bad?
    A state machine can only enter its own states. Boost.Statechart rejects such a
    transition with a long template error once the machine is instantiated; with two
    machines in one program, the usual cause is a state name that exists in both.

    ## Example
    ```cpp
    struct Idle : sc::simple_state< Idle, Pump > {
      typedef sc::transition< EvStart, Heating > reactions;  // Heating is Boiler's
    };
    ```

    ## Use instead
    Target a state of the same machine, and post an event to the other machine to
    change its state:
    ```cpp
    struct Idle : sc::simple_state< Idle, Pump > {
      typedef sc::transition< EvStart, Pumping > reactions;
    };
    ```
    """
    for machine in model.machines.values():
        for state in machine.states.values():
            if state.unresolved:
                continue  # a target may be what sclint could not resolve
            for reaction in state.reactions:
                for target in reaction.targets:
                    if target in machine.states:
                        continue
                    foreign = model.state(target)
                    if foreign is None:
                        yield check.RULE.about(
                            state,
                            f"transition from '{state.name}' to '{model.name(target)}', which is not a state",
                            at=reaction.location,
                        )
                        continue
                    yield check.RULE.about(
                        state,
                        f"transition from '{state.name}' to '{foreign.name}', a state of machine "
                        f"'{model.name(foreign.machine)}', not of '{machine.name}'",
                        at=reaction.location,
                        related=(Related(foreign.location, f"'{foreign.name}' is declared here"),),
                    )
