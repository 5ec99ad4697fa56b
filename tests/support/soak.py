"""How big the tests whose size is the point run: ``make test`` keeps them small enough
for the suite's budget, ``make soak`` (``SCLINT_SOAK=1``) runs them at ten times that."""

from __future__ import annotations

import os

SOAK = os.environ.get("SCLINT_SOAK") == "1"


def sized(count: int) -> int:
    """``count`` in ``make test``; ten times as many in ``make soak``."""
    return count * 10 if SOAK else count
