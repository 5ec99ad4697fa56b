"""Where the tests find the repository, its fixtures, Debian's Boost.Statechart examples
and the facts cache every test process of a run shares."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "fixtures"
#: The examples of libboost1.74-doc; tests that read them skip when it is not installed.
BOOST_EXAMPLES = Path("/usr/share/doc/libboost1.74-doc/examples/libs/statechart/example")

#: Facts shared by every test process of a run (and by later runs: entries are checked
#: against the sources, their includes and the analyzer's code, as for users).
FACTS_CACHE = ROOT / ".pytest_cache" / "sclint-facts"
