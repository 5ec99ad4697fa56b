"""CONTRIBUTING.md's module map against the tree: every module of sclint/ has its row,
every row names something that exists, and each module imports only what its row
allows (imports made for type checking alone aside)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "sclint"
ROW = re.compile(r"^\| `(?P<path>sclint/[^`]*)` \| (?P<purpose>[^|]+) \| (?P<allowed>[^|]+) \|$")


def module_map() -> dict[str, set[str] | None]:
    """Each row's path and the modules it may import (None: any of sclint's)."""
    rows = {}
    for line in (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8").splitlines():
        row = ROW.match(line)
        if row:
            allowed = row["allowed"].strip()
            rows[row["path"]] = None if allowed.startswith("any") else set(re.findall(r"`([\w.]+)`", allowed))
    return rows


MAP = module_map()
#: Known to break the map, each until the change that mends it lands (strict: a mended
#: one fails here until its mark goes).
BREAKING: dict[str, str] = {}
MODULES = [
    pytest.param(path, marks=pytest.mark.xfail(strict=True, reason=BREAKING[relative]))
    if (relative := path.relative_to(ROOT).as_posix()) in BREAKING
    else path
    for path in sorted(PACKAGE.rglob("*.py"))
]


def row_of(path: Path) -> str | None:
    """The row covering a module: its own, else its nearest package's."""
    relative = path.relative_to(ROOT).as_posix()
    if relative in MAP:
        return relative
    for folder in path.relative_to(ROOT).parents:
        if f"{folder.as_posix()}/" in MAP:
            return f"{folder.as_posix()}/"
    return None


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def runtime_imports(path: Path) -> set[str]:
    """sclint modules the file imports when it runs (also inside functions)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = {
        id(node)
        for block in ast.walk(tree)
        if isinstance(block, ast.If) and "TYPE_CHECKING" in ast.unparse(block.test)
        for statement in block.body
        for node in ast.walk(statement)
    }
    names = set()
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            # `from sclint import cli` imports the module sclint.cli; `from sclint import UserError` only sclint
            names.update(
                f"{node.module}.{alias.name}" if is_module(f"{node.module}.{alias.name}") else node.module
                for alias in node.names
            )
    return {name for name in names if name == "sclint" or name.startswith("sclint.")}


def is_module(name: str) -> bool:
    path = PACKAGE.parent / name.replace(".", "/")
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def allows(allowed: set[str], own: str, imported: str) -> bool:
    """Whether a module of the row's unit ``own`` may import ``imported``."""
    if imported == own or imported.startswith(own + "."):
        return True
    return any(imported == name or (name != "sclint" and imported.startswith(name + ".")) for name in allowed)


def test_every_row_names_a_module_or_package_that_exists():
    assert MAP, "no module map found in CONTRIBUTING.md"
    assert [path for path in MAP if not (ROOT / path).exists()] == []


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_module_has_its_row_and_imports_only_what_it_allows(path):
    row = row_of(path)
    assert row is not None, f"{path.relative_to(ROOT)} is in no row of CONTRIBUTING.md's module map"
    allowed = MAP[row]
    if allowed is None:
        return
    own = module_name(ROOT / row.rstrip("/")) if row.endswith("/") else module_name(path)
    forbidden = sorted(name for name in runtime_imports(path) if not allows(allowed, own, name))
    assert forbidden == [], f"{path.relative_to(ROOT)} imports {forbidden}; its row allows {sorted(allowed)}"


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(ROOT)))
def test_only_the_analyzer_imports_libclang(path):
    if PACKAGE / "analyzer" in path.parents:
        return
    tree = ast.parse(path.read_text(encoding="utf-8"))
    imported = {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import) for alias in node.names}
    imported |= {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module}
    assert not any(name == "clang" or name.startswith("clang.") for name in imported)
