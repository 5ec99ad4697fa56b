"""``sclint lsp`` started for a test as an editor starts it: over stdio, with pytest-lsp's
client, on a workspace folder."""

from __future__ import annotations

import asyncio
import contextlib
import os
import sys
from collections.abc import AsyncIterator
from pathlib import Path

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

from paths import FACTS_CACHE

#: What is published within this long, or the test fails (patience for a loaded machine).
PATIENCE = 90.0
#: The tests' debounce of edits (initializationOptions' debounceMs): short, as the tests wait for each.
DEBOUNCE_MS = 50


@contextlib.asynccontextmanager
async def lsp_session(
    workspace: Path, cache: Path = FACTS_CACHE, env: dict[str, str] | None = None, **options
) -> AsyncIterator[LanguageClient]:
    """A client of a server initialized on ``workspace``: its facts cache ``cache`` (by
    default the one the other tests share, as the command line's is with the editor's),
    ``env`` added to its environment, and ``options`` its initializationOptions (with
    ``DEBOUNCE_MS`` unless they say).  The server is shut down at the end, unless the
    test ended it."""
    config = ClientServerConfig(
        server_command=[sys.executable, "-m", "sclint", "lsp"],
        server_env={**os.environ, "SCLINT_CACHE_DIR": str(cache), **(env or {})},
    )
    client = await config.start()
    try:
        await client.initialize_session(
            types.InitializeParams(
                capabilities=pytest_lsp.client_capabilities("visual-studio-code"),
                root_uri=workspace.as_uri(),
                workspace_folders=[types.WorkspaceFolder(workspace.as_uri(), workspace.name)],
                initialization_options={"debounceMs": DEBOUNCE_MS, **options},
            )
        )
        yield client
    finally:
        if client._server.returncode is None:  # not ended by the test (the client alone would wait for it)
            await client.shutdown_session()
        await client.stop()


async def logged(client: LanguageClient, text: str, since: int = 0) -> str:
    """The first message of the server's log (window/logMessage) that holds ``text``,
    once it has come; ``since``: of those after the first ``since`` (a length of the
    client's ``log_messages``, taken before the test did what it waits for)."""

    async def wait():
        while True:
            for params in client.log_messages[since:]:
                if text in params.message:
                    return params.message
            await client.wait_for_notification(types.WINDOW_LOG_MESSAGE)

    return await asyncio.wait_for(wait(), PATIENCE)
