"""Everything that touches libclang: flags, compile databases, parsing, facts, merging.

``analyze()`` is the one entry point: a request in, a Model out.  No libclang object
leaves this package.  This module only re-exports what the rest of sclint uses; the
work is in its modules: the request (request.py), the plan and the report scope
(planning.py), include lines and folders (includes.py), the flags of a parse (flags.py),
a TU's preamble (preamble.py) and its precompiled header (pch.py), one translation
unit (unit.py) and the run (run.py).
"""

from typing import TYPE_CHECKING

from sclint.analyzer.compdb import DatabaseError
from sclint.analyzer.planning import headers_through_includers, in_scope, plan, report_scope
from sclint.analyzer.request import (
    HEADER_SUFFIXES,
    OTHER_CODE_SUFFIXES,
    SOURCE_SUFFIXES,
    AnalysisError,
    Request,
    display_path,
)

if TYPE_CHECKING:
    from sclint.analyzer.run import analyze

__all__ = [
    "HEADER_SUFFIXES",
    "OTHER_CODE_SUFFIXES",
    "SOURCE_SUFFIXES",
    "AnalysisError",
    "DatabaseError",
    "Request",
    "analyze",
    "display_path",
    "headers_through_includers",
    "in_scope",
    "plan",
    "report_scope",
]


def __getattr__(name: str):
    # The run's module loads when the run is first asked for: a check whose findings
    # are reused plans, but analyses nothing.
    if name == "analyze":
        from sclint.analyzer.run import analyze

        return analyze
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
