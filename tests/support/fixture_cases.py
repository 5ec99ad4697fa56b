"""Every fixture set and Boost example program as the tests analyse them, and the part of
their models two ways of analysing them must agree on."""

from __future__ import annotations

from pathlib import Path

from boost_examples import PROGRAMS
from paths import BOOST_EXAMPLES, FIXTURES

DOOR = FIXTURES / "projects" / "door"


def fixture_cases() -> list[tuple[str, tuple[Path, ...], tuple[str, ...]]]:
    """(id, paths analysed together, extra flags): each fixture file alone and each
    fixture folder as one project, as the other tests analyse them, the door project
    with its include folder, and each Boost example program."""
    folders = [FIXTURES / "document", FIXTURES / "constructs"]
    folders += sorted(p for p in (FIXTURES / "rules").iterdir() if p.is_dir())
    cases = []
    for folder in folders:
        for path in sorted(folder.iterdir()):
            if path.suffix == ".cpp" or path.is_dir():
                cases.append((str(path.relative_to(FIXTURES)), (path,), ()))
    cases.append(("projects/door", (DOOR / "src",), ("-I", str(DOOR / "include"))))
    if BOOST_EXAMPLES.is_dir():
        for name, files in sorted(PROGRAMS.items()):
            cases.append((f"boost-example:{name}", tuple(BOOST_EXAMPLES / f for f in files), ()))
    return cases


CASES = fixture_cases()


def comparable(model) -> dict:
    shown = model.to_json()
    shown["diagnostics"] = [d.to_json() for d in model.diagnostics if d.in_project]
    shown["files"] = model.files
    return shown
