"""Normalized coprime factor stability margin ``b(P, K)`` and the optimal margin ``b_opt(P)``.

``b(P, K) = ||[I; K] (I + P K)^-1 [I, P]||_inf^-1`` for the negative-feedback loop
``u = -K y`` (MATLAB ``ncfmargin`` default ``sign = -1``), and 0 if the loop is not internally
stable (Vinnicombe, *Uncertainty and Feedback*, 2001, sec. 2.3; Zhou, Doyle & Glover, *Robust
and Optimal Control*, 1996, ch. 18; McFarlane & Glover, 1990).  For positive feedback
``u = +K y`` (``sign = +1``, as ``ncfsyn`` controllers) the margin is ``b(P, -K)`` in the
negative convention.  Internal stability is decided from the eigenvalues of the closed-loop
realization built from minimal realizations of ``P`` and ``K``.

``b_opt(P) = sup_K b(P, K) = (1 + lambda_max(X Z))^-1/2`` with ``X``, ``Z`` the stabilizing
solutions of the generalized control and filter Riccati equations of the normalized coprime
factorization (Glover & McFarlane, IEEE TAC 34, 1989; Zhou, Doyle & Glover, 1996, ch. 18).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.validation import InputError, check_choice, check_range

from ._ss import (
    Realization,
    as_realization,
    minimal,
    to_continuous,
    warp_from_continuous,
)
from .coprime import _left_graph, _right_graph
from .norms import hinf_stable

__all__ = ["NcfMargin", "OptimalNcfMargin", "ncf_margin", "optimal_ncf_margin"]


@dataclass(frozen=True)
class NcfMargin:
    """Normalized coprime factor stability margin.

    Attributes
    ----------
    value : float
        ``b(P, K)`` in [0, 1] (from the upper bound of the H-infinity norm, so it never
        overstates the margin); 0 when the loop is not internally stable or ill-posed.
    peak_frequency : float
        Frequency [rad/s] where the closed-loop gain peaks (``nan`` if unstable).
    stable : bool
        Whether the closed loop is internally stable.
    upper : float
        ``1 / (achieved closed-loop gain)`` (``value <= b <= upper``).
    """

    value: float
    peak_frequency: float
    stable: bool
    upper: float

    def __float__(self) -> float:
        return float(self.value)


@dataclass(frozen=True)
class OptimalNcfMargin:
    """Optimal normalized coprime factor margin ``b_opt`` (``float(result)`` gives it).

    Attributes
    ----------
    value : float
        ``b_opt = (1 + lambda_max(X Z))^-1/2``.
    hankel_norm : float
        ``||[Nt, Mt]||_H = sqrt(1 - b_opt^2)``.
    """

    value: float
    hankel_norm: float

    def __float__(self) -> float:
        return float(self.value)


def _closed_loop(P: Realization, K: Realization):
    """Realization of ``[I; K](I + PK)^-1 [I, P]`` (continuous), or ``None`` if ill-posed."""
    Ap, Bp, Cp, Dp = P.A, P.B, P.C, P.D
    Ak, Bk, Ck, Dk = K.A, K.B, K.C, K.D
    p, m = Dp.shape
    n_p, n_k = Ap.shape[0], Ak.shape[0]
    Ip = np.eye(p)
    Emat = Ip + Dp @ Dk
    sv = np.linalg.svd(Emat, compute_uv=False)
    if sv[-1] <= 1e-12 * max(1.0, sv[0]):
        return None
    E = np.linalg.inv(Emat)
    # e = Ce x + De w, with x = [xp; xk], w = [w1; w2]
    Ce = E @ np.hstack([Cp, -Dp @ Ck])
    De = E @ np.hstack([Ip, Dp])
    Z0 = np.hstack([np.zeros((m, n_p)), Ck])
    Cv = -Z0 - Dk @ Ce
    Dv = np.hstack([np.zeros((m, p)), np.eye(m)]) - Dk @ De
    n = n_p + n_k
    A = np.zeros((n, n))
    A[:n_p, :n_p] = Ap
    A[n_p:, n_p:] = Ak
    A[:n_p, :] += Bp @ Cv
    A[n_p:, :] += Bk @ Ce
    B = np.vstack([Bp @ Dv, Bk @ De])
    C = np.vstack([Ce, Z0 + Dk @ Ce])
    D = np.vstack([De, Dk @ De])
    return A, B, C, D


def _prepare_pair(P, K, sign):
    rp = as_realization(P, "P")
    rk = as_realization(K, "K")
    if sign not in (-1, 1):
        check_choice("sign", sign, (-1, 1))
    p, m = rp.D.shape
    if rk.D.shape != (m, p):
        raise InputError(
            "K", f"K must be {m}x{p} for a {p}x{m} plant, got {rk.D.shape[0]}x{rk.D.shape[1]}"
        )
    if rk.dt and not rp.dt:
        rp = Realization(rp.A, rp.B, rp.C, rp.D, rk.dt) if rp.A.shape[0] == 0 else rp
    if rp.dt and not rk.dt and rk.A.shape[0] == 0:
        rk = Realization(rk.A, rk.B, rk.C, rk.D, rp.dt)
    if rp.dt != rk.dt:
        raise InputError("K", f"P has sampling time {rp.dt} s but K has {rk.dt} s")
    dt = rp.dt
    rp = to_continuous(minimal(rp), "P")
    rk = to_continuous(minimal(rk), "K")
    if sign == 1:
        rk = Realization(rk.A, rk.B, -rk.C, -rk.D)
    return rp, rk, dt


def ncf_margin_arrays(rp: Realization, rk: Realization, dt: float, tol: float) -> NcfMargin:
    """``b(P, K)`` for continuous(-equivalent) minimal realizations (negative feedback)."""
    cl = _closed_loop(rp, rk)
    if cl is None:
        return NcfMargin(0.0, np.nan, False, 0.0)
    A = cl[0]
    if A.shape[0]:
        ev = np.linalg.eigvals(A)
        if np.any(ev.real >= -1e-10 * max(1.0, np.abs(A).max())):
            return NcfMargin(0.0, np.nan, False, 0.0)
    else:
        ev = None
    lo, hi, w = hinf_stable(*cl, rtol=tol, seed=ev)
    return NcfMargin(
        float(min(1.0, 1.0 / hi)),
        float(warp_from_continuous(w, dt)),
        True,
        float(min(1.0, 1.0 / lo)),
    )


@single_blas_threaded
def ncf_margin(P, K, sign: int = -1, *, tol: float = 1e-6) -> NcfMargin:
    """Normalized coprime factor stability margin ``b(P, K)``.

    Parameters
    ----------
    P : control.StateSpace, control.TransferFunction or array_like
        Plant, ``p x m``, continuous or discrete.
    K : control.StateSpace, control.TransferFunction or array_like
        Controller, ``m x p``, same time domain.
    sign : {-1, +1}
        Feedback sign: ``-1`` for ``u = -K y`` (default, MATLAB ``ncfmargin``), ``+1`` for
        ``u = +K y``.
    tol : float
        Relative tolerance of the H-infinity norm.

    Returns
    -------
    NcfMargin

    Notes
    -----
    Vinnicombe (2001), sec. 2.3; Zhou, Doyle & Glover (1996), ch. 18.
    """
    tol = check_range("tol", tol, 0.0, 0.1, lo_open=True)
    rp, rk, dt = _prepare_pair(P, K, sign)
    return ncf_margin_arrays(rp, rk, dt, tol)


@single_blas_threaded
def optimal_ncf_margin(P) -> OptimalNcfMargin:
    """Optimal stability margin ``b_opt(P) = (1 + lambda_max(X Z))^-1/2``.

    Parameters
    ----------
    P : control.StateSpace, control.TransferFunction or array_like
        Plant, continuous or discrete (via the Cayley transform, which preserves ``b``).

    Returns
    -------
    OptimalNcfMargin
        ``float(result)`` is ``b_opt``.

    Notes
    -----
    Glover & McFarlane, IEEE TAC 34 (1989) 821-830; Zhou, Doyle & Glover (1996), ch. 18:
    ``b_opt = sqrt(1 - ||[Nt, Mt]||_H^2)``.
    """
    r = to_continuous(minimal(as_realization(P, "P")), "P")
    if r.A.shape[0] == 0:
        return OptimalNcfMargin(1.0, 0.0)
    X = _right_graph(r.A, r.B, r.C, r.D, "P")[5]
    Z = _left_graph(r.A, r.B, r.C, r.D, "P")[5]
    lam = float(np.max(np.real(np.linalg.eigvals(X @ Z))))
    lam = max(lam, 0.0)
    return OptimalNcfMargin(float(1.0 / np.sqrt(1.0 + lam)), float(np.sqrt(lam / (1.0 + lam))))
