"""Models of fixtures, analysed once per test process."""

from __future__ import annotations

import functools

from paths import FACTS_CACHE
from sclint.analyzer import Request, analyze


@functools.cache
def _model(paths: tuple[str, ...], extra: tuple[str, ...] = ()):
    return analyze(Request(paths=list(paths), extra_args=list(extra), cache_dir=FACTS_CACHE))


def model_of(*paths, extra=()):
    """The model of the given files or folders (cached: an analysis costs a parse a TU)."""
    return _model(tuple(str(p) for p in paths), tuple(extra))
