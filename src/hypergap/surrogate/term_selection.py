"""The term selection of :func:`hypergap.surrogate.fitting.fit_polynomial`: the held-out
squared error of every candidate fit from one QR factorization (:class:`TermSelector`), the
least-squares solve it is checked against (:func:`solve_least_squares`) and the step log
(:class:`FitStep`).  The procedure is described in :mod:`hypergap.surrogate.fitting`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_triangular
from scipy.optimize import least_squares

from hypergap.surrogate.candidates import monomial_name
from hypergap.surrogate.fit_options import FitMethod

__all__ = ["FitStep", "ReferenceSelector", "TermSelector", "solve_least_squares"]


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


def solve_least_squares(A: np.ndarray, y: np.ndarray, method: FitMethod) -> np.ndarray:
    """Least-squares coefficients of ``A c = y`` solved on the column-equilibrated matrix
    (:mod:`hypergap.surrogate.fitting` docstring, step 3)."""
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


class TermSelector:
    """The term selection of :func:`~hypergap.surrogate.fitting.fit_polynomial` (its module
    docstring, step 2): the chosen columns of the scaled design matrices, the held-out squared
    error and the step log.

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


class ReferenceSelector(TermSelector):
    """:class:`TermSelector` with one fresh least-squares solve per candidate
    (:meth:`TermSelector.sse`): the selection before the QR updates, kept as the reference
    the tests and ``benchmarks/bench_surrogate.py`` compare against."""

    def sse_added(self, candidates) -> np.ndarray:
        return np.array([self.sse(self.chosen + [int(t)]) for t in candidates])

    def sse_dropped(self) -> np.ndarray:
        return np.array([self.sse([u for u in self.chosen if u != t]) for t in self.chosen])
