"""The rule registry.

Each module in this package declares one rule in one place: ``@rule(id, name,
severity)`` on a ``check(model)`` whose docstring is the rule's doc.  ``check`` yields
findings through its rule (``check.RULE.about(state, message)``; ``check.RULE.finding``
for a file or a suppression's code: each gives the rule's id, name and severity) and
never prints.  Another module that needs one rule imports its module and uses its
``check.RULE``, never its id.  The registry imports every module here and sorts the
rules by id.

Rules run in one of three phases.  ``model`` rules read the model.  ``suppressions``
rules (only SC901) read the suppression comments after every finding was matched
against them: whether a comment suppressed something is known only then, so the
pipeline (``sclint.lint``) runs them last, on what ``sclint.suppress`` matched.
``recording`` rules (only SC601) read what replaying a run's recording through the
model found (``sclint.replay``): ``sclint trace check`` runs them, ``check`` never
does, since a model alone holds no recording.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from sclint.findings import SEVERITIES, Finding, Related, Subject
from sclint.model import Event, Location, Machine, Model, State

DOC_SECTIONS = ("What it does", "Why is this bad?", "Example", "Use instead")
PHASES = ("model", "suppressions", "recording")


@dataclass(frozen=True)
class Rule:
    """A rule: its id, name, severity and documentation, and the check that finds what it reports."""

    id: str
    name: str  # kebab-case, names the bad pattern
    severity: str  # default severity
    doc: str  # markdown with the DOC_SECTIONS as "## " headings
    #: ``check(model)``; for the ``suppressions`` phase ``check(suppressions)``, for the
    #: ``recording`` phase ``check(unexplained steps)``.
    check: Callable[..., Iterator[Finding]] = field(compare=False)
    tags: tuple[str, ...] = ()
    phase: str = "model"  # one of PHASES

    @property
    def summary(self) -> str:
        """The doc's first line: one sentence for listings and SARIF's shortDescription."""
        return self.doc.strip().splitlines()[0]

    def finding(self, message: str, location: Location, subject: Subject, related: tuple[Related, ...] = ()) -> Finding:
        """A finding of this rule, with its id, name and default severity."""
        return Finding(self.id, self.name, self.severity, message, location, subject, related)

    def about(
        self,
        thing: Machine | State | Event,
        message: str,
        *,
        at: Location | None = None,
        related: tuple[Related, ...] = (),
    ) -> Finding:
        """A finding about a machine, state or event, located ``at`` (default: where it
        is declared)."""
        return self.finding(message, thing.location if at is None else at, Subject.of(thing), related)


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
    """The findings of the model-phase ``rules`` (default: all) over the model, sorted
    by location: the pipeline's first step (``sclint.lint`` does the rest)."""
    findings: list[Finding] = []
    for current in REGISTRY if rules is None else rules:
        if current.phase == "model":
            findings += current.check(model)
    return sorted(findings, key=Finding.sort_key)
