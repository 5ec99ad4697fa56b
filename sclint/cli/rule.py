"""``sclint rule ID|NAME``: one rule's documentation."""

from __future__ import annotations

import argparse
import sys

from sclint.cli import EXIT_CLEAN, UsageError
from sclint.docs import rule_markdown
from sclint.rules import find_rule


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "key", metavar="ID|NAME", help="a rule's id (SC101) or name (unreachable-state), as 'sclint rules' lists them"
    )


def run(args: argparse.Namespace, extra: list[str]) -> int:
    found = find_rule(args.key)
    if found is None:
        raise UsageError(f"no rule {args.key!r} (try 'sclint rules')")
    sys.stdout.write(rule_markdown(found))
    return EXIT_CLEAN
