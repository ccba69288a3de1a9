"""Polynomial fits with forward term selection guided by the IFFD ranking.

Procedure (Liu et al. 2023, section 2.3: "the factors in polynomial approximation are
sequentially selected from the sensitivity analysis based on IFFD; the number of factors is
increased until the fitting performance is satisfied"):

1. The candidate terms are grouped by the screening ranking of the variables they involve:
   the constant first, then the terms of the most important variable, then those that also
   involve the second most important one, and so on.
2. Terms enter group by group in that order; within a group the term that lowers the held-out
   sum of squared errors most enters next, as long as it lowers it by more than
   ``min_improvement`` (relative); selection stops as soon as the held-out VAF reaches
   ``target_vaf`` (default :data:`TARGET_VAF`, 99.9 %) or ``max_terms`` is reached.  If the
   target is not met after
   the last group, stepwise refinement (Efroymson 1960) continues: the best candidate of all
   enters, then terms whose removal costs less than a tenth of ``min_improvement`` leave,
   a bounded number of times.  ``Selection.GREEDY`` ignores the
   groups (classical forward selection over all candidates); ``Selection.ALL`` fits every
   candidate (e.g. the paper's Eq. 20 structure,
   :data:`~hypergap.surrogate.candidates.PAPER_EQ20`).
3. Coefficients are found by linear least squares on scaled inputs: every variable is divided by
   its largest magnitude over the data bounds, ``s_j = x_j / f_j`` with ``|s_j| <= 1``, the
   columns of the design matrix are equilibrated to unit norm, and the problem is solved by
   SVD (:func:`numpy.linalg.lstsq`) or, with ``FitMethod.TRUST_REGION``, by
   :func:`scipy.optimize.least_squares` (``'trf'``, the paper's trust-region fit) started from
   zero on the QR-reduced problem ``min ||R c - Q^T y||`` (same minimizer).  Scaling without
   centring maps every monomial of the scaled variables onto exactly one
   monomial of the physical variables (Mach^-1 scales by ``f_M`` like Mach), so the selected
   terms are exactly the terms of the model file and the physical coefficients are
   ``c_phys = c_scaled / prod_j f_j^p_j``.  The 2-norm condition number of the equilibrated
   matrix is reported.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.surrogate.candidates import CandidateSet
from hypergap.surrogate.fit_options import TARGET_VAF, FitMethod, Selection
from hypergap.surrogate.metrics import FitMetrics, fit_metrics
from hypergap.surrogate.polynomial import (
    MACH_INDEX,
    Polynomial,
    monomial_matrix,
)
from hypergap.surrogate.term_selection import FitStep, TermSelector, solve_least_squares
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import VARIABLES

__all__ = ["GradientData", "PolynomialFit", "fit_polynomial", "order_by_ranking"]

_N_VAR = len(VARIABLES)

@dataclass(frozen=True, eq=False)
class PolynomialFit:
    """A fitted polynomial and how it was obtained.

    Attributes
    ----------
    polynomial : Polynomial
        The fit in physical units of the variables.
    metrics : FitMetrics
        On the held-out points.
    train_metrics : FitMetrics
        On the training points.
    terms : tuple of str
        Names of the selected terms, in order of entry.
    selected : CandidateSet
        The selected terms.
    history : tuple of FitStep
        The selection steps.
    target_met : bool
        Whether the held-out VAF reached the target.
    scale : numpy.ndarray
        Shape (5,), the factors ``f_j`` of the scaled variables ``x_j / f_j``.
    condition : float
        Condition number of the equilibrated scaled design matrix of the final fit.
    method : FitMethod
        Solver of the final coefficients.
    n_dropped : int
        Points left out because their response was not finite.
    """

    polynomial: Polynomial
    metrics: FitMetrics
    train_metrics: FitMetrics
    terms: tuple[str, ...]
    selected: CandidateSet
    history: tuple[FitStep, ...]
    target_met: bool
    scale: np.ndarray
    condition: float
    method: FitMethod
    n_dropped: int


def order_by_ranking(candidates: CandidateSet, ranking: Sequence[int] | None) -> np.ndarray:
    """Indices of the candidate terms in IFFD-importance order (module docstring, step 1).

    Parameters
    ----------
    candidates : CandidateSet
        The terms.
    ranking : sequence of int or None
        Variable indices (into :data:`VARIABLES`), most important first; variables left out rank
        last.  ``None`` keeps the candidate order.
    """
    n = candidates.n_terms
    if ranking is None:
        return np.arange(n)
    rank = list(int(r) for r in ranking)
    if len(set(rank)) != len(rank) or any(r < 0 or r >= _N_VAR for r in rank):
        raise InputError("ranking", f"ranking {rank} must list distinct variable indices in "
                                    f"[0, {_N_VAR - 1}]")
    position = np.full(_N_VAR, len(rank))
    position[rank] = np.arange(len(rank))
    keys = []
    for t, row in enumerate(candidates.powers):
        involved = np.flatnonzero(row != 0)
        top = int(position[involved].max()) if involved.size else -1
        keys.append((top, int(np.abs(row).sum()), tuple(sorted(position[involved])), t))
    return np.array([k[-1] for k in sorted(keys)], dtype=np.int64)


def _groups(candidates: CandidateSet, ranking, order: np.ndarray) -> list[list[int]]:
    """Split the ordered terms into groups by their least important involved variable."""
    if ranking is None:
        return [[int(t)] for t in order]
    position = np.full(_N_VAR, len(ranking))
    position[list(ranking)] = np.arange(len(ranking))
    groups: dict[int, list[int]] = {}
    for t in order:
        involved = np.flatnonzero(candidates.powers[t] != 0)
        top = int(position[involved].max()) if involved.size else -1
        groups.setdefault(top, []).append(int(t))
    return [groups[k] for k in sorted(groups)]


def _split(X, y, validation, seed):
    if isinstance(validation, tuple):
        Xv = check_array("validation X", validation[0], ndim=2)
        yv = np.asarray(validation[1], dtype=float).reshape(-1)
        if Xv.shape[1] != _N_VAR or Xv.shape[0] != yv.shape[0]:
            raise InputError("validation", f"validation must be (X (n, {_N_VAR}), y (n,)), got "
                                           f"{Xv.shape} and {yv.shape}")
        return X, y, Xv, yv
    frac = check_range("validation", validation, 0.0, 1.0, lo_open=True, hi_open=True)
    n_val = max(1, int(round(frac * X.shape[0])))
    if X.shape[0] - n_val < 1:
        raise InputError("validation", "no training points left after the held-out split")
    perm = np.random.default_rng(seed).permutation(X.shape[0])
    tr, va = perm[n_val:], perm[:n_val]
    return X[tr], y[tr], X[va], y[va]


def finite_rows(X, y):
    """The rows of ``X`` and ``y`` with finite values, and how many were dropped."""
    ok = np.isfinite(y) & np.all(np.isfinite(X), axis=1)
    return X[ok], y[ok], int(np.count_nonzero(~ok))


def _check_samples(X, y, candidates: CandidateSet) -> tuple[np.ndarray, np.ndarray]:
    """``X`` (n, 5) and ``y`` (n,) as float arrays, and the candidates, checked."""
    X = check_array("X", X, ndim=2)
    y = np.asarray(y, dtype=float).reshape(-1)
    if X.shape[1] != _N_VAR or X.shape[0] != y.shape[0]:
        raise InputError("X", f"X must be (n, {_N_VAR}) with n = len(y); got {X.shape} and "
                              f"{y.shape}")
    if not isinstance(candidates, CandidateSet) or candidates.n_terms == 0:
        raise InputError("candidates", "candidates must be a non-empty CandidateSet")
    return X, y


def _fit_data(X, y, candidates: CandidateSet, validation, seed):
    """Finite training and held-out points ``(Xt, yt, Xv, yv, n_dropped)`` (Mach > 0 where a
    candidate has a negative Mach power)."""
    X, y, n_drop = finite_rows(X, y)
    Xt, yt, Xv, yv = _split(X, y, validation, seed)
    Xv, yv, n_drop_v = finite_rows(Xv, yv)
    if Xt.shape[0] < 1 or Xv.shape[0] < 1:
        raise InputError("X", "no finite training or held-out points")
    if candidates.powers[:, MACH_INDEX].min() < 0 and (np.any(Xt[:, MACH_INDEX] <= 0)
                                                       or np.any(Xv[:, MACH_INDEX] <= 0)):
        raise InputError("mach", "Mach must be > 0 for candidates with negative Mach powers")
    return Xt, yt, Xv, yv, n_drop + n_drop_v


def _variable_scale(Xt: np.ndarray, Xv: np.ndarray, bounds) -> np.ndarray:
    """The factors ``f_j``: largest magnitude of each variable over ``bounds`` (default: the
    data), 1 for a variable that is zero throughout (module docstring, step 3)."""
    if bounds is None:
        scale = np.max(np.abs(np.vstack([Xt, Xv])), axis=0)
    else:
        b = check_array("bounds", bounds, shape=(_N_VAR, 2))
        scale = np.max(np.abs(b), axis=1)
    return np.where(scale > 0.0, scale, 1.0)


def fit_terms(A: np.ndarray, b: np.ndarray, powers: np.ndarray, scale: np.ndarray,
              method: FitMethod) -> tuple[Polynomial, float]:
    """Fit the terms ``powers`` whose scaled design matrix is ``A`` (module docstring, step 3).

    Returns
    -------
    (Polynomial, float)
        The fit in physical units and the condition number of the equilibrated ``A``.
    """
    c_scaled = solve_least_squares(A, b, method)
    norms = np.linalg.norm(A, axis=0)
    norms[norms == 0.0] = 1.0
    # sum c_s prod (x/f)^p = sum (c_s prod f^-p) x^p: the physical coefficients
    return Polynomial(c_scaled, powers).scaled(1.0 / scale), float(np.linalg.cond(A / norms))


@single_blas_threaded
def fit_polynomial(
    X,
    y,
    *,
    candidates: CandidateSet,
    ranking: Sequence[int] | None = None,
    target_vaf: float = TARGET_VAF.default,
    validation: tuple | float = 0.2,
    method: FitMethod = FitMethod.LSTSQ,
    selection: Selection = Selection.RANKED,
    max_terms: int | None = None,
    min_improvement: float = 1e-3,
    bounds=None,
    seed: int | None = 0,
) -> PolynomialFit:
    """Fit a polynomial with forward term selection (module docstring).

    Parameters
    ----------
    X : array_like, shape (n, 5)
        Training points, columns in :data:`VARIABLES` order (SI, rad).
    y : array_like, shape (n,)
        Responses; non-finite rows are dropped and counted.
    candidates : CandidateSet
        Candidate terms.
    ranking : sequence of int, optional
        Variable importance order from :func:`~hypergap.surrogate.screening.iffd_screening`.
    target_vaf : float
        Held-out VAF at which selection stops [%] (default: the declared
        ``surrogate.target_vaf``, :data:`TARGET_VAF`).
    validation : (X_val, y_val) or float
        Held-out points, or the fraction of ``X`` held out at random (seeded by ``seed``).
    method : FitMethod
        Solver of the final coefficients (selection itself uses linear least squares).
    selection : Selection
        Term selection strategy.
    max_terms : int, optional
        Largest number of terms (default: all candidates).
    min_improvement : float
        Relative decrease of the held-out squared error a term must bring to be kept (RANKED).
    bounds : array_like, shape (5, 2), optional
        Variable ranges for the scaling (default: the range of the training and held-out data).
    seed : int or None
        Seed of the random held-out split.

    Returns
    -------
    PolynomialFit
    """
    X, y = _check_samples(X, y, candidates)
    method, selection = FitMethod(method), Selection(selection)
    check_range("target_vaf", target_vaf, None, 100.0)
    Xt, yt, Xv, yv, n_drop = _fit_data(X, y, candidates, validation, seed)
    scale = _variable_scale(Xt, Xv, bounds)
    P = candidates.powers
    At = monomial_matrix(P, Xt / scale)
    Av = monomial_matrix(P, Xv / scale)
    limit = candidates.n_terms if max_terms is None else int(max_terms)
    if limit < 1:
        raise InputError("max_terms", f"max_terms = {max_terms} must be >= 1")
    sel = TermSelector(At, yt, Av, yv, P, limit=limit, target_vaf=target_vaf)
    order = order_by_ranking(candidates, ranking)
    if selection is Selection.ALL:
        sel.chosen = list(order[:limit])
    else:
        sel.forward(_groups(candidates, ranking, order) if selection is Selection.RANKED
                    else [[int(t) for t in order]], min_improvement)
        sel.stepwise(order, min_improvement, 2 * candidates.n_terms)
    cols = np.array(sel.chosen if sel.chosen else [int(order[0])])
    poly, condition = fit_terms(At[:, cols], yt, P[cols], scale, method)
    metrics = fit_metrics(yv, poly.evaluate(*Xv.T))
    train = fit_metrics(yt, poly.evaluate(*Xt.T))
    selected = CandidateSet(P[cols], candidates.name)
    scale = scale.copy()
    scale.flags.writeable = False
    return PolynomialFit(polynomial=poly, metrics=metrics, train_metrics=train,
                         terms=selected.names, selected=selected, history=tuple(sel.history),
                         target_met=bool(metrics.vaf >= target_vaf), scale=scale,
                         condition=condition, method=method, n_dropped=n_drop)


@dataclass(frozen=True, eq=False)
class GradientData:
    """Values and partial derivatives of the original model at some points, for a
    gradient-enhanced fit (:func:`hypergap.surrogate.gradient_fit.gradient_enhanced_fit`).

    Attributes
    ----------
    points : numpy.ndarray
        (m, 5) points, columns in :data:`VARIABLES` order [rad, rad, -, -, m].
    values : numpy.ndarray
        (m,) the coefficient there [-].
    gradients : numpy.ndarray
        (m, 5) its partial derivatives [per rad, per rad, per unit Mach, per unit phi, per m].
    """

    points: np.ndarray
    values: np.ndarray
    gradients: np.ndarray

    def __post_init__(self) -> None:
        x = check_array("points", self.points, ndim=2)
        m = x.shape[0]
        v = np.asarray(self.values, dtype=float).reshape(-1)
        g = np.asarray(self.gradients, dtype=float)
        if x.shape[1] != _N_VAR or v.shape != (m,) or g.shape != (m, _N_VAR):
            raise InputError("gradient_data", f"gradient_data: points (m, {_N_VAR}), values (m,), "
                                              f"gradients (m, {_N_VAR}) expected; got {x.shape}, "
                                              f"{v.shape}, {g.shape}")
        ok = np.all(np.isfinite(x), 1) & np.isfinite(v) & np.all(np.isfinite(g), 1)
        object.__setattr__(self, "points", x[ok])
        object.__setattr__(self, "values", v[ok])
        object.__setattr__(self, "gradients", g[ok])

    @property
    def n_points(self) -> int:
        """Points with finite data."""
        return int(self.points.shape[0])
