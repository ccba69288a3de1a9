"""Stage runner: content-hash caching, timings, progress and console output.

A stage is a function returning a typed result, a :class:`~hypergap.records.Record` (frozen
dataclass stored as JSON-able metadata plus numpy arrays, versioned).  The runner looks the
stage up in the :class:`~hypergap.pipeline.store.StageStore` by a key hashed
from its settings and the keys of the stages it reads; on a hit it loads the stored result,
otherwise it computes and stores it.  An interrupted run therefore resumes from the last
completed stage.
"""

from __future__ import annotations

import resource
import time
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TypeVar

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from hypergap.pipeline.store import StageStore
from hypergap.progress import StageProgress, no_progress
from hypergap.records import Record, StaleRecord
from hypergap.validation import StageFailure
from hypergap.workers import map_forked_reporting

__all__ = ["Runner", "StageJob", "StageRecord", "Verbosity", "progress_display"]

R = TypeVar("R", bound=Record)


class Verbosity:
    """Console verbosity levels."""

    QUIET = 0
    NORMAL = 1
    VERBOSE = 2


@dataclass(frozen=True)
class StageRecord:
    """Timing of one stage in a run.

    Attributes
    ----------
    name : str
        Stage name.
    key : str
        Cache key (stage name and content hash).
    seconds : float
        Wall time spent in this run (loading from the cache counts) [s].
    cached : bool
        Whether the result came from the cache.
    side_by_side : bool
        Whether it was computed beside other stages in a worker process
        (:meth:`Runner.run_jobs`): its time overlaps theirs.
    """

    name: str
    key: str
    seconds: float
    cached: bool
    side_by_side: bool = False


@dataclass(frozen=True)
class StageJob:
    """One cached stage, described so that it can run beside others (:meth:`Runner.run_jobs`).

    Attributes
    ----------
    name : str
        Stage name (and step name of its messages).
    settings : object
        What its result depends on besides ``upstream`` (hashed into the cache key).
    upstream : tuple of str
        Cache keys of the stages it reads.
    compute : callable
        ``compute(progress)`` returns a ``result_type``; reports to a
        :class:`~hypergap.progress.StageProgress`.
    result_type : type
        The :class:`~hypergap.records.Record` type of its result.
    cost : float
        Relative expected CPU time (the most expensive jobs are started first) [-].
    required : bool
        Whether the run cannot go on without it: its StageFailure ends the run instead of
        being recorded (the caller of :meth:`Runner.run_jobs` decides, by this flag).
    """

    name: str
    settings: object
    upstream: tuple[str, ...]
    compute: Callable[[StageProgress], Record]
    result_type: type
    cost: float = 1.0
    required: bool = False


def _timed_job(job: StageJob, progress: StageProgress):
    """``(result or StageFailure, seconds)`` of one job (run in a worker or here)."""
    t0 = time.perf_counter()
    try:
        value = job.compute(progress)
    except StageFailure as exc:  # carried back as a value, raised in its own stage
        value = exc
    return value, time.perf_counter() - t0


@dataclass
class Runner:
    """Runs stages with caching and reports progress.

    Parameters
    ----------
    store : StageStore
        The cache.
    verbosity : int
        :class:`Verbosity` level.
    console : rich.console.Console
        Where messages go (stderr by default).
    """

    store: StageStore
    verbosity: int = Verbosity.NORMAL
    console: Console = field(default_factory=lambda: Console(stderr=True))
    records: list[StageRecord] = field(default_factory=list)
    #: When the runner was made (``time.perf_counter``): the run's wall clock starts here.
    started: float = field(default_factory=time.perf_counter)

    @property
    def elapsed(self) -> float:
        """Wall time since the runner was made [s]."""
        return time.perf_counter() - self.started

    def log(self, message: str, level: int = Verbosity.NORMAL) -> None:
        """Print a message when the verbosity is at least ``level``."""
        if self.verbosity >= level:
            self.console.print(message)

    @property
    def live(self) -> bool:
        """Whether progress is drawn live (see :func:`progress_display`)."""
        return _live(self.console, self.verbosity)

    def multi_progress(self):
        """Progress of a computation with named sub-steps: :func:`progress_display` on this
        runner's console at its verbosity."""
        return progress_display(self.console, self.verbosity)

    def stage(
        self,
        name: str,
        settings,
        upstream: tuple[str, ...],
        compute: Callable[[], R],
        result_type: type[R],
        *,
        spinner: bool = True,
    ) -> tuple[str, R]:
        """Run or load one stage; return its cache key and its typed result.

        ``compute()`` returns a :class:`~hypergap.records.Record` of ``result_type``; it is
        stored as ``to_record()`` and loaded with ``result_type.from_record``.  A stored result
        of another format version (:class:`~hypergap.records.StaleRecord`) is recomputed.
        ``spinner`` shows a live status line while the stage computes; a stage that draws its
        own progress bars passes False (one live display at a time).
        """
        key = self.store.key(name, settings, *upstream)
        t0 = time.perf_counter()
        result = self._load(name, key, result_type)
        hit = result is not None
        if not hit:
            self.log(f"[bold]{name}[/bold] ...", Verbosity.NORMAL)
            if spinner and self.live:
                with self.console.status(f"  {name}"):
                    result = compute()
            else:
                result = compute()
            self._save(name, key, result, result_type)
        self.record(name, key, time.perf_counter() - t0, hit)
        return key, result

    def _load(self, name: str, key: str, result_type: type[R]) -> R | None:
        """The stored result under ``key``, or None (none, or of an older format)."""
        stored = self.store.load(key)
        if stored is None:
            return None
        try:
            return result_type.from_record(stored.meta, stored.arrays)
        except StaleRecord:
            self.log(f"  {name}: cache of an older format, recomputing", Verbosity.VERBOSE)
            return None

    def _save(self, name: str, key: str, result, result_type: type) -> None:
        """Store a computed stage result (of the type the stage declares)."""
        if not isinstance(result, result_type):
            raise TypeError(f"stage {name!r} returned a {type(result).__name__}, not a "
                            f"{result_type.__name__}")
        self.store.save(key, *result.to_record())

    def progress_stage(
        self,
        name: str,
        settings,
        upstream: tuple[str, ...],
        compute: Callable[[StageProgress], R],
        result_type: type[R],
    ) -> tuple[str, R]:
        """:meth:`stage` whose ``compute(progress)`` reports its counts to a
        :class:`~hypergap.progress.StageProgress` (:meth:`multi_progress`: bars in a
        terminal, plain lines otherwise); nothing is drawn when the result is cached."""

        def run() -> R:
            with self.multi_progress() as progress:
                return compute(progress)

        return self.stage(name, settings, upstream, run, result_type, spinner=False)

    def run_job(self, job: StageJob) -> tuple[str, Record]:
        """:meth:`progress_stage` of one :class:`StageJob`."""
        return self.progress_stage(job.name, job.settings, job.upstream, job.compute,
                                   job.result_type)

    def run_jobs(self, jobs: list[StageJob]) -> list[Record | StageFailure]:
        """Independent stages side by side: the ones not in the cache are computed in forked
        worker processes (:func:`hypergap.workers.map_forked_reporting`, the costliest
        first), each with its own progress bar, then stored and recorded here in the order of
        ``jobs`` (with the seconds they took in their worker).

        Returns every job's result, or the :class:`~hypergap.validation.StageFailure` it
        raised (for the caller to record); any other exception propagates.
        """
        loaded: dict[str, tuple[str, Record, float]] = {}  # each stored result read once
        missing = []
        for job in jobs:
            key, t0 = self.store.key(job.name, job.settings, *job.upstream), time.perf_counter()
            result = self._load(job.name, key, job.result_type)
            if result is None:
                missing.append(job)
            else:
                loaded[job.name] = (key, result, time.perf_counter() - t0)
        computed: dict[str, Record | StageFailure] = {}

        def store(i: int, value_seconds: tuple) -> None:
            # stored as soon as it is done: an interrupted block resumes from the finished jobs
            job, (value, seconds) = missing[i], value_seconds
            if not isinstance(value, StageFailure):
                key = self.store.key(job.name, job.settings, *job.upstream)
                self._save(job.name, key, value, job.result_type)
                self.record(job.name, key, seconds, False, side_by_side=True)
            computed[job.name] = value

        if len(missing) > 1:
            self.log("[bold]" + ", ".join(j.name for j in missing) + "[/bold] (side by side) "
                     "...")
            order = sorted(range(len(missing)), key=lambda i: -missing[i].cost)
            with self.multi_progress() as progress:
                map_forked_reporting(_timed_job, missing, progress=progress, order=order,
                                     on_result=store)
        out = []
        for job in jobs:
            if job.name in computed:
                out.append(computed[job.name])
                continue
            if job.name in loaded:
                key, result, seconds = loaded[job.name]
                self.record(job.name, key, seconds, True)
                out.append(result)
                continue
            try:
                out.append(self.run_job(job)[1])
            except StageFailure as exc:
                out.append(exc)
        return out

    def record(self, name: str, key: str, seconds: float, cached: bool, *,
               side_by_side: bool = False) -> None:
        """Record a step's time and print it: ``  name: cached`` when verbose (a step taken
        from a cache), ``  name: t s`` otherwise."""
        self.records.append(StageRecord(name, key, seconds, cached, side_by_side))
        note = "cached" if cached else f"{seconds:.2f} s"
        self.log(f"  {name}: {note}", Verbosity.VERBOSE if cached else Verbosity.NORMAL)

    def cached(self, name: str, settings, upstream: tuple[str, ...],
               result_type: type[R]) -> bool:
        """Whether :meth:`stage` with these arguments would load a usable cached result."""
        return self._load(name, self.store.key(name, settings, *upstream), result_type) is not None

    def timed(self, name: str, func: Callable[[], object]):
        """Run an uncached step (cheap, or producing objects) and record its time (printed
        when verbose, as every step of a verbose run is, cached or not)."""
        t0 = time.perf_counter()
        value = func()
        seconds = time.perf_counter() - t0
        self.records.append(StageRecord(name, "", seconds, False))
        self.log(f"  {name}: {seconds:.2f} s", Verbosity.VERBOSE)
        return value


def _live(console: Console, verbosity: int) -> bool:
    """Whether progress is drawn live (rich bars, spinners): an interactive terminal, not
    quiet.  A dumb terminal (``TERM=dumb`` or ``unknown``, e.g. an editor's shell or a CI log
    on a pseudo-terminal) cannot redraw a line: rich would print one blank line per live
    display there, so it gets the plain lines of a log instead."""
    return verbosity >= Verbosity.NORMAL and console.is_interactive


@contextmanager
def progress_display(console: Console, verbosity: int = Verbosity.NORMAL):
    """Progress of a computation with named sub-steps, shown on ``console``.

    Yields a :class:`hypergap.progress.StageProgress` callback ``progress(step, done,
    total)`` (the convention of :func:`hypergap.surrogate.build.build_surrogate`).  In a
    terminal: one rich bar per step name with counts, elapsed time and ETA (removed when
    done).  Otherwise (a log file, a pipe): plain lines ``  step: done/total (t s)``, one when
    a step starts, one per quarter of it and one when it ends, no blank lines.  Quiet
    (``verbosity <= Verbosity.QUIET``): nothing.
    """
    if verbosity <= Verbosity.QUIET:
        yield no_progress
        return
    if not _live(console, verbosity):
        yield _PlainProgress(console)
        return
    columns = (TextColumn("  {task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn())
    with Progress(*columns, console=console, transient=True) as bar:
        tasks: dict[str, int] = {}

        def callback(step: str, done: int, total: int) -> None:
            if step not in tasks:
                tasks[step] = bar.add_task(step, total=max(int(total), 1))
            bar.update(tasks[step], completed=int(done), total=max(int(total), 1))

        yield callback


class _PlainProgress:
    """Progress as plain log lines (see :meth:`Runner.multi_progress`)."""

    #: Fractions of a step at which a line is printed (besides its start and end).
    MARKS = (0.25, 0.5, 0.75)

    def __init__(self, console: Console) -> None:
        self.console = console
        self.t0 = time.perf_counter()
        self.reached: dict[str, int] = {}  # step -> marks passed (0 = started only)

    def __call__(self, step: str, done: int, total: int) -> None:
        done, total = int(done), max(int(total), 1)
        frac = done / total
        passed = sum(frac >= m for m in self.MARKS) + (done >= total)
        if step in self.reached and passed <= self.reached[step]:
            return
        self.reached[step] = passed
        self.console.print(f"  {step}: {done}/{total} ({time.perf_counter() - self.t0:.1f} s)",
                           highlight=False, markup=False, soft_wrap=True)


def peak_memory_mib() -> float:
    """Peak resident set size [MiB] of this process or of its largest finished worker
    process (:mod:`hypergap.workers`), whichever is larger (Linux ``ru_maxrss`` is
    in KiB)."""
    return max(resource.getrusage(who).ru_maxrss
               for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)) / 1024.0
