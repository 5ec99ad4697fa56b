"""What the server analyzes, and one analysis of it: the client's settings, and a
``Snapshot`` of the open documents' text with the model and findings found in it."""

from __future__ import annotations

import glob
import os
from dataclasses import dataclass, field

from sclint import UserError, suppress
from sclint.analyzer import analyze
from sclint.analyzer.kept import KeptUnits
from sclint.analyzer.runner import default_jobs
from sclint.findings import Finding
from sclint.lint import lint
from sclint.model import Model
from sclint.recording import read_records
from sclint.replay import Replay, replay
from sclint.session import prepare

#: After an edit, the analysis waits this long for the next keystroke (initializationOptions' debounceMs).
DEBOUNCE_MS = 300
#: The keys of ``initializationOptions`` the server reads (docs/editors.md says what each is).
OPTIONS = ("compileCommandsDir", "flags", "debounceMs", "traces")


@dataclass
class Settings:
    """What the client says in ``initializationOptions`` (all optional; OPTIONS)."""

    compile_commands_dir: str | None = None  # as -p
    flags: list[str] = field(default_factory=list)  # as after --
    debounce: float = DEBOUNCE_MS / 1000
    #: Recordings of runs (files or glob patterns, relative to the server's folder): a
    #: state's hover says how often they entered it.  None: no recordings configured.
    traces: list[str] | None = None

    @classmethod
    def from_options(cls, options) -> Settings:
        options = options if isinstance(options, dict) else {}
        flags = options.get("flags") or []
        directory = options.get("compileCommandsDir")
        debounce = options.get("debounceMs", DEBOUNCE_MS)
        traces = options.get("traces")
        return cls(
            compile_commands_dir=directory if isinstance(directory, str) and directory else None,
            flags=[str(flag) for flag in flags] if isinstance(flags, list) else [],
            debounce=max(float(debounce), 0.0) / 1000 if isinstance(debounce, (int, float)) else DEBOUNCE_MS / 1000,
            traces=[str(trace) for trace in traces if trace] if isinstance(traces, list) else None,
        )


@dataclass
class Snapshot:
    """One run over the open documents' text: the model, its findings, and the text they
    were found in (positions are converted against that text, not the newer one)."""

    model: Model
    findings: list[Finding]
    texts: dict[str, str]  # absolute path -> the text analyzed (open documents)
    problem: str = ""  # why there is no model (a bad configuration or database), else ""
    #: The configured recordings replayed through the model (None: none configured).
    replay: Replay | None = None
    #: (file, how its kept unit was parsed) of the open files parsed (analyzer/kept.py).
    kept: list[tuple[str, str]] = field(default_factory=list)

    def text_of(self, path: str) -> str:
        return text_of(self.texts, path)


def text_of(texts: dict[str, str], path: str) -> str:
    """A file's text: the editor's when it is open, else the file on disk's."""
    path = os.path.abspath(path)
    return texts[path] if path in texts else suppress.read_source(path)


#: The open files' translation units, kept parsed between edits (analyzer/kept.py).
KEPT = KeptUnits()


def run_analysis(texts: dict[str, str], settings: Settings) -> Snapshot:
    """The model and findings of the open documents, as ``sclint check`` on them would
    give, with the editor's text of those that differ from the file on disk."""
    unsaved = {
        path: text for path, text in texts.items() if not os.path.isfile(path) or suppress.read_source(path) != text
    }
    try:
        session = prepare(
            sorted(texts),
            build_dir=settings.compile_commands_dir,
            extra_args=settings.flags,
            jobs=default_jobs(),
            unsaved=unsaved,
            kept=KEPT,
        )
        model = analyze(session.request)
        findings = lint(model, session.config, read_source=lambda path: text_of(texts, path))
    except UserError as err:  # a configuration, database or input sclint cannot use
        return Snapshot(Model(), [], texts, problem=str(err), kept=KEPT.take_said())
    replay = None if settings.traces is None else replayed(model, settings.traces)
    return Snapshot(model, findings, texts, replay=replay, kept=KEPT.take_said())


def let_go_of_units() -> None:
    """The kept units go, the editor having closed their files."""
    KEPT.close()


def build_preambles() -> list[str]:
    """Once an analysis's diagnostics are out, the units of the open files it analysed
    without one are parsed in the background, each building its preamble
    (analyzer/kept.py); the files they are of."""
    return KEPT.build_preambles()


def replayed(model: Model, traces: list[str]) -> Replay:
    """The recordings ``traces`` names (files, or glob patterns) replayed through the
    model; one that matches nothing is an error of the replay, as a file that is not a
    recording is."""
    paths: list[str] = []
    missing = []
    for trace in traces:
        found = sorted(glob.glob(trace)) if glob.has_magic(trace) else [trace]
        paths += found
        missing += [] if found else [f"no recording matches '{trace}'"]
    done = replay(model, ((path, read_records(path)) for path in paths))
    done.errors[:0] = missing
    return done
