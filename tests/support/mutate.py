"""Token-level mutants of C++ sources for fuzzing: delete, duplicate or swap tokens.

Tokens are what a C++ lexer roughly sees (comments, literals, preprocessor directives'
names, identifiers, numbers, multi-character operators, single punctuation); the
whitespace after each is kept with it, so a mutant looks like edited code, not noise.
"""

from __future__ import annotations

import random
import re

TOKEN = re.compile(
    r"""
      //[^\n]*                      # line comment
    | /\*.*?\*/                     # block comment
    | "(?:\\.|[^"\\\n])*"           # string literal
    | '(?:\\.|[^'\\\n])*'           # character literal
    | \#\s*\w+                      # preprocessor directive
    | \w+                           # identifier, keyword, number
    | ::|->|<<|>>|&&|\|\||<=|>=|==|!=|\+\+|--
    | \S                            # any other character
    """,
    re.VERBOSE | re.DOTALL,
)
OPERATIONS = ("delete", "duplicate", "swap")


def tokens(source: str) -> list[str]:
    """The source as tokens, each with the whitespace that follows it; joined, they give
    the source back (leading whitespace is dropped)."""
    found = []
    for match in TOKEN.finditer(source):
        end = match.end()
        while end < len(source) and source[end].isspace():
            end += 1
        found.append(source[match.start() : end])
    return found


def mutate(source: str, rng: random.Random, edits: int) -> tuple[str, list[str]]:
    """``source`` with ``edits`` random token edits, and what each edit was."""
    parts = tokens(source)
    done = []
    for _ in range(edits):
        if len(parts) < 2:
            break
        operation = rng.choice(OPERATIONS)
        at = rng.randrange(len(parts))
        if operation == "delete":
            removed = parts.pop(at)
            done.append(f"delete {removed.strip()!r} at token {at}")
        elif operation == "duplicate":
            parts.insert(at, parts[at])
            done.append(f"duplicate {parts[at].strip()!r} at token {at}")
        else:  # a nearby token mostly, as typos are; sometimes any
            other = rng.randrange(len(parts)) if rng.random() < 0.25 else min(len(parts) - 1, at + rng.randint(1, 8))
            parts[at], parts[other] = parts[other], parts[at]
            done.append(f"swap tokens {at} and {other}")
    return "".join(parts), done
