"""Iterated fractional factorial design (IFFD) screening (Andres & Hajas 1993).

Each iteration ``k`` uses a two-level base design: the Sylvester--Hadamard matrix of order
``m = 2^ceil(log2(d + 1))`` without its constant column (a saturated resolution-III design with
``m - 1`` columns) folded over ``[H; -H]`` (resolution IV: main effects are not aliased with
two-factor interactions).  Two randomizations (Andres & Hajas 1993; Liu et al. 2023, Eqs. 17--19):

1. the factors are assigned to ``d`` randomly chosen, randomly ordered columns of the base design;
2. every factor gets an orientation per iteration, ``O[k, i]`` in {+1, -1, 0}; a fixed share
   (``null_fraction``) of the iterations of every factor is null (the factor sits at its mid
   level 0), the others are +1 or -1 at random.

The sampling matrix of iteration ``k`` is ``Q_k = J_k diag(O[k, :])`` (Eq. 17), levels -1, 0, +1
mapped to the lower bound, the centre and the upper bound.  With ``Y`` the responses:

- main effect ``ME_i = mean(Y | Q_i = +1) - mean(Y | Q_i = -1)`` (Eq. 18); for ``y = b s_i`` it is
  ``2 b`` (``s`` = the variable scaled to [-1, 1]);
- quadratic effect ``QE_i = mean(Y | Q_i = +-1) - mean(Y | Q_i = 0)`` (Eq. 19); ``c`` for
  ``c s_i^2``;
- interaction ``IE_ij = mean(Y | Q_i Q_j = +1) - mean(Y | Q_i Q_j = -1)`` over runs where both are
  non-null; ``2 b`` for ``b s_i s_j``.  Aliases between interactions in one iteration get random
  signs from the orientations and average out over the iterations, which is the point of IFFD.

Confidence intervals come from a percentile bootstrap over iterations (Efron & Tibshirani 1993,
ch. 13).  The ranking orders the factors by ``|ME_i| + |QE_i| + 1/2 sum_j |IE_ij|``, the total
response variation over the range attributed to factor ``i``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.surrogate.sampling import _check_bounds
from hypergap.validation import InputError, check_range

__all__ = ["IFFDDesign", "ScreeningResult", "iffd_analyze", "iffd_design", "iffd_screening",
           "sylvester_hadamard"]


def sylvester_hadamard(m: int) -> np.ndarray:
    """Sylvester's Hadamard matrix of order ``m`` (a power of two), entries +-1 (Sylvester 1867)."""
    if m < 1 or m & (m - 1):
        raise InputError("m", f"m = {m} must be a power of two")
    H = np.ones((1, 1), dtype=np.int64)
    while H.shape[0] < m:
        H = np.block([[H, H], [H, -H]])
    return H


@dataclass(frozen=True, eq=False)
class IFFDDesign:
    """The runs of an IFFD screening.

    Attributes
    ----------
    levels : numpy.ndarray of int
        Shape (n_runs, d), coded levels -1, 0, +1 (the stacked ``Q_k``).
    iteration : numpy.ndarray of int
        Shape (n_runs,), the iteration each run belongs to.
    orientation : numpy.ndarray of int
        Shape (n_iterations, d), ``O[k, i]`` in {-1, 0, +1}.
    points : numpy.ndarray
        Shape (n_runs, d), the runs in physical units.
    bounds : numpy.ndarray
        Shape (d, 2).
    """

    levels: np.ndarray
    iteration: np.ndarray
    orientation: np.ndarray
    points: np.ndarray
    bounds: np.ndarray

    @property
    def n_iterations(self) -> int:
        """Number of iterations."""
        return int(self.orientation.shape[0])


@dataclass(frozen=True, eq=False)
class ScreeningResult:
    """Effects of an IFFD screening (response units).

    Attributes
    ----------
    main_effects, quadratic_effects : numpy.ndarray
        Shape (d,): ``ME_i`` and ``QE_i`` (module docstring).
    interaction_effects : numpy.ndarray
        Shape (d, d), symmetric, zero diagonal: ``IE_ij``.
    main_ci, quadratic_ci : numpy.ndarray
        Shape (d, 2): bootstrap confidence interval (lower, upper).
    interaction_ci : numpy.ndarray
        Shape (d, d, 2).
    importance : numpy.ndarray
        Shape (d,): ``|ME| + |QE| + 1/2 sum_j |IE_ij|``.
    ranking : numpy.ndarray of int
        Factor indices, most important first.
    confidence : float
        Confidence level of the intervals.
    n_runs : int
        Responses used.
    n_failed : int
        Runs whose response was not finite (left out; reported, never silently used).
    """

    main_effects: np.ndarray
    quadratic_effects: np.ndarray
    interaction_effects: np.ndarray
    main_ci: np.ndarray
    quadratic_ci: np.ndarray
    interaction_ci: np.ndarray
    importance: np.ndarray
    ranking: np.ndarray
    confidence: float
    n_runs: int
    n_failed: int


def iffd_design(bounds, *, seed: int | None, n_iterations: int = 64,
                null_fraction: float = 0.25) -> IFFDDesign:
    """Build the runs of an IFFD (see the module docstring).

    Parameters
    ----------
    bounds : array_like, shape (d, 2)
        Lower and upper bound of each factor.
    seed : int or None
        Seed of :func:`numpy.random.default_rng`.
    n_iterations : int
        Iterations (each has ``2 m`` runs, ``m = 2^ceil(log2(d + 1))``).
    null_fraction : float
        Share of the iterations in which each factor sits at its mid level, in (0, 1).
    """
    b = _check_bounds(bounds)
    d = b.shape[0]
    check_range("null_fraction", null_fraction, 0.0, 1.0, lo_open=True, hi_open=True)
    n_null = int(round(null_fraction * n_iterations))
    if n_iterations < 4 or n_null < 1 or n_iterations - n_null < 2:
        raise InputError("n_iterations", f"n_iterations = {n_iterations} with null_fraction = "
                                         f"{null_fraction} must give at least one null and two "
                                         f"non-null iterations per factor (n_iterations >= 4)")
    rng = np.random.default_rng(seed)
    m = 1 << max(1, int(np.ceil(np.log2(d + 1))))
    H = sylvester_hadamard(m)[:, 1:]
    base = np.vstack([H, -H])                                  # fold-over, 2m runs
    orient = rng.choice(np.array([-1, 1]), size=(n_iterations, d))
    orient[_null_mask(n_iterations, d, null_fraction, n_null, rng)] = 0
    blocks = []
    for k in range(n_iterations):
        cols = rng.choice(m - 1, size=d, replace=False)         # random factor-to-column map
        blocks.append(base[:, cols] * orient[k][None, :])      # Q_k = J_k diag(O_k)
    levels = np.vstack(blocks).astype(np.int64)
    iteration = np.repeat(np.arange(n_iterations), 2 * m)
    mid, half = 0.5 * (b[:, 0] + b[:, 1]), 0.5 * (b[:, 1] - b[:, 0])
    points = mid + levels * half
    for arr in (levels, iteration, orient, points, b):
        arr.flags.writeable = False
    return IFFDDesign(levels=levels, iteration=iteration, orientation=orient, points=points,
                      bounds=b)


_GF_POLY = {2: 0b111, 3: 0b1011, 4: 0b10011}  # irreducible polynomials of GF(2^r)


def _gf_mul(a: np.ndarray, c: int, q: int) -> np.ndarray:
    """Product ``c * a`` in GF(q), q prime (mod arithmetic) or 2^r (carry-less, reduced)."""
    r = q.bit_length() - 1
    if q & (q - 1):
        return (a * c) % q
    if r == 1:
        return a * c
    out = np.zeros_like(a)
    x = a.copy()
    for bit in range(r):
        if (c >> bit) & 1:
            out ^= x
        x = x << 1
        x = np.where(x & q, x ^ _GF_POLY[r], x)
    return out


def _null_mask(n_iter: int, d: int, null_fraction: float, n_null: int, rng) -> np.ndarray:
    """Which factor is null in which iteration, shape (n_iter, d).

    When ``1/null_fraction`` is a prime power ``q`` with ``d <= q + 1`` and ``q^2`` divides the
    number of iterations, the null indicators are the symbols of a strength-2 orthogonal array
    OA(q^2, q + 1, q, 2) (Bose's linear construction over GF(q); Hedayat, Sloane & Stufken 1999,
    Thm. 3.1), replicated: every pair of factors is then null together in exactly
    ``null_fraction^2`` of the iterations, so the quadratic-effect contrast of one factor is not
    biased by the quadratic effects of the others.  Otherwise each factor gets exactly
    ``n_null`` random null iterations.
    """
    q = int(round(1.0 / null_fraction))
    prime_power = q in (2, 3, 4, 5, 7, 8, 11, 13, 16)
    if (prime_power and abs(q * null_fraction - 1.0) < 1e-12 and d <= q + 1
            and n_iter % (q * q) == 0):
        x, y = (g.ravel() for g in np.meshgrid(np.arange(q), np.arange(q), indexing="ij"))
        add = (lambda u, v: u ^ v) if not q & (q - 1) else (lambda u, v: (u + v) % q)
        cols = [y] + [add(x, _gf_mul(y, c, q)) for c in range(q)]
        oa = np.stack(cols, axis=1)                             # (q^2, q + 1)
        reps = []
        for _ in range(n_iter // (q * q)):
            pick = rng.permutation(q + 1)[:d]
            zero_symbol = rng.integers(0, q, size=d)
            reps.append(oa[:, pick] == zero_symbol[None, :])
        mask = np.vstack(reps)
        return mask[rng.permutation(n_iter)]
    mask = np.zeros((n_iter, d), dtype=bool)
    for i in range(d):
        mask[rng.choice(n_iter, size=n_null, replace=False), i] = True
    return mask


def _iteration_sums(levels, iteration, y, n_iter):
    """Per-iteration sums and counts for every contrast, shape (n_iter, ...)."""
    d = levels.shape[1]
    onehot = np.zeros((n_iter, levels.shape[0]))
    onehot[iteration, np.arange(levels.shape[0])] = 1.0
    sums, counts = {}, {}
    for name, mask in (("plus", levels == 1), ("minus", levels == -1), ("zero", levels == 0),
                       ("nonzero", levels != 0)):
        counts[name] = onehot @ mask
        sums[name] = onehot @ (mask * y[:, None])
    prod = levels[:, :, None] * levels[:, None, :]
    for name, mask in (("pp", prod == 1), ("mm", prod == -1)):
        flat = mask.reshape(len(y), d * d)
        counts[name] = onehot @ flat
        sums[name] = onehot @ (flat * y[:, None])
    return sums, counts


def _effects(w, sums, counts, d):
    """Effects for iteration weights ``w`` (B, n_iter); returns arrays with leading B."""
    def mean(name):
        with np.errstate(invalid="ignore", divide="ignore"):
            return (w @ sums[name]) / (w @ counts[name])

    me = mean("plus") - mean("minus")
    qe = mean("nonzero") - mean("zero")
    ie = (mean("pp") - mean("mm")).reshape(-1, d, d)
    idx = np.arange(d)
    ie[:, idx, idx] = 0.0
    return me, qe, ie


@single_blas_threaded
def iffd_analyze(design: IFFDDesign, y, *, n_bootstrap: int = 400, confidence: float = 0.95,
                 seed: int | None = 0) -> ScreeningResult:
    """Effects, bootstrap intervals and ranking from the responses ``y`` to ``design.points``.

    Parameters
    ----------
    design : IFFDDesign
        The runs.
    y : array_like, shape (n_runs,)
        Responses; non-finite entries are counted in ``n_failed`` and left out.
    n_bootstrap : int
        Bootstrap resamples of the iterations (0: intervals are the point estimate).
    confidence : float
        Confidence level of the percentile intervals, in (0, 1).
    seed : int or None
        Seed of the bootstrap.
    """
    y = np.asarray(y, dtype=float).reshape(-1)
    if y.shape[0] != design.levels.shape[0]:
        raise InputError("y", f"y has {y.shape[0]} entries, the design has "
                              f"{design.levels.shape[0]} runs")
    check_range("confidence", confidence, 0.0, 1.0, lo_open=True, hi_open=True)
    ok = np.isfinite(y)
    if np.count_nonzero(ok) < 4:
        raise InputError("y", "fewer than 4 finite responses: screening impossible")
    d = design.levels.shape[1]
    n_iter = design.n_iterations
    sums, counts = _iteration_sums(design.levels[ok], design.iteration[ok], y[ok], n_iter)
    me, qe, ie = _effects(np.ones((1, n_iter)), sums, counts, d)
    me, qe, ie = me[0], qe[0], ie[0]
    if n_bootstrap > 0:
        rng = np.random.default_rng(seed)
        w = rng.multinomial(n_iter, np.full(n_iter, 1.0 / n_iter), size=n_bootstrap)
        bme, bqe, bie = _effects(w.astype(float), sums, counts, d)
        q = [50.0 * (1.0 - confidence), 50.0 * (1.0 + confidence)]
        main_ci = np.nanpercentile(bme, q, axis=0).T
        quad_ci = np.nanpercentile(bqe, q, axis=0).T
        inter_ci = np.moveaxis(np.nanpercentile(bie, q, axis=0), 0, -1)
    else:
        main_ci = np.stack([me, me], axis=-1)
        quad_ci = np.stack([qe, qe], axis=-1)
        inter_ci = np.stack([ie, ie], axis=-1)
    me, qe, ie = (np.nan_to_num(a) for a in (me, qe, ie))
    importance = np.abs(me) + np.abs(qe) + 0.5 * np.abs(ie).sum(axis=1)
    ranking = np.argsort(-importance, kind="stable")
    return ScreeningResult(main_effects=me, quadratic_effects=qe, interaction_effects=ie,
                           main_ci=main_ci, quadratic_ci=quad_ci, interaction_ci=inter_ci,
                           importance=importance, ranking=ranking, confidence=float(confidence),
                           n_runs=int(np.count_nonzero(ok)),
                           n_failed=int(np.count_nonzero(~ok)))


def iffd_screening(
    func: Callable[[np.ndarray], np.ndarray],
    bounds,
    *,
    seed: int | None,
    n_iterations: int = 64,
    null_fraction: float = 0.25,
    n_bootstrap: int = 400,
    confidence: float = 0.95,
) -> ScreeningResult:
    """IFFD screening of ``func`` (Andres & Hajas 1993; Liu et al. 2023, Eqs. 17--19).

    Parameters
    ----------
    func : callable
        Maps an (n, d) array of points (physical units) to n responses (vectorized).
    bounds : array_like, shape (d, 2)
        Range of each factor.
    seed : int or None
        Seed of the design and of the bootstrap.
    n_iterations, null_fraction : see :func:`iffd_design`.
    n_bootstrap, confidence : see :func:`iffd_analyze`.

    Returns
    -------
    ScreeningResult
    """
    design = iffd_design(bounds, seed=seed, n_iterations=n_iterations,
                         null_fraction=null_fraction)
    y = np.asarray(func(np.array(design.points)), dtype=float).reshape(-1)
    boot_seed = None if seed is None else int(seed) + 1
    return iffd_analyze(design, y, n_bootstrap=n_bootstrap, confidence=confidence,
                        seed=boot_seed)
