"""Where one ``sclint check`` spends its wall time, as marks on one run's timeline.

    python bench/timeline.py [--repeat 3] -- check --jobs 1 --no-cache FOLDER

Runs the command in this process, the way the ``sclint`` script does (its collector
threshold too, but not its end, which comes after the last mark), and prints the
milliseconds since the script started at which: the command line's modules were
imported (then the analyzer's and the findings memo's, which the command would import
later), the plan was made, the findings memo was read, each worker was forked and gave
its result, the work done while the workers parse (``Request.while_parsing``) began
and ended, the model was merged, and the command returned.  The interpreter's own start
(``python -c pass``, bench/startup.py) comes before the first mark.  Benchmarks are not
tests: nothing here asserts a time.
"""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
import time

START = time.perf_counter()
MARKS: list[tuple[float, str]] = []


def mark(what: str) -> None:
    MARKS.append(((time.perf_counter() - START) * 1000, what))


def marked(owner, name: str, what: str, before: bool = False) -> None:
    """Mark each call of ``owner.name``, when it returns (or, ``before``, when it starts)."""
    function = getattr(owner, name)

    def wrapper(*args, **kwargs):
        if before:
            mark(what)
        result = function(*args, **kwargs)
        if not before:
            mark(what)
        return result

    setattr(owner, name, wrapper)


def timeline(argv: list[str]) -> None:
    import gc

    from sclint import cli

    gc.set_threshold(cli.START_COLLECTION_THRESHOLD)  # as cli.entry_point() does

    mark("the command line's modules imported")
    import sclint.analyzer
    from sclint import memo
    from sclint.analyzer import run, runner

    mark("the analyzer's and the findings memo's modules imported")
    for owner in (sclint.analyzer, run):  # the command line's calls, and the run's own
        marked(owner, "plan", "plan made")
    marked(memo.FindingsMemo, "get", "findings memo read")
    marked(runner._Running, "__init__", "worker forked", before=True)
    marked(runner._Running, "collect", "worker's result read")
    marked(run.Analysis, "model", "model merged")
    marked(cli, "import_linting", "while parsing: imports begin", before=True)
    marked(cli, "import_linting", "while parsing: imports end")
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        cli.main(argv)
    mark("command returned")


def main() -> None:
    argv = sys.argv[1:]
    repeat = 1
    if argv[:1] == ["--repeat"]:
        repeat, argv = int(argv[1]), argv[2:]
    if argv[:1] == ["--"]:
        argv = argv[1:]
    if repeat > 1:  # each run in a fresh interpreter: imports are what is measured
        for _ in range(repeat):
            subprocess.run([sys.executable, __file__, "--", *argv], check=False)
        return
    timeline(argv)
    print(" ".join(argv))
    for at, what in MARKS:
        print(f"{at:9.1f} ms  {what}")


if __name__ == "__main__":
    main()
