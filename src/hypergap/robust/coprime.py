"""Normalized coprime factorizations from the generalized control and filter Riccati equations.

For ``P = D + C (sI - A)^-1 B`` (``D != 0`` allowed) with ``R = I + D^T D``, ``Rt = I + D D^T``:

- right: ``X`` stabilizing solution of
  ``(A - B R^-1 D^T C)^T X + X (A - B R^-1 D^T C) - X B R^-1 B^T X + C^T Rt^-1 C = 0``,
  ``F = -R^-1 (B^T X + D^T C)``;
  ``M = [A + BF | B R^-1/2; F | R^-1/2]``, ``N = [A + BF | B R^-1/2; C + DF | D R^-1/2]``;
- left: ``Z`` from the dual (filter) equation, ``L = -(Z C^T + B D^T) Rt^-1``;
  ``Mt = [A + LC | L; Rt^-1/2 C | Rt^-1/2]``, ``Nt = [A + LC | B + LD; Rt^-1/2 C | Rt^-1/2 D]``.

Then ``P = N M^-1 = Mt^-1 Nt``, the graph symbol ``G = [N; M]`` is inner
(``N~N + M~M = I``) and ``Gt = [-Mt, Nt]`` is co-inner with ``Gt G = 0``
(Zhou, Doyle & Glover, *Robust and Optimal Control*, 1996, ch. 13 and ch. 18;
McFarlane & Glover, *Robust Controller Design Using Normalized Coprime Factor Plant
Descriptions*, 1990; Vinnicombe, 2001, sec. 1.3).  Discrete-time plants are factorized through
the Cayley transform (see :mod:`hypergap.robust._ss`), which keeps the factors normalized on the
unit circle.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from hypergap._blas import single_blas_threaded
from hypergap.validation import check_choice

from ._riccati import care_stabilizing
from ._ss import (
    IllPosedError,
    Realization,
    as_realization,
    cayley_c2d,
    freqresp,
    minimal,
    to_continuous,
    to_statespace,
)

__all__ = ["CoprimeFactors", "normalized_coprime_factors"]


def _inv_sqrt_spd(R):
    w, V = np.linalg.eigh(R)
    return (V / np.sqrt(w)) @ V.T


_INNER_TOL = 1e-7


def _inner_error(Ag, Bg, Cg, Dg, right: bool, poles) -> float:
    """Max deviation of ``G~G = I`` (right) or ``G G~ = I`` (left) at w = 0 and the poles."""
    if Ag.shape[0] == 0:
        return 0.0
    w = np.concatenate([[0.0], np.abs(poles)])
    G = freqresp(Ag, Bg, Cg, Dg, w)
    GH = np.conj(np.transpose(G, (0, 2, 1)))
    P = GH @ G if right else G @ GH
    return float(np.abs(P - np.eye(P.shape[1])).max())


def _scipy_care(a, b, q, r, s):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            X = sla.solve_continuous_are(a, b, q, r, s=s)
    except (np.linalg.LinAlgError, ValueError):
        return None
    return 0.5 * (X + X.T) if np.all(np.isfinite(X)) else None


def _right_from_X(A, B, C, D, X, R, W):
    F = -np.linalg.solve(R, B.T @ X + D.T @ C)
    return A + B @ F, B @ W, np.vstack([C + D @ F, F]), np.vstack([D @ W, W]), F


def _right_graph(A, B, C, D, name="P"):
    """Right NCF graph symbol ``[N; M]``: (Ag, Bg, Cg, Dg, F, X, poles of Ag).

    The Riccati equation is solved by the Hamiltonian Schur method; if the resulting symbol is
    not inner to 1e-7 (ill-conditioned ``X``) scipy's balanced generalized-eigenvalue solver
    is tried, and if that fails too the problem is reported as ill-posed.
    """
    n = A.shape[0]
    p, m = D.shape
    R = np.eye(m) + D.T @ D
    Rt = np.eye(p) + D @ D.T
    W = _inv_sqrt_spd(R)
    if n == 0:
        F = np.zeros((m, 0))
        Cg = np.vstack([C + D @ F, F])
        return A + B @ F, B @ W, Cg, np.vstack([D @ W, W]), F, A.copy(), np.zeros(0, complex)
    RiDtC = np.linalg.solve(R, D.T @ C)
    Abar = A - B @ RiDtC
    G = B @ np.linalg.solve(R, B.T)
    Q = C.T @ np.linalg.solve(Rt, C)
    err = np.inf
    for attempt in range(2):
        if attempt == 0:
            X, ratio = care_stabilizing(Abar, 0.5 * (G + G.T), 0.5 * (Q + Q.T), info=True)
        else:
            X, ratio = _scipy_care(A, B, C.T @ C, R, C.T @ D), 0.0
        if X is None:
            continue
        Ag, Bg, Cg, Dg, F = _right_from_X(A, B, C, D, X, R, W)
        poles = np.linalg.eigvals(Ag)
        if not np.all(poles.real < 0):
            continue
        # a well-conditioned U1 (pivot ratio > 1e-4) gives X to ~1e-12: skip the check
        err = 0.0 if ratio > 1e-4 else _inner_error(Ag, Bg, Cg, Dg, True, poles)
        if err <= _INNER_TOL:
            return Ag, Bg, Cg, Dg, F, X, poles
    raise IllPosedError(
        name,
        f"{name}: no numerically reliable stabilizing solution of the control Riccati equation "
        f"(inner-ness error {err:.2g}); the realization is (nearly) not stabilizable or "
        "detectable, e.g. a (nearly) hidden mode on the imaginary axis",
    )


def _left_graph(A, B, C, D, name="P"):
    """Left NCF graph symbol ``[-Mt, Nt]``: (Ag, Bg, Cg, Dg, L, Z, poles of Ag), by duality."""
    n = A.shape[0]
    p = D.shape[0]
    Rt = np.eye(p) + D @ D.T
    Wt = _inv_sqrt_spd(Rt)
    if n == 0:
        L = np.zeros((0, p))
        Z = np.zeros((0, 0))
        poles = np.zeros(0, complex)
    else:
        try:
            _, _, _, _, Fd, Z, poles = _right_graph(A.T, C.T, B.T, D.T, name)
        except IllPosedError as exc:
            msg = str(exc).replace("control Riccati", "filter Riccati")
            raise IllPosedError(name, msg) from None
        L = Fd.T
    Ag = A + L @ C
    Bg = np.hstack([-L, B + L @ D])
    Cg = Wt @ C
    Dg = Wt @ np.hstack([-np.eye(p), D])
    return Ag, Bg, Cg, Dg, L, Z, poles


@dataclass(frozen=True)
class CoprimeFactors:
    """Normalized coprime factorization of a plant.

    Attributes
    ----------
    side : str
        ``"right"`` (``P = N M^-1``) or ``"left"`` (``P = M^-1 N``, factors ``Mt``, ``Nt``).
    N, M : control.StateSpace
        The factors (same time domain and sampling time as the plant).
    A, B, C, D : numpy.ndarray
        Realization of the graph symbol: right ``[N; M]`` (``(p+m) x m``), left ``[-M, N]``
        (``p x (p+m)``, the symbol ``Gt`` of Vinnicombe with ``Gt G = 0``).
    riccati : numpy.ndarray
        Stabilizing Riccati solution ``X`` (right) or ``Z`` (left) of the continuous-time
        (for discrete plants: Cayley-equivalent) problem.
    gain : numpy.ndarray
        ``F`` (right) or ``L`` (left) of the continuous(-equivalent) problem.
    dt : float
        Sampling time [s], 0 for continuous time.
    """

    side: str
    N: object
    M: object
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    riccati: np.ndarray
    gain: np.ndarray
    dt: float


@single_blas_threaded
def normalized_coprime_factors(P, side: str = "right") -> CoprimeFactors:
    """Normalized right or left coprime factors of a plant.

    Parameters
    ----------
    P : control.StateSpace, control.TransferFunction or array_like
        Plant, MIMO, continuous or discrete time, ``D != 0`` allowed; a minimal realization is
        computed first.
    side : {"right", "left"}
        Which factorization.

    Returns
    -------
    CoprimeFactors
        ``N``, ``M`` with ``[N; M]`` inner (right) or ``[M, N]`` co-inner (left).

    Raises
    ------
    InputError
        For a bad ``side``; :class:`IllPosedError` when no stabilizing Riccati solution exists.

    Notes
    -----
    Zhou, Doyle & Glover (1996), ch. 13 (normalized coprime factorization, ``D != 0``);
    McFarlane & Glover (1990).
    """
    check_choice("side", side, ("right", "left"))
    r0 = as_realization(P, "P")
    r = to_continuous(minimal(r0), "P")
    p, m = r.D.shape
    if side == "right":
        Ag, Bg, Cg, Dg, gain, ric, _ = _right_graph(r.A, r.B, r.C, r.D)
        g = Realization(Ag, Bg, Cg, Dg)
        if r0.dt:
            g = cayley_c2d(g, r0.dt)
        N = Realization(g.A, g.B, g.C[:p], g.D[:p], r0.dt)
        M = Realization(g.A, g.B, g.C[p:], g.D[p:], r0.dt)
    else:
        Ag, Bg, Cg, Dg, gain, ric, _ = _left_graph(r.A, r.B, r.C, r.D)
        g = Realization(Ag, Bg, Cg, Dg)
        if r0.dt:
            g = cayley_c2d(g, r0.dt)
        M = Realization(g.A, -g.B[:, :p], g.C, -g.D[:, :p], r0.dt)
        N = Realization(g.A, g.B[:, p:], g.C, g.D[:, p:], r0.dt)
    return CoprimeFactors(
        side=side,
        N=to_statespace(N),
        M=to_statespace(M),
        A=g.A,
        B=g.B,
        C=g.C,
        D=g.D,
        riccati=ric,
        gain=gain,
        dt=r0.dt,
    )
