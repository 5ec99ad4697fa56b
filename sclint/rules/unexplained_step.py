from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from sclint.findings import Related, Subject
from sclint.model import Location
from sclint.rules import rule

if TYPE_CHECKING:
    from sclint.replay import Unexplained


@rule("SC601", "unexplained-step", "error", phase="recording")
def check(steps: Iterable[Unexplained]):
    """A step of a recorded run that the model of its machine cannot explain.

    ## What it does
    `sclint trace check` replays a recording of a running machine (written by
    `sclint/trace.hpp`, docs/trace-format.md) through the model, one record at a time,
    as Boost.Statechart would run it. It reports each record that no way of the model
    explains: after that event, from the states active before it, the model allows
    some configurations and the run reached another one (or took another event from
    the machine's queue). The finding is at the recording's line; its notes are the
    reactions of the states active before the step that could take the event. The
    replay then goes on from the states the run recorded, so one mismatch is reported
    once. `sclint check` never reports it: it needs a recording.

    ## Why is this bad?
    The run did something the code, as sclint reads it, cannot do: the recording is
    of an older or newer build than the sources, a reaction's behaviour depends on
    something sclint did not see (code it did not analyse, a `react()` whose result it
    cannot read), the machine was driven around the recorder, or the recording was
    edited. Each of these makes the diagram, the table and the rules describe another
    machine than the one that ran.

    ## Example
    The sources say that `EvStop` takes `Running` to `Stopped`:
    ```cpp
    struct Running : sc::simple_state< Running, Watch > {
      typedef sc::transition< EvStop, Stopped > reactions;
    };
    ```
    but the run, built before that change, went to `Paused`:
    ```json
    {"schema":"sclint-trace/1","machine":"Watch","instance":1,"seq":3,"time_ns":1717171717000061000,"kind":"event","event":"EvStop","queue":"folded","states":[["Paused"]]}
    ```

    ## Use instead
    Record a build of the sources you check (rebuild, record again), or check the
    recording against the revision it was built from. When the machine is driven
    outside the recorder too, drive it only through the recorder
    (`rec.process_event( EvStop() )`), so that every step is recorded.
    """
    for step in steps:
        yield check.RULE.finding(
            step.message,
            Location(step.recording, step.line, 1),
            Subject.of(step.machine),
            tuple(Related(reaction.location, said) for reaction, said in step.candidates),
        )
