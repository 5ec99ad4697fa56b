"""The editor set-ups of docs/editors.md and README.md: their command lines are valid
``sclint lsp`` invocations, their settings parse and name only options the server reads,
and the VS Code set-up, run as that extension runs it, starts a server that answers."""

from __future__ import annotations

import json
import os
import re
import sys
from pathlib import Path

import pytest
from lsprotocol import types
from pytest_lsp import client_capabilities, make_test_lsp_client

from paths import ROOT
from sclint.cli import parse_arguments
from sclint.lsp.analysis import OPTIONS

EDITORS = ROOT / "docs" / "editors.md"
README = ROOT / "README.md"


def blocks(language: str, path: Path = EDITORS) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", path.read_text(encoding="utf-8"), re.M | re.S)


def vscode_settings() -> dict:
    [block] = blocks("json")
    return json.loads(block)


def neovim_setup() -> str:
    [block] = blocks("lua")
    return block


def lua_strings(table: str) -> list[str]:
    return re.findall(r"'([^']*)'", table)


def assert_sclint_lsp(words: list[str]) -> None:
    assert Path(words[0]).name == "sclint", words
    args = parse_arguments(words[1:])
    assert args.command == "lsp", words


def test_the_vscode_settings_parse_and_start_sclint_lsp():
    settings = vscode_settings()
    assert_sclint_lsp([settings["glspc.server.command"], *settings["glspc.server.commandArguments"]])
    assert settings["glspc.server.languageId"] == ["cpp"]
    assert set(settings["glspc.server.initializationOptions"]) <= set(OPTIONS)


def test_the_neovim_setup_has_the_fields_vim_lsp_start_needs():
    lua = neovim_setup()
    start = re.search(r"vim\.lsp\.start\(\{(?P<body>.*?)\n    \}\)", lua, re.S)
    assert start, "no vim.lsp.start({ ... }) call"
    fields = dict(re.findall(r"^\s{6}(\w+) = (.*?),?$", start["body"], re.M))
    assert set(fields) == {"name", "cmd", "root_dir", "init_options"}
    assert lua_strings(fields["name"]) == ["sclint"]
    assert_sclint_lsp(lua_strings(re.fullmatch(r"\{(.*)\}", fields["cmd"])[1]))
    assert "vim.fs.root(" in fields["root_dir"]
    options = re.findall(r"(\w+) = ", re.fullmatch(r"\{(.*)\}", fields["init_options"])[1])
    assert options and set(options) <= set(OPTIONS)
    assert "pattern = { 'cpp' }" in lua
    assert lua.count("(") == lua.count(")") and lua.count("{") == lua.count("}")


def test_the_documented_options_are_the_servers():
    table = re.findall(r"^\| `(\w+)` \|", EDITORS.read_text(encoding="utf-8"), re.M)
    assert table == list(OPTIONS)


def test_the_readme_points_to_the_editor_setups():
    readme = README.read_text(encoding="utf-8")
    section = re.search(r"^## In your editor\n(.*?)(?=^## )", readme, re.M | re.S)
    assert section, "README.md has no 'In your editor' section"
    assert "docs/editors.md" in section[1] and "sclint lsp" in section[1]


@pytest.mark.asyncio
async def test_the_vscode_setup_starts_a_server_that_answers(tmp_path):
    """As the extension does: the command and its arguments, the options in initialize."""
    settings = vscode_settings()
    command = Path(sys.executable).parent / settings["glspc.server.command"]
    (tmp_path / "build").mkdir()  # the documented compileCommandsDir
    (tmp_path / "build" / "compile_commands.json").write_text("[]", encoding="utf-8")
    client = make_test_lsp_client()
    await client.start_io(str(command), *settings["glspc.server.commandArguments"], env={**os.environ})
    try:
        result = await client.initialize_session(
            types.InitializeParams(
                capabilities=client_capabilities("visual-studio-code"),
                root_uri=tmp_path.as_uri(),
                initialization_options=settings["glspc.server.initializationOptions"],
            )
        )
        capabilities = result.capabilities
        assert capabilities.hover_provider and capabilities.code_action_provider and capabilities.code_lens_provider
        assert "sclint.diagram" in capabilities.execute_command_provider.commands
        await client.shutdown_session()
        assert client._server.returncode == 0
    finally:
        await client.stop()
