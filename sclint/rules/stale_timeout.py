from __future__ import annotations

from sclint.findings import Related, Subject
from sclint.rules import rule
from sclint.rules._timers import STOPPED_ON_EXIT, inside, own_deliveries, reacting, timers_in_known_machines


@rule("SC502", "stale-timeout", "warning")
def check(model):
    """A timeout that outlives the state that armed it and fires in another.

    ## What it does
    Reports a timer armed in a reachable state whose event can still reach its machine
    once the state is exited, when a state outside the arming one reacts to that event:
    - the timer is neither stopped nor cancelled in the state's destructor (for the
      thesis' `runTimer`, its TimedSimpleState and TimedState do that for the state's own
      timers);
    - or it is an asio timer cancelled (or destroyed with the state) on exit, but its
      handler posts the event without checking for `operation_aborted`, with which asio
      calls the handler of a cancelled wait.

    Also reported: an asio handler that holds the arming state's `this` when the timer
    is not stopped on exit, whatever the event. Timers that deliver to another machine,
    timers whose facts sclint read from tokens or could not resolve, and machines whose
    reachability is unknown are left alone.

    ## Why is this bad?
    The timeout meant for one state arrives in another that reacts to the same event (a
    dial limit that hangs up a line that came up, a blink in a lamp that stopped
    blinking), and a handler that reaches the state through its `this` reads a destroyed
    object (AddressSanitizer: heap-use-after-free).

    ## Example
    ```cpp
    struct Dialing : sc::state< Dialing, Modem > {
      Dialing( my_context ctx ) : my_base( ctx ) {
        Modem & modem = outermost_context();
        modem.limit.expires_after( std::chrono::milliseconds( 60 ) );
        modem.limit.async_wait( [ &modem ]( const boost::system::error_code & ec ) {
          if ( !ec ) modem.process_event( EvTimeout() );
        } );
      }  // and Online reacts to EvTimeout too
    };
    ```

    ## Use instead
    Cancel the timer when the state is exited, and check the error code before posting:
    ```cpp
    struct Dialing : sc::state< Dialing, Modem > {
      Dialing( my_context ctx ) : my_base( ctx ) { /* as above */ }
      ~Dialing() { outermost_context().limit.cancel(); }
    };
    ```
    """
    for machine, reachable, timer, state in timers_in_known_machines(model):
        stopped = timer.on_exit in STOPPED_ON_EXIT or timer.on_exit == "destroyed"
        asio = timer.api != "runTimer"
        if asio and timer.uses_this and not stopped:
            yield check.RULE.finding(
                f"the handler of the timer '{timer.name}' armed in '{state.name}' uses the state's this after "
                f"'{state.name}' may have been exited: the timer is not stopped when '{state.name}' is exited",
                timer.location,
                subject=Subject.of(state),
            )
            continue
        if stopped and not (asio and not timer.checks_error):
            continue  # it delivers only while the state is active
        outside = [machine.states[o] for o in sorted(reachable) if not inside(machine, o, state.usr)]
        for event in dict.fromkeys(d.event for d in own_deliveries(machine, timer)):
            others = reacting(outside, event)
            if not others:
                continue
            name, first = model.name(event), others[0]
            if stopped:
                message = (
                    f"the handler of the timer '{timer.name}' armed in '{state.name}' posts '{name}' without "
                    f"checking for operation_aborted: the wait is cancelled when '{state.name}' is exited, "
                    f"and '{name}' then reaches '{first.name}', which reacts to it"
                )
            else:
                message = (
                    f"the timer '{timer.name}' armed in '{state.name}' is not stopped when '{state.name}' is "
                    f"exited: its event '{name}' can fire in '{first.name}', which reacts to it"
                )
            related = tuple(Related(other.location, f"'{other.name}' reacts to '{name}' here") for other in others)
            yield check.RULE.finding(message, timer.location, subject=Subject.of(state), related=related)
