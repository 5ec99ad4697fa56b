from __future__ import annotations

from sclint.rules import rule


@rule("SC203", "misnamed-reactions-typedef", "warning")
def check(model):
    """A reaction list is declared under a name other than `reactions`, which Boost ignores.

    ## What it does
    Reports a member type of a state whose type is a reaction or a list of reactions
    but whose name is not `reactions` (`reaction`, `Reactions`, `reactons`), when the
    state has no `reactions` typedef. A state that has one may build it from other
    named lists (`typedef my_list reactions;`), so those are left alone.

    ## Why is this bad?
    Boost.Statechart looks for a member named exactly `reactions` and silently uses an
    empty list when there is none: the state compiles, and reacts to nothing.

    ## Example
    ```cpp
    struct Idle : sc::simple_state< Idle, Machine > {
      typedef sc::transition< EvStart, Running > reaction;
    };
    ```

    ## Use instead
    ```cpp
    struct Idle : sc::simple_state< Idle, Machine > {
      typedef sc::transition< EvStart, Running > reactions;
    };
    ```
    """
    for state in model.states():
        if state.has_reactions_typedef:
            continue
        for member in state.misnamed_reactions:
            yield check.RULE.about(
                state,
                f"'{member.member}' in state '{state.name}' is a reaction list, but Boost only "
                "reads one named 'reactions'",
                at=member.location,
            )
