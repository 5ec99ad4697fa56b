from __future__ import annotations

from sclint.findings import Finding, Subject
from sclint.model import Diagnostic, Location, project_errors
from sclint.rules import rule


@rule("SC001", "clang-diagnostic", "error")
def check(model):
    """Clang could not compile a project file, so the model may miss what follows the error.

    ## What it does
    Reports clang's own errors (and fatal errors, such as a missing include) located in
    the analysed project's files. Errors inside system or Boost headers are left out:
    they are reported where the project's code caused them.

    ## Why is this bad?
    Code that does not compile is not what will run, and clang skips what it cannot
    parse: a state whose base class did not resolve is missing from the model, so other
    rules may stay silent about it or judge the machine without it.

    ## Example
    ```cpp
    #include "timers.hpp"  // error: 'timers.hpp' file not found

    struct Idle : sc::simple_state< Idle, Machine > {
      typedef sc::transition< EvStart, Running > reactions;
    };
    ```

    ## Use instead
    Give sclint the flags the compiler gets: `sclint check -p build` reads the build's
    `compile_commands.json`, or pass them after `--` (`sclint check src -- -Iinclude`).
    A header that the database's flags do not find is most often one the build
    generates: it exists once the build has run.

    A missing header is reported once for each `#include` that could not be found;
    the errors that follow it in a file (often hundreds: every type it declared is
    unknown) are summed up in one finding at the first of them.  `sclint check -v`
    lists them all, and `--format json` gives them under `diagnostics`.
    """
    errors = project_errors(model.diagnostics)
    # errors are summed up as the missing headers' doing only when one is reported:
    # one missed in a system header is nobody's to fix here
    shown_missing = any(d.missing_header is not None for d in errors)
    outside = {file for header, units in model.outside_database for file in (header, *units)}
    for file, in_file in errors_by_file(errors):
        missing = [d for d in in_file if d.missing_header is not None]
        cascade = [d for d in in_file if d.missing_header is None and d.after_missing_header and shown_missing]
        own = [d for d in in_file if d.missing_header is None and d not in cascade]
        with_database = model.database if file not in outside else None
        yield from (missing_header_finding(d, with_database) for d in missing)
        yield from (error_finding(d) for d in own)
        if cascade:
            yield cascade_finding(file, cascade)


#: What to do about a missing header, said once for each: without a compile database...
MISSING_HEADER_HINT = (
    "pass -p BUILD_DIR (its compile_commands.json) or -I folders after -- (sclint check src -- -Iinclude)"
)
#: ... and with one, whose flags did not find it.
DATABASE_MISSING_HEADER_HINT = (
    "{database} gives no include folder that holds it (a header the build generates "
    "exists once the build has run; else -I folders after --)"
)


def errors_by_file(errors: list[Diagnostic]) -> list[tuple[str, list[Diagnostic]]]:
    by_file: dict[str, list[Diagnostic]] = {}
    for error in errors:
        by_file.setdefault(error.file, []).append(error)
    return [(file, sorted(found, key=lambda d: (d.line, d.column))) for file, found in by_file.items()]


def location_of(diagnostic: Diagnostic) -> Location:
    return Location(diagnostic.file, diagnostic.line, diagnostic.column)


def error_finding(diagnostic: Diagnostic) -> Finding:
    return check.RULE.finding(f"clang: {diagnostic.message}", location_of(diagnostic), Subject.of_file(diagnostic.file))


def missing_header_finding(diagnostic: Diagnostic, database: str | None) -> Finding:
    hint = DATABASE_MISSING_HEADER_HINT.format(database=database) if database else MISSING_HEADER_HINT
    message = f"clang: {diagnostic.message}; {hint}"
    return check.RULE.finding(message, location_of(diagnostic), Subject.of_file(diagnostic.file))


def cascade_finding(file: str, cascade: list[Diagnostic]) -> Finding:
    """One finding for the errors that followed missing headers, at the first of them:
    with hundreds of them, one per error would bury the missing headers themselves."""
    first, more = cascade[0], len(cascade) - 1
    if more:
        errors = "error" if more == 1 else "errors"
        why = f"and {more} more {errors} in this file, most likely caused by the missing headers (listed by -v)"
    else:
        why = "most likely caused by the missing headers"
    return check.RULE.finding(f"clang: {first.message}; {why}", location_of(first), Subject.of_file(file))
