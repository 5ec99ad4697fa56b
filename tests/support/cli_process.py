"""Running the real command line in a child process, as CI does, and judging what it
left: exit code, stderr lines, the SARIF log.  Shared by the hostile-input, atomic-output
and fuzzing tests."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from sarif_schema import VALIDATOR

#: A machine with one state nothing enters: its SC101 warning shows that a file's results
#: survive whatever its neighbours on the command line do.
GOOD_CHART = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/transition.hpp>

namespace sc = boost::statechart;

struct EvGo : sc::event< EvGo > {};
struct Idle;
struct Busy;
struct Orphan;
struct Machine : sc::state_machine< Machine, Idle > {};
struct Idle : sc::simple_state< Idle, Machine > {
  typedef sc::transition< EvGo, Busy > reactions;
};
struct Busy : sc::simple_state< Busy, Machine > {
  typedef sc::transition< EvGo, Idle > reactions;
};
struct Orphan : sc::simple_state< Orphan, Machine > {
  typedef sc::transition< EvGo, Idle > reactions;
};
"""
#: Where GOOD_CHART's SC101 is reported (the line of ``struct Orphan :``).
GOOD_FINDING_LINE = GOOD_CHART.splitlines().index("struct Orphan : sc::simple_state< Orphan, Machine > {") + 1


def sclint_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "sclint", *args]


def run_sclint(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    """``python -m sclint ARGS`` in ``cwd``, its output as bytes decoded leniently (a
    hostile file name may be in it)."""
    done = subprocess.run(sclint_command(*args), cwd=cwd, capture_output=True, timeout=timeout)
    return subprocess.CompletedProcess(
        done.args, done.returncode, done.stdout.decode("utf-8", "replace"), done.stderr.decode("utf-8", "replace")
    )


def error_lines(stderr: str) -> list[str]:
    """The ``sclint: error:`` lines, after checking that stderr holds nothing but those
    and the one summary line: no traceback, no stray output."""
    assert "Traceback" not in stderr, stderr
    lines = stderr.splitlines()
    errors = [line for line in lines if line.startswith("sclint: error: ")]
    others = [line for line in lines if not line.startswith("sclint: error: ")]
    assert len(others) <= 1, f"more than the summary on stderr:\n{stderr}"
    return errors


def sarif_log(path: Path) -> dict:
    """The log at ``path``, after checking it against the SARIF 2.1.0 schema."""
    log = json.loads(path.read_text(encoding="utf-8"))
    errors = sorted(VALIDATOR.iter_errors(log), key=str)
    assert not errors, "\n".join(f"{list(e.absolute_path)}: {e.message}" for e in errors)
    return log


def notifications(log: dict) -> list[str]:
    (invocation,) = log["runs"][0]["invocations"]
    return [n["message"]["text"] for n in invocation["toolExecutionNotifications"]]


def results(log: dict) -> list[tuple[str, str, int]]:
    """(rule, file, line) of each result."""
    found = []
    for result in log["runs"][0]["results"]:
        physical = result["locations"][0]["physicalLocation"]
        line = physical.get("region", {}).get("startLine", 0)
        found.append((result["ruleId"], physical["artifactLocation"]["uri"], line))
    return found


def children(pid: int) -> list[int]:
    """The processes ``pid`` has forked and not yet reaped (sclint's workers)."""
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            found += [int(child) for child in (task / "children").read_text().split()]
        except OSError:  # the thread ended meanwhile
            pass
    return found
