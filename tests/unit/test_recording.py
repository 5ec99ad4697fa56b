"""sclint.recording reads sclint-trace/1 strictly: whole records become plain data, and
anything else is one RecordingError naming the file and the line."""

from __future__ import annotations

import json
import re

import pytest

from sclint import UserError
from sclint.recording import INCLUDE_FOLDER, MAX_LINE_BYTES, Record, RecordingError, read_records


def record(seq: int, kind: str = "event", instance: int = 1, **fields) -> dict:
    base = {
        "schema": "sclint-trace/1",
        "machine": "ns::Machine",
        "instance": instance,
        "seq": seq,
        "time_ns": 1_700_000_000_000_000_000 + seq,
        "kind": kind,
        "queue": "folded",
        "states": [["ns::Outer", "ns::Outer::Inner"]],
    }
    if kind in ("event", "queued"):
        base["event"] = "ns::EvGo"
    return {**base, **fields}


def line(data: dict) -> str:
    return json.dumps(data, separators=(",", ":")) + "\n"


def write(tmp_path, *lines: str | bytes):
    path = tmp_path / "run.sctrace"
    path.write_bytes(b"".join(part.encode() if isinstance(part, str) else part for part in lines))
    return path


def error_of(path) -> str:
    with pytest.raises(RecordingError) as caught:
        list(read_records(path))
    return str(caught.value)


def test_whole_records_become_plain_data(tmp_path):
    path = write(
        tmp_path,
        line(record(0, "start", queue="recorded", states=[])),
        line(record(1, "initiate", queue="recorded")),
        line(record(2, queue="recorded", result="deferred")),
        line(record(3, "queued", queue="recorded", result="consumed", states=[["A"], ["B", "B::C"]])),
        line(record(4, queue="recorded", exception=True, states=[])),
        line(record(5, "terminate", queue="recorded", states=[])),
    )
    records = list(read_records(path))
    assert records[0] == Record(1, "ns::Machine", 1, 0, 1_700_000_000_000_000_000, "start", "recorded", ())
    assert [(r.line, r.kind, r.event, r.result, r.exception) for r in records] == [
        (1, "start", None, None, False),
        (2, "initiate", None, None, False),
        (3, "event", "ns::EvGo", "deferred", False),
        (4, "queued", "ns::EvGo", "consumed", False),
        (5, "event", "ns::EvGo", None, True),
        (6, "terminate", None, None, False),
    ]
    assert records[3].states == (("A",), ("B", "B::C"))


def test_instances_interleave_and_a_start_begins_a_new_run(tmp_path):
    path = write(
        tmp_path,
        line(record(0, "start", instance=1)),
        line(record(0, "start", instance=2, machine="ns::Other")),
        line(record(1, instance=2, machine="ns::Other")),
        line(record(1, instance=1)),
        line(record(0, "start", instance=1)),  # a second run appended to the file
        line(record(1, "initiate", instance=1)),
    )
    assert [(r.instance, r.seq) for r in read_records(path)] == [(1, 0), (2, 0), (2, 1), (1, 1), (1, 0), (1, 1)]


def test_a_last_line_without_its_newline_is_read_when_whole(tmp_path):
    path = write(tmp_path, line(record(0, "start")), line(record(1)).rstrip("\n"))
    assert [r.seq for r in read_records(path)] == [0, 1]


def test_an_empty_file_has_no_records(tmp_path):
    assert list(read_records(write(tmp_path))) == []


def test_the_records_before_an_error_are_read(tmp_path):
    path = write(tmp_path, line(record(0, "start")), "garbage\n")
    records = read_records(path)
    assert next(records).seq == 0
    with pytest.raises(RecordingError, match=r"run\.sctrace:2: the line is not JSON"):
        next(records)


def test_a_recording_error_is_a_user_error_naming_a_missing_file(tmp_path):
    with pytest.raises(UserError, match=r"cannot read recording .*absent\.sctrace: No such file"):
        list(read_records(tmp_path / "absent.sctrace"))


start = line(record(0, "start"))


@pytest.mark.parametrize(
    "lines, message",
    [
        ([start, line(record(1))[:-20]], r":2: the recording ends inside this record \(truncated\)"),
        ([start, "{not json\n"], r":2: the line is not JSON \(Expecting property name"),
        ([start, "\n"], r":2: the line is empty"),
        ([start, b'{"schema": "\xff"}\n'], r":2: the line is not UTF-8 text"),
        ([start, "[1, 2]\n"], r":2: the line is not a JSON object"),
        (
            [line({**record(0, "start"), "schema": "sclint-trace/2"})],
            r":1: the record is sclint-trace/2; this sclint reads sclint-trace/1",
        ),
        (
            [line({**record(0, "start"), "schema": "sclint-model/3"})],
            r':1: the line is not a sclint-trace/1 record \(its schema is "sclint-model/3"\)',
        ),
        (['{"machine": "M"}\n'], r":1: the line is not a sclint-trace/1 record \(its schema is null\)"),
        (
            [start, line(record(1)).replace('"seq":1', '"seq":1,"seq":1')],
            r':2: the line is not JSON \(the field "seq" appears twice\)',
        ),
        (
            [start, line(record(1)).replace('"time_ns":1700000000000000001', '"time_ns":NaN')],
            r":2: the line is not JSON \(NaN is not a JSON number\)",
        ),
        (
            [start, line({**record(1), "reaction": "transition"})],
            r":2: the record has a field sclint-trace/1 does not have: reaction",
        ),
        (
            [start, line({k: v for k, v in record(1).items() if k != "states"})],
            r":2: the record lacks the field states",
        ),
        ([start, line(record(1, machine=""))], r':2: the field machine is "", not a name'),
        ([start, line(record(1, instance=0))], r":2: the field instance is 0, not a whole number from 1"),
        ([start, line(record(1, instance=True))], r":2: the field instance is true, not a whole number from 1"),
        ([start, line(record(1, time_ns=1.5))], r":2: the field time_ns is 1.5, not a whole number from 0"),
        (
            [start, line(record(1, kind="exit"))],
            r':2: the field kind is "exit", not one of start, initiate, event, queued, terminate',
        ),
        ([start, line(record(1, queue="lost"))], r':2: the field queue is "lost", not one of folded, recorded'),
        ([start, line(record(1, "queued"))], r':2: a "queued" record comes only from a recorder that sees the queue'),
        (
            [start, line(record(1, exception=False))],
            r":2: the field exception is true on a step that threw, and absent otherwise",
        ),
        ([line(record(0, "start", exception=True))], r":1: the field exception is true on a step that threw"),
        (
            [start, line({k: v for k, v in record(1).items() if k != "event"})],
            r':2: the "event" record lacks the field event',
        ),
        ([start, line(record(1, "initiate", event="ns::EvGo"))], r':2: a "initiate" record has no event'),
        (
            [start, line(record(1, result="consumed"))],
            r":2: the record has a result only for an event the recorder saw to its end",
        ),
        (
            [line(record(0, "start", queue="recorded")), line(record(1, queue="recorded"))],
            r":2: the record lacks the field result \(its queue is recorded\)",
        ),
        (
            [line(record(0, "start", queue="recorded")), line(record(1, queue="recorded", result="lost"))],
            r':2: the field result is "lost", not one of consumed, deferred, unconsumed',
        ),
        ([start, line(record(1, states=[[]]))], r":2: the field states holds \[\], not a path of state names"),
        (
            [start, line(record(1, states=[["A", 3]]))],
            r':2: the field states holds \["A", 3\], not a path of state names',
        ),
        ([start, line(record(1, states="A"))], r":2: the field states is not a list of state paths"),
        ([line(record(3, "start"))], r':1: a "start" record is number 0, this one is 3'),
        ([line(record(4))], r':1: the first record of instance 1 of ns::Machine is not its "start" but number 4'),
        (
            [start, line(record(1)), line(record(4))],
            r":3: record 4 of ns::Machine \(instance 1\) follows record 1 at line 2: 2 records are missing",
        ),
        (
            [start, line(record(2))],
            r":2: record 2 of ns::Machine \(instance 1\) follows record 0 at line 1: 1 record is missing",
        ),
        (
            [start, line(record(1)), line(record(1))],
            r":3: record 1 of ns::Machine \(instance 1\) follows record 1 at line 2: out of order",
        ),
        (
            [start, line(record(1, machine="ns::Other"))],
            r":2: instance 1 was ns::Machine \(queue folded\) at line 1, this record says ns::Other",
        ),
    ],
)
def test_anything_but_a_whole_record_is_one_error_naming_file_and_line(tmp_path, lines, message):
    path = write(tmp_path, *lines)
    error = error_of(path)
    assert error.startswith(f"{path}:"), error
    assert re.search(message, error), error


def test_an_oversized_line_is_refused_without_reading_it_whole(tmp_path):
    huge = line(record(1, states=[["S" * 1000]] * (MAX_LINE_BYTES // 1000)))
    path = write(tmp_path, start, huge)
    assert error_of(path) == f"{path}:2: the line is longer than {MAX_LINE_BYTES} bytes: not a record"


def test_the_header_is_in_the_package():
    assert (INCLUDE_FOLDER / "sclint" / "trace.hpp").read_text().startswith("// sclint/trace.hpp")
