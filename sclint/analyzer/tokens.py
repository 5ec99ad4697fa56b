"""Reading C++ from its tokens, where clang's types say nothing (plain data in, out)."""

from __future__ import annotations


def split_template_args(tokens: list[str]) -> list[list[str]]:
    """The comma-separated arguments of a template argument list, given the tokens after
    its ``<``; stops at the matching ``>`` (``>>`` closes two lists)."""
    args: list[list[str]] = []
    current: list[str] = []
    depth = 0
    for token in tokens:
        closers = token.count(">") if set(token) == {">"} else 0
        if token == "," and depth == 0:
            args.append(current)
            current = []
            continue
        if closers > depth:  # this token also closes our list
            args.append(current + [">"] * depth)
            return args
        depth += token.count("<") if set(token) == {"<"} else 0
        depth -= closers
        current.append(token)
    return args


def is_identifier(token: str) -> bool:
    return token[:1].isalpha() or token[:1] == "_"


def spelled_name(tokens: list[str]) -> str:
    """``:: a :: b`` -> ``a::b``: a qualified name as written (``typename`` dropped)."""
    return "".join(t for t in tokens if t not in ("typename", "template", "struct", "class")).removeprefix("::")


def template_use(tokens: list[str]) -> tuple[str, list[list[str]]] | None:
    """``[ns ::] name < args >`` -> (``name`` unqualified, its arguments); a name
    without arguments -> (name, []); None when the tokens are no such thing."""
    words = [t for t in tokens if t not in ("typename", "template", "struct", "class")]
    for i, token in enumerate(words):
        if not is_identifier(token):
            if token != "::":
                return None
            continue
        if i + 1 < len(words) and words[i + 1] == "<":
            return token, split_template_args(words[i + 2 :])
        if i + 1 < len(words) and words[i + 1] == "::":
            continue
        return (token, []) if i + 1 == len(words) else None
    return None


def qualifier(tokens: list[str]) -> str:
    """``sc :: transition < ... >`` -> ``sc``: what qualifies the leading name."""
    parts = []
    for token in tokens:
        if token == "<":
            break
        parts.append(token)
    return "::".join(p for p in spelled_name(parts).split("::")[:-1])


def top_level(tokens: list[str], open_at: int) -> list[tuple[int, str]]:
    """(index, token) of the tokens directly inside the brace opened at ``open_at``
    (those of nested braces left out), up to its closing brace."""
    found, depth = [], 0
    for i in range(open_at + 1, len(tokens)):
        token = tokens[i]
        if token == "{":
            depth += 1
        elif token == "}":
            if depth == 0:
                break
            depth -= 1
        elif depth == 0:
            found.append((i, token))
    return found


def member_types(tokens: list[str]) -> list[tuple[str, int, list[str]]]:
    """(name, index of the type's first token, type tokens) of each ``typedef T name;``
    and ``using name = T;`` directly in the body of the class whose tokens are given."""
    if "{" not in tokens:
        return []
    found: list[tuple[str, int, list[str]]] = []
    statement: list[tuple[int, str]] = []  # (index, token)
    previous = -1
    for i, token in top_level(tokens, tokens.index("{")):
        if i != previous + 1:
            statement = []  # a block was skipped (a function body): a statement ended there
        previous = i
        if token != ";":
            statement.append((i, token))
            continue
        words = [t for _, t in statement]
        while words[:1] in (["public"], ["private"], ["protected"]) and words[1:2] == [":"]:
            words, statement = words[2:], statement[2:]
        if len(words) > 2 and words[0] == "typedef" and is_identifier(words[-1]):
            found.append((words[-1], statement[1][0], words[1:-1]))
        elif len(words) > 3 and words[0] == "using" and words[2] == "=":
            found.append((words[1], statement[3][0], words[3:]))
        statement = []
    return found


def parameter_lists(tokens: list[str], name: str) -> list[list[str]]:
    """The parameter tokens of each ``name ( ... )``, declaration or definition."""
    return [params for params, _ in _parenthesised(tokens, name)]


def _parenthesised(tokens: list[str], name: str):
    """(parameter tokens, index of the closing parenthesis) of each ``name ( ... )``."""
    for i, token in enumerate(tokens[:-1]):
        if token != name or tokens[i + 1] != "(":
            continue
        depth, j = 0, i + 1
        while j < len(tokens):
            depth += {"(": 1, ")": -1}.get(tokens[j], 0)
            if depth == 0:
                break
            j += 1
        yield tokens[i + 2 : j], j


def functions_named(tokens: list[str], name: str) -> list[tuple[list[str], list[str]]]:
    """(parameter tokens, body tokens) of each definition ``name ( ... ) ... { ... }``."""
    found = []
    for params, j in _parenthesised(tokens, name):
        k = j + 1
        while k < len(tokens) and tokens[k] not in ("{", ";"):
            k += 1
        if k == len(tokens) or tokens[k] == ";":
            continue
        end, depth = k, 0
        for end in range(k, len(tokens)):
            depth += {"{": 1, "}": -1}.get(tokens[end], 0)
            if depth == 0:
                break
        found.append((params, tokens[k + 1 : end]))
    return found


def parameter_type(params: list[str]) -> list[str]:
    """``const ns :: E & e`` -> ``ns :: E``: the type of a single parameter, as written."""
    words = [t for t in params if t not in ("const", "volatile", "&", "&&", "*")]
    if len(words) > 1 and is_identifier(words[-1]) and words[-2] != "::":
        words = words[:-1]  # the parameter's name
    return words


def declared_by_macros(tokens: list[str], open_at: int) -> set[str]:
    """Names a scope's body declares through a macro clang could not expand:
    ``MAKE_EVENT( Name )`` directly in the body (``Name`` a single identifier)."""
    body = top_level(tokens, open_at)
    found = set()
    for n in range(len(body) - 3):
        (i, macro), (_, paren), (_, name), (_, close) = body[n : n + 4]
        if is_identifier(macro) and paren == "(" and is_identifier(name) and close == ")":
            before = body[n - 1][1] if n else "{"
            if before in (";", "{", ")", ":") or i == 0 or tokens[i - 1] == "}":
                found.add(name)
    return found


def directive_end_offset(text: bytes, start: int) -> int:
    """Where the directive starting at ``start`` ends: at the first line end that no
    backslash continues (clang, as GCC, allows blanks after the backslash)."""
    at = start
    while True:
        end = text.find(b"\n", at)
        if end == -1:
            return len(text)
        if not text[at:end].rstrip(b" \t\r").endswith(b"\\"):
            return end
        at = end + 1


def template_argument_spellings(spelling: str) -> list[str]:
    """``ns::T< A, B< C, D >, &F >`` -> ["A", "B< C, D >", "&F"]: the arguments of the
    first template argument list of a type's spelling, as clang spells them."""
    opening = spelling.find("<")
    if opening == -1:
        return []
    args, depth, start = [], 0, opening + 1
    for at in range(opening, len(spelling)):
        char = spelling[at]
        if char in "<([":
            depth += 1
        elif char in ">)]":
            depth -= 1
            if depth == 0:
                args.append(spelling[start:at].strip())
                return [a for a in args if a]
        elif char == "," and depth == 1:
            args.append(spelling[start:at].strip())
            start = at + 1
    return []
