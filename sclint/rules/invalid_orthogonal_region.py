from __future__ import annotations

from sclint.findings import Related
from sclint.rules import rule


@rule("SC402", "invalid-orthogonal-region", "error")
def check(model):
    """A state placed in a region its outer state does not have.

    ## What it does
    Reports a state whose context is `Outer::orthogonal< N >` when `Outer` lists fewer
    than N + 1 inner initial states (its regions), and an outer state that has inner
    states but names no inner initial state at all.

    ## Why is this bad?
    Every region needs an initial state, which Boost.Statechart enters with its outer
    state; a region with no initial state could never be entered. Boost rejects both
    with a static assertion inside its headers, whose message does not say which state
    is wrong.

    ## Example
    ```cpp
    struct Active : sc::simple_state< Active, Keyboard,
      mpl::list< NumLockOff, CapsLockOff > > {};                // regions 0 and 1
    struct ScrollLockOff : sc::simple_state<
      ScrollLockOff, Active::orthogonal< 2 > > {};             // no region 2
    ```

    ## Use instead
    Give the outer state one initial state per region:
    ```cpp
    struct Active : sc::simple_state< Active, Keyboard,
      mpl::list< NumLockOff, CapsLockOff, ScrollLockOff > > {};
    ```
    """
    for machine in model.machines.values():
        for outer in machine.states.values():
            if outer.unresolved:
                continue  # its inner initial states may be what sclint could not read
            inner = [s for s in machine.children(outer.usr) if not s.unresolved]
            regions = len(outer.initial)
            if not regions and any(s.declared_region is None for s in inner):
                yield check.RULE.about(
                    outer,
                    f"state '{outer.name}' has inner states but no inner initial state",
                    related=tuple(
                        Related(s.location, f"'{s.name}' is an inner state of '{outer.name}'")
                        for s in inner
                        if s.declared_region is None
                    ),
                )
            for state in inner:
                if state.declared_region is not None and state.declared_region >= regions:
                    yield check.RULE.about(
                        state,
                        f"state '{state.name}' is in region {state.declared_region} of '{outer.name}', "
                        f"which has {_regions(regions)}",
                        related=(Related(outer.location, f"'{outer.name}' declares its inner initial states here"),),
                    )


def _regions(count: int) -> str:
    if count == 0:
        return "no regions"
    return "1 region (0)" if count == 1 else f"{count} regions (0 to {count - 1})"
