"""Stacked kernels for many plants of one shape: minimality, graph symbols, winding, loops.

Each function takes stacks ``A (N, n, n)``, ``B (N, n, m)``, ``C (N, p, n)``, ``D (N, p, m)``
of continuous-time realizations and returns stacked results with a boolean ``ok`` per plant.
They follow the one-plant kernels (:func:`hypergap.robust._ss.minimal`,
:func:`hypergap.robust.coprime._right_graph`, :func:`hypergap.robust.gap._winding`,
:func:`hypergap.robust.margins._closed_loop`) formula for formula, with LAPACK called once on
the whole stack; where a plant needs a decision the stacked form cannot take the same way for
all plants (a rank profile that differs from the others', a Riccati solution that fails the
inner-ness check, a zero within rounding of the imaginary axis), ``ok`` is False and the
caller computes that plant with the one-plant kernel, which stays the reference.

The stabilizing Riccati solution is taken from the eigenvectors of the Hamiltonian of the
stable eigenvalues, ``X = U2 U1^-1`` (MacFarlane, Q. J. Mech. Appl. Math. 16, 1963; Potter,
SIAM J. Appl. Math. 14, 1966; Laub, IEEE TAC 24, 1979, whose Schur vectors the one-plant
kernel uses instead), because ``numpy.linalg.eig`` works on stacks and the ordered real Schur
form does not.  Eigenvectors can be ill-conditioned where Schur vectors are not, so every
stacked factorization is accepted only if its symbol is inner to ``_INNER_TOL`` at ``w = 0``
and at the pole magnitudes (the one-plant kernel's check, with a tighter tolerance).
"""

from __future__ import annotations

import numpy as np

from ._balance import system_scaling
from ._stacked_norms import freqresp_pairs

__all__ = ["closed_loop_many", "left_graph_many", "minimal_many", "right_graph_many",
           "series_many", "winding_many"]

_INNER_TOL = 1e-9  # the one-plant kernel accepts 1e-7 (coprime._INNER_TOL)
_AXIS_RTOL = 1e-12  # Hamiltonian eigenvalues this close to the axis: none stabilizing


def _t(X):
    return np.swapaxes(X, -1, -2)


def _staircase(A, B, C, tol):
    """Orthogonal controllability staircase of ``_ss._controllable_part`` on a stack.

    Returns the rotated ``(A, B, C)`` and ``full``: whether the plant is controllable by the
    rank profile shared with the other plants (a plant with another profile is not ``full``:
    the one-plant kernel decides it).
    """
    N, n = A.shape[0], A.shape[-1]
    A, B, C = A.copy(), B.copy(), C.copy()
    full = np.ones(N, dtype=bool)
    k = 0
    blk = B
    while k < n:
        if blk.shape[-1] == 0:
            return A, B, C, np.zeros(N, dtype=bool)
        U, s, _ = np.linalg.svd(blk, full_matrices=True)
        r = np.count_nonzero(s > tol[:, None], axis=1)
        common = int(np.bincount(r[full], minlength=1).argmax()) if full.any() else 0
        full &= r == common
        if common == 0 or not full.any():
            return A, B, C, np.zeros(N, dtype=bool)
        Ut = _t(U)
        A[:, k:, :] = Ut @ A[:, k:, :]
        A[:, :, k:] = A[:, :, k:] @ U
        B[:, k:, :] = Ut @ B[:, k:, :]
        C[:, :, k:] = C[:, :, k:] @ U
        blk = A[:, k + common:, k:k + common]
        k += common
    return A, B, C, full


def minimal_many(A, B, C, D, rtol: float = 1e-10):
    """The balanced realizations of :func:`hypergap.robust._ss.minimal` for plants it keeps
    whole.

    Returns
    -------
    tuple
        ``(Ab, Bb, Cb, D, ok)``: where ``ok``, ``minimal`` would remove no state and returns
        exactly this realization; elsewhere the caller applies ``minimal`` itself.  Single-input
        or single-output plants (its Hessenberg branch) are never ``ok``.
    """
    N, n = A.shape[0], A.shape[-1]
    if n == 0 or N == 0:
        return A, B, C, D, np.ones(N, dtype=bool)
    p, m = D.shape[-2:]
    sca = np.array([system_scaling(A[i], B[i], C[i]) for i in range(N)])
    Ab = A * (1.0 / sca)[:, :, None] * sca[:, None, :]
    Bb = B / sca[:, :, None]
    Cb = C * sca[:, None, :]
    if n == 1 or m == 1 or p == 1:
        return Ab, Bb, Cb, D, np.zeros(N, dtype=bool)
    bn = np.linalg.norm(Bb, axis=1)
    bn[bn == 0.0] = 1.0
    cn = np.linalg.norm(Cb, axis=2)
    cn[cn == 0.0] = 1.0
    tol = rtol * np.maximum(1.0, np.abs(Ab).sum(axis=1).max(axis=1)) * n  # ||A||_1
    Bn, Cn = Bb / bn[:, None, :], Cb / cn[:, :, None]
    Ar, Br, Cr, ok = _staircase(Ab, Bn, Cn, tol)
    _, _, _, ok_o = _staircase(_t(Ar), _t(Cr), _t(Br), tol)
    # minimal() returns the unit-norm columns and rows scaled back, as here
    return Ab, Bn * bn[:, None, :], Cn * cn[:, :, None], D, ok & ok_o


def _inv_sqrt_spd(R):
    w, V = np.linalg.eigh(R)
    return (V / np.sqrt(w)[:, None, :]) @ _t(V)


def _care_many(Abar, G, Q):
    """Stabilizing solutions of ``Abar^T X + X Abar - X G X + Q = 0`` from the Hamiltonian's
    stable eigenvectors; ``(X, ok)``, ``ok`` False without ``n`` eigenvalues clearly on each
    side of the imaginary axis or with a (nearly) singular ``U1``."""
    N, n = Abar.shape[0], Abar.shape[-1]
    H = np.block([[Abar, -G], [-Q, -_t(Abar)]])
    ev, V = np.linalg.eig(H)
    order = np.argsort(ev.real, axis=1)
    re = np.take_along_axis(ev.real, order, axis=1)
    hnorm = np.maximum(1.0, np.abs(H).max(axis=(1, 2)))
    ok = (re[:, n - 1] < 0.0) & (re[:, n] > 0.0) & (
        np.abs(re).min(axis=1) > _AXIS_RTOL * hnorm)
    U = np.take_along_axis(V, order[:, None, :n], axis=2)
    U1, U2 = U[:, :n], U[:, n:]
    sv = np.linalg.svd(U1, compute_uv=False)
    ok &= sv[:, -1] > 1e-10 * sv[:, 0]
    X = np.zeros((N, n, n))
    if ok.any():
        Xc = _t(np.linalg.solve(_t(U1[ok]), _t(U2[ok])))  # X U1 = U2
        X[ok] = Xc.real
    X = 0.5 * (X + _t(X))
    return X, ok & np.all(np.isfinite(X), axis=(1, 2))


def _inner_errors(Ag, Bg, Cg, Dg, poles):
    """``max |G~G - I|`` at ``w = 0`` and the pole magnitudes, per plant (right symbols)."""
    N = Ag.shape[0]
    if N == 0:
        return np.zeros(0)
    w = np.concatenate([np.zeros((N, 1)), np.abs(poles)], axis=1)
    which = np.repeat(np.arange(N), w.shape[1])
    G = freqresp_pairs(Ag, Bg, Cg, Dg, which, w.ravel())
    P = np.conj(_t(G)) @ G
    err = np.abs(P - np.eye(P.shape[-1])).max(axis=(1, 2)).reshape(N, -1).max(axis=1)
    return np.where(np.isfinite(err), err, np.inf)


def right_graph_many(A, B, C, D):
    """Right normalized graph symbols ``[N; M]`` of a stack (``coprime._right_graph``).

    Returns
    -------
    tuple
        ``((Ag, Bg, Cg, Dg), F, poles, ok)``; where not ``ok`` the entries are meaningless and
        the one-plant kernel decides (it may still find a factorization, or report the plant
        ill-posed).
    """
    n = A.shape[-1]
    p, m = D.shape[-2:]
    Dt = _t(D)
    R = np.eye(m) + Dt @ D
    Rt = np.eye(p) + D @ Dt
    W = _inv_sqrt_spd(R)
    Abar = A - B @ np.linalg.solve(R, Dt @ C)
    G = B @ np.linalg.solve(R, _t(B))
    Q = _t(C) @ np.linalg.solve(Rt, C)
    X, ok = _care_many(Abar, 0.5 * (G + _t(G)), 0.5 * (Q + _t(Q)))
    F = -np.linalg.solve(R, _t(B) @ X + Dt @ C)
    Ag = A + B @ F
    Bg = B @ W
    Cg = np.concatenate([C + D @ F, F], axis=1)
    Dg = np.concatenate([D @ W, W], axis=1)
    poles = np.linalg.eigvals(np.where(ok[:, None, None], Ag, -np.eye(n)))
    ok &= np.all(poles.real < 0.0, axis=1)
    idx = np.flatnonzero(ok)
    ok[idx] = _inner_errors(Ag[idx], Bg[idx], Cg[idx], Dg[idx], poles[idx]) <= _INNER_TOL
    return (Ag, Bg, Cg, Dg), F, poles, ok


def left_graph_many(A, B, C, D):
    """Left normalized graph symbols ``[-Mt, Nt]`` of a stack (``coprime._left_graph``, by
    duality); ``((Ag, Bg, Cg, Dg), poles, ok)``."""
    p = D.shape[-2]
    _, Fd, poles, ok = right_graph_many(_t(A), _t(C), _t(B), _t(D))
    L = _t(Fd)
    Wt = _inv_sqrt_spd(np.eye(p) + D @ _t(D))
    Ag = A + L @ C
    Bg = np.concatenate([-L, B + L @ D], axis=2)
    Cg = Wt @ C
    Dg = Wt @ np.concatenate([np.broadcast_to(-np.eye(p), D.shape[:1] + (p, p)), D], axis=2)
    return (Ag, Bg, Cg, Dg), poles, ok


def series_many(outer, inner):
    """Realization of ``outer(s) @ inner(s)`` (``gap._series``), stacks broadcast."""
    a1, b1, c1, d1 = inner
    a2, b2, c2, d2 = outer
    N = max(a1.shape[0] if a1.ndim == 3 else 1, a2.shape[0] if a2.ndim == 3 else 1)
    n1, n2 = a1.shape[-1], a2.shape[-1]
    a1, b1, c1, d1, a2, b2, c2, d2 = (np.broadcast_to(x, (N,) + x.shape[-2:])
                                      for x in (a1, b1, c1, d1, a2, b2, c2, d2))
    A = np.block([[a1, np.zeros((N, n1, n2))], [b2 @ c1, a2]])
    return (A, np.concatenate([b1, b2 @ d1], axis=1), np.concatenate([d2 @ c1, c2], axis=2),
            d2 @ d1)


def winding_many(Ga, Gb, axis_rtol: float):
    """Winding test of ``det(Gb~ Ga)`` (``gap._winding``) for stacked ``Ga`` and one or as
    many ``Gb`` (2-D matrices broadcast).

    Returns
    -------
    tuple
        ``(ok, wno, decided)``: where ``decided`` is False a zero lies within ``axis_rtol`` of
        the imaginary axis and the caller asks the one-plant test, which looks at the symbol
        there.
    """
    a1, b1, c1, d1 = Ga
    N, n1, n2 = a1.shape[0], a1.shape[-1], Gb[0].shape[-1]
    a2, b2, c2, d2 = (np.broadcast_to(x, (N,) + x.shape[-2:]) for x in Gb)
    DH = _t(d2) @ d1
    sv = np.linalg.svd(DH, compute_uv=False)
    singular = (sv[:, -1] <= 1e-10 * np.maximum(1.0, sv[:, 0]) if sv.shape[-1]
                else np.zeros(N, dtype=bool))
    if n1 + n2 == 0:
        return ~singular, np.zeros(N, dtype=int), np.ones(N, dtype=bool)
    A = np.block([[a1, np.zeros((N, n1, n2))], [-_t(c2) @ c1, -_t(a2)]])
    Bm = np.concatenate([b1, -_t(c2) @ d1], axis=1)
    Cm = np.concatenate([_t(d2) @ c1, _t(b2)], axis=2)
    DHs = np.where(singular[:, None, None], np.eye(DH.shape[-1]), DH)
    z = np.linalg.eigvals(A - Bm @ np.linalg.solve(DHs, Cm))
    near = np.any(np.abs(z.real) <= axis_rtol * np.maximum(1.0, np.abs(z)), axis=1)
    wno = np.count_nonzero(z.real > 0, axis=1) - n2
    return ~singular & (wno == 0), np.where(singular, 0, wno), singular | ~near


def closed_loop_many(P, K):
    """``[I; K](I + P K)^-1 [I, P]`` for stacked plants ``P`` and one controller ``K``
    (``margins._closed_loop``); ``((A, B, C, D), ok)``, ``ok`` False where the loop is
    ill-posed (``I + Dp Dk`` singular)."""
    Ap, Bp, Cp, Dp = P
    Ak, Bk, Ck, Dk = K
    N, n_p = Ap.shape[0], Ap.shape[-1]
    p, m = Dp.shape[-2:]
    n_k = Ak.shape[-1]
    Emat = np.eye(p) + Dp @ Dk
    sv = np.linalg.svd(Emat, compute_uv=False)
    ok = sv[:, -1] > 1e-12 * np.maximum(1.0, sv[:, 0])
    E = np.linalg.inv(np.where(ok[:, None, None], Emat, np.eye(p)))
    bc = lambda x: np.broadcast_to(x, (N,) + x.shape)  # noqa: E731
    Ce = E @ np.concatenate([Cp, -Dp @ Ck], axis=2)
    De = E @ np.concatenate([bc(np.eye(p)), Dp], axis=2)
    Z0 = bc(np.hstack([np.zeros((m, n_p)), Ck]))
    Cv = -Z0 - Dk @ Ce
    Dv = bc(np.hstack([np.zeros((m, p)), np.eye(m)])) - Dk @ De
    A = np.block([[Ap, np.zeros((N, n_p, n_k))], [np.zeros((N, n_k, n_p)), bc(Ak)]])
    A = A + np.concatenate([Bp @ Cv, Bk @ Ce], axis=1)
    B = np.concatenate([Bp @ Dv, Bk @ De], axis=1)
    C = np.concatenate([Ce, Z0 + Dk @ Ce], axis=1)
    D = np.concatenate([De, Dk @ De], axis=1)
    return (A, B, C, D), ok
