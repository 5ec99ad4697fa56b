"""``sclint path``: the shortest event sequence that takes a machine into a state."""

from __future__ import annotations

import argparse
import difflib

from sclint.cli import EXIT_CLEAN, EXIT_FAILURE, EXIT_FINDINGS, UsageError
from sclint.cli.inputs import (
    add_input_arguments,
    add_machine_argument,
    analyze_showing_progress,
    chosen_machines,
    print_failures,
    session_of,
)
from sclint.cli.output import write_output
from sclint.model import Machine, Model, State
from sclint.reporters import path as path_reporter


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "path")
    add_machine_argument(parser, "search")
    parser.add_argument(
        "--to",
        required=True,
        metavar="STATE",
        help="the state to get to: its name, qualified or not, when no other state of the machine has it",
    )
    parser.add_argument(
        "--from",
        dest="start",
        metavar="STATE",
        help="start where this state is first active (default: from initiate())",
    )
    parser.add_argument("--format", choices=path_reporter.FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 0 when a sequence was found, 1 when none (the reason said), 2 for a state
    name that is unknown or ambiguous, or files that gave no facts."""
    from sclint.simulator import Simulator, route

    session = session_of(args, extra)
    model = analyze_showing_progress(session)
    print_failures(model)
    machines = chosen_machines(model, session, args.machine)
    machine, target = find_state(model, machines, args.to)
    start = None if args.start is None else find_state(model, [machine], args.start)[1]
    found = route(Simulator(model, machine), target.usr, via=None if start is None else start.usr)
    reason = None if found.edges is not None else why_not(model, machine, target, start, found)
    write_output(args.output, path_reporter.render(model, machine, target, start, found, reason, args.format))
    if model.failures:
        return EXIT_FAILURE  # a missing unit may hold the way in
    return EXIT_CLEAN if found.edges is not None else EXIT_FINDINGS


def find_state(model: Model, machines: list[Machine], name: str) -> tuple[Machine, State]:
    """The one state of the machines named ``name``: its qualified name or a ``::``
    suffix of it.  Unknown or ambiguous: a usage error naming the candidates."""
    candidates = [
        (machine, state) for machine in machines for state in machine.states.values() if names_state(state.name, name)
    ]
    if len(candidates) == 1:
        return candidates[0]
    where = f"machine '{machines[0].name}'" if len(machines) == 1 else "the machines"
    if candidates:
        listed = ", ".join(f"'{state.name}' ({machine.name})" for machine, state in candidates)
        raise UsageError(f"state '{name}' is ambiguous in {where}: {listed}; name one of them in full or use --machine")
    known = sorted({state.name for machine in machines for state in machine.states.values()})
    short = {state.rpartition("::")[2]: state for state in known}
    close = difflib.get_close_matches(name.rpartition("::")[2], list(short), n=5, cutoff=0.6)
    shown = [short[c] for c in close] if close else known[:20]
    more = "" if close or len(known) <= 20 else f" and {len(known) - 20} more"
    hint = "did you mean" if close else "states"
    raise UsageError(f"no state named '{name}' in {where} ({hint}: {', '.join(shown) or 'none'}{more})")


def names_state(qualified: str, name: str) -> bool:
    return qualified == name or qualified.endswith("::" + name.removeprefix("::"))


def why_not(model: Model, machine: Machine, target: State, start: State | None, found) -> str:
    """Why no sequence was found, in one sentence: unreachable-state's reason when it
    reports the state (or an outer one), else what the search covered."""
    from sclint.rules import unreachable_state

    if start is None or found.lead:
        for finding in unreachable_state.check(model.with_machines([machine.usr])):
            usr = finding.subject.usr
            if usr == target.usr or usr in machine.ancestors(target.usr):
                return finding.message
    if start is not None and not found.lead:
        goal, origin = start, "initiate()"
    else:
        goal, origin = target, "initiate()" if start is None else f"where '{start.name}' is first active"
    searched = f"{found.searched:,} configuration" + ("" if found.searched == 1 else "s")
    if found.complete:
        return (
            f"no sequence of the machine's events makes '{goal.name}' active from {origin} ({searched}, all there are)"
        )
    stops = [edge.outcome.limit for edge in found.stopped][:1]
    return (
        f"no sequence found that makes '{goal.name}' active from {origin} within the search ({searched}; "
        f"{'; '.join(found.bounds + stops)}): one may exist beyond it"
    )
