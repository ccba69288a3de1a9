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
from scipy.linalg import solve_triangular
from scipy.optimize import least_squares

from hypergap._blas import single_blas_threaded
from hypergap.surrogate.candidates import CandidateSet, monomial_name
from hypergap.surrogate.fit_options import TARGET_VAF, FitMethod, Selection
from hypergap.surrogate.metrics import FitMetrics, fit_metrics
from hypergap.surrogate.polynomial import (
    MACH_INDEX,
    Polynomial,
    monomial_matrix,
)
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import VARIABLES

__all__ = ["FitStep", "GradientData", "PolynomialFit", "fit_polynomial", "order_by_ranking"]

_N_VAR = len(VARIABLES)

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


def solve_least_squares(A: np.ndarray, y: np.ndarray, method: FitMethod) -> np.ndarray:
    """Least-squares coefficients of ``A c = y`` solved on the column-equilibrated matrix
    (module docstring, step 3)."""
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


class _Selector:
    """The term selection of :func:`fit_polynomial` (module docstring, step 2): the chosen
    columns of the scaled design matrices, the held-out squared error and the step log.

    Every selection step compares the held-out squared error of many least-squares fits that
    differ from the current one by one column.  They are evaluated together from one
    Householder QR factorization of the current (column-equilibrated) training matrix
    ``B_S = Q R`` (Golub & Van Loan, *Matrix Computations*, 4th ed., sections 5.2 and 6.5:
    adding or deleting a column of a least-squares problem):

    * adding a column ``b``: with ``e = b - Q Q^T b`` (projected twice, "twice is enough",
      Giraud et al. 2005, *Numer. Math.* 101, 87-100) and ``g = R^-1 Q^T b``, the new
      coefficient of ``b`` is ``gamma = e^T y / e^T e`` and the others change by
      ``-gamma g``, so the held-out residual becomes ``r_v - gamma (b_v - B_vS g)``;
    * deleting column ``j``: with ``M = (R^T R)^-1``, the coefficients change by
      ``-c_j M[:, j] / M_jj`` and the held-out residual becomes
      ``r_v + (c_j / M_jj) B_vS M[:, j]``.

    A column that is numerically in the span of the chosen ones (``||e||`` below the
    ``numpy.linalg.lstsq`` rank cut-off ``eps max(n, k) ||B||``) leaves the fit unchanged, as
    the minimum-norm solution does.  :meth:`sse` is the reference: one fresh
    :func:`solve_least_squares` per candidate (tests compare the two).
    """

    def __init__(self, At, yt, Av, yv, powers, *, limit: int, target_vaf: float):
        self.At, self.yt, self.Av, self.yv, self.powers = At, yt, Av, yv, powers
        norms = np.linalg.norm(At, axis=0)
        norms[norms == 0.0] = 1.0
        self.Bt, self.Bv = At / norms, Av / norms   # equilibrated, as solve_least_squares
        self.limit, self.target_vaf = limit, target_vaf
        self.yv_norm2 = float(yv @ yv)
        self.exact_floor = 1e-26 * max(self.yv_norm2, 1e-300)
        self.current = self.yv_norm2  # the empty model predicts zero
        self.chosen: list[int] = []
        self.history: list[FitStep] = []

    def sse(self, cols) -> float:
        """Held-out sum of squared errors of the least-squares fit on ``cols`` (reference)."""
        c = solve_least_squares(self.At[:, cols], self.yt, FitMethod.LSTSQ)
        r = self.yv - self.Av[:, cols] @ c
        return float(r @ r)

    def _current_fit(self):
        """QR of the chosen training columns, their coefficients and the held-out residual."""
        S = self.chosen
        Q, R = np.linalg.qr(self.Bt[:, S])
        c = _solve_upper(R, Q.T @ self.yt)
        rv = self.yv - self.Bv[:, S] @ c
        return Q, R, c, rv

    def sse_added(self, candidates) -> np.ndarray:
        """Held-out squared error of the fit on ``chosen + [t]`` for every ``t`` in
        ``candidates`` (class docstring), as one array operation."""
        T = list(candidates)
        Q, R, _, rv = self._current_fit()
        Bc, Bvc = self.Bt[:, T], self.Bv[:, T]
        W = Q.T @ Bc
        E = Bc - Q @ W
        W2 = Q.T @ E                 # second projection: orthogonal to working precision
        E -= Q @ W2
        W += W2
        e2 = np.einsum("ij,ij->j", E, E)
        k = len(self.chosen) + 1
        cutoff = np.finfo(float).eps * max(self.Bt.shape[0], k) * np.sqrt(k)  # ||B||_2 bound
        independent = np.sqrt(e2) > cutoff
        gamma = np.where(independent, (E.T @ self.yt) / np.where(independent, e2, 1.0), 0.0)
        G = _solve_upper(R, W)
        F = Bvc - self.Bv[:, self.chosen] @ G
        Rv = rv[:, None] - F * gamma[None, :]
        return np.einsum("ij,ij->j", Rv, Rv)

    def sse_dropped(self) -> np.ndarray:
        """Held-out squared error of the fit without each chosen term (class docstring)."""
        _, R, c, rv = self._current_fit()
        Rinv = _solve_upper(R, np.eye(R.shape[0]))
        M = Rinv @ Rinv.T
        H = self.Bv[:, self.chosen] @ M
        Rv = rv[:, None] + H * (c / np.diag(M))[None, :]
        return np.einsum("ij,ij->j", Rv, Rv)

    def vaf_of(self, s: float) -> float:
        """Held-out VAF [%] of a model with squared error ``s``."""
        n2 = self.yv_norm2
        return (1.0 - s / n2) * 100.0 if n2 > 0 else (100.0 if s == 0 else -np.inf)

    def done(self) -> bool:
        """Term limit, target VAF or an exact fit reached."""
        return (len(self.chosen) >= self.limit or self.vaf_of(self.current) >= self.target_vaf
                or self.current <= self.exact_floor)

    def log(self, t: int, accepted: bool, label: str = "") -> None:
        """Record a step: term ``t`` tried (``label`` prefixes its name), kept or not."""
        self.history.append(FitStep(label + monomial_name(self.powers[t]), accepted,
                                    len(self.chosen), self.vaf_of(self.current),
                                    float(np.sqrt(self.current / len(self.yv)))))

    def forward(self, groups: list[list[int]], min_improvement: float) -> None:
        """Group by group, the best remaining term enters while it improves enough."""
        for group in groups:
            remaining = list(group)
            while remaining and not self.done():
                errs = self.sse_added(remaining)
                k = int(np.argmin(errs))
                t = remaining.pop(k)
                keep = errs[k] < self.current * (1.0 - min_improvement)
                if keep:
                    self.chosen.append(t)
                    self.current = float(errs[k])
                self.log(t, bool(keep))
                if not keep:
                    break

    def stepwise(self, order: np.ndarray, min_improvement: float, rounds: int) -> None:
        """Stepwise refinement (Efroymson 1960) when the target is not met: add the best
        candidate of all, then drop terms that no longer matter, at most ``rounds`` times."""
        for _ in range(rounds):
            if self.done():
                break
            pool = [int(t) for t in order if int(t) not in self.chosen]
            if not pool:
                break
            errs = self.sse_added(pool)
            k = int(np.argmin(errs))
            if not errs[k] < self.current * (1.0 - min_improvement):
                break
            self.chosen.append(pool[k])
            self.current = float(errs[k])
            self.log(pool[k], True)
            self.drop_unneeded(min_improvement)

    def drop_unneeded(self, min_improvement: float) -> None:
        """Remove terms whose removal costs less than a tenth of ``min_improvement``."""
        while len(self.chosen) > 1:
            errs = self.sse_dropped()
            k = int(np.argmin(errs))
            if not (errs[k] <= self.current * (1.0 + 0.1 * min_improvement)
                    or errs[k] <= self.exact_floor):
                break
            t = self.chosen.pop(k)
            self.current = float(errs[k])
            self.log(t, False, "drop ")


def _solve_upper(R: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``R^-1 B`` for an upper-triangular ``R`` (back substitution)."""
    if R.shape[0] == 0:
        return np.zeros((0,) + B.shape[1:])
    return solve_triangular(R, B, lower=False)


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
    sel = _Selector(At, yt, Av, yv, P, limit=limit, target_vaf=target_vaf)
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
