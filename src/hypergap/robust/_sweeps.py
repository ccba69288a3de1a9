"""Stacked sweeps behind :mod:`hypergap.robust.batch`: grouping plants of one size into stacks
and the nu-gap and margin pipelines on them (the kernels are in :mod:`._stacked` and
:mod:`._stacked_norms`; see the notes of :mod:`hypergap.robust.batch`).
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from collections.abc import Sequence

import numpy as np

from ._plant import PlantData
from ._ss import Realization, as_realization
from ._stacked import (
    closed_loop_many,
    left_graph_many,
    minimal_many,
    right_graph_many,
    series_many,
    winding_many,
)
from ._stacked_norms import hinf_stable_many
from .gap import _ATOL, _AXIS_RTOL, _winding

__all__ = ["groups", "minimal_cached", "nu_to_reference", "pair_groups", "pairs_nu",
           "right_graphs", "stacked_margins", "stacked_nu"]


def groups(plants: Sequence, shape, name: str = "plants"):
    """``(indices, (A, B, C, D) stacks)`` of the continuous-time plants with output x input
    dimensions ``shape`` and at least one state, one group per state dimension (the rest, and
    :class:`PlantData` entries, are left to the one-plant kernels)."""
    by_n: dict[int, list[int]] = {}
    reals: dict[int, Realization] = {}
    for i, P in enumerate(plants):
        if isinstance(P, PlantData):
            continue
        r = as_realization(P, f"{name}[{i}]")
        if r.dt or r.D.shape != tuple(shape) or r.A.shape[0] == 0:
            continue
        reals[i] = r
        by_n.setdefault(r.A.shape[0], []).append(i)
    for idx in by_n.values():
        rs = [reals[i] for i in idx]
        yield np.array(idx), tuple(np.array([getattr(r, f) for r in rs]) for f in "ABCD")


MINIMAL: OrderedDict = OrderedDict()  # the last few minimal_many results, by content
_MINIMAL_LOCK = threading.Lock()  # sweeps may run in threads (a Dask worker's tasks)


def minimal_cached(A, B, C, D):
    """:func:`minimal_many`, remembered by the stacks' contents: a map's gaps and margins
    (``nu_gap_to`` and ``ncf_margins`` on the same plants) reduce them once.  Safe in
    threads: the memo is read and updated under a lock (the reduction itself runs outside
    it)."""
    h = hashlib.blake2b(digest_size=16)
    for x in (A, B, C, D):
        h.update(str(x.shape).encode())
        h.update(np.ascontiguousarray(x).tobytes())
    key = h.digest()
    with _MINIMAL_LOCK:
        hit = MINIMAL.get(key)
    if hit is None:
        hit = minimal_many(A, B, C, D)
        with _MINIMAL_LOCK:
            MINIMAL[key] = hit
            while len(MINIMAL) > 4:
                MINIMAL.popitem(last=False)
    Ab, Bb, Cb, Db, ok = hit
    return Ab, Bb, Cb, Db, ok.copy()


def right_graphs(A, B, C, D):
    """Minimal realizations and right graph symbols of stacks: ``(ok, symbol, poles)``."""
    Ab, Bb, Cb, Db, ok = minimal_cached(A, B, C, D)
    G, _, poles, ok_g = right_graph_many(Ab, Bb, Cb, Db)
    return ok & ok_g, G, poles


def stacked_nu(Ga, poles_a, right_b, left_b, left_poles_b, tol: float):
    """``_nu_core(P_a, P_b)`` on stacks: ``(winding_ok, value, upper, peak_frequency)``; the
    ``P_b`` pieces are stacks or one plant's (2-D, shared by all pairs)."""
    wok, _wno, decided = winding_many(Ga, right_b, _AXIS_RTOL)
    shared = right_b[0].ndim == 2
    for k in np.flatnonzero(~decided):  # a zero near the axis: the one-plant test decides
        gb = right_b if shared else tuple(x[k] for x in right_b)
        wok[k] = _winding(tuple(x[k] for x in Ga), gb)[0]
    seed = np.concatenate([poles_a, np.broadcast_to(left_poles_b, poles_a.shape[:1]
                                                    + left_poles_b.shape[-1:])], axis=1)
    lo, hi, w = hinf_stable_many(*series_many(left_b, Ga), rtol=tol, atol=_ATOL, seed=seed)
    return (wok, np.where(wok, np.minimum(lo, 1.0), 1.0), np.where(wok, np.minimum(hi, 1.0), 1.0),
            w)


def nu_to_reference(ref: PlantData, A, B, C, D, tol: float):
    """nu-gaps of stacked plants to ``ref`` (as ``_nu_core(plant, ref)``): ``(ok, (winding_ok,
    value, upper, peak_frequency))``, the second only for the plants where ``ok``."""
    ok, Ga, poles = right_graphs(A, B, C, D)
    if not ok.any():
        return ok, ()
    return ok, stacked_nu(tuple(x[ok] for x in Ga), poles[ok], ref.right, ref.left,
                             ref.left_poles, tol)


def pair_groups(first: Sequence, second: Sequence):
    """``(indices, (stacks of first, stacks of second))`` of the continuous-time pairs with
    states on both sides and equal dimensions, one group per (state dimensions, shape)."""
    keys: dict[tuple, list[int]] = {}
    reals = {}
    for i, (P1, P2) in enumerate(zip(first, second)):
        if isinstance(P1, PlantData) or isinstance(P2, PlantData):
            continue
        r = (as_realization(P1, f"first[{i}]"), as_realization(P2, f"second[{i}]"))
        if r[0].dt or r[1].dt or r[0].D.shape != r[1].D.shape or 0 in (r[0].A.shape[0],
                                                                       r[1].A.shape[0]):
            continue
        reals[i] = r
        keys.setdefault((r[0].A.shape[0], r[1].A.shape[0], r[0].D.shape), []).append(i)
    for idx in keys.values():
        yield np.array(idx), tuple(tuple(np.array([getattr(reals[i][side], f) for i in idx])
                                         for f in "ABCD") for side in (0, 1))


def pairs_nu(Sa, Sb, tol: float):
    """nu-gaps of stacked pairs (as ``_nu_core(P_a, P_b)``): ``(ok, (winding_ok, value,
    upper, peak_frequency))``, the second only for the pairs where ``ok``."""
    ok_a, Ga, poles_a = right_graphs(*Sa)
    ok_b, Gb, _ = right_graphs(*Sb)
    Lb, lpoles, ok_l = left_graph_many(*minimal_cached(*Sb)[:4])
    ok = ok_a & ok_b & ok_l
    if not ok.any():
        return ok, ()
    return ok, stacked_nu(tuple(x[ok] for x in Ga), poles_a[ok], tuple(x[ok] for x in Gb),
                          tuple(x[ok] for x in Lb), lpoles[ok], tol)


def stacked_margins(stacks, rk: Realization, tol: float):
    """``b(P, K)`` of stacked plants (as ``ncf_margin_arrays``): ``(ok, (value,
    peak_frequency, stable))``, the second only for the plants where ``ok``."""
    Ab, Bb, Cb, Db, ok = minimal_cached(*stacks)
    if not ok.any():
        return ok, ()
    (A, B, C, D), posed = closed_loop_many(tuple(x[ok] for x in (Ab, Bb, Cb, Db)),
                                          (rk.A, rk.B, rk.C, rk.D))
    ev = np.linalg.eigvals(A)
    lim = -1e-10 * np.maximum(1.0, np.abs(A).max(axis=(1, 2)))
    good = posed & np.all(ev.real < lim[:, None], axis=1)
    value = np.zeros(good.size)
    peak = np.full(good.size, np.nan)
    _, hi, w = hinf_stable_many(A[good], B[good], C[good], D[good], rtol=tol, seed=ev[good])
    value[good] = np.minimum(1.0, 1.0 / hi)
    peak[good] = w
    return ok, (value, peak, good)
