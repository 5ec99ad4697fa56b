"""Recordings of running machines: the JSON lines ``sclint/trace.hpp`` writes (schema
``sclint-trace/1``, docs/trace-format.md), read strictly into plain data.

A recording is data from the tree being analysed: it is parsed as JSON and checked
field by field, never evaluated.  Anything that is not a whole record of the schema (a
truncated or oversized line, an unknown field, a record missing between two of one
machine's) is one ``RecordingError`` naming the file and the line.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from sclint import UserError

SCHEMA = "sclint-trace/1"

#: The folder to compile against (``-I``) for ``#include <sclint/trace.hpp>``: package data.
INCLUDE_FOLDER = Path(__file__).parent / "include"

#: The longest line read (bytes, newline included): a record lists the active states,
#: a few hundred bytes; a megabyte is a machine of thousands of active states, and a
#: longer line is not a record of this schema.
MAX_LINE_BYTES = 1 << 20

#: What each record is the configuration after.
KINDS = ("start", "initiate", "event", "queued", "terminate")
#: How the machine's own queue is recorded: "folded" into the record of the call that
#: processed it, or "recorded" as a record of kind "queued" for each event taken from it.
QUEUES = ("folded", "recorded")
#: What became of an event, where the recorder could see it (queue "recorded").
RESULTS = ("consumed", "deferred", "unconsumed")

_EVENT_KINDS = ("event", "queued")
_COMMON_FIELDS = frozenset({"schema", "machine", "instance", "seq", "time_ns", "kind", "queue", "states"})
_OPTIONAL_FIELDS = frozenset({"event", "result", "exception"})


class RecordingError(UserError):
    """A recording that is not a whole sclint-trace/1 recording, with the line that is not."""


@dataclass(frozen=True, slots=True)
class Record:
    """One record: what a recorded machine was in after one of its steps.

    ``states`` holds each active innermost state's path from the outermost state down to
    it, in the order of Boost's list of innermost states; empty when the machine was not
    running.  ``event`` names the event of an "event" or "queued" record, ``result`` what
    became of it when the recorder saw it (queue "recorded"); ``exception`` says that the
    step ended in an exception (Boost then terminates the machine)."""

    line: int
    machine: str
    instance: int
    seq: int
    time_ns: int
    kind: str
    queue: str
    states: tuple[tuple[str, ...], ...]
    event: str | None = None
    result: str | None = None
    exception: bool = False


def read_records(path: str | Path) -> Iterator[Record]:
    """The records of one recording file, in file order.

    Raises RecordingError at the first line that is not a record, or whose record does
    not follow the last one of its machine instance (after the records before it)."""
    last_of: dict[int, Record] = {}
    try:
        with open(path, "rb") as file:
            number = 0
            while raw := file.readline(MAX_LINE_BYTES + 1):
                number += 1
                where = f"{path}:{number}"
                if len(raw) > MAX_LINE_BYTES:
                    raise RecordingError(f"{where}: the line is longer than {MAX_LINE_BYTES} bytes: not a record")
                record = _record(raw, where, number, ends_file=not raw.endswith(b"\n"))
                _check_follows(record, last_of.get(record.instance), where)
                last_of[record.instance] = record
                yield record
    except OSError as err:
        raise RecordingError(f"cannot read recording {path}: {err.strerror or err}") from None


def _record(raw: bytes, where: str, number: int, *, ends_file: bool) -> Record:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise RecordingError(f"{where}: the line is not UTF-8 text") from None
    if not text.strip():
        raise RecordingError(f"{where}: the line is empty: every line of a recording is a record")
    try:
        data = json.loads(text, object_pairs_hook=_unique_keys, parse_constant=_no_constant)
    except (ValueError, RecursionError) as err:
        if ends_file:
            raise RecordingError(f"{where}: the recording ends inside this record (truncated)") from None
        reason = err.msg if isinstance(err, json.JSONDecodeError) else str(err)
        raise RecordingError(f"{where}: the line is not JSON ({reason})") from None
    if not isinstance(data, dict):
        raise RecordingError(f"{where}: the line is not a JSON object, so not a record")
    schema = data.get("schema")
    if schema != SCHEMA:
        if isinstance(schema, str) and schema.startswith("sclint-trace/"):
            raise RecordingError(f"{where}: the record is {schema}; this sclint reads {SCHEMA}")
        raise RecordingError(f"{where}: the line is not a {SCHEMA} record (its schema is {json.dumps(schema)})")
    return _validated(data, where, number)


def _unique_keys(pairs: list[tuple[str, object]]) -> dict[str, object]:
    data: dict[str, object] = {}
    for key, value in pairs:
        if key in data:
            raise ValueError(f"the field {json.dumps(key)} appears twice")
        data[key] = value
    return data


def _no_constant(name: str) -> object:
    raise ValueError(f"{name} is not a JSON number")


def _validated(data: dict, where: str, number: int) -> Record:
    unknown = sorted(data.keys() - _COMMON_FIELDS - _OPTIONAL_FIELDS)
    if unknown:
        raise RecordingError(f"{where}: the record has a field {SCHEMA} does not have: {', '.join(unknown)}")
    missing = sorted(_COMMON_FIELDS - data.keys())
    if missing:
        raise RecordingError(f"{where}: the record lacks the field {', '.join(missing)}")
    machine = _name(data["machine"], "machine", where)
    instance = _integer(data["instance"], "instance", where, least=1)
    seq = _integer(data["seq"], "seq", where, least=0)
    time_ns = _integer(data["time_ns"], "time_ns", where, least=0)
    kind = _choice(data["kind"], "kind", KINDS, where)
    queue = _choice(data["queue"], "queue", QUEUES, where)
    if kind == "queued" and queue != "recorded":
        raise RecordingError(f'{where}: a "queued" record comes only from a recorder that sees the queue ("recorded")')
    exception = data.get("exception", False)
    if "exception" in data and (exception is not True or kind == "start"):
        raise RecordingError(f"{where}: the field exception is true on a step that threw, and absent otherwise")
    event = None
    if kind in _EVENT_KINDS:
        if "event" not in data:
            raise RecordingError(f'{where}: the "{kind}" record lacks the field event')
        event = _name(data["event"], "event", where)
    elif "event" in data:
        raise RecordingError(f'{where}: a "{kind}" record has no event')
    result = None
    if kind in _EVENT_KINDS and queue == "recorded" and not exception:
        if "result" not in data:
            raise RecordingError(f"{where}: the record lacks the field result (its queue is recorded)")
        result = _choice(data["result"], "result", RESULTS, where)
    elif "result" in data:
        raise RecordingError(f"{where}: the record has a result only for an event the recorder saw to its end")
    states = _states(data["states"], where)
    return Record(number, machine, instance, seq, time_ns, kind, queue, states, event, result, exception)


def _name(value: object, field: str, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise RecordingError(f"{where}: the field {field} is {json.dumps(value)}, not a name")
    return value


def _integer(value: object, field: str, where: str, *, least: int) -> int:
    if type(value) is not int or value < least:
        raise RecordingError(f"{where}: the field {field} is {json.dumps(value)}, not a whole number from {least}")
    return value


def _choice(value: object, field: str, choices: tuple[str, ...], where: str) -> str:
    if not isinstance(value, str) or value not in choices:
        raise RecordingError(f"{where}: the field {field} is {json.dumps(value)}, not one of {', '.join(choices)}")
    return value


def _states(value: object, where: str) -> tuple[tuple[str, ...], ...]:
    if not isinstance(value, list):
        raise RecordingError(f"{where}: the field states is not a list of state paths")
    paths = []
    for path in value:
        if not isinstance(path, list) or not path or not all(isinstance(s, str) and s for s in path):
            raise RecordingError(f"{where}: the field states holds {json.dumps(path)}, not a path of state names")
        paths.append(tuple(path))
    return tuple(paths)


def _check_follows(record: Record, last: Record | None, where: str) -> None:
    """A machine instance's records number 0 ("start"), 1, 2...; a "start" begins a new run
    (recordings appended to one file).  A gap is records lost, which no check may skip."""
    if record.kind == "start":
        if record.seq != 0:
            raise RecordingError(f'{where}: a "start" record is number 0, this one is {record.seq}')
        return
    if last is None:
        raise RecordingError(
            f'{where}: the first record of instance {record.instance} of {record.machine} is not its "start"'
            f" but number {record.seq}: the recording lacks its beginning"
        )
    if record.machine != last.machine or record.queue != last.queue:
        raise RecordingError(
            f"{where}: instance {record.instance} was {last.machine} (queue {last.queue}) at line {last.line},"
            f" this record says {record.machine} (queue {record.queue})"
        )
    if record.seq != last.seq + 1:
        lost = record.seq - last.seq - 1
        detail = f"{lost} record{'s are' if lost != 1 else ' is'} missing" if lost > 0 else "out of order"
        raise RecordingError(
            f"{where}: record {record.seq} of {record.machine} (instance {record.instance}) follows record"
            f" {last.seq} at line {last.line}: {detail}"
        )
