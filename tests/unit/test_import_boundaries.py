"""What each layer may import (CONTRIBUTING.md's module map): the command line is the
top, so no module of sclint's imports it but ``__main__``; only the analyzer touches
libclang; rules and reporters get the model, never a parser or the command line."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "sclint"


def imported(path: Path) -> set[str]:
    """Every module an ``import`` or ``from ... import`` in the file names, also inside functions."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def modules(*folders: str) -> list[Path]:
    return sorted(path for folder in folders for path in (PACKAGE / folder).rglob("*.py"))


def reaches(names: set[str], module: str) -> bool:
    return any(name == module or name.startswith(module + ".") for name in names)


@pytest.mark.parametrize("path", modules(""), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_only_main_imports_the_command_line(path):
    if path.parent == PACKAGE / "cli" or path.name == "__main__.py":
        return
    assert not reaches(imported(path), "sclint.cli")


@pytest.mark.parametrize("path", modules(""), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_only_the_analyzer_imports_libclang(path):
    if PACKAGE / "analyzer" in path.parents:
        return
    assert not reaches(imported(path), "clang")


@pytest.mark.parametrize("path", modules("rules", "reporters"), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_rules_and_reporters_read_the_model_not_the_analyzer_or_the_command_line(path):
    names = imported(path)
    assert not reaches(names, "sclint.analyzer")
    assert not reaches(names, "sclint.cli")
    assert not reaches(names, "sclint.lsp")
