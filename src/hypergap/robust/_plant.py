"""Per-plant cache: minimal continuous(-equivalent) realization and its graph symbols.

A :class:`PlantData` is built once per plant; its right and left normalized graph symbols are
computed on first use and kept, so that sweeps (:mod:`hypergap.robust.batch`) solve each
Riccati equation once per plant.  Balanced realizations of the symbols (used by the gap metric,
whose Riccati and Lyapunov equations are sensitive to the plant's state scaling) are cached the
same way.
"""

from __future__ import annotations

from collections import OrderedDict

from hypergap.validation import InputError

from ._balance import balanced_stable
from ._ss import Realization, as_realization, minimal, to_continuous
from .coprime import _left_graph, _right_graph

__all__ = ["PlantData", "plant_data", "check_compatible"]


class PlantData:
    """Cached data of one plant (internal)."""

    __slots__ = (
        "name",
        "dt",
        "p",
        "m",
        "r",
        "_right",
        "_left",
        "_right_poles",
        "_left_poles",
        "_right_bal",
        "_left_bal",
    )

    def __init__(self, sys, name: str = "P", *, reduce: bool = True):
        r0 = as_realization(sys, name)
        self.name = name
        self.dt = r0.dt
        self.p, self.m = r0.D.shape
        r = minimal(r0) if reduce else r0
        self.r: Realization = to_continuous(r, name)
        self._right = None
        self._left = None
        self._right_poles = None
        self._left_poles = None
        self._right_bal = None
        self._left_bal = None

    @property
    def right(self):
        """``(Ag, Bg, Cg, Dg)`` of the right graph symbol ``[N; M]``."""
        if self._right is None:
            r = self.r
            g = _right_graph(r.A, r.B, r.C, r.D, self.name)
            self._right, self._right_poles = g[:4], g[6]
        return self._right

    @property
    def left(self):
        """``(Ag, Bg, Cg, Dg)`` of the left graph symbol ``[-Mt, Nt]``."""
        if self._left is None:
            r = self.r
            g = _left_graph(r.A, r.B, r.C, r.D, self.name)
            self._left, self._left_poles = g[:4], g[6]
        return self._left

    @property
    def right_balanced(self):
        """Right graph symbol in balanced coordinates (see :mod:`._balance`)."""
        if self._right_bal is None:
            self._right_bal = balanced_stable(*self.right)[:4]
        return self._right_bal

    @property
    def left_balanced(self):
        """Left graph symbol in balanced coordinates (see :mod:`._balance`)."""
        if self._left_bal is None:
            self._left_bal = balanced_stable(*self.left)[:4]
        return self._left_bal

    @property
    def right_poles(self):
        if self._right_poles is None:
            _ = self.right
        return self._right_poles

    @property
    def left_poles(self):
        if self._left_poles is None:
            _ = self.left
        return self._left_poles


_CACHE: OrderedDict = OrderedDict()
_CACHE_SIZE = 64


def _key(r: Realization):
    return (r.dt, r.A.shape, r.D.shape, r.A.tobytes(), r.B.tobytes(), r.C.tobytes(), r.D.tobytes())


def plant_data(sys, name: str = "P") -> PlantData:
    """A :class:`PlantData`, from a small LRU cache keyed on the realization's values.

    Repeated calls with the same plant (e.g. ``nu_gap(reference, P)`` in a loop) reuse its
    minimal realization and normalized coprime factors.  Keys are the numerical contents, so a
    modified system never hits a stale entry.
    """
    if isinstance(sys, PlantData):
        return sys
    r0 = as_realization(sys, name)
    key = _key(r0)
    hit = _CACHE.get(key)
    if hit is not None:
        _CACHE.move_to_end(key)
        hit.name = name
        return hit
    d = PlantData(r0, name)
    _CACHE[key] = d
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return d


def check_compatible(a: PlantData, b: PlantData) -> None:
    """Same input/output dimensions and sampling time, else :class:`InputError` (bad input)."""
    if (a.p, a.m) != (b.p, b.m):
        raise InputError(
            b.name,
            f"{a.name} is {a.p}x{a.m} but {b.name} is {b.p}x{b.m}; the distance between plants "
            "needs equal input and output dimensions",
        )
    if a.dt != b.dt:
        raise InputError(
            b.name, f"{a.name} has sampling time {a.dt} s but {b.name} has {b.dt} s"
        )
