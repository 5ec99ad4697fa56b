"""Output formats: pure functions of (model, findings) returning str or bytes; none prints."""

from collections.abc import Callable

from sclint.model import Reaction, State


def listed_reactions(state: State, display: Callable[[str], str], drawn: Callable[[Reaction], list]) -> list[str]:
    """The reactions a diagram lists in the state rather than draws as edges, as the
    document writes them: ``E / defer``, ``E / in state``, and custom reactions that
    ``drawn`` gives no edge (they only discard, forward or defer)."""
    lines = []
    for reaction in state.reactions:
        event = display(reaction.event)
        if reaction.kind == "deferral":
            lines.append(f"{event} / defer")
        elif reaction.kind == "in_state":
            lines.append(f"{event} / in state" + (f": {display(reaction.action)}" if reaction.action else ""))
        elif reaction.kind == "custom" and not drawn(reaction):
            lines.append(f"{event} / {', '.join(sorted(reaction.results)) or 'react()'}")
    return lines
