from __future__ import annotations

from sclint.rules import rule

#: The history modes of a state (``has_..._history``) that let each kind of history target in.
ENABLING = {"shallow": ("shallow", "full"), "deep": ("deep", "full")}


@rule("SC403", "history-not-enabled", "error")
def check(model):
    """A transition to a history whose outer state does not keep that history.

    ## What it does
    Reports a `sc::transition< E, sc::shallow_history< D > >` (or `deep_history`) where
    the state containing `D` is not declared with `sc::has_shallow_history` (or
    `sc::has_deep_history`) or `sc::has_full_history`.

    ## Why is this bad?
    Boost.Statechart rejects it with a static assertion deep inside its headers once the
    machine is instantiated; the reason is hard to find in the compiler's template
    backtrace. Until something instantiates the machine, the code even compiles.

    ## Example
    ```cpp
    struct Playing : sc::simple_state< Playing, Player, First > {};
    struct Paused : sc::simple_state< Paused, Player > {
      typedef sc::transition< EvResume, sc::shallow_history< First > > reactions;
    };
    ```

    ## Use instead
    Enable the history mode in the outer state:
    ```cpp
    struct Playing : sc::simple_state<
      Playing, Player, First, sc::has_shallow_history > {};
    ```
    """
    for machine in model.machines.values():
        for state in machine.states.values():
            for reaction in state.reactions:
                if reaction.history not in ENABLING:
                    continue
                for default in reaction.targets:
                    inner = machine.states.get(default)
                    if inner is None:
                        continue  # not a state of this machine: transition-to-foreign-state
                    outer = machine.states.get(inner.parent)
                    if outer is not None and outer.unresolved:
                        continue  # its history mode may be what sclint could not read
                    if outer is not None and outer.history in ENABLING[reaction.history]:
                        continue
                    owner = f"'{outer.name}'" if outer is not None else f"the machine '{machine.name}'"
                    yield check.RULE.about(
                        state,
                        f"transition to {reaction.history}_history< {inner.name} >, but {owner} "
                        f"does not enable {reaction.history} history",
                        at=reaction.location,
                    )
