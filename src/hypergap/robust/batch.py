"""Many plants at once: nu-gap to a reference, the pairwise nu-gap matrix, margins of a sweep.

Each plant is reduced and factorized once, the reference's factors are shared by all pairs,
and python-control objects are never built in the loop.  A plant whose factorization is
ill-posed is reported per point (``status``) instead of aborting the sweep.

Continuous-time plants of one state dimension are computed together as stacks
(:mod:`hypergap.robust._stacked`, :mod:`hypergap.robust._stacked_norms`: the one-plant kernels'
formulas with each LAPACK call made once on the stack); a plant the stacked kernels cannot
decide the same way as the others (see there) and every other plant goes through the one-plant
kernels (:class:`hypergap.robust._plant.PlantData`, :func:`hypergap.robust.gap._nu_core`,
:func:`hypergap.robust.margins.ncf_margin_arrays`), which remain the reference.  Nothing loops
over frequencies.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.validation import InputError, check_range

from ._plant import PlantData, check_compatible, plant_data
from ._ss import (
    IllPosedError,
    as_realization,
    minimal,
    to_continuous,
    warp_from_continuous,
)
from ._sweeps import groups, nu_to_reference, pair_groups, pairs_nu, stacked_margins
from .gap import _nu_core
from .margins import _prepare_pair, ncf_margin_arrays

__all__ = [
    "GapMatrix",
    "MarginSweep",
    "NuGapSweep",
    "PointStatus",
    "gap_matrix",
    "ncf_margins",
    "nu_gap_pairs",
    "nu_gap_to",
]


class PointStatus(enum.IntEnum):
    """Outcome of one point of a sweep."""

    OK = 0
    ILL_POSED = 1  #: no normalized coprime factorization (see the error text in ``messages``)
    INCOMPATIBLE = 2  #: dimensions or sampling time differ from the reference's (``messages``)


class _ArrayResult:
    """Mixin: ``np.asarray(result)`` gives ``values``; indexing and ``len`` go to ``values``."""

    def __array__(self, dtype=None, copy=None):
        v = self.values
        return np.array(v, dtype=dtype, copy=True) if dtype is not None else np.array(v)

    def __len__(self) -> int:
        return len(self.values)

    def __getitem__(self, idx):
        return self.values[idx]


@dataclass(frozen=True)
class NuGapSweep(_ArrayResult):
    """nu-gaps of many plants to one reference (array-like: ``np.asarray(r)`` is ``values``).

    Attributes
    ----------
    values : numpy.ndarray
        ``delta_nu(reference, P_i)``; ``nan`` only where ``status`` is not OK.
    peak_frequencies : numpy.ndarray
        Frequency of the largest chordal distance [rad/s].
    winding_ok : numpy.ndarray of bool
        Winding condition per plant.
    upper : numpy.ndarray
        Proven upper bounds.
    status : numpy.ndarray of int
        :class:`PointStatus` per plant.
    messages : tuple of str
        Error text per plant ("" when OK).
    tol : float
        Relative tolerance of the H-infinity norms.
    """

    values: np.ndarray
    peak_frequencies: np.ndarray
    winding_ok: np.ndarray
    upper: np.ndarray
    status: np.ndarray
    messages: tuple[str, ...]
    tol: float


@dataclass(frozen=True)
class GapMatrix(_ArrayResult):
    """Symmetric matrix of pairwise nu-gaps (array-like: ``np.asarray(r)`` is ``values``).

    Attributes
    ----------
    values : numpy.ndarray
        ``n x n``, zero diagonal; rows/columns of ill-posed plants are ``nan``.
    winding_ok : numpy.ndarray of bool
        ``n x n`` winding condition.
    status : numpy.ndarray of int
        :class:`PointStatus` per plant.
    tol : float
        Relative tolerance of the H-infinity norms.
    """

    values: np.ndarray
    winding_ok: np.ndarray
    status: np.ndarray
    tol: float


@dataclass(frozen=True)
class MarginSweep(_ArrayResult):
    """``b(P_i, K)`` of many plants with one controller (array-like over ``values``).

    Attributes
    ----------
    values : numpy.ndarray
        Margins (0 where the loop is unstable).
    peak_frequencies : numpy.ndarray
        Frequencies of the closed-loop gain peak [rad/s] (``nan`` where unstable).
    stable : numpy.ndarray of bool
        Internal stability per plant.
    """

    values: np.ndarray
    peak_frequencies: np.ndarray
    stable: np.ndarray


def _prepare(plants: Sequence, name: str, offset=None):
    if isinstance(plants, (str, bytes)) or not hasattr(plants, "__len__"):
        raise InputError(name, f"{name} must be a sequence of plants")
    data, msgs = [], []
    for i, P in enumerate(plants):
        j = i if offset is None else int(offset[i])
        try:
            d = plant_data(P, f"{name}[{j}]")
            _ = d.right  # factorize now so failures are per point
            msgs.append("")
        except IllPosedError as exc:
            d = None
            msgs.append(str(exc))
        data.append(d)
    return data, msgs


@single_blas_threaded
def nu_gap_to(reference, plants: Sequence, *, tol: float = 1e-4) -> NuGapSweep:
    """nu-gap of every plant in ``plants`` to ``reference``, reference factors cached.

    Parameters
    ----------
    reference : control.StateSpace, control.TransferFunction or array_like
        Reference plant.
    plants : sequence
        Plants with the reference's dimensions and sampling time.
    tol : float
        Relative tolerance of each H-infinity norm (default 1e-4).

    Returns
    -------
    NuGapSweep
        Array-like over the nu-gap values.  A plant without a normalized coprime factorization
        has status ``ILL_POSED``, one whose input/output dimensions or sampling time differ from
        the reference's has status ``INCOMPATIBLE``; both have value ``nan`` and the reason in
        ``messages``, and the other plants are computed.
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    ref = plant_data(reference, "reference")
    _ = ref.right, ref.left, ref.right_poles, ref.left_poles
    if isinstance(plants, (str, bytes)) or not hasattr(plants, "__len__"):
        raise InputError("plants", "plants must be a sequence of plants")
    n = len(plants)
    vals = np.full(n, np.nan)
    upper = np.full(n, np.nan)
    peaks = np.full(n, np.nan)
    wok = np.zeros(n, dtype=bool)
    status = np.zeros(n, dtype=int)
    done = np.zeros(n, dtype=bool)
    if not ref.dt:
        for idx, (A, B, C, D) in groups(plants, (ref.p, ref.m)):
            ok, res = nu_to_reference(ref, A, B, C, D, tol)
            if ok.any():
                k = idx[ok]
                wok[k], vals[k], upper[k], peaks[k] = res
                done[k] = True
    rest = np.flatnonzero(~done)
    data, msgs_rest = _prepare([plants[i] for i in rest], "plants", offset=rest)
    msgs = [""] * n
    for i, d, msg in zip(rest, data, msgs_rest):
        msgs[i] = msg
        if d is None:
            status[i] = PointStatus.ILL_POSED
            continue
        try:
            check_compatible(ref, d)
        except (InputError, IllPosedError) as exc:  # a mismatch is reported for this point
            status[i] = PointStatus.INCOMPATIBLE
            msgs[i] = str(exc)
            continue
        ok, _wno, lo, hi, w = _nu_core(d, ref, tol)
        wok[i] = ok
        vals[i] = lo if ok else 1.0
        upper[i] = hi if ok else 1.0
        peaks[i] = w
    if ref.dt:
        peaks = 2.0 * np.arctan(peaks) / ref.dt
    return NuGapSweep(vals, peaks, wok, upper, status, tuple(msgs), tol)


@single_blas_threaded
def nu_gap_pairs(first: Sequence, second: Sequence, *, tol: float = 1e-4) -> NuGapSweep:
    """nu-gaps ``delta_nu(first[k], second[k])`` of many pairs of plants.

    Parameters
    ----------
    first, second : sequence
        Plants, pairwise of equal dimensions and sampling time.
    tol : float
        Relative tolerance of each H-infinity norm (default 1e-4).

    Returns
    -------
    NuGapSweep
        Array-like over the values, one per pair; a pair with an ill-posed plant or with
        differing dimensions or sampling times is reported in ``status`` and ``messages`` as in
        :func:`nu_gap_to`.

    Notes
    -----
    The value of each pair is that of :func:`hypergap.robust.nu_gap` (Vinnicombe 2001, Def.
    3.1) to the norms' tolerance: the continuous-time pairs of equal state dimensions are
    computed as stacks, every other pair by the one-pair kernel.
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    for name, seq in (("first", first), ("second", second)):
        if isinstance(seq, (str, bytes)) or not hasattr(seq, "__len__"):
            raise InputError(name, f"{name} must be a sequence of plants")
    n = len(first)
    if len(second) != n:
        raise InputError("second", f"second has {len(second)} plants, first has {n}")
    vals, upper, peaks = (np.full(n, np.nan) for _ in range(3))
    wok = np.zeros(n, dtype=bool)
    status = np.zeros(n, dtype=int)
    msgs = [""] * n
    done = np.zeros(n, dtype=bool)
    for idx, (Sa, Sb) in pair_groups(first, second):
        ok, res = pairs_nu(Sa, Sb, tol)
        if ok.any():
            k = idx[ok]
            wok[k], vals[k], upper[k], peaks[k] = res
            done[k] = True
    for i in np.flatnonzero(~done):
        try:
            a = plant_data(first[i], f"first[{i}]")
            b = plant_data(second[i], f"second[{i}]")
            _ = a.right, b.right, b.left
        except IllPosedError as exc:
            status[i], msgs[i] = PointStatus.ILL_POSED, str(exc)
            continue
        try:
            check_compatible(a, b)
        except (InputError, IllPosedError) as exc:
            status[i], msgs[i] = PointStatus.INCOMPATIBLE, str(exc)
            continue
        ok, _wno, lo, hi, w = _nu_core(a, b, tol)
        wok[i], vals[i], upper[i] = ok, (lo if ok else 1.0), (hi if ok else 1.0)
        peaks[i] = warp_from_continuous(w, a.dt)
    return NuGapSweep(vals, peaks, wok, upper, status, tuple(msgs), tol)


@single_blas_threaded
def gap_matrix(plants: Sequence, *, tol: float = 1e-4) -> GapMatrix:
    """Symmetric matrix of pairwise nu-gaps (each plant factorized once).

    Parameters
    ----------
    plants : sequence
        Plants with equal dimensions and sampling time.
    tol : float
        Relative tolerance of each H-infinity norm.

    Returns
    -------
    GapMatrix
        Array-like over the ``n x n`` values.
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    data, _ = _prepare(plants, "plants")
    n = len(data)
    vals = np.full((n, n), np.nan)
    wok = np.zeros((n, n), dtype=bool)
    status = np.array([PointStatus.OK if d is not None else PointStatus.ILL_POSED for d in data])
    good = [i for i in range(n) if data[i] is not None]
    for i in good:
        _ = data[i].left, data[i].right_poles, data[i].left_poles
        if i != good[0]:
            check_compatible(data[good[0]], data[i])
        vals[i, i] = 0.0
        wok[i, i] = True
    for a_i, i in enumerate(good):
        for j in good[a_i + 1 :]:
            ok, _wno, lo, _hi, _w = _nu_core(data[i], data[j], tol)
            v = lo if ok else 1.0
            vals[i, j] = vals[j, i] = v
            wok[i, j] = wok[j, i] = ok
    return GapMatrix(vals, wok, status, tol)


@single_blas_threaded
def ncf_margins(plants: Sequence, K, sign: int = -1, *, tol: float = 1e-4) -> MarginSweep:
    """``b(P_i, K)`` for every plant of a sweep with one controller.

    Parameters
    ----------
    plants : sequence
        Plants (``p x m``).
    K : control.StateSpace, control.TransferFunction or array_like
        Controller (``m x p``); reduced once.
    sign : {-1, +1}
        Feedback sign as in :func:`hypergap.robust.ncf_margin`.
    tol : float
        Relative tolerance of each H-infinity norm.

    Returns
    -------
    MarginSweep
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    n = len(plants)
    vals = np.zeros(n)
    peaks = np.full(n, np.nan)
    stable = np.zeros(n, dtype=bool)
    if n == 0:
        return MarginSweep(vals, peaks, stable)
    raw = []
    for i, P in enumerate(plants):
        if isinstance(P, PlantData):
            raise InputError("plants", "ncf_margins takes plants, not PlantData")
        if i == 0:
            rp, rk, dt = _prepare_pair(P, K, sign)
            shape = (rp.D.shape, dt)
        r0 = as_realization(P, f"plants[{i}]")
        if i and (r0.D.shape, r0.dt) != shape:
            raise InputError(f"plants[{i}]", f"plants[{i}] differs in dimensions or sampling time")
        raw.append(r0)
    done = np.zeros(n, dtype=bool)
    if not dt:
        for idx, stacks in groups(raw, shape[0]):
            ok, res = stacked_margins(stacks, rk, tol)
            if ok.any():
                k = idx[ok]
                vals[k], peaks[k], stable[k] = res
                done[k] = True
    for i in np.flatnonzero(~done):
        if i:
            rp = to_continuous(minimal(raw[i]), f"plants[{i}]")
        res = ncf_margin_arrays(rp, rk, dt, tol)
        vals[i], peaks[i], stable[i] = res.value, res.peak_frequency, res.stable
    return MarginSweep(vals, peaks, stable)
