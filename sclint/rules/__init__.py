"""The rule registry.

Each module in this package declares one rule in one place: a ``RULE`` (id, name,
default severity, doc) and a ``check(model)`` that yields findings and never prints.
The registry imports every module here and sorts the rules by id.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace

from sclint.model import Location, Model

SEVERITIES = ("note", "warning", "error")  # in rising order
DOC_SECTIONS = ("What it does", "Why is this bad?", "Example", "Use instead")


@dataclass(frozen=True)
class Related:
    """A secondary location shown as a ``note:`` (e.g. the reaction that shadows this one)."""

    location: Location
    message: str


@dataclass(frozen=True)
class Finding:
    rule: str  # the rule's id, e.g. "SC101"
    message: str
    location: Location
    subject: str  # qualified name of the state or event it is about
    related: tuple[Related, ...] = ()
    severity: str = ""  # filled from the rule (and configuration) when empty

    def sort_key(self):
        return (self.location.file, self.location.line, self.location.column, self.rule, self.message)


@dataclass(frozen=True)
class Rule:
    id: str
    name: str  # kebab-case, names the bad pattern
    severity: str  # default severity
    doc: str  # markdown with the DOC_SECTIONS as "## " headings
    check: Callable[[Model], Iterator[Finding]] = field(compare=False)
    tags: tuple[str, ...] = ()

    @property
    def summary(self) -> str:
        """The doc's first line: one sentence for listings and SARIF's shortDescription."""
        return self.doc.strip().splitlines()[0]


def rule(id: str, name: str, severity: str, tags: tuple[str, ...] = ()):
    """Declare a module's rule: ``@rule("SC101", "unreachable-state", "warning")`` on check().

    The decorated function's docstring is the rule's doc.
    """

    def declare(check):
        check.RULE = Rule(id, name, severity, check.__doc__ or "", check, tags)
        return check

    return declare


def _load() -> list[Rule]:
    found = []
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        found += [
            obj.RULE
            for obj in vars(module).values()
            if hasattr(obj, "RULE") and getattr(obj, "__module__", None) == module.__name__
        ]
    return sorted(found, key=lambda r: r.id)


REGISTRY: list[Rule] = _load()


def find_rule(key: str) -> Rule | None:
    """A rule by id (``SC101``) or by name (``unreachable-state``)."""
    for candidate in REGISTRY:
        if key in (candidate.id, candidate.name) or key.upper() == candidate.id:
            return candidate
    return None


def run_all(model: Model, rules: list[Rule] | None = None) -> list[Finding]:
    """The findings of ``rules`` (default: all) over the model, each with its rule's
    default severity unless the rule set one, sorted by location."""
    findings = []
    for current in REGISTRY if rules is None else rules:
        for finding in current.check(model):
            if not finding.severity:
                finding = replace(finding, severity=current.severity)
            findings.append(finding)
    return sorted(findings, key=Finding.sort_key)
