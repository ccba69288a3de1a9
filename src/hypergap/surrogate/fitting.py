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
   ``target_vaf`` (default 99 %) or ``max_terms`` is reached.  If the target is not met after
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

import dataclasses
import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from hypergap.surrogate.candidates import CandidateSet, monomial_name
from hypergap.surrogate.metrics import FitMetrics, fit_metrics
from hypergap.surrogate.polynomial import (
    MACH_INDEX,
    Polynomial,
    monomial_gradient_matrix,
    monomial_matrix,
)
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import VARIABLES

__all__ = ["FitMethod", "FitStep", "GradientData", "PolynomialFit", "Selection",
           "fit_polynomial", "gradient_enhanced_fit", "order_by_ranking"]

_N_VAR = len(VARIABLES)


class FitMethod(enum.Enum):
    """Solver of the linear least-squares problem."""

    LSTSQ = "lstsq"                 #: SVD-based linear least squares
    TRUST_REGION = "trust-region"   #: scipy.optimize.least_squares, method 'trf'


class Selection(enum.Enum):
    """Term selection strategy."""

    RANKED = "ranked"    #: groups in IFFD-importance order, best term first (the paper's way)
    GREEDY = "greedy"    #: best held-out improvement at each step
    ALL = "all"          #: every candidate term, no selection


@dataclass(frozen=True)
class FitStep:
    """One step of the term selection.

    Attributes
    ----------
    term : str
        The monomial tried.
    accepted : bool
        Whether it was kept.
    n_terms : int
        Terms in the model after this step.
    vaf : float
        Held-out VAF after this step [%].
    rmse : float
        Held-out RMSE after this step.
    """

    term: str
    accepted: bool
    n_terms: int
    vaf: float
    rmse: float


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


def _solve(A: np.ndarray, y: np.ndarray, method: FitMethod) -> np.ndarray:
    """Least-squares coefficients of the column-equilibrated matrix ``A``."""
    norms = np.linalg.norm(A, axis=0)
    norms[norms == 0.0] = 1.0
    B = A / norms
    c, *_ = np.linalg.lstsq(B, y, rcond=None)
    if method is FitMethod.TRUST_REGION:
        # ||B x - y||^2 = ||R x - Q^T y||^2 + const (B = QR, reduced): the same minimizer on a
        # square system, so each trust-region iteration costs O(n_terms^3), not O(n n_terms^2).
        Q, R = np.linalg.qr(B)
        z = Q.T @ y
        res = least_squares(lambda x: R @ x - z, np.zeros(B.shape[1]), jac=lambda x: R,
                            method="trf", ftol=1e-12, xtol=1e-12, gtol=1e-12, max_nfev=500)
        c = res.x
    return c / norms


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


def _finite_rows(X, y):
    ok = np.isfinite(y) & np.all(np.isfinite(X), axis=1)
    return X[ok], y[ok], int(np.count_nonzero(~ok))


def fit_polynomial(
    X,
    y,
    *,
    candidates: CandidateSet,
    ranking: Sequence[int] | None = None,
    target_vaf: float = 99.0,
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
        Held-out VAF at which selection stops [%].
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
    X = check_array("X", X, ndim=2)
    y = np.asarray(y, dtype=float).reshape(-1)
    if X.shape[1] != _N_VAR or X.shape[0] != y.shape[0]:
        raise InputError("X", f"X must be (n, {_N_VAR}) with n = len(y); got {X.shape} and "
                              f"{y.shape}")
    if not isinstance(candidates, CandidateSet) or candidates.n_terms == 0:
        raise InputError("candidates", "candidates must be a non-empty CandidateSet")
    method, selection = FitMethod(method), Selection(selection)
    check_range("target_vaf", target_vaf, None, 100.0)
    X, y, n_drop = _finite_rows(X, y)
    Xt, yt, Xv, yv = _split(X, y, validation, seed)
    Xv, yv, n_drop_v = _finite_rows(Xv, yv)
    n_drop += n_drop_v
    if Xt.shape[0] < 1 or Xv.shape[0] < 1:
        raise InputError("X", "no finite training or held-out points")
    P = candidates.powers
    if P[:, MACH_INDEX].min() < 0 and (np.any(Xt[:, MACH_INDEX] <= 0)
                                       or np.any(Xv[:, MACH_INDEX] <= 0)):
        raise InputError("mach", "Mach must be > 0 for candidates with negative Mach powers")
    if bounds is None:
        allx = np.vstack([Xt, Xv])
        scale = np.max(np.abs(allx), axis=0)
    else:
        b = check_array("bounds", bounds, shape=(_N_VAR, 2))
        scale = np.max(np.abs(b), axis=1)
    scale = np.where(scale > 0.0, scale, 1.0)
    At = monomial_matrix(P, Xt / scale)
    Av = monomial_matrix(P, Xv / scale)
    limit = candidates.n_terms if max_terms is None else int(max_terms)
    if limit < 1:
        raise InputError("max_terms", f"max_terms = {max_terms} must be >= 1")
    yv_norm2 = float(yv @ yv)
    exact_floor = 1e-26 * max(yv_norm2, 1e-300)

    def sse(cols):
        c = _solve(At[:, cols], yt, FitMethod.LSTSQ)
        r = yv - Av[:, cols] @ c
        return float(r @ r)

    def vaf_of(s):
        return (1.0 - s / yv_norm2) * 100.0 if yv_norm2 > 0 else (100.0 if s == 0 else -np.inf)

    history: list[FitStep] = []
    order = order_by_ranking(candidates, ranking)
    chosen: list[int] = []
    current = yv_norm2  # the empty model predicts zero
    if selection is Selection.ALL:
        chosen = list(order[:limit])
    else:
        groups = (_groups(candidates, ranking, order) if selection is Selection.RANKED
                  else [[int(t) for t in order]])

        def done():
            return (len(chosen) >= limit or vaf_of(current) >= target_vaf
                    or current <= exact_floor)

        def log(t, accepted, label=""):
            history.append(FitStep(label + monomial_name(P[t]), accepted, len(chosen),
                                   vaf_of(current), float(np.sqrt(current / len(yv)))))

        for group in groups:                       # forward, group by group
            remaining = list(group)
            while remaining and not done():
                errs = [sse(chosen + [t]) for t in remaining]
                k = int(np.argmin(errs))
                t = remaining.pop(k)
                keep = errs[k] < current * (1.0 - min_improvement)
                if keep:
                    chosen.append(t)
                    current = errs[k]
                log(t, bool(keep))
                if not keep:
                    break
        # Stepwise refinement (Efroymson 1960) when the target is not met: add the best
        # candidate of all, then drop terms that no longer matter, a bounded number of times.
        for _ in range(2 * candidates.n_terms):
            if done():
                break
            pool = [int(t) for t in order if int(t) not in chosen]
            if not pool:
                break
            errs = [sse(chosen + [t]) for t in pool]
            k = int(np.argmin(errs))
            if not errs[k] < current * (1.0 - min_improvement):
                break
            chosen.append(pool[k])
            current = errs[k]
            log(pool[k], True)
            while len(chosen) > 1:
                errs = [sse([u for u in chosen if u != t]) for t in chosen]
                k = int(np.argmin(errs))
                if not (errs[k] <= current * (1.0 + 0.1 * min_improvement)
                        or errs[k] <= exact_floor):
                    break
                t = chosen.pop(k)
                current = errs[k]
                log(t, False, "drop ")
    if not chosen:
        chosen = [int(order[0])]
    cols = np.array(chosen)
    c_scaled = _solve(At[:, cols], yt, method)
    sub = At[:, cols]
    norms = np.linalg.norm(sub, axis=0)
    norms[norms == 0.0] = 1.0
    condition = float(np.linalg.cond(sub / norms))
    poly = Polynomial(c_scaled, P[cols]).scaled(1.0 / scale)
    # sum c_s prod (x/f)^p = sum (c_s prod f^-p) x^p: the physical coefficients
    metrics = fit_metrics(yv, poly.evaluate(*Xv.T))
    train = fit_metrics(yt, poly.evaluate(*Xt.T))
    sel = CandidateSet(P[cols], candidates.name)
    scale = scale.copy()
    scale.flags.writeable = False
    return PolynomialFit(polynomial=poly, metrics=metrics, train_metrics=train,
                         terms=sel.names, selected=sel, history=tuple(history),
                         target_met=bool(metrics.vaf >= target_vaf), scale=scale,
                         condition=condition, method=method, n_dropped=n_drop)


@dataclass(frozen=True, eq=False)
class GradientData:
    """Values and partial derivatives of the original model at some points, for a
    gradient-enhanced fit (:func:`gradient_enhanced_fit`).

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


def gradient_enhanced_fit(fit: PolynomialFit, X, y, data: GradientData, *, weight: float,
                          validation: tuple, target_vaf: float) -> PolynomialFit:
    """Refit the selected terms of ``fit`` to values and derivatives (Hermite least squares).

    The coefficients minimize, in the scaled variables ``s = x / f`` of ``fit``,

    ``sum_i (p(s_i) - y_i)^2 + w^2 sum_k [(p(s_k) - y_k)^2 + sum_j (dp/ds_j(s_k) - f_j g_kj)^2]``

    over the training points i and the points k of ``data`` (gradient-enhanced polynomial
    regression: Roderick, Anitescu & Fischer 2010, *Nucl. Sci. Eng.* 164, 122-139, their
    "polynomial regression with derivative information"), with
    ``w^2 = weight * n / (6 m)``: ``weight`` is the share of the derivative rows relative to
    the ``n`` value rows (6 rows per point of ``data``: value and five partials).  The term
    structure is kept, so the model-file format does not change.

    Parameters
    ----------
    fit : PolynomialFit
        The fit whose terms (``fit.selected``) and scaling (``fit.scale``) are kept.
    X, y : array_like
        Its training points (n, 5) and responses (n,); non-finite rows are dropped.
    data : GradientData
        Values and partial derivatives of the original model.
    weight : float
        Relative weight of ``data``, >= 0 (0 reproduces the plain least-squares fit).
    validation : (X_val, y_val)
        Held-out points for the metrics.
    target_vaf : float
        Held-out VAF target [%] (``target_met``).

    Returns
    -------
    PolynomialFit
        Same terms and history; new coefficients, metrics and condition number.
    """
    w2 = check_range("weight", weight, 0.0, None)
    X = check_array("X", X, ndim=2)
    y = np.asarray(y, dtype=float).reshape(-1)
    X, y, _ = _finite_rows(X, y)
    Xv, yv, _ = _finite_rows(check_array("validation X", validation[0], ndim=2),
                             np.asarray(validation[1], dtype=float).reshape(-1))
    P, f = fit.selected.powers, np.asarray(fit.scale, dtype=float)
    rows, rhs = [monomial_matrix(P, X / f)], [y]
    if data.n_points and w2 > 0.0:
        w = np.sqrt(w2 * X.shape[0] / (6.0 * data.n_points))
        S = data.points / f
        D = monomial_gradient_matrix(P, S)                 # (m, 5, terms): d/ds_j
        rows += [w * monomial_matrix(P, S)] + [w * D[:, j, :] for j in range(_N_VAR)]
        rhs += [w * data.values] + [w * f[j] * data.gradients[:, j] for j in range(_N_VAR)]
    A, b = np.vstack(rows), np.concatenate(rhs)
    c_scaled = _solve(A, b, fit.method)
    norms = np.linalg.norm(A, axis=0)
    norms[norms == 0.0] = 1.0
    poly = Polynomial(c_scaled, P).scaled(1.0 / f)
    metrics = fit_metrics(yv, poly.evaluate(*Xv.T))
    return dataclasses.replace(
        fit, polynomial=poly, metrics=metrics, train_metrics=fit_metrics(y, poly.evaluate(*X.T)),
        target_met=bool(metrics.vaf >= target_vaf), condition=float(np.linalg.cond(A / norms)))
