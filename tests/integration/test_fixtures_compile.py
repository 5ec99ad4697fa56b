"""Every C++ fixture is real Boost.Statechart code: g++ accepts it against Boost 1.74.

A fixture about code that Boost itself rejects at compile time (a static assertion in
the library) says so with a first-lines comment `// g++ rejects: <why>`; it is then
required to fail, so that the comment stays true.

Most fixtures begin with the same four include lines, most of a compile's work: g++
reads them from one precompiled header (``-include``), which is those lines as they
stand at the top of the file, so each such fixture is compiled exactly as it is written.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from paths import FIXTURES

REJECTED_MARK = "// g++ rejects:"
SOURCES = sorted(p for p in FIXTURES.rglob("*.cpp") if "projects" not in p.relative_to(FIXTURES).parts[:1])
LANGUAGE = ["-std=c++17"]
#: The headers most fixtures include first, in this order.
PREFIX = [f"boost/statechart/{name}.hpp" for name in ("event", "state_machine", "simple_state", "transition")]


def leading_includes(path: Path) -> list[str]:
    """The <headers> a file includes before any line but comments and blank ones."""
    headers = []
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.strip() and not line.lstrip().startswith("//"):
            found = re.fullmatch(r"#include <([^>]+)>\s*", line)
            if not found:
                break
            headers.append(found.group(1))
    return headers


def rejected(path):
    head = path.read_text(encoding="utf-8", errors="replace").splitlines()[:10]
    return any(line.startswith(REJECTED_MARK) for line in head)


@pytest.fixture(scope="module")
def prefix(tmp_path_factory) -> Path:
    """PREFIX's include lines, precompiled beside them (g++ reads prefix.hpp.gch instead)."""
    header = tmp_path_factory.mktemp("precompiled") / "prefix.hpp"
    header.write_text("".join(f"#include <{name}>\n" for name in PREFIX))
    command = ["g++", *LANGUAGE, "-x", "c++-header", str(header), "-o", f"{header}.gch"]
    subprocess.run(command, check=True, capture_output=True)
    return header


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")
@pytest.mark.parametrize("source", SOURCES, ids=lambda p: str(p.relative_to(FIXTURES)))
def test_fixture_compiles_with_gxx(source, prefix):
    own_headers = source.parent / "include"  # fixtures/real/: the headers a partial build misses
    precompiled = ["-include", str(prefix)] if leading_includes(source)[: len(PREFIX)] == PREFIX else []
    result = subprocess.run(
        ["g++", "-fsyntax-only", *LANGUAGE, *precompiled, f"-I{source.parent}", f"-I{own_headers}", str(source)],
        capture_output=True,
        text=True,
    )
    if rejected(source):
        assert result.returncode != 0, f"{source} is marked '{REJECTED_MARK}' but compiles"
    else:
        assert result.returncode == 0, result.stderr[-3000:]
