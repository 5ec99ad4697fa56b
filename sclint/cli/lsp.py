"""``sclint lsp``: the language server, over stdio (docs/editors.md)."""

from __future__ import annotations

import argparse

from sclint.cli import EXIT_CLEAN, UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--stdio", action="store_true", help="accepted for the clients that pass it: stdio is the default"
    )


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Until the client says exit; its settings come in initializationOptions, not argv."""
    if extra:
        raise UsageError('sclint lsp takes no clang flags: give them in initializationOptions\' "flags"')
    from sclint.lsp.server import serve  # pygls loads only for the editor

    serve()
    return EXIT_CLEAN
