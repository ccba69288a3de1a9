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
items are evaluated in this process, in order.  An exception in a
worker propagates to the caller unchanged (the pool is shut down first); nothing is swallowed.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

from hypergap._blas import single_blas_thread

__all__ = ["available_workers", "map_forked"]

_T = TypeVar("_T")
_R = TypeVar("_R")

#: (func, items) of the map in progress; set before the pool forks, read by the children.
_JOB: tuple[Callable, Sequence] | None = None


def available_workers() -> int:
    """CPUs this process may run on (its affinity mask where the platform has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - platforms without sched_getaffinity
        return max(1, os.cpu_count() or 1)


def _can_fork() -> bool:
    """Whether worker processes may be forked here (module docstring)."""
    return ("fork" in multiprocessing.get_all_start_methods()
            and not multiprocessing.current_process().daemon
            and threading.current_thread() is threading.main_thread())


def _run(index: int):
    func, items = _JOB
    with single_blas_thread():
        return func(items[index])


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
        ``progress(done, total)`` after each finished item (in the calling process).

    Returns
    -------
    list
        The results in the order of ``items``.
    """
    global _JOB
    items = list(items)
    n = len(items)
    workers = available_workers() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers = {workers} must be >= 1")
    if progress is not None:
        progress(0, n)
    if workers == 1 or n <= 1 or not _can_fork():
        out = []
        for x in items:
            out.append(func(x))
            if progress is not None:
                progress(len(out), n)
        return out
    _JOB = (func, items)
    try:
        with ProcessPoolExecutor(max_workers=min(workers, n),
                                 mp_context=multiprocessing.get_context("fork")) as pool:
            futures = [pool.submit(_run, i) for i in range(n)]
            done = 0
            results = []
            for fut in futures:  # in order; a worker's exception is raised here
                results.append(fut.result())
                done += 1
                if progress is not None:
                    progress(done, n)
            return results
    finally:
        _JOB = None
