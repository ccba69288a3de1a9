"""Optimized Latin hypercube sampling (the paper's Eq. 14 criterion).

The design keeps the Latin stratification -- in every column each of the ``n`` equal strata of
the unit interval holds exactly one point, at its centre -- and minimizes the Audze--Eglajs
potential energy (Audze & Eglajs 1977; Liu et al. 2023, Eq. 14)

    E = sum_i sum_{j>i} 1 / ||x_i - x_j||^2

on the unit cube.  The search is the enhanced stochastic evolutionary algorithm (ESE) of
Jin, Chen & Sudjianto (2005, J. Stat. Plan. Inference 134, 268-287): element exchanges within a
column (which preserve the stratification), ``J`` candidate exchanges per step of which the best
is taken, threshold acceptance ``dE <= T * u`` with ``u ~ U(0, 1)``, and the threshold ``T``
adapted between an improvement and an exploration phase.  Every candidate exchange changes only
two rows of the pairwise distance matrix, so its ``dE`` costs O(n); the ``J`` candidates of a step
are evaluated together as one (J, n) array operation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.validation import InputError, check_array

__all__ = ["LatinHypercube", "audze_eglais", "latin_hypercube"]


@dataclass(frozen=True, eq=False)
class LatinHypercube:
    """An optimized Latin hypercube design.

    Attributes
    ----------
    points : numpy.ndarray
        Shape (n, d): the design in the physical bounds.
    unit_points : numpy.ndarray
        Shape (n, d): the design on the unit cube (stratum centres ``(k + 0.5) / n``).
    criterion : float
        Audze--Eglajs energy E of :attr:`unit_points` (Eq. 14) [-].
    initial_criterion : float
        E of the random Latin hypercube the search started from [-].
    bounds : numpy.ndarray
        Shape (d, 2): lower and upper bound per dimension.
    n_exchanges : int
        Number of accepted element exchanges.
    n_steps : int
        Number of search steps (each evaluating ``J`` candidate exchanges).
    seed : int or None
        The seed used.
    """

    points: np.ndarray
    unit_points: np.ndarray
    criterion: float
    initial_criterion: float
    bounds: np.ndarray
    n_exchanges: int
    n_steps: int
    seed: int | None


def audze_eglais(unit_points) -> float:
    """Audze--Eglajs criterion ``E = sum_{i<j} 1/||x_i - x_j||^2`` (Eq. 14 of the paper).

    Parameters
    ----------
    unit_points : array_like, shape (n, d)
        Points (normally on the unit cube).

    Returns
    -------
    float
        E; ``inf`` if two points coincide.
    """
    X = check_array("unit_points", unit_points, ndim=2)
    n = X.shape[0]
    total = 0.0
    block = max(1, 2_000_000 // max(n, 1))
    for start in range(0, n, block):
        stop = min(n, start + block)
        diff = X[start:stop, None, :] - X[None, :, :]
        d2 = np.einsum("ijk,ijk->ij", diff, diff)
        iu = np.arange(start, stop)[:, None] < np.arange(n)[None, :]
        with np.errstate(divide="ignore"):
            total += float(np.sum(1.0 / d2[iu]))
    return total


def _squared_distances(U: np.ndarray) -> np.ndarray:
    """Pairwise squared distances, column by column (no (n, n, d) temporary); diagonal inf."""
    n = U.shape[0]
    D = np.zeros((n, n))
    for k in range(U.shape[1]):
        diff = U[:, k, None] - U[None, :, k]
        diff *= diff
        D += diff
    np.fill_diagonal(D, np.inf)
    return D


def _check_bounds(bounds) -> np.ndarray:
    b = check_array("bounds", bounds, ndim=2)
    if b.shape[1] != 2 or b.shape[0] < 1:
        raise InputError("bounds", f"bounds must have shape (d, 2), got {b.shape}")
    if not np.all(np.isfinite(b)) or np.any(b[:, 1] <= b[:, 0]):
        k = int(np.flatnonzero(~(b[:, 1] > b[:, 0]))[0]) if np.any(~(b[:, 1] > b[:, 0])) else 0
        raise InputError("bounds", f"bounds[{k}] = {b[k].tolist()} must be finite with "
                                   f"lower < upper")
    return b


def _ese_sizes(n: int, d: int, n_inner, n_candidates) -> tuple[int, int]:
    """Candidate exchanges per step ``J`` and steps per outer iteration ``M`` (defaults of
    Jin et al. 2005: ``J = min(max(n_e / 5, 1), 50)``, ``M = min(2 n_e d / J, 100)``)."""
    n_pairs = n * (n - 1) // 2
    J = int(n_candidates) if n_candidates is not None else int(min(max(n_pairs // 5, 1), 50))
    if J < 1:
        raise InputError("n_candidates", f"n_candidates = {n_candidates!r} must be >= 1")
    M = int(n_inner) if n_inner is not None else int(min(max(2 * n_pairs * d // J, 1), 100))
    if M < 1:
        raise InputError("n_inner", f"n_inner = {n_inner!r} must be >= 1")
    return J, M


class _Design:
    """A Latin hypercube on the unit cube being improved by element exchanges, with its
    pairwise squared distances ``D`` (diagonal inf), ``Inv = 1 / D``, the row sums ``S`` of
    ``Inv`` and the energy ``E = S.sum() / 2`` (Eq. 14), kept up to date incrementally."""

    def __init__(self, U: np.ndarray):
        self.U = U
        self.resync()

    def resync(self) -> None:
        """Recompute the running sums from ``U`` (bounds the drift of incremental updates)."""
        self.D = _squared_distances(self.U)
        self.Inv = 1.0 / self.D
        self.S = self.Inv.sum(axis=1)
        self.E = 0.5 * float(self.S.sum())

    def candidates(self, k: int, i1: np.ndarray, i2: np.ndarray):
        """Energy changes ``dE`` (J,) of swapping ``U[i1, k]`` and ``U[i2, k]``, and the new
        distance rows ``D1``, ``D2`` (J, n) of points i1 and i2: O(n) per candidate."""
        col = self.U[:, k]
        rows = np.arange(i1.size)
        a = col[i1][:, None]
        bb = col[i2][:, None]
        delta = (bb - col[None, :]) ** 2 - (a - col[None, :]) ** 2
        delta[rows, i1] = 0.0
        delta[rows, i2] = 0.0
        D1 = self.D[i1] + delta
        D2 = self.D[i2] - delta
        dE = (np.sum(1.0 / D1, axis=1) - self.S[i1]) + (np.sum(1.0 / D2, axis=1) - self.S[i2])
        return dE, D1, D2

    def exchange(self, k: int, p: int, q: int, d_p: np.ndarray, d_q: np.ndarray,
                 dE: float) -> None:
        """Swap ``U[p, k]`` and ``U[q, k]`` given their new distance rows and energy change."""
        U, D, Inv, S = self.U, self.D, self.Inv, self.S
        U[p, k], U[q, k] = U[q, k], U[p, k]
        D[p], D[q] = d_p, d_q
        D[:, p], D[:, q] = d_p, d_q
        inv_p, inv_q = 1.0 / d_p, 1.0 / d_q
        S += (inv_p - Inv[p]) + (inv_q - Inv[q])
        S[p], S[q] = inv_p.sum(), inv_q.sum()
        Inv[p], Inv[q] = inv_p, inv_q
        Inv[:, p], Inv[:, q] = inv_p, inv_q
        self.E += dE


def _ese_inner(design: _Design, rng: np.random.Generator, *, steps: int, n_candidates: int,
               threshold: float, best: tuple[float, np.ndarray]):
    """``steps`` ESE steps: the best of ``n_candidates`` random exchanges in column
    ``step % d`` is accepted if ``dE <= threshold * u``, u ~ U(0, 1) (Jin et al. 2005).

    Returns
    -------
    (int, int, (float, numpy.ndarray))
        Accepted exchanges, accepted ones that improved on the best design, and the best
        (energy, design) so far.
    """
    n, d = design.U.shape
    best_E, best_U = best
    n_acc = n_imp = 0
    for step in range(steps):
        k = step % d
        i1 = rng.integers(0, n, size=n_candidates)
        i2 = (i1 + rng.integers(1, n, size=n_candidates)) % n
        dE, D1, D2 = design.candidates(k, i1, i2)
        r = int(np.argmin(dE))
        if dE[r] <= threshold * rng.random():
            design.exchange(k, int(i1[r]), int(i2[r]), D1[r], D2[r], float(dE[r]))
            n_acc += 1
            if design.E < best_E:
                best_E, best_U = design.E, design.U.copy()
                n_imp += 1
    return n_acc, n_imp, (best_E, best_U)


def _next_threshold(T: float, improved: bool, ratio: float, n_acc: int, n_imp: int) -> float:
    """Threshold update between outer iterations (Jin et al. 2005): the improvement phase
    cools while most accepted exchanges do not improve; the exploration phase heats when few
    are accepted and cools slowly when most are."""
    if improved:                                 # improvement phase
        if ratio > 0.1 and n_imp < n_acc:
            T *= 0.8
        elif ratio <= 0.1:
            T /= 0.8
    else:                                        # exploration phase
        if ratio < 0.1:
            T /= 0.7
        elif ratio > 0.8:
            T *= 0.9
    return T


def latin_hypercube(
    n: int,
    bounds,
    *,
    seed: int | None,
    n_outer: int = 30,
    n_inner: int | None = None,
    n_candidates: int | None = None,
    threshold_factor: float = 0.005,
) -> LatinHypercube:
    """Latin hypercube minimizing the Audze--Eglajs energy by ESE (Jin, Chen & Sudjianto 2005).

    Parameters
    ----------
    n : int
        Number of points (>= 2).
    bounds : array_like, shape (d, 2)
        Lower and upper bound of each dimension (physical units).
    seed : int or None
        Seed of :func:`numpy.random.default_rng`; the same seed gives the same design.
    n_outer : int
        Outer ESE iterations (threshold updates); 0 returns the random Latin hypercube.
    n_inner : int, optional
        Steps per outer iteration; default ``min(2 n_e d / J, 100)`` with ``n_e = n(n-1)/2``
        (Jin et al. 2005).
    n_candidates : int, optional
        Candidate exchanges ``J`` per step; default ``min(max(n_e / 5, 1), 50)`` (Jin et al.).
    threshold_factor : float
        Initial threshold ``T0 = threshold_factor * E0`` (Jin et al. use 0.005).

    Returns
    -------
    LatinHypercube
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
        raise InputError("n", f"n = {n!r} must be an integer >= 2")
    n = int(n)
    b = _check_bounds(bounds)
    d = b.shape[0]
    if n_outer < 0:
        raise InputError("n_outer", f"n_outer = {n_outer} must be >= 0")
    rng = np.random.default_rng(seed)
    J, M = _ese_sizes(n, d, n_inner, n_candidates)
    levels = np.stack([rng.permutation(n) for _ in range(d)], axis=1)
    design = _Design((levels + 0.5) / n)
    E0 = design.E
    best = (E0, design.U.copy())
    T = threshold_factor * E0
    n_acc_total = 0
    for outer in range(n_outer):
        E_best_old = best[0]
        n_acc, n_imp, best = _ese_inner(design, rng, steps=M, n_candidates=J, threshold=T,
                                        best=best)
        n_acc_total += n_acc
        T = _next_threshold(T, best[0] < E_best_old * (1.0 - 1e-9), n_acc / M, n_acc, n_imp)
        if (outer + 1) % 10 == 0:
            design.resync()
    best_U = best[1]
    best_U.flags.writeable = False
    pts = b[:, 0] + best_U * (b[:, 1] - b[:, 0])
    pts.flags.writeable = False
    b = b.copy()
    b.flags.writeable = False
    return LatinHypercube(points=pts, unit_points=best_U, criterion=audze_eglais(best_U),
                          initial_criterion=E0, bounds=b, n_exchanges=n_acc_total,
                          n_steps=n_outer * M, seed=seed)
