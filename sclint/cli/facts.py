"""``sclint facts``: analyse a share of the translation units for a CI matrix, and write what it found."""

from __future__ import annotations

import argparse
import re
import sys

from sclint.analyzer.shards import MAX_SHARDS, analyse_shard, shard_document, shard_summary
from sclint.cli import EXIT_CLEAN
from sclint.cli.inputs import add_input_arguments, session_of
from sclint.cli.output import write_output


def shard_spec(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"(\d{1,9})/(\d{1,9})", text)
    if not match or not 1 <= int(match[1]) <= int(match[2]):
        raise argparse.ArgumentTypeError(f"'{text}' is not K/N with 1 <= K <= N, e.g. 2/3")
    if int(match[2]) > MAX_SHARDS:
        raise argparse.ArgumentTypeError(f"{match[2]} shards are more than the {MAX_SHARDS:,} sclint shares out")
    return int(match[1]), int(match[2])


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_input_arguments(parser, "facts", merge=False)
    parser.add_argument("--shard", type=shard_spec, metavar="K/N", help="analyse the K-th of N shares (default: all)")
    parser.add_argument("-o", dest="output", metavar="FILE", default="-", help="write to FILE (default: stdout)")


def run(args: argparse.Namespace, extra: list[str]) -> int:
    """Exit 0 once the file is written, with the TUs that gave no facts in it: those are
    ``check --facts``'s to report, as one run reports them (exit 2)."""
    shard = args.shard or (1, 1)
    analysis, owned = analyse_shard(session_of(args, extra).request, shard)
    write_output(args.output, shard_document(analysis, owned, shard))
    print(f"sclint: {shard_summary(analysis, owned, shard)}", file=sys.stderr)
    return EXIT_CLEAN
