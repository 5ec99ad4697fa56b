"""Findings as data: what a rule reports, apart from the rules that report it.

A finding names its rule (id and name) and its severity, so that reporters need no
registry; where it is; and what it is about: a ``Subject`` carries the model's identity
of that thing (kind and USR) besides the display name that messages use, so that two
same-named states of different machines never share a diagram's marks.
"""

from __future__ import annotations

from dataclasses import dataclass

from sclint.model import Event, Location, Machine, Model, State

SEVERITIES = ("note", "warning", "error")  # in rising order

#: What a finding can be about.  "file": a source file (clang's diagnostics);
#: "code": the rule code a suppression comment names ("" for a bare NOSCLINT).
SUBJECT_KINDS = ("machine", "state", "event", "file", "code")


@dataclass(frozen=True)
class Subject:
    """What a finding is about: a machine, state, event, file or piece of code."""

    kind: str  # one of SUBJECT_KINDS
    usr: str  # the model's identity: a USR; for "file" the path, for "code" the code
    name: str  # the display name, as messages say it

    @classmethod
    def of(cls, thing: Machine | State | Event) -> Subject:
        kind = "state" if isinstance(thing, State) else "event" if isinstance(thing, Event) else "machine"
        return cls(kind, thing.usr, thing.name)

    @classmethod
    def of_event_usr(cls, model: Model, usr: str) -> Subject:
        """An event known by its USR only (it may be defined outside the project)."""
        return cls("event", usr, model.name(usr))

    @classmethod
    def of_file(cls, path: str) -> Subject:
        return cls("file", path, path)

    @classmethod
    def of_code(cls, code: str) -> Subject:
        return cls("code", code, code)


@dataclass(frozen=True)
class Related:
    """A secondary location shown as a ``note:`` (e.g. the reaction that shadows this one)."""

    location: Location
    message: str


@dataclass(frozen=True)
class Finding:
    """One thing a rule reports: where, about what, and the notes that explain it."""

    rule: str  # the rule's id, e.g. "SC101"
    rule_name: str  # e.g. "unreachable-state"
    severity: str  # one of SEVERITIES: the rule's, or the configured one
    message: str
    location: Location
    subject: Subject
    related: tuple[Related, ...] = ()

    def sort_key(self):
        return (self.location.file, self.location.line, self.location.column, self.rule, self.message)

    @property
    def label(self) -> str:
        """``SC101 unreachable-state``, as the text formats show the rule."""
        return f"{self.rule} {self.rule_name}"
