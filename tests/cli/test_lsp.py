"""``sclint lsp`` end to end: pytest-lsp's client talks to the server over stdio, as an editor would.

Each test copies its fixtures into a fresh workspace folder, starts ``sclint lsp`` there
(the facts cache shared with the other tests, as the command line's is with the
editor's), opens files and waits for what the server publishes.
"""

from __future__ import annotations

import asyncio
import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import pytest_asyncio
from lsprotocol import types
from pytest_lsp import LanguageClient

from expect_markers import expected_findings
from lsp_session import PATIENCE, logged, lsp_session
from paths import FACTS_CACHE, FIXTURES
from sclint.analyzer import Request, analyze
from sclint.config import Config
from sclint.docs import help_uri
from sclint.lint import lint
from sclint.model import Model
from sclint.reporters import sarif
from sclint.rules import REGISTRY, find_rule

pytestmark = pytest.mark.asyncio

LAMP = FIXTURES / "rules" / "custom-reaction-without-react" / "missing_react.cpp"
DOOR = FIXTURES / "projects" / "door"


@pytest_asyncio.fixture
async def client(tmp_path):
    workspace = tmp_path / "workspace"
    workspace.mkdir()
    shutil.copy(LAMP, workspace / LAMP.name)
    shutil.copytree(DOOR, workspace / "door")
    lamp_text = LAMP.read_text(encoding="utf-8")
    # a machine mid-edit (a reactions list cut short), and one whose project header is missing
    broken = lamp_text.replace("    > reactions;\n  };\n}", "    > reactions\n  };\n}")
    assert broken != lamp_text
    (workspace / "broken.cpp").write_text(broken, encoding="utf-8")
    missing = lamp_text.replace("#include <boost/mpl/list.hpp>", '#include <boost/mpl/list.hpp>\n#include "timers.hpp"')
    (workspace / "missing.cpp").write_text(missing, encoding="utf-8")
    async with lsp_session(workspace) as lsp_client:
        yield on_workspace(lsp_client, workspace)


def on_workspace(client: LanguageClient, workspace: Path) -> LanguageClient:
    """The client, with its workspace and what the test sends it (see open_file)."""
    client.workspace_path = workspace
    client.versions, client.texts = {}, {}
    return client


def open_file(client: LanguageClient, path: Path, text: str | None = None) -> str:
    uri = path.as_uri()
    text = path.read_text(encoding="utf-8") if text is None else text
    client.text_document_did_open(types.DidOpenTextDocumentParams(types.TextDocumentItem(uri, "cpp", 1, text)))
    client.versions[uri] = 1
    client.texts[uri] = text
    return uri


def change_file(client: LanguageClient, uri: str, text: str) -> None:
    """The whole buffer replaced, not saved."""
    client.versions[uri] += 1
    client.texts[uri] = text
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            types.VersionedTextDocumentIdentifier(client.versions[uri], uri),
            [types.TextDocumentContentChangeWholeDocument(text)],
        )
    )


async def published(client: LanguageClient, uri: str, until) -> list[types.Diagnostic]:
    """The diagnostics published for ``uri`` once ``until(diagnostics)`` holds."""

    async def wait():
        while uri not in client.diagnostics or not until(client.diagnostics[uri]):
            await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        return client.diagnostics[uri]

    return await asyncio.wait_for(wait(), PATIENCE)


def codes(diagnostics) -> list[str]:
    return sorted(d.code for d in diagnostics)


def apply(text: str, edits: list[types.TextEdit]) -> str:
    """The text after the edits (ASCII text: LSP characters are str indexes)."""
    lines = text.splitlines(keepends=True)
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line))

    def offset(position: types.Position) -> int:
        return offsets[position.line] + position.character

    for edit in sorted(edits, key=lambda e: offset(e.range.start), reverse=True):
        text = text[: offset(edit.range.start)] + edit.new_text + text[offset(edit.range.end) :]
    return text


def position_of(text: str, needle: str, skip: int = 0) -> types.Position:
    """Where ``needle`` starts in ``text`` (its first occurrence after ``skip`` others)."""
    at = -1
    for _ in range(skip + 1):
        at = text.index(needle, at + 1)
    line = text.count("\n", 0, at)
    return types.Position(line, at - (text.rfind("\n", 0, at) + 1))


@pytest.fixture
def lamp(client: LanguageClient):
    return client.workspace_path / LAMP.name


async def test_opening_a_fixture_publishes_the_findings_its_markers_expect(client: LanguageClient, lamp):
    uri = open_file(client, lamp)
    diagnostics = await published(client, uri, lambda found: bool(found))
    expected = expected_findings(lamp)
    assert [(e.rule, e.line, e.column) for e in expected] == [
        (d.code, d.range.start.line + 1, d.range.start.character + 1) for d in diagnostics
    ]
    for diagnostic, expectation in zip(diagnostics, expected, strict=True):
        assert expectation.message in diagnostic.message
        assert diagnostic.source == "sclint"
        assert diagnostic.code_description.href == help_uri(diagnostic.code, find_rule(diagnostic.code).name)
        assert diagnostic.severity == types.DiagnosticSeverity.Error  # SC204's severity
    described = json.loads(sarif.render(Model(), [], REGISTRY))["runs"][0]["tool"]["driver"]["rules"]
    sarif_rule = next(rule for rule in described if rule["id"] == "SC204")
    assert diagnostics[0].code_description.href == sarif_rule["helpUri"]  # one link, no twin


async def test_an_unsaved_edit_that_strands_a_state_publishes_the_new_finding(client: LanguageClient, lamp):
    uri = open_file(client, lamp)
    await published(client, uri, lambda found: codes(found) == ["SC204"])
    text = client.texts[uri]
    edited = text.replace("sc::transition< EvFlip, On > reactions;", "sc::transition< EvFlip, Off > reactions;")
    assert edited != text
    change_file(client, uri, edited)
    diagnostics = await published(client, uri, lambda found: "SC101" in codes(found))
    unreachable = next(d for d in diagnostics if d.code == "SC101")
    assert unreachable.range.start == position_of(edited, "On : sc::simple_state")
    assert "no_react::On" in unreachable.message
    # the buffer was analysed, not the file, and its facts never reached the shared cache
    assert lamp.read_text(encoding="utf-8") == text
    from_disk = lint(analyze(Request(paths=[str(lamp)], cache_dir=FACTS_CACHE)), Config())
    assert sorted(f.rule for f in from_disk) == ["SC204"]


def with_database(door: Path) -> Path:
    """The door project, with a compile database of its two sources."""
    flags = ["c++", "-std=c++17", "-Iinclude", "-c"]
    (door / "compile_commands.json").write_text(
        json.dumps(
            [
                {"directory": str(door), "file": str(door / "src" / name), "arguments": [*flags, f"src/{name}"]}
                for name in ("main.cpp", "closed.cpp")
            ]
        ),
        encoding="utf-8",
    )
    return door


async def test_a_whole_model_finding_follows_an_edit_into_another_open_file(client: LanguageClient):
    door = with_database(client.workspace_path / "door")
    closed = open_file(client, door / "src" / "closed.cpp")
    locked = open_file(client, door / "include" / "door" / "locked.hpp")
    await published(client, locked, lambda found: not found)
    await published(client, closed, lambda found: not found)
    text = client.texts[closed]
    change_file(client, closed, text.replace("return transit< Locked >();", "return discard_event();"))
    diagnostics = await published(client, locked, lambda found: "SC101" in codes(found))
    assert "door::Locked" in next(d for d in diagnostics if d.code == "SC101").message
    change_file(client, closed, text)  # undone: the finding goes, the diagnostics are cleared
    await published(client, locked, lambda found: not found)


async def test_the_first_diagnostics_wait_for_one_parse_and_the_kept_unit_is_parsed_after_them(tmp_path):
    """An open file is parsed for its first diagnostics as any TU is, once; its kept unit
    (analyzer/kept.py) is parsed after the server has published them, by one parse that
    builds its preamble, and an edit reparses it with that preamble.  So too for a file
    whose facts came from the cache.  The preambles are the workers' files, one a unit,
    and go with their files or the server."""
    shutil.copytree(DOOR, tmp_path / "door")
    door = with_database(tmp_path / "door")
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    closed_cpp, main_cpp = door / "src" / "closed.cpp", door / "src" / "main.cpp"
    body = "return transit< Locked >();"
    async with lsp_session(door, cache=tmp_path / "cache", env={"TMPDIR": str(temporary)}) as client:
        on_workspace(client, door)
        closed = open_file(client, closed_cpp)
        # the cache is the test's: cold; no unit is kept yet, so none parsed on the way
        assert "(0 from the cache, 0 failed)" in await logged(client, "analysed 2 translation units in")
        await published(client, closed, lambda found: not found)
        await logged(client, "building the precompiled preamble of src/closed.cpp in the background")
        assert not [m for m in client.log_messages if "src/closed.cpp: " in m.message]
        # and the two TUs alike were parsed side by side, not after a precompiled header's build
        cached = analyze(Request(build_dir=str(door), cache_dir=tmp_path / "cache"))
        assert [Path(file).name for file in cached.from_cache] == ["closed.cpp", "main.cpp"]
        assert [how.split(": ", 1)[1] for _, how in cached.precompiled] == [
            "the editor builds none for 2 TUs, parsed at once"
        ] * 2

        since = len(client.log_messages)
        change_file(client, closed, client.texts[closed].replace(body, f"(void)1; {body}"))
        await logged(client, "src/closed.cpp: reparsed with its precompiled preamble (1 parse and 1 reparse by", since)
        (folder,) = temporary.iterdir()  # one unit kept, whose worker's folder holds its preamble
        assert [path.suffix for path in folder.iterdir()] == [".pch"]

        since = len(client.log_messages)
        main = open_file(client, main_cpp)  # its facts come from the cache, which the first analysis filled
        assert "(1 from the cache, 0 failed)" in await logged(client, "analysed 2 translation units in", since)
        await logged(client, "src/closed.cpp: reparsed with its precompiled preamble (1 parse and 2 reparses", since)
        await logged(client, "building the precompiled preamble of src/main.cpp in the background", since)
        since = len(client.log_messages)
        change_file(client, main, client.texts[main].replace("return 0;", "(void)2; return 0;"))
        await logged(client, "src/main.cpp: reparsed with its precompiled preamble (1 parse and 1 reparse by", since)
        assert len(list(temporary.iterdir())) == 2

        since = len(client.log_messages)
        client.text_document_did_close(types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(closed)))
        await logged(client, "src/main.cpp: reparsed with its precompiled preamble", since)
        assert len(list(temporary.iterdir())) == 1  # a closed file's unit goes, and its preamble
        client.text_document_did_close(types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(main)))
        await asyncio.wait_for(gone(temporary), PATIENCE)  # and the last one's, with no analysis to run
        since = len(client.log_messages)
        open_file(client, closed_cpp)
        await logged(client, "building the precompiled preamble of src/closed.cpp in the background", since)
        await client.shutdown_session()
    assert list(temporary.iterdir()) == []  # the workers removed their folders as the server ended


async def gone(folder: Path) -> None:
    """Once ``folder`` is empty."""
    while any(folder.iterdir()):
        await asyncio.sleep(0.05)


async def test_hover_on_a_state_shows_its_place_reactions_and_findings(client: LanguageClient, lamp):
    uri = open_file(client, lamp)
    await published(client, uri, lambda found: bool(found))
    text = client.texts[uri]
    hover = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri), position_of(text, "On : sc::simple_state"))
    )
    markdown = hover.contents.value
    assert "**state** `On` of `no_react::Lamp`" in markdown  # named as `sclint table` names it
    assert "| EvFlip | transition | Off |  |\n| EvCheck | custom |  |  |" in markdown
    assert "SC204 custom-reaction-without-react" in markdown
    assert "**How to get here:** initiate(), then EvFlip" in markdown  # as `sclint path --to On` says it
    event = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri), position_of(text, "EvFlip", skip=3))
    )
    assert "**event** `no_react::EvFlip`" in event.contents.value
    assert "| no\\_react::Lamp | Off | transition | On |  |" in event.contents.value
    nothing = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri), position_of(text, "typedef"))
    )
    assert nothing is None


async def edited_by_action(client: LanguageClient, lamp: Path, title: str) -> tuple[str, str, types.Diagnostic]:
    """(uri, the lamp's text after the code action ``title`` offered on its SC204, that diagnostic)."""
    uri = open_file(client, lamp)
    (diagnostic,) = await published(client, uri, lambda found: codes(found) == ["SC204"])
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            types.TextDocumentIdentifier(uri), diagnostic.range, types.CodeActionContext([diagnostic])
        )
    )
    action = next(a for a in actions if a.title == title)
    return uri, apply(client.texts[uri], action.edit.changes[uri]), diagnostic


async def test_the_suppression_action_silences_the_finding(client: LanguageClient, lamp):
    uri, edited, diagnostic = await edited_by_action(client, lamp, "Suppress with // NOSCLINT(SC204)")
    line = edited.splitlines()[diagnostic.range.start.line]
    assert line.startswith("      sc::custom_reaction< EvCheck > //") and line.endswith("  // NOSCLINT(SC204)")
    change_file(client, uri, edited)  # analysed again: the comment silences it, and is used
    await published(client, uri, lambda found: not found)


async def test_the_react_action_declares_the_missing_react(client: LanguageClient, lamp):
    uri, edited, _ = await edited_by_action(client, lamp, "Add the missing react()")
    # in On's body, with the file's alias for boost::statechart
    assert "    > reactions;\n    sc::result react( const EvCheck & );\n  };\n}\n" in edited
    change_file(client, uri, edited)
    await published(client, uri, lambda found: not found)


async def test_the_diagram_command_and_code_lens(client: LanguageClient, lamp):
    uri = open_file(client, lamp)
    await published(client, uri, lambda found: bool(found))
    lenses = await client.text_document_code_lens_async(types.CodeLensParams(types.TextDocumentIdentifier(uri)))
    (lens,) = lenses
    assert lens.command.title == "Show diagram" and lens.command.command == "sclint.diagram"
    assert lens.range.start == position_of(client.texts[uri], "Lamp : sc::state_machine")
    by_lens = await client.workspace_execute_command_async(
        types.ExecuteCommandParams(lens.command.command, lens.command.arguments)
    )
    assert by_lens["machine"] == "no_react::Lamp"
    under_cursor = await client.workspace_execute_command_async(
        types.ExecuteCommandParams(
            "sclint.diagram",
            [{"uri": uri, "position": {"line": position_of(client.texts[uri], "Off : sc").line, "character": 10}}],
        )
    )
    assert under_cursor == by_lens
    assert by_lens["mermaid"].startswith("stateDiagram-v2") or "stateDiagram-v2" in by_lens["mermaid"]
    assert "EvFlip" in by_lens["mermaid"]
    svg = ET.fromstring(by_lens["svg"])
    assert svg.tag == "{http://www.w3.org/2000/svg}svg"
    texts = " ".join(t.text or "" for t in svg.iter("{http://www.w3.org/2000/svg}text"))
    assert "On" in texts and "Off" in texts


async def test_files_that_do_not_compile_give_sc001_and_the_server_keeps_answering(client: LanguageClient):
    broken = open_file(client, client.workspace_path / "broken.cpp")
    missing = open_file(client, client.workspace_path / "missing.cpp")
    found = await published(client, broken, lambda found: "SC001" in codes(found))
    (syntax,) = [d for d in found if d.code == "SC001"]
    assert "expected ';'" in syntax.message
    found = await published(client, missing, lambda found: "SC001" in codes(found))
    (header,) = [d for d in found if d.code == "SC001"]
    assert "'timers.hpp' file not found" in header.message
    assert header.range.start.line == position_of(client.texts[missing], '#include "timers.hpp"').line
    hover = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(broken), position_of(client.texts[broken], "Off : sc"))
    )
    assert "**state**" in hover.contents.value  # the server is alive, and the rest of the file analysed


async def test_shutdown_and_exit_end_the_server_cleanly(client: LanguageClient, lamp):
    uri = open_file(client, lamp)
    await published(client, uri, lambda found: bool(found))
    await client.shutdown_async(None)
    client.exit(None)
    server = client._server
    assert await asyncio.wait_for(server.wait(), 30) == 0
