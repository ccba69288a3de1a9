"""One BLAS thread inside hypergap's small-matrix kernels, whatever the process setting.

hypergap's linear algebra is on small matrices (5- to 20-state plants, 10x10 to 40x40
Hamiltonians), where a multi-threaded BLAS spends more time waking and synchronizing its
threads than computing: on a shared 2-core machine ``hypergap.robust.nu_gap`` on 6-state 2x2
plants ran at ~80 evaluations/s of CPU with OpenBLAS's default thread count and ~350/s with
one thread.  Instead of asking users to set ``OPENBLAS_NUM_THREADS=1`` before numpy loads,
the public entry points of the hot paths (robust, LPV grid, trim and linearization, LQI
design, closed-loop simulation) run under :func:`single_blas_thread`, which limits every
loaded BLAS library to one thread for the duration of the outermost call and restores the
caller's setting afterwards.

Design, and its cost (measured in ``benchmarks/bench_blas.py``):

- The BLAS libraries are found once, with a cached :class:`threadpoolctl.ThreadpoolController`
  (building one scans the loaded shared libraries, ~0.3-1 ms); it is rebuilt only when
  :func:`refresh` is called (e.g. after a new BLAS library was loaded).
- Entering is re-entrant and counted: only the outermost entry touches the libraries (one
  ``get_num_threads`` and, if it is not already 1, one ``set_num_threads`` per library, and
  the same on exit, tens of microseconds); nested entries cost a lock and a counter.
- The BLAS thread count is process-wide state, so the counter is process-wide too (guarded by
  a lock): while any Python thread is inside a hypergap kernel, BLAS runs on one thread; the
  previous counts come back when the last one leaves.

References
----------
threadpoolctl (O. Grisel, J. Du Boisberranger, T. Moreau et al., scikit-learn developers),
https://github.com/joblib/threadpoolctl -- ``ThreadpoolController`` and its library
controllers' ``get_num_threads``/``set_num_threads``.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import ParamSpec, TypeVar

from threadpoolctl import ThreadpoolController

__all__ = ["blas_libraries", "refresh", "single_blas_thread", "single_blas_threaded"]

_P = ParamSpec("_P")
_R = TypeVar("_R")

_lock = threading.Lock()
_depth = 0
_saved: list[tuple[object, int]] = []
_controllers: list | None = None


def _blas_controllers() -> list:
    global _controllers
    if _controllers is None:
        # scipy.linalg brings its own OpenBLAS beside numpy's: load both before scanning.
        import numpy  # noqa: F401
        import scipy.linalg  # noqa: F401

        ctl = ThreadpoolController().select(user_api="blas")
        _controllers = list(ctl.lib_controllers)
    return _controllers


def refresh() -> None:
    """Forget the cached BLAS libraries; the next kernel call scans the process again."""
    global _controllers
    with _lock:
        _controllers = None


def blas_libraries() -> list[tuple[str, str, int]]:
    """The BLAS libraries hypergap limits, as (internal API, file path, current threads)."""
    return [(c.internal_api, c.filepath, int(c.get_num_threads())) for c in _blas_controllers()]


@contextmanager
def single_blas_thread() -> Iterator[None]:
    """Run the enclosed block with every loaded BLAS library limited to one thread.

    Re-entrant and thread-safe; the caller's thread counts are restored when the outermost
    block exits, even on an exception.
    """
    global _depth
    with _lock:
        if _depth == 0:
            _saved.clear()
            for lib in _blas_controllers():
                n = int(lib.get_num_threads())
                if n != 1:
                    lib.set_num_threads(1)
                    _saved.append((lib, n))
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                for lib, n in _saved:
                    lib.set_num_threads(n)
                _saved.clear()


def single_blas_threaded(func: Callable[_P, _R]) -> Callable[_P, _R]:
    """Decorator: run ``func`` under :func:`single_blas_thread`."""

    @functools.wraps(func)
    def wrapper(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        with single_blas_thread():
            return func(*args, **kwargs)

    return wrapper
