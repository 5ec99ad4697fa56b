"""Models of fixtures, analysed once per test process."""

from __future__ import annotations

import functools
from pathlib import Path

from paths import FACTS_CACHE
from sclint.analyzer import Request, analyze


@functools.cache
def _model(paths: tuple[str, ...], extra: tuple[str, ...], cache: Path):
    return analyze(Request(paths=list(paths), extra_args=list(extra), cache_dir=cache))


def model_of(*paths, extra=(), cache: Path = FACTS_CACHE):
    """The model of the given files or folders (cached: an analysis costs a parse a TU),
    with the facts of ``cache``."""
    return _model(tuple(str(p) for p in paths), tuple(extra), cache)
