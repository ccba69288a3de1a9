"""Independent pieces of a stage on both cores: forked worker processes, results in order.

:func:`map_forked` evaluates ``func(item)`` for every item, in worker processes started with
``fork`` (so that ``func`` and the items, which may hold closures, models and configuration
objects, are inherited by the children instead of pickled; only the results travel back, and
they must pickle).  The results come back in the order of ``items`` and each is computed by the
same deterministic code whatever the number of workers, so a stage's result does not depend on
it (tested).  Inside a worker BLAS runs on one thread (:func:`hypergap._blas.single_blas_thread`):
two workers with a multi-threaded BLAS each would oversubscribe a 2-core machine.

Where ``fork`` is not available (Windows, or a platform whose default forbids it), with one
worker or one item, inside a daemon process (which may not have children, e.g. a Dask worker's
``multiprocessing`` process) or from a thread other than the main one (forking a process whose
other threads may hold locks can deadlock the child, e.g. a Dask worker's task threads), the
items are evaluated in this process, in order; so are the items of a map started inside a
worker (the workers already occupy the cores: grandchildren would oversubscribe them).  An
exception in a
worker propagates to the caller unchanged (the pool is shut down first); nothing is swallowed.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import TypeVar

from hypergap._blas import single_blas_thread
from hypergap.progress import StageProgress, no_progress

__all__ = ["available_workers", "map_forked", "map_forked_reporting"]

_T = TypeVar("_T")
_R = TypeVar("_R")

#: (func, items) of the map in progress; set before the pool forks, read by the children.
_JOB: tuple[Callable, Sequence] | None = None
#: The progress queue of the map in progress (inherited by the children).
_QUEUE = None
#: True in a worker process: a map started there runs in that process (no grandchildren).
_IN_WORKER = False


def available_workers() -> int:
    """CPUs this process may run on (its affinity mask where the platform has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - platforms without sched_getaffinity
        return max(1, os.cpu_count() or 1)


def _can_fork() -> bool:
    """Whether worker processes may be forked here (module docstring)."""
    return ("fork" in multiprocessing.get_all_start_methods()
            and not _IN_WORKER
            and not multiprocessing.current_process().daemon
            and threading.current_thread() is threading.main_thread())


def _run(index: int):
    global _IN_WORKER
    _IN_WORKER = True  # a map inside this worker runs here, in order (module docstring)
    func, items = _JOB
    with single_blas_thread():
        return func(items[index], _QueueProgress(_QUEUE))


class _QueueProgress:
    """A :class:`~hypergap.progress.StageProgress` in a worker: sends ``(step, done, total)``
    to the parent, at most every :attr:`INTERVAL` seconds per step (and always its start and
    end), so a fine-grained counter does not flood the queue."""

    INTERVAL = 0.2  # [s]

    def __init__(self, queue) -> None:
        self.queue = queue
        self.sent: dict[str, float] = {}

    def __call__(self, step: str, done: int, total: int) -> None:
        now = time.monotonic()
        last = self.sent.get(step)
        if last is not None and now - last < self.INTERVAL and 0 < done < total:
            return
        self.sent[step] = now
        self.queue.put((step, int(done), int(total)))


def map_forked(func: Callable[[_T], _R], items: Sequence[_T], *, workers: int | None = None,
               progress: Callable[[int, int], None] | None = None) -> list[_R]:
    """``[func(x) for x in items]``, spread over up to ``workers`` forked processes.

    Parameters
    ----------
    func : callable
        Evaluated once per item; must not depend on which process runs it.
    items : sequence
        The independent inputs.
    workers : int, optional
        Process count (default :func:`available_workers`); 1 evaluates in this process.
    progress : callable, optional
        ``progress(done, total)`` when items ``0 .. done - 1`` have all finished (in the
        calling process; ``done`` rises to ``total``).

    The pool is that of :func:`map_forked_reporting` (an exception in one item is raised once
    the items already running have finished).

    Returns
    -------
    list
        The results in the order of ``items``.
    """
    items = list(items)
    n = len(items)
    finished: set[int] = set()
    prefix = 0

    def count(index: int, _result) -> None:
        # done = the items finished in order (items 0 .. done-1), as callers map counts back
        nonlocal prefix
        finished.add(index)
        start = prefix
        while prefix in finished:
            prefix += 1
        if progress is not None:
            for done in range(start + 1, prefix + 1):
                progress(done, n)

    if progress is not None:
        progress(0, n)
    return map_forked_reporting(lambda x, _progress: func(x), items, progress=no_progress,
                                workers=workers, on_result=count)


def map_forked_reporting(func: Callable[[_T, StageProgress], _R], items: Sequence[_T], *,
                         progress: StageProgress, workers: int | None = None,
                         order: Sequence[int] | None = None,
                         on_result: Callable[[int, _R], None] | None = None) -> list[_R]:
    """``[func(x, progress) for x in items]`` in forked worker processes, each item's own
    progress counts forwarded to ``progress`` in the calling process.

    For independent computations that each report ``progress(step, done, total)`` (e.g. the
    stages of a run that only read what is already computed): the workers send their counts
    through a queue, the calling process draws them while it waits.

    Parameters
    ----------
    func : callable
        ``func(item, progress)``; must not depend on which process runs it.
    items : sequence
        The independent inputs.
    progress : StageProgress
        Receives every item's ``(step, done, total)`` (in the calling process).
    workers : int, optional
        Process count (default :func:`available_workers`); 1 evaluates in this process.
    order : sequence of int, optional
        The order in which the items are handed to the workers (e.g. the longest first, for
        the best balance); default the order of ``items``.  It does not change the results.
    on_result : callable, optional
        ``on_result(index, result)`` in the calling process as soon as an item is done (in
        the order they finish), e.g. to store it before the others end.  When an item raises,
        no further item is started, the running ones finish and are reported, then the
        exception is raised (an interrupt cancels the items not yet started too).

    Returns
    -------
    list
        The results in the order of ``items``.
    """
    global _JOB, _QUEUE
    items = list(items)
    n = len(items)
    workers = available_workers() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers = {workers} must be >= 1")
    order = list(range(n)) if order is None else [int(i) for i in order]
    if sorted(order) != list(range(n)):
        raise ValueError(f"order = {order} must be a permutation of range({n})")
    report = (lambda i, r: None) if on_result is None else on_result
    if workers == 1 or n <= 1 or not _can_fork():
        results: dict[int, _R] = {}
        for i in order:
            results[i] = func(items[i], progress)
            report(i, results[i])
        return [results[i] for i in range(n)]
    ctx = multiprocessing.get_context("fork")
    _JOB, _QUEUE = (func, items), ctx.SimpleQueue()
    try:
        with ProcessPoolExecutor(max_workers=min(workers, n), mp_context=ctx) as pool:
            try:
                return _pool_map(pool, n, order, min(workers, n), progress, report)
            except BaseException:  # an item's error or an interrupt: start nothing more
                pool.shutdown(wait=True, cancel_futures=True)
                raise
    finally:
        _QUEUE.close()
        _JOB = _QUEUE = None


def _pool_map(pool, n: int, order: list[int], width: int, progress: StageProgress,
              report) -> list:
    """The items handed to ``pool`` in ``order``, at most ``width`` at a time (so an error
    stops the ones not yet started); the first worker exception is raised once the items
    already running are done and reported."""
    queued = iter(order)
    futures: dict = {}
    for i in [next(queued) for _ in range(width)]:
        futures[pool.submit(_run, i)] = i
    pending, results, error = set(futures), {}, None
    while pending:
        _drain(_QUEUE, progress)
        done, pending = wait(pending, timeout=0.1, return_when=FIRST_COMPLETED)
        _drain(_QUEUE, progress)
        for fut in sorted(done, key=lambda f: futures[f]):
            if fut.exception() is not None:
                error = error or fut.exception()
                continue
            results[futures[fut]] = fut.result()
            report(futures[fut], results[futures[fut]])
            nxt = next(queued, None) if error is None else None
            if nxt is not None:
                new = pool.submit(_run, nxt)
                futures[new] = nxt
                pending.add(new)
    if error is not None:
        raise error
    return [results[i] for i in range(n)]


def _drain(queue, progress: StageProgress) -> None:
    """Forward every count waiting in ``queue`` to ``progress``."""
    while not queue.empty():  # a SimpleQueue: a worker's put is in the pipe when it returns
        progress(*queue.get())
