"""Fixtures of the integration tests."""

from __future__ import annotations

import shutil

import pytest

from door import UNREACHABLE_IN_HEADER
from paths import FIXTURES


@pytest.fixture
def jammed_project(tmp_path):
    """The door project with one unreachable state, so that the reports have a finding."""
    project = tmp_path / "door"
    shutil.copytree(FIXTURES / "projects" / "door", project)
    header = project / "include" / "door" / "closed.hpp"
    header.write_text(header.read_text().replace("#endif\n", UNREACHABLE_IN_HEADER + "\n#endif\n"))
    return project
