"""sclint's configuration: ``[tool.sclint]`` in ``pyproject.toml`` or ``.sclint.toml``.

Looked up from the inputs' common folder (the current folder without inputs) upward;
in each folder ``.sclint.toml`` wins over ``pyproject.toml``, and a ``pyproject.toml``
without a ``[tool.sclint]`` table is passed over, as ruff does.  Command-line flags
replace the file's values key by key.

Rule selectors are rule ids or their prefixes (``SC1`` is every SC1xx, as in ruff) or
rule names; a rule runs when some ``select`` entry matches it and no ``ignore``
entry does.  Globs (``exclude``, ``per-file-ignores``) match paths relative to the
configuration file's folder; a glob without ``/`` also matches a bare file name.

The rules are imported when a selector is checked or the enabled rules are asked for,
not with this module: a warm run that reuses the previous run's findings needs none.
"""

from __future__ import annotations

import fnmatch
import os
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING

from sclint import UserError
from sclint.findings import SEVERITIES, Finding

if TYPE_CHECKING:
    from sclint.rules import Rule

FILE_NAMES = (".sclint.toml", "pyproject.toml")
KEYS = (
    "select",
    "ignore",
    "severity",
    "per-file-ignores",
    "exclude",
    "compile-commands",
    "extra-args",
    "pch",
    "mermaid-layout",
)
#: The layouts ``mermaid-layout`` may name: the keys of reporters.mermaid.LAYOUTS (a
#: test keeps them alike; the configuration does not import the reporters).
MERMAID_LAYOUTS = ("dagre", "elk")


class ConfigError(UserError):
    """A configuration sclint cannot use; the message names the offending key."""


@dataclass
class Config:
    """The settings of a configuration file ([tool.sclint] or .sclint.toml), or the defaults."""

    select: list[str] = field(default_factory=lambda: ["SC"])
    ignore: list[str] = field(default_factory=list)
    severity: dict[str, str] = field(default_factory=dict)  # rule id -> severity
    per_file_ignores: dict[str, list[str]] = field(default_factory=dict)  # glob -> selectors
    exclude: list[str] = field(default_factory=list)
    compile_commands: str | None = None  # a build folder, as -p
    extra_args: list[str] = field(default_factory=list)
    pch: bool = True  # parse with precompiled headers of Boost's headers (false: as --no-pch)
    mermaid_layout: str = "dagre"  # one of MERMAID_LAYOUTS: what diagram's .mmd asks Mermaid for
    root: str = "."  # the folder the globs are relative to (the configuration file's)
    path: str | None = None  # the configuration file, when there is one

    def enabled_rules(self) -> list[Rule]:
        from sclint.rules import REGISTRY  # see the module docstring

        return [r for r in REGISTRY if selected(r, self.select) and not selected(r, self.ignore)]

    def apply(self, findings: list[Finding]) -> list[Finding]:
        """The findings not ignored for their file, with the configured severities."""
        return [
            replace(f, severity=self.severity.get(f.rule, f.severity))
            for f in findings
            if not self.ignored_in_file(f.rule, f.location.file)
        ]

    def ignored_in_file(self, rule_id: str, path: str) -> bool:
        from sclint.rules import find_rule  # see the module docstring

        found = find_rule(rule_id)
        return any(
            self.matches(glob, path) and selected(found, selectors) for glob, selectors in self.per_file_ignores.items()
        )

    def excluded(self, path: str) -> bool:
        """True for a path below an ``exclude`` glob (the glob may name a folder)."""
        return any(self.matches(glob, path, folders=True) for glob in self.exclude)

    def matches(self, glob: str, path: str, folders: bool = False) -> bool:
        relative = PurePosixPath(Path(os.path.relpath(os.path.abspath(path), os.path.abspath(self.root))).as_posix())
        candidates = [relative, *relative.parents[:-1]] if folders else [relative]
        return any(
            fnmatch.fnmatchcase(str(c), glob) or ("/" not in glob and fnmatch.fnmatchcase(c.name, glob))
            for c in candidates
        )


def selected(rule: Rule | None, selectors: list[str]) -> bool:
    return rule is not None and any(rule.id.startswith(s.upper()) or s == rule.name for s in selectors)


def check_selectors(selectors: list[str], key: str) -> list[str]:
    """The selectors, or a ConfigError naming the first that selects no rule."""
    from sclint.rules import REGISTRY  # see the module docstring

    for selector in selectors:
        if not isinstance(selector, str) or not any(selected(r, [selector]) for r in REGISTRY):
            raise ConfigError(f"{key}: unknown rule selector {selector!r}")
    return list(selectors)


def find_config(paths: list[str]) -> Path | None:
    """The nearest configuration file above the inputs (or the current folder)."""
    inputs = [os.path.abspath(p) for p in paths] or [os.getcwd()]
    start = Path(os.path.commonpath(inputs))
    if not start.is_dir():
        start = start.parent
    for folder in (start, *start.parents):
        for name in FILE_NAMES:
            candidate = folder / name
            if candidate.is_file() and (name != "pyproject.toml" or "sclint" in _read(candidate).get("tool", {})):
                return candidate
    return None


def load_config(path: Path) -> Config:
    data = _read(path)
    table = data.get("tool", {}).get("sclint", {}) if path.name == "pyproject.toml" else data
    prefix = "tool.sclint." if path.name == "pyproject.toml" else ""
    return from_table(table, root=str(path.parent), path=str(path), prefix=f"{path}: {prefix}")


def from_table(table: dict, root: str = ".", path: str | None = None, prefix: str = "") -> Config:
    """A Config from a TOML table; ``prefix`` leads the offending key's name in errors."""
    from sclint.rules import find_rule  # see the module docstring

    for key in table:
        if key not in KEYS:
            raise ConfigError(f"{prefix}{key}: unknown key (known: {', '.join(KEYS)})")
    config = Config(root=root, path=path)
    if "select" in table:
        config.select = check_selectors(_strings(table, "select", prefix), f"{prefix}select")
    if "ignore" in table:
        config.ignore = check_selectors(_strings(table, "ignore", prefix), f"{prefix}ignore")
    for key, level in _table(table, "severity", prefix).items():
        found = find_rule(key)
        if found is None:
            raise ConfigError(f"{prefix}severity.{key}: unknown rule")
        if level not in SEVERITIES:
            raise ConfigError(f"{prefix}severity.{key}: {level!r} is not one of {', '.join(SEVERITIES)}")
        config.severity[found.id] = level
    for glob, selectors in _table(table, "per-file-ignores", prefix).items():
        key = f"{prefix}per-file-ignores.{glob}"
        if not isinstance(selectors, list):
            raise ConfigError(f"{key}: expected a list of rule selectors")
        config.per_file_ignores[glob] = check_selectors(selectors, key)
    if "exclude" in table:
        config.exclude = _strings(table, "exclude", prefix)
    if "compile-commands" in table:
        folder = table["compile-commands"]
        if not isinstance(folder, str):
            raise ConfigError(f"{prefix}compile-commands: expected a folder name")
        config.compile_commands = os.path.join(root, folder)
    if "extra-args" in table:
        config.extra_args = _strings(table, "extra-args", prefix)
    if "pch" in table:
        if not isinstance(table["pch"], bool):
            raise ConfigError(f"{prefix}pch: expected true or false")
        config.pch = table["pch"]
    if "mermaid-layout" in table:
        if table["mermaid-layout"] not in MERMAID_LAYOUTS:
            raise ConfigError(f"{prefix}mermaid-layout: expected one of {', '.join(MERMAID_LAYOUTS)}")
        config.mermaid_layout = table["mermaid-layout"]
    return config


def _read(path: Path) -> dict:
    # here, not above: most runs find no configuration file, and the parser's import costs a start
    if sys.version_info >= (3, 11):
        import tomllib
    else:
        import tomli as tomllib

    try:
        with open(path, "rb") as source:
            return tomllib.load(source)
    except (OSError, tomllib.TOMLDecodeError) as err:
        raise ConfigError(f"{path}: {err}") from err


def _strings(table: dict, key: str, prefix: str) -> list[str]:
    value = table[key]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ConfigError(f"{prefix}{key}: expected a list of strings")
    return value


def _table(table: dict, key: str, prefix: str) -> dict:
    value = table.get(key, {})
    if not isinstance(value, dict):
        raise ConfigError(f"{prefix}{key}: expected a table")
    return value
