"""``sclint rules``: the rules, one line each, or their reference (docs/rules.md)."""

from __future__ import annotations

import argparse

from sclint.cli import EXIT_CLEAN
from sclint.cli.output import write_output
from sclint.docs import reference_markdown
from sclint.rules import REGISTRY


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--markdown", action="store_true", help="print the rules reference (docs/rules.md)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    if args.markdown:
        text = reference_markdown(REGISTRY)
    else:
        width = max(len(r.name) for r in REGISTRY)
        text = "".join(f"{r.id}  {r.name:<{width}}  {r.severity:<7}  {r.summary}\n" for r in REGISTRY)
    write_output(args.output, text)
    return EXIT_CLEAN
