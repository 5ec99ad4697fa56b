from __future__ import annotations

from sclint.findings import Related, Subject
from sclint.model import Timer
from sclint.rules import rule
from sclint.rules._semantics import may_be_active_together
from sclint.rules._timers import STOPPED_ON_EXIT, timers_in_known_machines


@rule("SC503", "timer-restarted-without-stop", "warning")
def check(model):
    """An asio timer armed again while its earlier wait may be pending, whose handler
    does not check for operation_aborted.

    ## What it does
    For each asio timer (`deadline_timer`, `steady_timer`, `system_timer`) armed in two
    places of a machine, or in a reaction that may run twice, reports the later arming
    when it can run while the earlier wait is pending (its state may be active then, or
    the earlier wait is not stopped when its state is exited) and the earlier wait's
    handler posts without checking its error code. `expires_after`, `expires_from_now`
    and `expires_at` cancel the pending wait, and asio calls its handler with
    `operation_aborted`. The thesis' `runTimer` is left alone: its timer list replaces a
    running timer of the same number.

    ## Why is this bad?
    Two timeouts run at once: the cancelled wait delivers its event at once, and the new
    one delivers it again when it expires. A debounce that should fire after the last
    bounce fires at the first.

    ## Example
    ```cpp
    sc::result react( const EvBounce & ) {
      settle.expires_after( std::chrono::milliseconds( 400 ) );
      settle.async_wait( [ &button = outermost_context() ]( const boost::system::error_code & ) {
        button.process_event( EvSettled() );
      } );
      return discard_event();
    }
    ```

    ## Use instead
    Return from the handler of a cancelled wait:
    ```cpp
    settle.async_wait( [ &button = outermost_context() ]( const boost::system::error_code & ec ) {
      if ( ec != boost::asio::error::operation_aborted )
        button.process_event( EvSettled() );
    } );
    ```
    """
    seen = set()
    for machine, reachable, later, later_state in timers_in_known_machines(model):
        if later.api == "runTimer" or later.in_handler or later.location in seen:
            continue
        for earlier in machine.timers:
            if earlier.timer != later.timer or earlier.checks_error or earlier.state not in reachable:
                continue
            if not _may_run_while_pending(machine, earlier, later):
                continue
            seen.add(later.location)
            events = ", ".join(f"'{model.name(e)}'" for e in earlier.events)
            armed = f"'{model.name(earlier.state)}'" if earlier.state else "its machine"
            yield check.RULE.finding(
                f"the timer '{later.name}' is armed again here while its wait armed in {armed} may be pending, "
                f"and its handler does not check for operation_aborted: the cancelled wait still delivers {events}",
                later.location,
                subject=Subject.of(later_state),
                related=(Related(earlier.location, "the earlier wait is armed here"),) if earlier is not later else (),
            )
            break


def _may_run_while_pending(machine, earlier: Timer, later: Timer) -> bool:
    """Whether ``later``'s code may run while ``earlier``'s wait is pending."""
    if earlier.on_exit not in (*STOPPED_ON_EXIT, "destroyed"):
        return True  # pending whatever state is active
    if later.context == "entry" and (later.state == earlier.state or later.state in machine.ancestors(earlier.state)):
        return False  # entering it (or an outer state) means the earlier state was exited
    if later.context == "exit" or later.state is None or earlier.state is None:
        return False
    return may_be_active_together(machine, later.state, earlier.state)
