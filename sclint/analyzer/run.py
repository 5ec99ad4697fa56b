"""A run: every planned translation unit's facts, from the cache, parsed in worker
processes, or skipped by the pre-filter, merged into one model."""

from __future__ import annotations

import collections
import contextlib
import os
from collections.abc import Callable
from typing import TYPE_CHECKING

from sclint.analyzer.compdb import CompileCommand
from sclint.analyzer.planning import database_of, outside_database, plan
from sclint.analyzer.request import Request
from sclint.model import Failure, Model

if TYPE_CHECKING:  # the facts' classes load with the parse: a run whose findings are reused needs none
    from sclint.analyzer.facts import HeaderUse, TUFacts
    from sclint.analyzer.pch import Precompiled, Use
    from sclint.analyzer.prefilter import Screening


def analyze(request: Request, progress: Callable[[int, int], None] | None = None) -> Model:
    """The model of every planned translation unit: from the cache where it is still
    valid, else parsed in worker processes.  ``progress(done, total)`` follows the run.
    With ``request.facts``, the model of the shard files ``sclint facts`` wrote instead
    (shards.py): what this run would have analysed, read back."""
    if request.facts:
        from sclint.analyzer.shards import merged_analysis

        return merged_analysis(request, progress).model()
    left_out: list[str] = []
    commands = plan(request, left_out)
    analysis = Analysis(request, commands, progress)
    analysis.left_out = left_out
    analysis.run(range(len(commands)))
    analysis.outside = outside_database(request, analysis.files_reached())
    if analysis.outside:
        analysis.parse_also([command for commands in analysis.outside.values() for command in commands])
    return analysis.model()


class Analysis:
    """One run's results by plan number: from the cache, parsed, or skipped by the
    pre-filter.  ``run`` analyses some of the plan's TUs (all of them, or a shard's)."""

    def __init__(self, request: Request, commands: list[CompileCommand], progress=None):
        from sclint.analyzer.cache import FactsCache

        self.request, self.commands, self.progress = request, commands, progress
        self.cache = FactsCache(request.cache_dir, root=request.root) if request.cache_dir is not None else None
        self.results: dict[int, TUFacts | Failure] = {}
        self.from_cache: list[int] = []
        self.screening: Screening | None = None
        #: Named headers no TU of the database reached, each with the TUs that analysed it.
        self.outside: dict[str, list[CompileCommand]] = {}
        self.left_out: list[str] = []  # sources of folders named that git ignores (plan's ``left_out``)
        #: Which precompiled header each TU parsed is parsed with, or why none: its facts' own.
        self.headers: dict[int, HeaderUse] = {}

    def run(self, numbers, prefilter=None) -> None:
        """Analyse the TUs ``numbers``; ``prefilter``: one that has read their files already."""
        from sclint.analyzer.prefilter import Screening

        commands, unsaved = self.commands, self.request.unsaved
        todo = self.take_from_cache(numbers)
        if self.request.kept:
            self.keep_open(numbers)
        self.report_progress()
        # an unsaved TU is always parsed; the pre-filter reads the editor's text of the headers
        screened = [n for n in todo if commands[n].file not in unsaved]
        self.screening = Screening(commands, screened, prefilter, unsaved) if self.request.prefilter else None
        always = [n for n in todo if commands[n].file in unsaved]
        self.parse(always + self.screening.to_parse if self.screening else todo)
        if self.screening:
            self.parse_named_and_skip(self.screening)
        if self.cache:
            self.cache.evict()

    def take_from_cache(self, numbers) -> list[int]:
        """The TUs of ``numbers`` whose cached facts are still valid get them; the others,
        returned, are to be parsed."""
        commands, cache, unsaved = self.commands, self.cache, self.request.unsaved
        for number in numbers:
            cached = cache.get(commands[number]) if cache and commands[number].file not in unsaved else None
            if cached is not None and not self.reads_unsaved(cached):
                self.results[number] = cached
                self.from_cache.append(number)
        return [n for n in numbers if n not in self.results]

    def parse_also(self, commands: list[CompileCommand]) -> None:
        """Analyse more TUs after the run (``outside_database``): from the cache or parsed,
        never skipped (they were named)."""
        first = len(self.commands)
        self.commands = [*self.commands, *commands]
        self.parse(self.take_from_cache(range(first, len(self.commands))))

    def files_reached(self) -> set[str]:
        """Every file a TU of the run includes or is, and those the pre-filter read."""
        reached = set(self.screening.prefilter.files_read()) if self.screening else set()
        for result in self.results.values():
            if not isinstance(result, Failure):
                reached.update((result.file, *result.includes))
        return reached

    def keep_open(self, numbers) -> None:
        """The editor's kept units: those of files it closed go, and those of open files
        whose facts came from the cache are parsed after the diagnostics, so that an edit
        reparses them."""
        kept, commands = self.request.kept, self.commands
        assert kept is not None  # run() calls this for the editor's analyses only
        open_files = {os.path.abspath(path) for path in self.request.paths}
        kept.keep({commands[n].file for n in numbers} & open_files)
        for number in self.from_cache:
            if commands[number].file in open_files:
                kept.warm(commands[number], self.request.unsaved)

    def parse_named_and_skip(self, screening: Screening) -> None:
        """After the pre-filter's TUs: those that name a class of the results (they may post
        its event), then the others are skipped, with no facts."""
        from sclint.analyzer.facts import TUFacts

        self.parse(screening.also_to_parse(self.results.values()))
        for number in screening.skipped:
            self.results[number] = TUFacts(self.commands[number].file)
        self.report_progress()

    def reads_unsaved(self, facts: TUFacts) -> bool:
        """Whether the TU is, or includes, a file of ``request.unsaved``."""
        unsaved = self.request.unsaved
        return facts.file in unsaved or not unsaved.keys().isdisjoint(facts.includes)

    def report_progress(self) -> None:
        if self.progress:
            self.progress(len(self.results), len(self.commands))

    def parse(self, numbers: list[int]) -> None:
        if numbers:
            # Load the bindings and libclang.so here, once: every worker is forked from this
            # process and inherits them, instead of each paying the import.
            import sclint.analyzer.extract  # noqa: F401
        # The editor's open files whose units are kept are reparsed by them; the others
        # are parsed as any TU, and their units parsed after the diagnostics (kept.py).
        kept, open_files = self.request.kept, {os.path.abspath(path) for path in self.request.paths}
        in_editor = [n for n in numbers if kept and kept.holds(self.commands[n])]
        for number in in_editor:
            assert kept is not None  # in_editor is empty without it
            kept.submit(self.commands[number], self.request.unsaved)
        others = [n for n in numbers if n not in in_editor]
        with contextlib.ExitStack() as folder:
            headers = self.precompiled(others, folder) if self.request.precompile and others else {}
            self.parse_with(others, headers)
        for number in in_editor:
            assert kept is not None  # in_editor is empty without it
            self.took(number, kept.result(self.commands[number], self.request.tu_timeout))
        for number in others:
            if kept and self.commands[number].file in open_files:
                kept.warm(self.commands[number], self.request.unsaved)

    def parse_with(self, numbers: list[int], headers: dict[str, Use]) -> None:
        """Parse the TUs ``numbers``, each with its precompiled header of ``headers``."""
        from sclint.analyzer.facts import HeaderUse, TUFacts
        from sclint.analyzer.runner import default_jobs, run_parallel
        from sclint.analyzer.unit import Parsed, analyze_one

        commands, unsaved = self.commands, self.request.unsaved
        by_command = {id(commands[n]): n for n in numbers}

        def analyse(command: CompileCommand) -> Parsed:  # in a worker
            rejected: list[str] = []
            header = headers.get(command.file)
            result = analyze_one(command, unsaved=unsaved or None, header=header, rejected=rejected.append)
            return Parsed(result, rejected[0] if rejected else None)

        jobs = self.request.jobs or default_jobs()
        to_parse = [commands[n] for n in numbers]
        while_waiting = self.while_waiting(to_parse)
        for command, parsed in run_parallel(to_parse, analyse, jobs, self.request.tu_timeout, while_waiting):
            number = by_command[id(command)]
            result = parsed.result if isinstance(parsed, Parsed) else parsed  # a Failure of the worker itself
            if isinstance(parsed, Parsed) and parsed.rejected:
                self.headers[number] = HeaderUse(f"parsed without its precompiled header: {parsed.rejected}")
            if isinstance(result, TUFacts) and number in self.headers:
                result.precompiled = self.headers[number]
            self.took(number, result)

    def while_waiting(self, tasks: list) -> Callable[[], object] | None:
        """``request.while_parsing``, taken by the first workers that have ``tasks`` (a run
        whose headers all come from the cache, or that builds none, has it called by its
        parses), so that it is called once, while the first workers run."""
        if not tasks:
            return None
        call, self.request.while_parsing = self.request.while_parsing, None
        return call

    def took(self, number: int, result: TUFacts | Failure) -> None:
        self.results[number] = result
        if self.cache and not isinstance(result, Failure) and not self.reads_unsaved(result):
            self.cache.put(self.commands[number], result)
        self.report_progress()

    def precompiled(self, numbers: list[int], folder: contextlib.ExitStack) -> dict[str, Use]:
        """The precompiled headers of the TUs ``numbers`` by TU, from the cache or built in
        workers now (pch.py) in a folder of the run's own that ``folder`` removes; what each
        TU is given, or why nothing, goes to ``headers``."""
        from sclint.analyzer import pch
        from sclint.analyzer.facts import HeaderUse
        from sclint.analyzer.prefilter import Prefilter
        from sclint.analyzer.runner import default_jobs, run_parallel

        commands, unsaved, cache = self.commands, self.request.unsaved, self.cache
        prefilter = self.screening.prefilter if self.screening else Prefilter(unsaved=unsaved)
        secret = pch.user_key() if cache is not None else None
        kept = pch.HeaderCache(cache, secret) if cache is not None and secret else None
        run_folder = folder.enter_context(pch.run_folder())
        # A header for one TU alone pays when the cache keeps it for its next parse (or for
        # another file's that begins alike), and holds a machine header (pch.plan_headers);
        # not in the editor, whose first open would pay the build for TUs it then takes
        # from the cache (and reparses the open files with their kept units' own preambles).
        alone = kept is not None and self.request.kept is None
        plan = pch.plan_headers(commands, numbers, prefilter, run_folder, unsaved, alone, self.sharers())
        ready: dict[str, Precompiled] = {}
        unusable: dict[str, str] = {}
        to_build = []
        for key, header in plan.headers.items():
            hit = kept.get(header, kept.folder.still_valid) if kept else None
            if hit:
                ready[key] = hit
            else:
                to_build.append(header)
        jobs = self.request.jobs or default_jobs()
        if self.request.kept is not None:
            # In the editor, a header is built on the way to the diagnostics only for more
            # TUs than parse at once: for fewer, its build (about one parse) would come
            # before parses that run side by side anyway (bench/RESULTS.md).
            users = collections.Counter(plan.uses.values())
            for header in to_build:
                if users[header.key] <= jobs:
                    unusable[header.key] = f"the editor builds none for {users[header.key]} TUs, parsed at once"
            to_build = [header for header in to_build if header.key not in unusable]
        while_waiting = self.while_waiting(to_build)
        for header, built in run_parallel(to_build, pch.build, jobs, self.request.tu_timeout, while_waiting):
            if isinstance(built, Failure):
                unusable[header.key] = built.message
                continue
            ready[header.key] = built
            if kept:
                kept.put(header, built, kept.folder.stamp)
        uses = {}
        for number, key in plan.uses.items():
            header, built = plan.headers[key], ready.get(key)
            if built and unsaved.keys().isdisjoint(built.includes):
                uses[commands[number].file] = pch.Use(built, plan.texts[number])
                self.headers[number] = HeaderUse(f"parsed with the precompiled header of {header.label}")
            else:
                why = unusable.get(key, "the editor holds unsaved text of a file it would hold")
                self.headers[number] = HeaderUse(f"no precompiled header of {header.label}: {why}")
        self.headers.update(plan.none)
        return uses

    def sharers(self) -> list[int]:
        """The TUs of the plan whose preambles decide which runs of directives TUs share
        (pch.plan_headers): all but those that cannot begin with Boost.Statechart's headers
        (the pre-filter skips them; their cached facts include none), whose files need
        not be read."""
        from sclint.analyzer.unit import STATECHART_FOLDER

        skipped = set(self.screening.skipped) if self.screening else set()

        def may_begin_with_boost(number: int) -> bool:
            result = self.results.get(number)
            if result is None:
                return number not in skipped
            return not isinstance(result, Failure) and any(STATECHART_FOLDER in path for path in result.includes)

        return [number for number in range(len(self.commands)) if may_begin_with_boost(number)]

    def model(self) -> Model:
        # here, not at the top: planning a run, and a run whose findings are reused, need none of them
        from sclint.analyzer.factsdata import files_named
        from sclint.analyzer.merge import Merger

        merger = Merger()
        failures = []
        for number in range(len(self.commands)):  # in plan order, so that the model is deterministic
            result = self.results[number]
            if isinstance(result, Failure):
                failures.append(result)
            else:
                merger.add(result)
        model = merger.build(failures)
        model.from_cache = sorted(merger.display(self.commands[n].file) for n in self.from_cache)
        if self.request.precompile:  # as the facts say, wherever they came from
            model.precompiled = sorted(
                (merger.display(result.file), said_of(result.precompiled, merger.display))
                for result in self.results.values()
                if not isinstance(result, Failure) and result.precompiled
            )
        if self.screening:
            shown = [merger.display(command.file) for command in self.commands]
            model.skipped = sorted(shown[n] for n in self.screening.skipped)
            model.in_doubt = sorted((shown[n], why) for n, why in self.screening.doubts.items())
        # every file the run read, for the findings memo's stamps
        inputs = self.files_reached()
        for result in self.results.values():
            if not isinstance(result, Failure):
                inputs.update(files_named(result))
        model.inputs = sorted(inputs - {""})
        model.left_out = sorted(merger.display(file) for file in self.left_out)
        model.project_includes = {
            merger.display(result.file): project_headers(result.includes, merger.display)
            for result in self.results.values()
            if not isinstance(result, Failure) and result.includes
        }
        database = database_of(self.request)
        model.database = merger.display(str(database)) if database else None
        model.outside_database = [
            (merger.display(header), [merger.display(c.file) for c in commands])
            for header, commands in self.outside.items()
        ]
        return model


def said_of(use: HeaderUse, display: Callable[[str], str]) -> str:
    """What ``-v`` says of a TU's precompiled header."""
    if not use.ended_by:
        return use.said
    at = use.ended_at
    where = f"they end at {display(at.file)}{f':{at.line}' if at.line else ''}: " if at else ""
    return f"{use.said} ({where}{use.ended_by})"


def project_headers(includes: list[str], display: Callable[[str], str]) -> list[str]:
    """The headers of ``includes`` below the working directory, Boost's own aside."""
    from sclint.analyzer.statechart import is_boost_header

    shown = (display(path) for path in includes if not is_boost_header(path))
    return sorted(path for path in shown if not os.path.isabs(path) and not path.startswith(".."))
