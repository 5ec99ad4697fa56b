"""Shards for CI matrices: ``sclint facts --shard K/N`` writes a K-th of a run as data;
``--facts FILE...`` reads the N files back as the model of the whole run.

Where one machine is not enough, the CI system's matrix is the distributed engine: its
job K analyses a deterministic K-th of the translation units (with the facts cache, as
any run), and a last job merges the files and reports exactly what one run would.

Sharing out.  Every shard plans the same TUs and has the pre-filter judge all of them (a
scan of ``#include`` lines), so that all shards share them out alike whatever their caches
hold: the TUs the pre-filter parses are taken largest source first (then by path) and each
given to the shard with the fewest bytes so far; the TUs it skips, which cost next to
nothing, are shared out the same way, apart.

Paths.  Paths below the current folder are stored relative to it (below the cache's
stand-in root) and read back below the reader's: the jobs may check the project out at
different places, but each must run from the same folder of the checkout (its top).  Files
outside it (the system's headers) are named as they are: the jobs need one image.

The pre-filter's second look.  A TU the pre-filter skips is parsed all the same when it
names a class of another TU's machines (``Screening.also_to_parse``).  A shard knows only
its own TUs' classes: it parses the skipped TUs of its share that name one of those, and
keeps, for the others, the files the pre-filter would read again.  The merge reads those
with the classes of every shard and parses, here, any TU that one run would have parsed.

The file is JSON (``sclint-shard/1``), its facts in factsdata's codec, read back as a
stranger's data: never unpickled, checked whole; a file that is not whole, that another
sclint wrote, or that does not fit with the others is one sentence and exit 2, never a
partial result.
"""

from __future__ import annotations

import hashlib
import heapq
import os
from collections.abc import Callable
from dataclasses import dataclass
from stat import S_ISREG

from sclint import __version__
from sclint.analyzer import AnalysisError, Request, display_path, factsdata, plan
from sclint.analyzer.cache import ROOT_MARK, analyzer_digest, relocate, relocate_text
from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.facts import TUFacts
from sclint.analyzer.factsdata import FactsDataError
from sclint.analyzer.run import Analysis
from sclint.model import Failure

SCHEMA = "sclint-shard/1"
#: A file larger than this is not sclint's (a share of 10,000 TUs' facts is far smaller).
MAX_FILE_BYTES = 1024**3
#: More shards than any CI matrix runs (GitHub's allows 256 jobs, GitLab's parallel: 200).
MAX_SHARDS = 1000


class ShardError(AnalysisError):
    """Shard files that do not make one whole run: what is wrong, in one sentence."""


@dataclass
class SkippedUnit:
    """A TU the pre-filter skipped: how to parse it, and the files it would read again."""

    directory: str
    args: list[str]
    project_files: list[str]


@dataclass
class Unit:
    """One TU of a shard: its facts, its failure, or the pre-filter's skip."""

    index: int  # in the plan: the merge adds the facts in plan order, as one run does
    file: str
    facts: TUFacts | None = None
    failure: Failure | None = None
    skipped: SkippedUnit | None = None
    from_cache: bool = False
    #: Parsed though the pre-filter found no Boost.Statechart in it: why (``check -v``).
    doubt: str | None = None


@dataclass
class Shard:
    """What ``sclint facts --shard K/N`` writes: one share of the plan's facts."""

    sclint: str  # the sclint that wrote it: another one's facts are other facts
    shard: list[int]  # [K, N]
    planned: int  # TUs in the whole run's plan
    plan: str  # a hash of the plan's files and flags: every shard must have planned the same
    units: list[Unit]


_encode, _decode = factsdata.codec(Shard)


def identity() -> str:
    return f"{__version__} {analyzer_digest()[:12]}"


def source_size(path: str) -> int:
    try:
        return os.stat(path).st_size
    except OSError:
        return 0  # its shard reports it as a failure


def share_out(commands: list[CompileCommand], parsed: set[int], count: int) -> list[list[int]]:
    """The plan numbers of each of ``count`` shards: the ``parsed`` TUs balanced by the
    size of their sources, and the others apart (the same on every machine of one checkout:
    sizes, and paths relative to the current folder)."""
    root = os.getcwd()
    shares: list[list[int]] = [[] for _ in range(count)]
    numbers = range(len(commands))
    for group in ([n for n in numbers if n in parsed], [n for n in numbers if n not in parsed]):
        sizes = {n: source_size(commands[n].file) + 1 for n in group}  # + 1: empty files are shared out too
        lightest = [(0, k) for k in range(count)]  # (bytes so far, shard): a heap
        for number in sorted(group, key=lambda n: (-sizes[n], display_path(commands[n].file, root), n)):
            load, k = heapq.heappop(lightest)
            shares[k].append(number)
            heapq.heappush(lightest, (load + sizes[number], k))
    return [sorted(share) for share in shares]


def plan_digest(commands: list[CompileCommand], root: str) -> str:
    digest = hashlib.sha256()
    for command in commands:
        words = (command.file, command.directory, *command.args)
        text = "\0".join(relocate_text(word, root, ROOT_MARK) for word in words) + "\0\0"
        digest.update(text.encode("utf-8", "surrogateescape"))
    return digest.hexdigest()


def analyse_shard(
    request: Request, shard: tuple[int, int], progress: Callable[[int, int], None] | None = None
) -> tuple[Analysis, list[int]]:
    """The analysis of shard K of N of the plan, and the plan numbers it analysed."""
    from sclint.analyzer.prefilter import Screening

    number, count = shard
    commands = plan(request)
    parsed, prefilter = set(range(len(commands))), None
    if request.prefilter and count > 1:
        screening = Screening(commands, list(range(len(commands))))
        parsed, prefilter = set(screening.to_parse), screening.prefilter
    owned = share_out(commands, parsed, count)[number - 1]
    analysis = Analysis(request, commands, progress)
    analysis.run(owned, prefilter)
    return analysis, owned


def shard_document(analysis: Analysis, owned: list[int], shard: tuple[int, int]) -> bytes:
    """What a shard found, as the JSON of ``sclint-shard/1``."""
    root = os.getcwd()
    screening = analysis.screening
    skipped: set[int] = set(screening.skipped) if screening else set()
    doubts: dict[int, str] = screening.doubts if screening else {}
    from_cache = set(analysis.from_cache)
    units = []
    for number in owned:
        command, result = analysis.commands[number], analysis.results[number]
        unit = Unit(number, command.file, from_cache=number in from_cache, doubt=doubts.get(number))
        if screening and number in skipped:
            args = [relocate_text(arg, root, ROOT_MARK) for arg in command.args]
            unit.skipped = SkippedUnit(command.directory, args, screening.project_files(number))
        elif isinstance(result, Failure):
            unit.failure = result
        else:
            unit.facts = result
        units.append(unit)
    data = Shard(identity(), list(shard), len(analysis.commands), plan_digest(analysis.commands, root), units)
    return factsdata.dumps({"schema": SCHEMA, **_encode(relocate(data, root, ROOT_MARK))})


def shard_summary(analysis: Analysis, owned: list[int], shard: tuple[int, int]) -> str:
    """What ``sclint facts`` says of its shard: how many of the plan's units it owned and
    how each was had (parsed, from the cache, skipped by the pre-filter, no facts)."""
    failed = sum(isinstance(analysis.results[n], Failure) for n in owned)
    skipped = len(analysis.screening.skipped) if analysis.screening else 0
    cached = len(analysis.from_cache)
    return (
        f"shard {shard[0]}/{shard[1]}: {len(owned)} of {len(analysis.commands)} translation units: "
        f"{len(owned) - cached - skipped - failed} parsed, {cached} from the cache, {skipped} skipped by the "
        f"pre-filter, {failed} gave no facts"
    )


def read_shard(path: str) -> Shard:
    """A shard file, checked whole and moved below the current folder; ShardError else."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)  # a FIFO must not block
        with open(fd, "rb") as file:
            if not S_ISREG(os.fstat(fd).st_mode):
                raise ShardError(f"{path}: not a regular file, so not one that 'sclint facts' wrote")
            text = file.read(MAX_FILE_BYTES + 1)
    except OSError as err:
        raise ShardError(f"cannot read {path}: {err.strerror or err}") from None
    try:
        if len(text) > MAX_FILE_BYTES:
            raise FactsDataError(f"more than the {MAX_FILE_BYTES:,} bytes such a file can be")
        data = factsdata.loads(text)
        if type(data) is not dict or data.get("schema") != SCHEMA:
            found = data.get("schema") if type(data) is dict else None
            raise FactsDataError(f"not {SCHEMA} data ({repr(found)[:80] if isinstance(found, str) else 'no schema'})")
        if data.get("sclint") != identity():
            shown = repr(data.get("sclint"))[:80]
            raise ShardError(
                f"{path} was written by another sclint ({shown}, this is {identity()!r}): "
                "run the shards and the merge with one sclint"
            )
        shard = _decode({key: value for key, value in data.items() if key != "schema"})
        checked(shard)
    except FactsDataError as err:
        raise ShardError(f"{path} is not a whole file of 'sclint facts' ({err}); write it again") from None
    root = os.getcwd()
    for unit in shard.units:
        if unit.skipped:
            unit.skipped.args = [relocate_text(arg, ROOT_MARK, root) for arg in unit.skipped.args]
    return relocate(shard, ROOT_MARK, root)


def checked(shard: Shard) -> None:
    """What the codec does not check: the shard's number, the units' paths and indices."""
    if len(shard.shard) != 2 or not 1 <= shard.shard[0] <= shard.shard[1]:
        raise FactsDataError("shard: not [K, N] with 1 <= K <= N")
    if shard.planned < 0:
        raise FactsDataError("planned: a negative number of translation units")
    for position, unit in enumerate(shard.units):
        try:
            if not 0 <= unit.index < shard.planned:
                raise FactsDataError(f"index {unit.index} is not one of the {shard.planned} planned", "index")
            paths: list[tuple[str, Callable[[object], object], object]] = [("file", factsdata.decode_path, unit.file)]
            if unit.skipped:
                paths += [
                    ("skipped.directory", factsdata.decode_path, unit.skipped.directory),
                    ("skipped.project_files", factsdata.decode_paths, unit.skipped.project_files),
                ]
            for where, decode, value in paths:
                try:
                    decode(value)
                except FactsDataError as err:
                    raise err.inside(where) from None
            if sum(part is not None for part in (unit.facts, unit.failure, unit.skipped)) != 1:
                raise FactsDataError("not exactly one of facts, failure and skipped")
            if unit.facts and unit.facts.file != unit.file:
                raise FactsDataError(f"facts of {unit.facts.file[:200]}, not of {unit.file[:200]}", "facts")
        except FactsDataError as err:
            raise err.inside(f"units[{position}]") from None


def merged_analysis(request: Request, progress: Callable[[int, int], None] | None = None) -> Analysis:
    """The analysis of a whole run, read back from the shard files ``request.facts``:
    all N of one plan, each once; the TUs the shards skipped that name a class of another
    shard's machines parsed here, as one run would have parsed them."""
    from sclint.analyzer.prefilter import Screening

    shards = [(path, read_shard(path)) for path in request.facts]
    first_path, first = shards[0]
    count = first.shard[1]
    given: dict[int, str] = {}
    for path, shard in shards:
        number, of = shard.shard
        if of != count:
            raise ShardError(f"{path} is shard {number}/{of}, {first_path} one of {count}: give one matrix's files")
        if (shard.planned, shard.plan) != (first.planned, first.plan):
            raise ShardError(
                f"{path} and {first_path} were written for different translation units "
                "(another commit, compile database or flags): write every shard from one checkout"
            )
        if number in given:
            raise ShardError(f"shard {number}/{count} is given twice: {given[number]} and {path}")
        given[number] = path
    missing = [f"{k}/{count}" for k in range(1, count + 1) if k not in given]
    if missing:
        which = "shards " + ", ".join(missing) + " are" if len(missing) > 1 else f"shard {missing[0]} is"
        raise ShardError(f"{which} missing: the facts of all {count} shards are needed for a whole result")
    units: dict[int, tuple[str, Unit]] = {}
    for path, shard in shards:
        for unit in shard.units:
            if unit.index in units:
                other = units[unit.index][0]
                raise ShardError(f"{unit.file} is in both {other} and {path}: were they written by one sclint?")
            units[unit.index] = (path, unit)
    if len(units) != first.planned:
        absent = min(set(range(first.planned)) - units.keys())
        raise ShardError(
            f"the shards hold {len(units)} of their {first.planned} translation units (the #{absent + 1} of the plan "
            "is in none): they shared them out differently, so their pre-filters did not see the same files"
        )
    ordered = [units[n][1] for n in range(first.planned)]
    commands = [
        CompileCommand(u.file, u.skipped.directory, tuple(u.skipped.args))
        if u.skipped
        else CompileCommand(u.file, os.path.dirname(u.file), ())
        for u in ordered
    ]
    analysis = Analysis(request, commands, progress)
    for number, unit in enumerate(ordered):
        result = unit.facts or unit.failure  # checked(): exactly one of them, unless the unit was skipped
        if result is not None:
            analysis.results[number] = result
        if unit.from_cache:
            analysis.from_cache.append(number)
    skipped = {n: u.skipped.project_files for n, u in enumerate(ordered) if u.skipped}
    screening = analysis.screening = Screening.restored(commands, skipped)
    screening.doubts.update((n, u.doubt) for n, u in enumerate(ordered) if u.doubt is not None)
    analysis.parse_named_and_skip(screening)
    return analysis
