"""The repository's own .pre-commit-config.yaml installs what pyproject.toml pins: a hook
of another ruff or mypy than `make lint` and `make typecheck` run would pass or fail
other code than they do.  (tests/integration/test_precommit.py runs the hooks.)"""

from __future__ import annotations

import tomllib
import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from paths import ROOT


def pinned() -> dict[str, str]:
    """pyproject.toml's pins that hold for this Python, by package name."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    pins = {}
    for line in [*project["dependencies"], *project["optional-dependencies"]["test"]]:
        requirement = Requirement(line)
        if requirement.marker is None or requirement.marker.evaluate():
            pins[canonicalize_name(requirement.name)] = str(requirement.specifier)
    return pins


def hook_dependencies() -> dict[str, list[str]]:
    config = yaml.safe_load((ROOT / ".pre-commit-config.yaml").read_text(encoding="utf-8"))
    return {hook["id"]: hook.get("additional_dependencies", []) for repo in config["repos"] for hook in repo["hooks"]}


def test_every_hook_installs_the_versions_pyproject_pins():
    pins = pinned()
    hooks = hook_dependencies()
    assert set(hooks) == {"ruff-check", "ruff-format", "mypy"}
    for hook, dependencies in hooks.items():
        assert dependencies, f"{hook}: no pinned environment"
        for dependency in dependencies:
            requirement = Requirement(dependency)
            name = canonicalize_name(requirement.name)
            assert name in pins, f"{hook}: {dependency} is no dependency pyproject.toml pins"
            assert str(requirement.specifier) == pins[name], f"{hook}: {dependency}, pyproject.toml pins {pins[name]}"
