"""H-infinity norm by Hamiltonian bisection (Bruinsma & Steinbuch 1990; Boyd & Balakrishnan 1990).

For a stable ``G = D + C (sI - A)^-1 B`` and ``gamma > sigma_max(D)``, ``gamma`` is a singular
value of ``G(j w)`` if and only if ``j w`` is an eigenvalue of the Hamiltonian

``H(gamma) = [[A - B R^-1 D^T C, -gamma B R^-1 B^T], [gamma C^T S^-1 C, -(A - B R^-1 D^T C)^T]]``

with ``R = D^T D - gamma^2 I`` and ``S = D D^T - gamma^2 I`` (Boyd, Balakrishnan & Kabamba,
Math. Control Signals Systems 2, 1989).  The Bruinsma–Steinbuch iteration (Systems & Control
Letters 14, 1990) raises a lower bound ``gamma_lb`` (an achieved value ``sigma_max(G(j w))``)
by evaluating ``G`` at the midpoints of the imaginary-eigenvalue intervals of
``H((1 + 2 rtol) gamma_lb)``; it stops when that Hamiltonian has no imaginary eigenvalue, which
proves ``gamma_lb <= ||G||_inf < (1 + 2 rtol) gamma_lb``.  Convergence is quadratic.  The
seed values at ``w = 0``, ``w = inf`` (``sigma_max(D)``) and at the pole magnitudes only
initialize the lower bound; the supremum itself never comes from a grid, so peaks at 0, at
infinity or at sharp resonances are found.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded

from ._ss import as_realization, freqresp, to_continuous, warp_from_continuous

__all__ = ["HinfNorm", "hinf_norm"]

_MAX_ITER = 30


def sigma_max(A, B, C, D, omega):
    """Largest singular value of ``G(j omega)`` for a vector of frequencies (batched)."""
    G = freqresp(A, B, C, D, omega)
    if G.shape[1] == 1 or G.shape[2] == 1:
        return np.sqrt(np.sum(np.abs(G) ** 2, axis=(1, 2)))
    return np.linalg.svd(G, compute_uv=False)[:, 0]


def _imag_frequencies(ev, hscale):
    """Non-negative frequencies of (numerically) imaginary eigenvalues, sorted."""
    re = np.abs(ev.real)
    mag = np.abs(ev)
    on = re <= 1e-6 * (1.0 + mag) + 1e-10 * hscale
    w = np.abs(ev.imag[on])
    return np.unique(np.round(w, 14)) if w.size else w


def hinf_stable(A, B, C, D, *, rtol=1e-6, atol=0.0, seed=None):
    """H-infinity norm of a stable continuous realization (no stability check).

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        Stable continuous-time realization.
    rtol : float
        Relative tolerance: on return ``lower <= ||G||_inf <= upper``, ``upper <= (1 + 2 rtol)
        lower`` (or ``upper <= atol`` when the norm is below ``atol``).
    atol : float
        Absolute floor on the test level (for norms that may be exactly zero).
    seed : array_like, optional
        Poles of ``A`` (if known) used to seed the lower bound; computed if ``None``.

    Returns
    -------
    tuple
        ``(lower, upper, peak_frequency)``, frequency [rad/s] (``inf`` for a peak at infinity).
    """
    n = A.shape[0]
    dmax = np.linalg.norm(D, 2) if D.size else 0.0
    if n == 0:
        return dmax, dmax, np.inf
    if seed is None:
        seed = np.linalg.eigvals(A)
    seed = np.asarray(seed)
    w0 = np.concatenate([[0.0], np.abs(seed), np.abs(seed.imag[seed.imag > 0])])
    s0 = sigma_max(A, B, C, D, w0)
    k = int(np.argmax(s0))
    lb, wpk = float(s0[k]), float(w0[k])
    if dmax >= lb:
        lb, wpk = dmax, np.inf
    scale = max(1.0, np.abs(A).max())
    if atol <= 0.0:
        atol = 1e-14 * max(1.0, np.abs(B).max() * np.abs(C).max(), dmax)
    DtC = D.T @ C
    DDt = D @ D.T
    DtD = D.T @ D
    Ip = np.eye(D.shape[0])
    Im = np.eye(D.shape[1])
    gam = max((1.0 + 2.0 * rtol) * lb, atol)
    H = np.empty((2 * n, 2 * n))
    for _ in range(_MAX_ITER):
        gam = max((1.0 + 2.0 * rtol) * lb, atol)
        g2 = gam * gam
        R = DtD - g2 * Im
        S = DDt - g2 * Ip
        RiBt = np.linalg.solve(R, B.T)
        H11 = A - RiBt.T @ DtC  # R is symmetric: (R^-1 B^T)^T = B R^-1
        H12 = -gam * (B @ RiBt)
        H21 = gam * (C.T @ np.linalg.solve(S, C))
        H[:n, :n] = H11
        H[:n, n:] = H12
        H[n:, :n] = H21
        H[n:, n:] = -H11.T
        ev = np.linalg.eigvals(H)
        w = _imag_frequencies(ev, scale + np.abs(H12).max() + np.abs(H21).max())
        if w.size == 0:
            return lb, gam, wpk
        mids = 0.5 * (w[1:] + w[:-1]) if w.size > 1 else w
        sm = sigma_max(A, B, C, D, mids)
        j = int(np.argmax(sm))
        if sm[j] <= lb * (1.0 + rtol):
            # numerically tangent crossing (or spurious near-axis eigenvalues): the peak is
            # within rounding of gam; widen the reported upper bound by one more tolerance step
            return lb, gam * (1.0 + rtol), wpk
        lb, wpk = float(sm[j]), float(mids[j])
    return lb, max((1.0 + 2.0 * rtol) * lb, atol), wpk


@dataclass(frozen=True)
class HinfNorm:
    """H-infinity norm with its bracket.

    Attributes
    ----------
    value : float
        Lower bound: an achieved ``sigma_max(G(j w))`` (``inf`` if unstable).
    upper : float
        Proven upper bound, ``upper <= (1 + 2 tol) value``.
    peak_frequency : float
        Frequency of the peak [rad/s] (``inf`` at infinity; for discrete systems the physical
        frequency, ``pi/dt`` at the Nyquist frequency).
    """

    value: float
    upper: float
    peak_frequency: float

    def __float__(self) -> float:
        return float(self.value)


@single_blas_threaded
def hinf_norm(sys, *, tol: float = 1e-6) -> HinfNorm:
    """H-infinity norm of a python-control system by Hamiltonian bisection.

    Parameters
    ----------
    sys : control.StateSpace, control.TransferFunction or array_like
        Continuous or discrete, MIMO.
    tol : float
        Relative tolerance of the bracket ``[value, upper]``.

    Returns
    -------
    HinfNorm
        ``value = upper = inf`` when the system has a pole in the closed right half plane
        (outside the open unit disc for discrete systems).

    Notes
    -----
    Bruinsma & Steinbuch, Systems & Control Letters 14 (1990) 287-293; Boyd & Balakrishnan,
    Systems & Control Letters 15 (1990) 1-7.
    """
    r0 = as_realization(sys, "sys")
    if r0.dt and r0.A.shape[0]:
        poles = np.linalg.eigvals(r0.A)
        if np.any(np.abs(poles) >= 1.0 - 1e-12):
            return HinfNorm(np.inf, np.inf, np.nan)
    r = to_continuous(r0, "sys")
    if r.A.shape[0]:
        poles = np.linalg.eigvals(r.A)
        if np.any(poles.real >= -1e-12 * max(1.0, np.abs(r.A).max())):
            return HinfNorm(np.inf, np.inf, np.nan)
    else:
        poles = None
    lo, hi, w = hinf_stable(r.A, r.B, r.C, r.D, rtol=tol, seed=poles)
    return HinfNorm(lo, hi, float(warp_from_continuous(w, r0.dt)))
