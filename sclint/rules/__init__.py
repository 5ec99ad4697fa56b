"""The rule registry.

Each module in this package declares one rule in one place: a ``RULE`` (id, name,
default severity, doc) and a ``check(model)`` that yields findings and never prints.
The registry imports every module here and sorts the rules by id.

Rules run in one of two phases.  ``model`` rules read the model.  ``suppressions``
rules (only SC901) read the suppression comments after every finding was matched
against them: whether a comment suppressed something is known only then, so
``lint()`` runs them last, on what ``sclint.suppress`` matched.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field, replace

from typing import TYPE_CHECKING

from sclint import suppress
from sclint.model import Location, Model

if TYPE_CHECKING:
    from sclint.config import Config

SEVERITIES = ("note", "warning", "error")  # in rising order
DOC_SECTIONS = ("What it does", "Why is this bad?", "Example", "Use instead")
PHASES = ("model", "suppressions")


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
    #: ``check(model)``; for the ``suppressions`` phase ``check(suppressions)``.
    check: Callable[..., Iterator[Finding]] = field(compare=False)
    tags: tuple[str, ...] = ()
    phase: str = "model"  # one of PHASES

    @property
    def summary(self) -> str:
        """The doc's first line: one sentence for listings and SARIF's shortDescription."""
        return self.doc.strip().splitlines()[0]


def rule(id: str, name: str, severity: str, tags: tuple[str, ...] = (), phase: str = "model"):
    """Declare a module's rule: ``@rule("SC101", "unreachable-state", "warning")`` on check().

    The decorated function's docstring is the rule's doc.
    """
    if severity not in SEVERITIES or phase not in PHASES:
        raise ValueError(f"{id}: severity {severity!r} or phase {phase!r} is not one sclint knows")

    def declare(check):
        check.RULE = Rule(id, name, severity, inspect.cleandoc(check.__doc__ or ""), check, tags, phase)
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
    """The findings of the model-phase ``rules`` (default: all) over the model, each
    with its rule's default severity unless the rule set one, sorted by location."""
    findings = []
    for current in REGISTRY if rules is None else rules:
        if current.phase == "model":
            findings += _with_severity(current, current.check(model))
    return sorted(findings, key=Finding.sort_key)


def _with_severity(current: Rule, findings: Iterable[Finding]) -> list[Finding]:
    return [f if f.severity else replace(f, severity=current.severity) for f in findings]


def lint(model: Model, config: Config) -> list[Finding]:
    """What ``sclint check`` reports: the enabled rules' findings less suppression
    comments, plus the findings of the suppressions-phase rules, with the configured
    severities and per-file ignores, sorted by location."""
    enabled = config.enabled_rules()
    findings = config.apply(run_all(model, enabled))
    files = sorted(suppress.project_files(model) | {finding.location.file for finding in findings})
    comments = [c for path in files for c in suppress.parse(path, suppress.read_source(path))]
    kept = suppress.apply(findings, comments, find_rule, {r.id for r in enabled})
    for current in enabled:
        if current.phase == "suppressions":
            kept += config.apply(_with_severity(current, current.check(comments)))
    return sorted(kept, key=Finding.sort_key)
