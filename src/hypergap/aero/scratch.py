"""Reusable scratch buffers for the temporaries of the friction kernel.

The kernel works on flat arrays of the live panels of one chunk of conditions (about 1e5
elements, ~1 MB each).  Fresh arrays of that size come from ``mmap`` or from a heap top that
glibc trims back after each chunk, so every chunk would pay page faults on each temporary
(measured on the default vehicle, 200 conditions: 185,000 minor faults, about a third of the
viscous evaluation's CPU time).  A :class:`ScratchPool` hands out the same buffers chunk after
chunk; :func:`scratch_scope` keeps one per thread while an evaluation runs and drops it after.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

__all__ = ["FRESH", "FreshArrays", "ScratchPool", "current_pool", "scratch_scope"]


class ScratchPool:
    """Numbered byte buffers reused across calls: ``empty(n)`` takes the next one (grown if
    needed), ``mark()``/``release(mark)`` give back those taken since (stack order;
    ``release(0)`` gives back all of them).  A buffer is valid until it is given back."""

    __slots__ = ("_bufs", "_next")

    def __init__(self) -> None:
        # per buffer: {dtype: the whole buffer viewed as that dtype} (the views are made once:
        # a dtype view costs microseconds, a slice of one a fraction of that)
        self._bufs: list[dict] = []
        self._next = 0

    def mark(self) -> int:
        """The current position (for :meth:`release`)."""
        return self._next

    def release(self, mark: int) -> None:
        """Give back the buffers taken since ``mark``."""
        self._next = mark

    def empty(self, shape, dtype=float) -> np.ndarray:
        """An uninitialized array of ``shape`` (int or tuple) and ``dtype`` from the next
        buffer."""
        dt = _DTYPES.get(dtype) or np.dtype(dtype)
        n = math.prod(shape) if isinstance(shape, tuple) else int(shape)
        i = self._next
        self._next = i + 1
        if i == len(self._bufs):
            self._bufs.append({})
        views = self._bufs[i]
        typed = views.get(dt)
        if typed is None or typed.size < n:
            typed = _typed_view(views, dt, n)
        return typed[:n].reshape(shape) if isinstance(shape, tuple) else typed[:n]


def _typed_view(views: dict, dt: np.dtype, n: int) -> np.ndarray:
    """The byte buffer of ``views`` as ``dt`` with room for ``n`` elements (grown if needed)."""
    base = views.get(_BYTE)
    need = n * dt.itemsize
    if base is None or base.nbytes < need:
        base = np.empty(max(need + need // 4, 64), np.uint8)
        views.clear()
        views[_BYTE] = base
    typed = views[dt] = base[:base.size - base.size % dt.itemsize].view(dt)
    return typed


_BYTE = np.dtype(np.uint8)
_DTYPES = {float: np.dtype(float), bool: np.dtype(bool), np.int64: np.dtype(np.int64)}


class FreshArrays:
    """The :class:`ScratchPool` interface on plain new arrays (no pool open)."""

    __slots__ = ()

    def mark(self) -> int:
        """No position."""
        return 0

    def release(self, mark: int) -> None:
        """Nothing to give back."""

    def empty(self, shape, dtype=float) -> np.ndarray:
        """``numpy.empty(shape, dtype)``."""
        return np.empty(shape, dtype)


FRESH = FreshArrays()


_LOCAL = threading.local()


@contextmanager
def scratch_scope() -> Iterator[ScratchPool]:
    """This thread's pool, kept while any scope is open (nested scopes share it)."""
    depth = getattr(_LOCAL, "depth", 0)
    if depth == 0:
        _LOCAL.pool = ScratchPool()
    _LOCAL.depth = depth + 1
    try:
        yield _LOCAL.pool
    finally:
        _LOCAL.depth = depth
        if depth == 0:
            _LOCAL.pool = None


def current_pool() -> ScratchPool | FreshArrays:
    """The pool of the open scope of this thread, or :data:`FRESH` outside any."""
    pool = getattr(_LOCAL, "pool", None)
    return FRESH if pool is None else pool
