from __future__ import annotations

from sclint.findings import Related, Subject
from sclint.rules import rule
from sclint.rules._behaviour import assumed, explored_machines, how_edge_gets_there, states_of


@rule("SC104", "posted-event-discarded", "warning")
def check(model):
    """An event a state's code posts that no state active then reacts to: Boost discards it.

    ## What it does
    Runs each machine as Boost.Statechart does (sclint's simulator, from `initiate()`
    through every sequence of the events its reactions name) and reports a
    `post_event()` in a state's constructor, destructor or `react()`, or in a
    reaction's action, whose event finds, when Boost processes it, no active state that
    reacts to it or defers it: not the innermost states, not their outer states, not the
    states of another region. Boost then discards it (`unconsumed_event()`). The note
    names the states active then, in Boost's order, and the shortest sequence of events
    that leads there; when that depends on what the model cannot decide (the result a
    `react()` returns, a post under a condition), it says what it assumed.

    A posted event is processed after the reaction that posted it is complete: a
    transition's exit and entry actions have all run, so the states active then are
    those the transition entered. The search covers up to 10,000 configurations of a
    machine. A machine with facts read from tokens (a partial build) or not resolved is
    skipped, and so is every machine when a file gave no facts.

    ## Why is this bad?
    The event was posted to move the machine on; discarded, it does nothing, and the
    machine stays where the code meant it to leave. Often the state that should react
    has already been left, or is not entered yet, when the event comes to be processed.

    ## Example
    ```cpp
    struct Heating : sc::state< Heating, Oven > {
      typedef sc::transition< EvHot, Baking > reactions;
      Heating( my_context ctx ) : my_base( ctx ) {}
      ~Heating() { post_event( EvHot() ); }  // processed once Heating is left: nobody takes it
    };
    ```

    ## Use instead
    Post the event where a state that reacts to it is active when it is processed:
    ```cpp
    struct Heating : sc::state< Heating, Oven > {
      typedef sc::transition< EvHot, Baking > reactions;
      Heating( my_context ctx ) : my_base( ctx ) { post_event( EvHot() ); }
    };
    ```
    """
    for exploration in explored_machines(model):
        reported = set()
        for edge in exploration.edges:
            for dispatch in edge.outcome.dispatches:
                post = dispatch.post
                if dispatch.result != "unconsumed" or post is None or post.location in reported:
                    continue
                reported.add(post.location)
                event = model.name(post.event)
                where = model.state(dispatch.leaves[0]).location if dispatch.leaves else post.location
                yield check.RULE.finding(
                    f"event '{event}' posted here is discarded: no state active when it is processed "
                    "reacts to it or defers it",
                    post.location,
                    subject=Subject.of_event_usr(model, post.event),
                    related=(
                        Related(
                            where,
                            f"active then: {states_of(model, dispatch.leaves)}, after "
                            f"{how_edge_gets_there(model, exploration, edge)}{assumed(model, edge)}",
                        ),
                    ),
                )
