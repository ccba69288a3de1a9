"""Vinnicombe's nu-gap, the pointwise chordal distance and the Georgiou–Smith gap metric.

nu-gap (Vinnicombe, IEEE TAC 38, 1993; *Uncertainty and Feedback*, 2001, ch. 3): with ``G1``
the normalized right graph symbol of ``P1`` and ``Gt2`` the normalized left graph symbol of
``P2``,

``delta_nu(P1, P2) = ||Gt2 G1||_inf = sup_w ||(I + P2 P2*)^-1/2 (P2 - P1) (I + P1* P1)^-1/2||``

if ``det(G2~ G1)(j w) != 0`` for all ``w`` including infinity and
``wno det(G2~ G1) = 0``; otherwise ``delta_nu = 1``.

The winding condition is decided algebraically.  ``H = G2~ G1`` has the realization
``(A_H, B_H, C_H, D_H)`` built from the two graph symbols; its ``A_H`` is block triangular with
the stable ``A1 + B1 F1`` and the anti-stable ``-(A2 + B2 F2)^T`` on the diagonal, so ``H`` has
exactly ``n2`` poles in the open right half plane and none on the axis, whatever poles ``P1``
and ``P2`` have on the imaginary axis (integrators included).  For square ``H`` with
``D_H`` invertible, ``det H(s) = det D_H det(sI - A_H + B_H D_H^-1 C_H) / det(sI - A_H)`` for any
realization, so by the argument principle ``wno det H = Z_+ - n2`` with ``Z_+`` the number of
eigenvalues of ``A_H - B_H D_H^-1 C_H`` in the open right half plane, and ``det H(j w) = 0``
for some finite ``w`` if and only if one of them lies on the axis.  ``det H(inf) = 0`` if and
only if ``D_H = W2 (I + D2^T D1) W1`` is singular.  No frequency grid and no phase unwrapping.

Gap metric (Georgiou, Systems & Control Letters 11, 1988; Georgiou & Smith, IEEE TAC 35, 1990):
``delta_g = max(dir(P1, P2), dir(P2, P1))``, ``dir(P1, P2) = inf_{Q in H_inf} ||G1 - G2 Q||``.
Multiplying by the unitary ``[G2~; Gt2]`` turns it into the two-block problem
``inf_Q ||[G2~ G1 - Q; Gt2 G1]||``.  For ``gamma > ||Gt2 G1||`` let ``Y`` be the outer spectral
factor ``Y~ Y = gamma^2 I - (Gt2 G1)~ (Gt2 G1)``; the level ``gamma`` is achievable iff the
Hankel norm of the anti-stable part of ``G2~ G1 Y^-1`` is ``<= 1`` (Nehari; Zhou, Doyle & Glover,
1996, ch. 8 and 17).  ``gamma`` is found by bisection between ``||Gt2 G1||`` and 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from hypergap._blas import single_blas_threaded
from hypergap.validation import check_range

from ._plant import PlantData, check_compatible, plant_data
from ._riccati import care_stabilizing
from ._ss import freqresp, warp_from_continuous, warp_to_continuous
from .norms import hinf_stable

__all__ = ["GapMetricResult", "NuGapResult", "chordal_distance", "gap_metric", "nu_gap"]

_AXIS_RTOL = 1e-8
_ATOL = 1e-12
_GALLOP = (1e-3, 1e-2, 1e-1)  # relative steps above the lower bound tried before bisecting


def _series(outer, inner):
    """Realization of ``outer(s) @ inner(s)`` (``inner`` acts first)."""
    a1, b1, c1, d1 = inner
    a2, b2, c2, d2 = outer
    n1, n2 = a1.shape[0], a2.shape[0]
    A = np.empty((n1 + n2, n1 + n2))
    A[:n1, :n1] = a1
    A[:n1, n1:] = 0.0
    A[n1:, :n1] = b2 @ c1
    A[n1:, n1:] = a2
    B = np.vstack([b1, b2 @ d1])
    C = np.hstack([d2 @ c1, c2])
    return A, B, C, d2 @ d1


def _winding(Ga, Gb):
    """Algebraic winding test of ``det(Gb~ Ga)``: ``(ok, winding_number)``."""
    a1, b1, c1, d1 = Ga
    a2, b2, c2, d2 = Gb
    n1, n2 = a1.shape[0], a2.shape[0]
    DH = d2.T @ d1
    sv = np.linalg.svd(DH, compute_uv=False)
    if sv.size and sv[-1] <= 1e-10 * max(1.0, sv[0]):
        return False, 0  # det(G2~ G1)(inf) = 0
    if n1 + n2 == 0:
        return True, 0
    A = np.empty((n1 + n2, n1 + n2))
    A[:n1, :n1] = a1
    A[:n1, n1:] = 0.0
    A[n1:, :n1] = -c2.T @ c1
    A[n1:, n1:] = -a2.T
    B = np.vstack([b1, -c2.T @ d1])
    C = np.hstack([d2.T @ c1, b2.T])
    Az = A - B @ np.linalg.solve(DH, C)
    z = np.linalg.eigvals(Az)
    near = np.abs(z.real) <= _AXIS_RTOL * np.maximum(1.0, np.abs(z))
    on_axis = False
    if np.any(near):
        # a zero within rounding of the axis is genuine only if det(G2~ G1) really vanishes
        # there (sigma_min(G2~ G1)(jw) ~ 0, i.e. chordal distance 1); otherwise it nearly
        # cancels a pole of a graph symbol close to the axis and is counted by its sign
        Hw = freqresp(A, B, C, DH, np.abs(z.imag[near]))
        smin = np.linalg.svd(Hw, compute_uv=False)[:, -1]
        on_axis = bool(np.any(smin <= 1e-8))
    wno = int(np.count_nonzero(z.real > 0)) - n2
    return (not on_axis) and wno == 0, wno


def _nu_core(Pa: PlantData, Pb: PlantData, rtol: float):
    """nu-gap pieces for ``(Pa, Pb)``: (ok, wno, chordal_lo, chordal_hi, peak_w_continuous)."""
    Ga = Pa.right
    ok, wno = _winding(Ga, Pb.right)
    S = _series(Pb.left, Ga)
    seed = np.concatenate([Pa.right_poles, Pb.left_poles])
    lo, hi, w = hinf_stable(*S, rtol=rtol, atol=_ATOL, seed=seed)
    return ok, wno, min(lo, 1.0), min(hi, 1.0), w


@dataclass(frozen=True)
class NuGapResult:
    """Vinnicombe nu-gap of two plants.

    Attributes
    ----------
    value : float
        ``delta_nu`` in [0, 1] (lower end of the bracket: an achieved chordal distance, or 1
        when the winding condition fails).
    peak_frequency : float
        Frequency [rad/s] of the largest chordal distance (``inf`` at infinity; physical
        frequency for discrete plants).  Reported also when the winding condition fails.
    winding_ok : bool
        ``det(G2~ G1)`` has no zero on the imaginary axis or at infinity and winding number 0.
    winding_number : int
        Winding number of ``det(G2~ G1)`` (number of its right-half-plane zeros minus poles).
    chordal_max : float
        ``sup_w kappa(P1(jw), P2(jw))`` (lower end of its bracket), whatever the winding.
    upper : float
        Proven upper bound on ``delta_nu`` (``value <= delta_nu <= upper``).
    tol : float
        Relative tolerance used for the H-infinity norm.
    """

    value: float
    peak_frequency: float
    winding_ok: bool
    winding_number: int
    chordal_max: float
    upper: float
    tol: float

    def __float__(self) -> float:
        return float(self.value)


def _nu_result(Pa, Pb, tol) -> NuGapResult:
    if Pb._left is None and Pa._left is not None:
        # delta_nu is symmetric: use the plant whose left factor is already cached as Pb;
        # wno det(G1~ G2) = -wno det(G2~ G1) (complex conjugate on the axis)
        ok, wno, lo, hi, w = _nu_core(Pb, Pa, tol)
        wno = -wno
    else:
        ok, wno, lo, hi, w = _nu_core(Pa, Pb, tol)
    w = float(warp_from_continuous(w, Pa.dt))
    if ok:
        return NuGapResult(float(lo), w, True, wno, float(lo), float(hi), tol)
    return NuGapResult(1.0, w, False, wno, float(lo), 1.0, tol)


@single_blas_threaded
def nu_gap(P1, P2, *, tol: float = 1e-6) -> NuGapResult:
    """Vinnicombe nu-gap ``delta_nu(P1, P2)``.

    Parameters
    ----------
    P1, P2 : control.StateSpace, control.TransferFunction or array_like
        Plants with equal dimensions and sampling time (MIMO, continuous or discrete).
    tol : float
        Relative tolerance of the H-infinity norm (Hamiltonian bisection), in (0, 0.1].

    Returns
    -------
    NuGapResult

    Notes
    -----
    Vinnicombe, *Uncertainty and Feedback*, 2001, Def. 3.1 and ch. 3; Vinnicombe, IEEE TAC 38
    (1993) 1371-1383.  The H-infinity norm is computed by the Bruinsma–Steinbuch iteration and
    the winding condition by counting zeros of a realization of ``G2~ G1`` (see module notes).
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    a = plant_data(P1, "P1")
    b = plant_data(P2, "P2")
    check_compatible(a, b)
    return _nu_result(a, b, tol)


@single_blas_threaded
def chordal_distance(P1, P2, omega) -> np.ndarray:
    """Pointwise chordal distance ``kappa(P1(jw), P2(jw))`` (vectorized over ``omega``).

    ``kappa = sigma_max((I + P2 P2*)^-1/2 (P2 - P1) (I + P1* P1)^-1/2) = sigma_max(Gt2 G1)``,
    evaluated through the normalized graph symbols so that it is finite and continuous at poles
    on the imaginary axis (Vinnicombe, 2001, sec. 3.1).

    Parameters
    ----------
    P1, P2 : control.StateSpace, control.TransferFunction or array_like
        Plants with equal dimensions and sampling time.
    omega : array_like
        Frequencies [rad/s], any shape, non-negative; ``inf`` allowed.  For discrete plants
        ``z = exp(j omega dt)``.

    Returns
    -------
    numpy.ndarray
        ``kappa`` in [0, 1], same shape as ``omega``.
    """
    om = np.asarray(omega, dtype=float)
    check_range("omega", om, 0.0, np.inf)  # inf allowed: the D term
    a = plant_data(P1, "P1")
    b = plant_data(P2, "P2")
    check_compatible(a, b)
    wc = warp_to_continuous(om.ravel(), a.dt)
    G1 = freqresp(*a.right, wc)
    Gt2 = freqresp(*b.left, wc)
    K = Gt2 @ G1
    s = np.linalg.svd(K, compute_uv=False)[:, 0]
    return np.minimum(s, 1.0).reshape(om.shape)


# --------------------------------------------------------------------------------------------
# gap metric
# --------------------------------------------------------------------------------------------


def _inv_sqrt_spd(R):
    w, V = np.linalg.eigh(R)
    return (V / np.sqrt(w)) @ V.T


class _DirectedGap:
    """Two-block test ``inf_Q ||[G2~ G1 - Q; Gt2 G1]|| <= gamma`` for fixed plants."""

    def __init__(self, Pa: PlantData, Pb: PlantData, rtol: float):
        # balanced coordinates of the (co-)inner symbols: the spectral-factor Riccati equation,
        # the Sylvester equation and the gramians below are then independent of the plant's
        # state scaling (in the plant's coordinates an altitude state in m next to angles in rad
        # gave gramians with condition 1e10 and spurious "no stabilizing solution" answers,
        # i.e. a non-monotone feasibility test and a wrong bisection result)
        self.G1 = Pa.right_balanced
        a2, b2, c2, d2 = Pb.right_balanced
        self.a2, self.b2, self.c2, self.d2 = a2, b2, c2, d2
        self.S = _series(Pb.left_balanced, self.G1)
        seed = np.concatenate([Pa.right_poles, Pb.left_poles])
        self.s_lo, self.s_hi, _ = hinf_stable(*self.S, rtol=rtol, atol=_ATOL, seed=seed)
        n2 = a2.shape[0]
        # observability gramian of the mirror of the anti-stable part (independent of gamma)
        self.Qo = sla.solve_continuous_lyapunov(a2, -b2 @ b2.T) if n2 else np.zeros((0, 0))

    def feasible(self, gam: float) -> bool:
        if gam <= self.s_lo:
            return False
        As, Bs, Cs, Ds = self.S
        m = Bs.shape[1]
        Rg = gam * gam * np.eye(m) - Ds.T @ Ds
        try:
            np.linalg.cholesky(Rg)
        except np.linalg.LinAlgError:
            return False
        RiDtC = np.linalg.solve(Rg, Ds.T @ Cs)
        Abar = As + Bs @ RiDtC
        G = -Bs @ np.linalg.solve(Rg, Bs.T)
        Q = Cs.T @ Cs + Cs.T @ Ds @ RiDtC
        X = care_stabilizing(Abar, 0.5 * (G + G.T), 0.5 * (Q + Q.T))
        if X is None:
            return False
        F = np.linalg.solve(Rg, Bs.T @ X + Ds.T @ Cs)
        Wr = _inv_sqrt_spd(Rg)
        Yinv = (As + Bs @ F, Bs @ Wr, F, Wr)
        Aw, Bw, Cw, Dw = _series(self.G1, Yinv)  # W = G1 Y^-1, stable
        n2 = self.a2.shape[0]
        if n2 == 0:
            return True  # G2~ G1 Y^-1 has no anti-stable part
        # anti-stable part of G2~ W: G2~ = (-a2^T, -c2^T, b2^T, d2^T)
        Aa = -self.a2.T
        Ba = -self.c2.T
        Pi = sla.solve_sylvester(Aa, -Aw, -Ba @ Cw)
        Bp = Ba @ Dw - Pi @ Bw
        # mirror (a2^T, Bp, -b2^T) is stable: controllability gramian
        Pc = sla.solve_continuous_lyapunov(self.a2.T, -Bp @ Bp.T)
        h2 = np.max(np.real(np.linalg.eigvals(Pc @ self.Qo)))
        return bool(h2 < 1.0)

    def solve(self, rtol: float):
        lo = max(min(self.s_lo, 1.0), _ATOL)
        # common case: the directed gap equals ||Gt2 G1|| (e.g. close plants); one test settles it
        first = min(1.0 - 1e-12, max(self.s_hi, lo) * (1.0 + rtol))
        if first > lo and self.feasible(first):
            hi = first
        else:
            lo = max(lo, first)
            hi = None
            # galloping: the directed gap is usually just above ||Gt2 G1|| (by 1e-4..1e-3
            # relative for neighbouring flight conditions), so bracket it before bisecting
            for step in _GALLOP:
                g = lo * (1.0 + step)
                if g >= 1.0 - 1e-12:
                    break
                if self.feasible(g):
                    hi = g
                    break
                lo = g
            if hi is None:
                hi = 1.0
                if not self.feasible(hi * (1.0 - 1e-12)):
                    return 1.0, 1.0
        while hi - lo > rtol * hi + _ATOL:
            mid = np.sqrt(lo * hi)
            if self.feasible(mid):
                hi = mid
            else:
                lo = mid
        return float(lo), float(hi)


@dataclass(frozen=True)
class GapMetricResult:
    """Georgiou–Smith gap metric of two plants.

    Attributes
    ----------
    value : float
        ``delta_g`` reported as the upper end of the bracket (as MATLAB ``gapmetric``).
    directed : tuple of float
        Upper bounds of the directed gaps ``(dir(P1, P2), dir(P2, P1))``.
    lower, upper : float
        Bracket ``lower <= delta_g <= upper``, ``upper - lower <= tol * upper`` (+1e-12).
    nu_gap : float
        ``delta_nu(P1, P2)`` computed on the way (``nu_gap <= lower``).
    tol : float
        Relative tolerance of the bisection and of the H-infinity norms.
    """

    value: float
    directed: tuple[float, float]
    lower: float
    upper: float
    nu_gap: float
    tol: float

    def __float__(self) -> float:
        return float(self.value)


@single_blas_threaded
def gap_metric(P1, P2, *, tol: float = 1e-5) -> GapMetricResult:
    """Gap metric ``delta_g(P1, P2)`` with both directed gaps, by bisection.

    Parameters
    ----------
    P1, P2 : control.StateSpace, control.TransferFunction or array_like
        Plants with equal dimensions and sampling time.
    tol : float
        Relative tolerance of the bisection, in (0, 0.1].

    Returns
    -------
    GapMetricResult
        Satisfies ``0 <= nu_gap <= lower <= upper <= 1``.

    Notes
    -----
    Georgiou, Systems & Control Letters 11 (1988) 253-257; Georgiou & Smith, IEEE TAC 35
    (1990) 673-686; two-block reduction and Nehari's theorem as in Zhou, Doyle & Glover (1996).
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    a = plant_data(P1, "P1")
    b = plant_data(P2, "P2")
    check_compatible(a, b)
    nu = _nu_result(a, b, tol)
    d12 = _DirectedGap(a, b, tol).solve(tol)
    d21 = _DirectedGap(b, a, tol).solve(tol)
    lower = max(d12[0], d21[0], nu.value)
    upper = max(d12[1], d21[1], lower)
    return GapMetricResult(upper, (d12[1], d21[1]), lower, upper, nu.value, tol)
