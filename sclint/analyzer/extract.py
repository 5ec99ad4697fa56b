"""Facts from one parsed translation unit, walking only cursors in project files.

A Boost.Statechart TU holds ~150,000 cursors, of which the user's part is a few
hundred: the walk descends only into namespaces, classes and function bodies located
in project files, and hands classes to ``classes.ClassVisitor`` and function bodies to
``bodies.BodyVisitor``, which read Boost's templates through the types the user wrote
(``templates.TemplateResolver``).
"""

from __future__ import annotations

import os

from clang import cindex as ci

from sclint.analyzer import libclang
from sclint.analyzer.bodies import BodyVisitor
from sclint.analyzer.classes import ClassVisitor
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.recover import Recovery
from sclint.analyzer.statechart import is_boost_header
from sclint.analyzer.templates import CLASS_KINDS, Names, TemplateResolver
from sclint.model import Diagnostic, Location

K = ci.CursorKind

SCOPE_KINDS = {K.NAMESPACE, K.LINKAGE_SPEC, K.UNEXPOSED_DECL}
FUNCTION_KINDS = {
    K.FUNCTION_DECL,
    K.CXX_METHOD,
    K.CONSTRUCTOR,
    K.DESTRUCTOR,
    K.FUNCTION_TEMPLATE,
    K.CONVERSION_FUNCTION,
}


class Extractor:
    def __init__(self, tu: ci.TranslationUnit):
        self.tu = tu
        self.facts = TUFacts(file=os.path.abspath(tu.spelling))
        self._project_cache: dict[int, bool] = {}  # by file handle
        self._real_folders: dict[str, str] = {}
        names = Names(self.facts.names)
        resolver = TemplateResolver(names)
        # Only where clang had errors: a TU it compiled has all its facts in the types.
        has_errors = any(d.severity >= ci.Diagnostic.Error for d in tu.diagnostics)
        self.recovery = Recovery(self.facts, names) if has_errors else None
        self.classes = ClassVisitor(self.facts, names, resolver, self.recovery)
        self.bodies = BodyVisitor(self.facts, names, resolver, self.is_project, self.recovery)

    # -- where ------------------------------------------------------------------------

    def is_project(self, located: ci.Cursor | ci.Diagnostic) -> bool:
        loc = libclang.location_of(located) if isinstance(located, ci.Cursor) else located.location
        handle = libclang.file_of(loc)
        known = self._project_cache.get(handle)
        if known is None:
            name = libclang.file_name(handle) if handle else ""
            known = bool(name) and not loc.is_in_system_header and not is_boost_header(name)
            self._project_cache[handle] = known
        return known

    # -- walk -------------------------------------------------------------------------

    def run(self) -> TUFacts:
        self.walk(self.tu.cursor)
        if self.recovery is not None:
            self.recovery.resolve()
        self.facts.diagnostics = self.diagnostics()
        self.facts.includes = sorted({self.real_path(name) for name in libclang.included_files(self.tu)})
        return self.facts

    def real_path(self, name: str) -> str:
        """realpath, not abspath: clang names GCC's headers "/../lib/gcc/.../../../../include",
        which only resolves right through the /lib -> /usr/lib symlink.  A TU includes
        ~700 files from a few dozen folders, so each folder's realpath is taken once."""
        folder = os.path.dirname(name)
        real = self._real_folders.get(folder)
        if real is None:
            real = self._real_folders[folder] = os.path.realpath(folder)
        path = os.path.join(real, os.path.basename(name))
        return os.path.realpath(path) if os.path.islink(path) else path

    def walk(self, parent: ci.Cursor) -> None:
        for cursor in libclang.children(parent):
            kind = libclang.kind_of(cursor)
            if kind in SCOPE_KINDS:
                if self.is_project(cursor) or kind != K.NAMESPACE:
                    if self.recovery is not None and kind == K.NAMESPACE:
                        self.recovery.saw(cursor, kind)
                    self.walk(cursor)
                continue
            if not self.is_project(cursor):
                continue
            if kind in CLASS_KINDS and self.recovery is not None:
                self.recovery.saw(cursor, kind)
            elif kind == K.NAMESPACE_ALIAS and self.recovery is not None:
                self.recovery.saw_alias(cursor)
            if kind in CLASS_KINDS:
                if cursor.is_definition():
                    self.classes.visit_class(cursor)
                    self.walk(cursor)
            elif kind in FUNCTION_KINDS and cursor.is_definition():
                if self.recovery is not None:
                    self.recovery.saw_function(cursor)
                self.bodies.visit_function(cursor)

    def diagnostics(self) -> list[Diagnostic]:
        """clang's warnings and errors, in clang's order, which tells the errors that
        follow a missing header (most likely caused by it) from the others."""
        found, missed_header = [], False
        for diag in self.tu.diagnostics:
            if diag.severity >= 2:
                found.append(self.diagnostic(diag, missed_header))
                missed_header = missed_header or found[-1].missing_header is not None
        return found

    def diagnostic(self, diag: ci.Diagnostic, after_missing_header: bool = False) -> Diagnostic:
        loc = diag.location
        severity = {2: "warning", 3: "error", 4: "fatal"}[diag.severity]
        if loc.file is None:  # about the command line (an unknown flag): so about this translation unit
            return Diagnostic(self.facts.file, 0, 0, severity, diag.spelling, True, None, after_missing_header)
        in_project = self.is_project(diag)
        return Diagnostic(
            os.path.abspath(loc.file.name),
            loc.line,
            loc.column,
            severity,
            diag.spelling,
            in_project,
            None if in_project or severity == "warning" else self.instantiation_in_project(diag),
            after_missing_header,
        )

    def instantiation_in_project(self, diag: ci.Diagnostic) -> Location | None:
        """The project line that made clang instantiate the Boost template an error is in:
        the innermost "in instantiation of ... requested here" note in a project file."""
        for note in diag.children:
            if note.spelling.startswith("in instantiation of") and note.location.file and self.is_project(note):
                return Location(os.path.abspath(note.location.file.name), note.location.line, note.location.column)
        return None
