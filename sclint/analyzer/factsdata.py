"""A translation unit's facts as plain data: the format ``sclint-facts/1``.

The facts cache stores facts in this form, and anything else that keeps facts on disk
should too: it is JSON, whose reader builds dicts, lists, strings and numbers and
nothing else, so reading a file planted in the analysed tree cannot run code (a pickle
can).  ``to_data`` and ``from_data`` round-trip a TU's facts exactly.

``from_data`` trusts nothing: the data may come from a repository's stranger.  It
checks every field's type, that every string and list has a bounded size, that kinds,
history modes and severities are among those the extractor makes, and that every file
name is an absolute, normalized path; anything else raises ``FactsDataError`` with one
sentence saying what is wrong where.

The codec is derived from the dataclasses of facts.py (their fields and annotations),
so a field added there is stored and checked without a change here; a field of a type
this module does not know fails at import, in every test.  ``codec`` gives the same
strict codec for sclint's other data kept on disk (the findings memo's findings, the
records of a shard file, whose TUFacts fields are stored in this format).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import types
import typing
from collections.abc import Callable
from typing import Any, TypeVar

from sclint.findings import SEVERITIES, SUBJECT_KINDS
from sclint.model import (
    DIAGNOSTIC_SEVERITIES,
    HISTORY_MODES,
    REACTION_KINDS,
    RESULT_KINDS,
    SENDING_CALLS,
    TIMER_APIS,
    TIMER_STOP_CALLS,
    Diagnostic,
    Location,
)

if typing.TYPE_CHECKING:
    from sclint.analyzer.facts import TUFacts

FORMAT = "sclint-facts/1"

#: Bounds far above any real TU's (a 1,000-state machine's facts stay under a tenth of
#: them), so that an absurd entry costs a check, not the memory and time of using it.
MAX_TEXT = 64 * 1024  # characters in one string
MAX_ITEMS = 1_000_000  # items in one list or mapping
INT_BOUND = 2**63  # integers are line and column numbers, sizes, times in ns

#: What a function that arms or stops a timer is (TimerFact.function).
FUNCTION_ROLES = ("constructor", "destructor", "method", "function")
#: The values the extractor gives these fields; anything else is not its data.  By the
#: class's name: the facts' classes are imported where facts are read or written, which a
#: run whose findings are reused (``sclint.memo``) does not do.
CHOICES: dict[tuple[str, str], tuple[str, ...]] = {
    ("MachineFact", "kind"): ("sync", "async"),
    ("StateFact", "base"): ("simple_state", "state"),
    ("StateFact", "history"): HISTORY_MODES,
    ("ReactionFact", "kind"): REACTION_KINDS,
    ("ReactionFact", "history"): ("shallow", "deep"),
    ("Transit", "history"): ("shallow", "deep"),
    ("ReactBody", "results"): RESULT_KINDS,
    ("PostFact", "call"): SENDING_CALLS,
    ("PostFact", "results"): RESULT_KINDS,
    ("PostFact", "function"): FUNCTION_ROLES,
    ("Diagnostic", "severity"): DIAGNOSTIC_SEVERITIES,
    ("TimerFact", "api"): TIMER_APIS,
    ("TimerFact", "function"): FUNCTION_ROLES,
    ("TimerStopFact", "call"): TIMER_STOP_CALLS,
    ("TimerStopFact", "function"): FUNCTION_ROLES,
    ("Finding", "severity"): SEVERITIES,
    ("Subject", "kind"): SUBJECT_KINDS,
}
#: Fields that name files: absolute normalized paths ("" where clang gave no file).
PATHS = {("Location", "file"), ("Diagnostic", "file"), ("TUFacts", "file"), ("TUFacts", "includes")}


class FactsDataError(ValueError):
    """Data that is not a translation unit's facts; the message says what and where."""

    def __init__(self, reason: str, where: str = ""):
        self.reason, self.where = reason, where
        super().__init__(f"{where}: {reason}" if where else reason)

    def inside(self, outer: str) -> FactsDataError:
        """The same error, located one level further out (``outer`` is a field or [index])."""
        if not self.where:
            return FactsDataError(self.reason, outer)
        joiner = "" if self.where.startswith("[") else "."
        return FactsDataError(self.reason, f"{outer}{joiner}{self.where}")


Decoder = Callable[[object], object]
#: An encoder is given a field's value, of whichever type the field's annotation says.
Encoder = Callable[[Any], object]

_JSON_NAMES = {str: "a string", int: "an integer", bool: "true or false", list: "a list", dict: "an object"}


def _kind_of(value: object) -> str:
    if value is None:
        return "null"
    return _JSON_NAMES.get(type(value), "a number" if isinstance(value, float) else type(value).__name__)


def json_name(kind: type) -> str:
    """How the format's readers call a type: "a string", "an integer", ..."""
    return _JSON_NAMES[kind]


_T = TypeVar("_T")


def _expect(value: object, kind: type[_T]) -> _T:
    """``value``, which must be exactly of ``kind`` (not isinstance: true is no integer here, nor 1.0)."""
    if type(value) is kind:
        return value
    raise FactsDataError(f"expected {json_name(kind)}, found {_kind_of(value)}")


def _sized(value: list | dict) -> None:
    if len(value) > MAX_ITEMS:
        raise FactsDataError(f"{len(value):,} items, more than the {MAX_ITEMS:,} allowed")


# The leaf decoders return at once on good data (the common case, taken some 10,000
# times a warm run) and say what is wrong only when it is.


def _decode_text(value: object) -> str:
    if type(value) is str and len(value) <= MAX_TEXT:
        return value
    text = _expect(value, str)
    raise FactsDataError(f"a string of {len(text):,} characters, more than the {MAX_TEXT:,} allowed")


def _decode_int(value: object) -> int:
    if type(value) is int and -INT_BOUND < value < INT_BOUND:  # not isinstance: true is no integer
        return value
    _expect(value, int)
    raise FactsDataError("an integer out of range")


def _decode_bool(value: object) -> bool:
    return _expect(value, bool)


#: Paths already found valid in this process: a run's TUs include the same headers, so
#: a TU's list of them (600 a Boost example) is mostly checked in one set operation.
_valid_paths: set[str] = set()


def decode_path(value: object) -> str:
    """A file name as the format holds it: "" (no file) or an absolute, normalized path."""
    if type(value) is str and value in _valid_paths:  # a list is unhashable: checked below
        return value
    value = _decode_text(value)
    if "\0" in value:
        raise FactsDataError("a file name holding a NUL character")
    if value and (not os.path.isabs(value) or os.path.normpath(value) != value):
        raise FactsDataError(f"a file name that is not an absolute, normalized path: {value[:200]!r}")
    _valid_paths.add(value)
    return value


def decode_paths(value: object) -> list[str]:
    """A list of file names (see decode_path), checked in one set operation when known."""
    value = _expect(value, list)
    _sized(value)
    fresh: set[str] | None
    try:
        fresh = set(value).difference(_valid_paths)
    except TypeError:  # an unhashable item, found below
        fresh = None
    if fresh is None or fresh:
        for index, item in enumerate(value):
            if fresh is None or item in fresh:
                try:
                    decode_path(item)
                except FactsDataError as err:
                    raise err.inside(f"[{index}]") from None
    return list(value)


def _choice(allowed: tuple[str, ...]) -> Decoder:
    def decode(value: object) -> str:
        if value not in allowed or type(value) is not str:
            shown = repr(value)[:80] if isinstance(value, str) else _kind_of(value)
            raise FactsDataError(f"{shown} is none of {', '.join(allowed)}")
        return value

    return decode


def _optional(decode: Decoder) -> Decoder:
    return lambda value: None if value is None else decode(value)


def _items(decode: Decoder, build: type) -> Decoder:
    def decode_items(value: object) -> object:
        value = _expect(value, list)
        _sized(value)
        out = []
        for index, item in enumerate(value):
            try:
                out.append(decode(item))
            except FactsDataError as err:
                raise err.inside(f"[{index}]") from None
        return out if build is list else build(out)

    return decode_items


def _mapping(decode_key: Decoder, decode_value: Decoder) -> Decoder:
    def decode(value: object) -> dict:
        value = _expect(value, dict)
        _sized(value)
        out = {}
        for key, item in value.items():
            try:
                out[decode_key(key)] = decode_value(item)
            except FactsDataError as err:
                raise err.inside(f"[{key[:80]!r}]") from None
        return out

    return decode


@functools.cache  # one codec per dataclass, however many fields name it
def _record(cls: type) -> tuple[Encoder, Decoder]:
    """A dataclass as a JSON object with exactly its fields; a frozen one (a value:
    Location, Diagnostic) as an array of its fields in order, which reads in half the time
    (every fact has a Location)."""
    hints = typing.get_type_hints(cls)
    names = tuple(f.name for f in dataclasses.fields(cls))
    codecs = [_field_codec(cls, name, hints[name]) for name in names]
    # every dataclass has __dataclass_params__, the one place its frozen flag is kept
    # (there is no public accessor); typeshed declares a dataclass's fields only
    if cls.__dataclass_params__.frozen:  # type: ignore[attr-defined]
        return _value(cls, names, codecs)
    expected = frozenset(names)
    encoders = tuple(zip(names, (encode for encode, _ in codecs), strict=True))
    decoders = tuple(zip(names, (decode for _, decode in codecs), strict=True))

    def encode(value) -> dict:
        return {name: enc(getattr(value, name)) for name, enc in encoders}

    def decode(value: object) -> object:
        value = _expect(value, dict)
        if value.keys() != expected:
            missing, extra = sorted(expected - value.keys()), sorted(str(k)[:80] for k in value.keys() - expected)
            said = [f"lacks {', '.join(missing)}"] if missing else []
            said += [f"has unknown {', '.join(map(repr, extra))}"] if extra else []
            raise FactsDataError(f"a {cls.__name__} that {' and '.join(said)}")
        try:
            return cls(*[dec(value[name]) for name, dec in decoders])
        except FactsDataError:
            for name, dec in decoders:  # again, one field at a time, to say which
                try:
                    dec(value[name])
                except FactsDataError as err:
                    raise err.inside(name) from None
            raise

    return encode, decode


def _value(cls: type, names: tuple[str, ...], codecs: list) -> tuple[Encoder, Decoder]:
    encoders = tuple((name, encode) for name, (encode, _) in zip(names, codecs, strict=True))
    decoders = tuple(decode for _, decode in codecs)

    def encode(value) -> list:
        return [enc(getattr(value, name)) for name, enc in encoders]

    def decode(value: object):
        if type(value) is not list or len(value) != len(decoders):
            raise FactsDataError(f"a {cls.__name__} is an array of {len(decoders)} ({', '.join(names)})")
        try:
            return cls(*[dec(item) for dec, item in zip(decoders, value, strict=True)])
        except FactsDataError:
            for name, dec, item in zip(names, decoders, value, strict=True):  # again, to say which
                try:
                    dec(item)
                except FactsDataError as err:
                    raise err.inside(name) from None
            raise

    return encode, decode


def _field_codec(cls: type, name: str, hint) -> tuple[Encoder, Decoder]:
    if (cls.__name__, name) in CHOICES:
        return _codec(hint, leaf=_choice(CHOICES[cls.__name__, name]))
    if (cls.__name__, name) in PATHS:
        return _codec(hint, leaf=decode_path)
    return _codec(hint)


def _identity(value):
    return value


def _codec(hint, leaf: Decoder | None = None) -> tuple[Encoder, Decoder]:
    """(encoder, decoder) of an annotated type; ``leaf`` decodes its strings instead."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is str:
        return _identity, leaf or _decode_text
    if hint is int:
        return _identity, _decode_int
    if hint is bool:
        return _identity, _decode_bool
    if origin in (types.UnionType, typing.Union) and len(args) == 2 and type(None) in args:
        (inner,) = [a for a in args if a is not type(None)]
        encode, decode = _codec(inner, leaf)
        return (lambda value: None if value is None else encode(value)), _optional(decode)
    if origin is list and args == (str,) and leaf is decode_path:
        return list, decode_paths
    if origin is list and len(args) == 1:
        encode, decode = _codec(args[0], leaf)
        plain = encode is _identity
        return (list if plain else lambda value: [encode(item) for item in value]), _items(decode, list)
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        encode, decode = _codec(args[0], leaf)
        return (lambda value: [encode(item) for item in value]), _items(decode, tuple)
    if origin is set and args == (str,):
        return sorted, _items(leaf or _decode_text, set)
    if origin is dict and args[0] is str:
        encode, decode = _codec(args[1])
        plain = encode is _identity
        return (dict if plain else lambda value: {key: encode(item) for key, item in value.items()}), _mapping(
            _decode_text, decode
        )
    if isinstance(hint, type) and dataclasses.is_dataclass(hint) and hint in _RECORDS_MADE:
        # a field of its own type (TypeArg.args): its codec, once it is made
        return (lambda value: _record(hint)[0](value)), (lambda value: _record(hint)[1](value))
    if isinstance(hint, type) and dataclasses.is_dataclass(hint):
        _RECORDS_MADE.add(hint)
        return _record(hint)
    raise TypeError(f"factsdata cannot store {hint!r}: teach _codec this type")


#: The dataclasses whose codec is made or being made: one that holds values of its own
#: type reads and writes them through its codec once it is there.
_RECORDS_MADE: set[type] = set()


def codec(cls: type[_T]) -> tuple[Callable[[_T], Any], Callable[[object], _T]]:
    """(encode, decode) of a dataclass as this format stores it, checked as strictly as
    the facts (file names absolute and normalized, kinds and severities known).  The
    encoder gives a JSON object (a dict), or an array for a frozen dataclass; the decoder
    gives an instance of ``cls``."""
    # a class is hashable; mypy reads type[_T] against Hashable through the unbound
    # __hash__ of _T (python/mypy#11470), hence the ignore on the cached call
    codecs = _record(cls)  # type: ignore[arg-type]
    return typing.cast("tuple[Callable[[_T], Any], Callable[[object], _T]]", codecs)


def to_data(facts: TUFacts) -> dict:
    """The facts as JSON-ready data (dicts, lists, strings, numbers), with their format."""
    from sclint.analyzer.facts import TUFacts

    encode, _ = codec(TUFacts)
    return {"format": FORMAT, **encode(facts)}


def from_data(data: object) -> TUFacts:
    """The facts ``data`` holds; FactsDataError when it is not exactly ``to_data``'s form."""
    from sclint.analyzer.facts import TUFacts

    if type(data) is not dict or data.get("format") != FORMAT:
        found = data.get("format") if type(data) is dict else None
        shown = repr(found)[:80] if isinstance(found, str) else "no format"
        raise FactsDataError(f"not {FORMAT} data ({shown})")
    _, decode = codec(TUFacts)
    try:
        return decode({key: value for key, value in data.items() if key != "format"})
    except RecursionError:  # a written type nested past Python's stack (TypeArg.args)
        raise FactsDataError("nested too deeply to be sclint's") from None


def files_named(facts: TUFacts) -> set[str]:
    """Every file the facts' locations and diagnostics name (not their includes)."""
    named: set[str] = set()

    def visit(value: object) -> None:
        if isinstance(value, (Location, Diagnostic)):
            named.add(value.file)
        elif isinstance(value, list):
            for item in value:
                visit(item)
        else:
            for name in _nested(type(value)):  # type: ignore[arg-type]  # hashable: see codec()
                visit(getattr(value, name))

    visit(facts)
    return named


@functools.cache
def _nested(cls: type) -> tuple[str, ...]:
    """The fields of a facts dataclass that hold dataclasses (or lists of them)."""
    nested = []
    for name, hint in typing.get_type_hints(cls).items():
        inner = typing.get_args(hint)[0] if typing.get_origin(hint) is list else hint
        if dataclasses.is_dataclass(inner):
            nested.append(name)
    return tuple(nested)


def dumps(data: object) -> bytes:
    """Data as compact JSON (ASCII: a file name that is not UTF-8 stays its own escapes)."""
    return json.dumps(data, separators=(",", ":"), allow_nan=False).encode("ascii")


def _no_constant(name: str):
    raise FactsDataError(f"{name} is not a number sclint writes")


def loads(text: bytes) -> object:
    """JSON to data; FactsDataError (never another exception) when it is not JSON."""
    try:
        return json.loads(text, parse_constant=_no_constant)
    except FactsDataError:
        raise
    except RecursionError:
        raise FactsDataError("nested too deeply to be sclint's") from None
    except json.JSONDecodeError as err:
        raise FactsDataError(f"not valid JSON ({err.msg.lower()})") from None
    except UnicodeDecodeError:
        raise FactsDataError("not valid JSON (not UTF-8 text)") from None
    except ValueError:  # the one other: an integer of more than 4,300 digits
        raise FactsDataError("not valid JSON (an integer too long)") from None
