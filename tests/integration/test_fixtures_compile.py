"""Every C++ fixture is real Boost.Statechart code: g++ accepts it against Boost 1.74.

A fixture about code that Boost itself rejects at compile time (a static assertion in
the library) says so with a first-lines comment `// g++ rejects: <why>`; it is then
required to fail, so that the comment stays true.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest

from paths import FIXTURES

REJECTED_MARK = "// g++ rejects:"
SOURCES = sorted(p for p in FIXTURES.rglob("*.cpp") if "projects" not in p.relative_to(FIXTURES).parts[:1])


def rejected(path):
    head = path.read_text(encoding="utf-8", errors="replace").splitlines()[:10]
    return any(line.startswith(REJECTED_MARK) for line in head)


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")
@pytest.mark.parametrize("source", SOURCES, ids=lambda p: str(p.relative_to(FIXTURES)))
def test_fixture_compiles_with_gxx(source):
    own_headers = source.parent / "include"  # fixtures/real/: the headers a partial build misses
    result = subprocess.run(
        ["g++", "-fsyntax-only", "-std=c++17", f"-I{source.parent}", f"-I{own_headers}", str(source)],
        capture_output=True,
        text=True,
    )
    if rejected(source):
        assert result.returncode != 0, f"{source} is marked '{REJECTED_MARK}' but compiles"
    else:
        assert result.returncode == 0, result.stderr[-3000:]
