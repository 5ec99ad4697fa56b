"""Where the time of one large translation unit goes, phase by phase, in one process.

    python bench/generate.py /tmp/big --big 1000
    python bench/phases.py /tmp/big/big.cpp -- -I/tmp/big

Prints the seconds of libclang's parse, of the fact extraction (the walk over the
project's cursors), and of what follows the facts: the model (merge), all rules, and
the dot drawing; and the last three as a total beyond the parse and the extraction.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sclint.analyzer import Request, libclang, plan  # noqa: E402
from sclint.analyzer.extract import Extractor  # noqa: E402
from sclint.analyzer.merge import Merger  # noqa: E402
from sclint.reporters.dot import to_dot  # noqa: E402
from sclint.rules import run_all  # noqa: E402


def main() -> None:
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1 :] if "--" in argv else []
    paths = argv[: argv.index("--")] if "--" in argv else argv
    (command,) = plan(Request(paths=paths, extra_args=extra, use_database=False))
    phases = {}

    def timed(name, work):
        start = time.perf_counter()
        result = work()
        phases[name] = time.perf_counter() - start
        return result

    tu = timed("parse", lambda: libclang.parse(command.file, list(command.args)))
    facts = timed("extract", lambda: Extractor(tu).run())
    tu = None  # free the TU before the model is built, as the analyzer does
    merger = Merger()
    model = timed("model", lambda: (merger.add(facts), merger.build())[1])
    findings = timed("rules", lambda: run_all(model))
    timed("dot", lambda: to_dot(model, findings))
    states = sum(len(m.states) for m in model.machines.values())
    print(f"{command.file}: {states} states, {len(model.reactions())} reactions, {len(findings)} findings")
    for name, seconds in phases.items():
        print(f"{name:10} {seconds:7.3f} s")
    print(f"{'model+rules+dot':10} {phases['model'] + phases['rules'] + phases['dot']:7.3f} s")


if __name__ == "__main__":
    main()
