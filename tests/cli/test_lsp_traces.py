"""The language server given recordings of runs (initializationOptions' ``traces``): the
hover on a state says how often they entered it, and what kept a recording from counting."""

from __future__ import annotations

import asyncio
import json
import shutil

import pytest
import pytest_asyncio
from lsprotocol import types
from pytest_lsp import LanguageClient

from lsp_session import PATIENCE, lsp_session
from paths import FIXTURES

pytestmark = pytest.mark.asyncio

LAMP = FIXTURES / "rules" / "custom-reaction-without-react" / "missing_react.cpp"


def record(seq: int, kind: str, states: list[list[str]], event: str | None = None) -> str:
    fields = {"schema": "sclint-trace/1", "machine": "no_react::Lamp", "instance": 1, "seq": seq, "time_ns": seq}
    fields |= {"kind": kind} | ({"event": event} if event else {}) | {"queue": "folded", "states": states}
    return json.dumps(fields) + "\n"


@pytest_asyncio.fixture
async def client(tmp_path):
    workspace = tmp_path / "workspace"
    workspace.mkdir()
    shutil.copy(LAMP, workspace / LAMP.name)
    # the lamp switched on, off and on again; and a recording cut short in its second record
    flips = [record(0, "start", []), record(1, "initiate", [["no_react::Off"]])]
    flips += [
        record(2 + i, "event", [[state]], "no_react::EvFlip")
        for i, state in enumerate(["no_react::On", "no_react::Off", "no_react::On"])
    ]
    (workspace / "flips.sctrace").write_text("".join(flips))
    (workspace / "cut.sctrace").write_text(flips[0] + flips[1][:30])
    async with lsp_session(workspace, traces=[str(workspace / "*.sctrace")]) as lsp_client:
        lsp_client.workspace_path = workspace
        yield lsp_client


async def test_the_hover_on_a_state_says_how_often_the_recordings_entered_it(client: LanguageClient):
    path = client.workspace_path / LAMP.name
    text = path.read_text()
    uri = path.as_uri()
    client.text_document_did_open(types.DidOpenTextDocumentParams(types.TextDocumentItem(uri, "cpp", 1, text)))

    async def published():
        while uri not in client.diagnostics:
            await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)

    await asyncio.wait_for(published(), PATIENCE)
    line = next(n for n, line in enumerate(text.splitlines()) if "struct On : sc::simple_state" in line)
    column = text.splitlines()[line].index("On")
    hover = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri), types.Position(line, column))
    )
    cut = client.workspace_path / "cut.sctrace"
    assert (
        f"**In the recorded runs:** entered 2 times in 2 recordings of `no_react::Lamp`;"
        f" {cut}:2: the recording ends inside this record (truncated)"
    ) in hover.contents.value
