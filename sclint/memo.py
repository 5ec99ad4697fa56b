"""The findings memo: a warm ``sclint check`` in which no input changed shows the
previous run's findings without merging facts, building a graph or running a rule.

pre-commit and editors run the same check again and again on code that did not
change; the facts cache spares the parse, this memo the rest.  An entry holds what a
check shows of a run (``Report``: its findings, the model's translation units and
clang's diagnostics that the formats count and show, and what ``-v`` says) and is
found by a hash of everything that decides those, besides the files:

- sclint's version and the sclint package's Python files (the rules, the pipeline,
  the analyzer), and the libclang library (by size and mtime);
- the current folder (findings name files relative to it);
- the planned translation units with their flags (the compile database's, the
  configuration's and the command line's), and the paths reported on;
- the configuration as loaded, with the command line's ``--select`` and ``--ignore``;
- the baseline's fingerprints.

It stamps, by size and mtime, every file the run read: each translation unit's source
and includes, the files its facts name, the files the pre-filter read to skip a TU; it
is used only while every stamp still matches, as the facts cache trusts a stamp (a
file touched without a change is a miss here, and the facts cache then still saves the
parse).  A run during which one of those files changed is not remembered: its findings
may be of the file before the change, its stamp of the file after.  A run in which some
TU gave no facts is not remembered either, so that the next one tries that TU again.
As for the facts cache, a header newly created earlier on a TU's include path than the
one it includes is not noticed.

Entries live in the facts cache's folder, in the same form (``CacheFolder``): JSON
(``sclint-findings/3``) decoded as strictly as facts are (factsdata's codec of the
findings' own fields; file names absolute), never unpickled; an entry that is
malformed, or that names a file it does not stamp, is a miss, and the run is made in
full and remembered again.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time

# hashlib.blake2b itself, from the interpreter's own module: hashlib loads OpenSSL first
from _blake2 import blake2b
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from stat import S_ISREG
from typing import TYPE_CHECKING

from sclint import __version__
from sclint.analyzer import display_path
from sclint.analyzer.cache import CacheFolder, wheel_native_folders
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.factsdata import FactsDataError, codec, decode_paths, dumps, json_name, loads
from sclint.config import Config
from sclint.findings import Finding
from sclint.model import Diagnostic, Location

if TYPE_CHECKING:  # a check without --baseline loads no fingerprints
    from sclint.fingerprint import Fingerprint

FORMAT = "sclint-findings/3"
#: The stamp of each file a run read, by column, with the JSON type of each column's items.
_STAMP_COLUMNS = {"path": str, "size": int, "mtime_ns": int}
#: Environment variables that change what clang and the pre-filter include.
_INCLUDE_ENVIRONMENT = ("CPATH", "CPLUS_INCLUDE_PATH")


@dataclass
class Report:
    """What ``sclint check`` shows of a run, besides the format it renders it in."""

    findings: list[Finding]
    files: list[str]  # the model's translation units, as it names them
    diagnostics: list[Diagnostic]  # the model's: the errors the formats show
    verbose: list[str]  # the lines ``-v`` prints
    skipped: list[str]  # the model's translation units the pre-filter skipped
    notes: list[str]  # the notes printed before the summary (``text.outside_database_notes``)


_encode_report, _decode_report = codec(Report)


def code_stamps() -> list[list]:
    """The sclint package's Python files (the rules, the pipeline, the analyzer) by
    path, size and mtime: other code may make other findings under the same version
    number (a development checkout, a patched install).  Stamps, as for every file the
    memo trusts: some 70 stats a start, where hashing the code read 500 KB."""
    package = os.path.dirname(os.path.abspath(__file__))
    stamps = []
    for folder, subfolders, names in os.walk(package):
        subfolders[:] = sorted(name for name in subfolders if name != "__pycache__")
        for name in sorted(names):
            if name.endswith(".py"):
                stat = os.stat(os.path.join(folder, name))
                stamps.append([os.path.relpath(os.path.join(folder, name), package), stat.st_size, stat.st_mtime_ns])
    return stamps


def libclang_stamp() -> list:
    """The libclang library the bindings load (clang/native/, beside cindex.py), by path,
    size and mtime: another library, other facts.  Found without importing the bindings,
    which a run whose findings are reused does not need."""
    folders = wheel_native_folders()
    if not folders:
        return []
    library = os.path.join(folders[0], "libclang.so")
    try:
        stat = os.stat(library)
    except OSError:
        return [library]
    return [library, stat.st_size, stat.st_mtime_ns]


class FindingsMemo:
    """The memo of one check: the run's inputs besides the files (see the module's
    docstring) make its key."""

    def __init__(
        self,
        folder: Path,
        commands: list[CompileCommand],
        config: Config,
        scope: list[str] | None,
        baseline: set[Fingerprint] | None,
    ):
        self.folder = CacheFolder(folder)
        self.root = os.getcwd()
        self.started_ns = time.time_ns()
        run = {
            "format": FORMAT,
            "sclint": [__version__, code_stamps()],
            "libclang": libclang_stamp(),
            "folder": self.root,
            "environment": [os.environ.get(name, "") for name in _INCLUDE_ENVIRONMENT],
            "units": [[c.file, c.directory, *c.args] for c in commands],
            "scope": scope,
            "config": dataclasses.asdict(config),
            "baseline": None if baseline is None else sorted(baseline),
        }
        # surrogateescape: a file name or flag that is not UTF-8 is still its own bytes
        text = json.dumps(run, sort_keys=True, ensure_ascii=False).encode("utf-8", "surrogateescape")
        self.key = blake2b(text, digest_size=32).hexdigest()

    def get(self) -> Report | None:
        """The previous run's report, when every file it read is unchanged."""
        return self.folder.load(self.key, self._report_of)

    def put(self, report: Report, inputs: list[str]) -> None:
        """Remember the run's report; ``inputs``: the files it read (``Model.inputs``)."""
        stored = self._moved(report, _absolute)
        if self._moved(stored, self._displayed) != report:
            return  # a file name that would not read back as it is shown: not remembered
        paths = sorted(set(inputs) | _files_named(stored))
        stamps: list[tuple[int, int]] = []
        for path in paths:
            stamp = _stamp(path)
            if stamp is None or stamp[1] >= self.started_ns:
                return  # a file vanished, is no regular file or changed during the run: nothing to trust
            stamps.append(stamp)
        sizes, mtimes = zip(*stamps, strict=True) if stamps else ((), ())
        inputs_data = {"path": paths, "size": sizes, "mtime_ns": mtimes}
        self.folder.store(self.key, dumps({"format": FORMAT, "report": _encode_report(stored), "inputs": inputs_data}))

    def _report_of(self, text: bytes) -> Report | None:
        """The entry's report when every file it stamps is unchanged; None when one
        changed; FactsDataError when it is not an entry of this format."""
        data = loads(text)
        if type(data) is not dict or data.keys() != {"format", "report", "inputs"} or data["format"] != FORMAT:
            raise FactsDataError(f"not an entry of the {FORMAT} format")
        report = _decode_report(data["report"])
        inputs = data["inputs"]
        if type(inputs) is not dict or inputs.keys() != _STAMP_COLUMNS.keys():
            raise FactsDataError(f"inputs: not an object of {', '.join(_STAMP_COLUMNS)}")
        try:
            paths = decode_paths(inputs["path"])
        except FactsDataError as err:
            raise err.inside("inputs.path") from None
        for name, kind in _STAMP_COLUMNS.items():
            column = inputs[name]
            if type(column) is not list or len(column) != len(paths):
                raise FactsDataError(f"inputs.{name}: not a list of one item per stamped file")
            if not set(map(type, column)) <= {kind}:
                raise FactsDataError(f"inputs.{name}: an item that is not {json_name(kind)}")
        stray = sorted(_files_named(report).difference(paths))
        if stray:
            raise FactsDataError(f"names a file it does not stamp: {stray[0][:200]}")
        if not all(map(_unchanged, paths, inputs["size"], inputs["mtime_ns"])):
            return None
        return self._moved(report, self._displayed)

    def _displayed(self, path: str) -> str:
        return display_path(path, self.root)

    @staticmethod
    def _moved(report: Report, move: Callable[[str], str]) -> Report:
        """The report with each file its findings and diagnostics name passed through ``move``."""

        def located(at: Location) -> Location:
            return replace(at, file=move(at.file))

        def moved(finding: Finding) -> Finding:
            related = tuple(replace(r, location=located(r.location)) for r in finding.related)
            return replace(finding, location=located(finding.location), related=related)

        findings = [moved(f) for f in report.findings]
        diagnostics = [
            replace(d, file=move(d.file), instantiated_at=d.instantiated_at and located(d.instantiated_at))
            for d in report.diagnostics
        ]
        return replace(report, findings=findings, diagnostics=diagnostics)


def _absolute(path: str) -> str:
    return os.path.abspath(path) if path else path  # "": clang gave no file


def _files_named(report: Report) -> set[str]:
    named = {f.location.file for f in report.findings}
    named.update(r.location.file for f in report.findings for r in f.related)
    named.update(d.file for d in report.diagnostics)
    named.update(d.instantiated_at.file for d in report.diagnostics if d.instantiated_at)
    named.discard("")
    return named


def _stamp(path: str) -> tuple[int, int] | None:
    try:
        stat = os.stat(path)
    except OSError:
        return None
    return (stat.st_size, stat.st_mtime_ns) if S_ISREG(stat.st_mode) else None


def _unchanged(path: str, size: int, mtime_ns: int) -> bool:
    return _stamp(path) == (size, mtime_ns)
