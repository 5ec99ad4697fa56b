from __future__ import annotations

from sclint.rules import rule


@rule("SC202", "missing-reactions-typedef", "note")
def check(model):
    """A state has no `reactions` typedef, so it reacts to no event itself.

    ## What it does
    Reports a state that declares no member type named `reactions`. This is the check
    the Boost.Statechart viewer printed as a warning; sclint makes it a note, because
    many valid states are left only through an outer state's reactions (the `Storing`
    state of Boost's Camera example). A state that can never be left at all gets
    `dead-end-state` instead, and a reaction list under another name gets
    `misnamed-reactions-typedef`.

    ## Why is this bad?
    It is not always wrong, but it is worth a look: a state without reactions relies
    entirely on its outer states, and a forgotten typedef looks exactly like this.

    ## Example
    ```cpp
    struct Storing : sc::simple_state< Storing, Shooting > {
      Storing() { std::cout << "Picture taken!\\n"; }
    };
    ```

    ## Use instead
    When the outer state's reactions are what is meant, say so with a suppression:
    ```cpp
    struct Storing : sc::simple_state< Storing, Shooting > {  // NOSCLINT(missing-reactions-typedef)
      Storing() { std::cout << "Picture taken!\\n"; }
    };
    ```
    """
    for state in model.states():
        # an unresolved state may get its reactions from where sclint cannot see;
        # a misnamed list is reported, more precisely, by SC203
        if not state.has_reactions_typedef and not state.unresolved and not state.misnamed_reactions:
            yield check.RULE.about(
                state, f"state '{state.name}' has no reactions typedef: it reacts to no event itself"
            )
