"""The H-infinity norm of many stable systems of one shape at once (stacked arrays).

The same Bruinsma–Steinbuch iteration as :func:`hypergap.robust.norms.hinf_stable` (Bruinsma &
Steinbuch, Systems & Control Letters 14, 1990; Boyd & Balakrishnan, Systems & Control Letters
15, 1990; Hamiltonian of Boyd, Balakrishnan & Kabamba, Math. Control Signals Systems 2, 1989),
step for step: the same seeds, the same test levels ``(1 + 2 rtol) gamma_lb``, the same
imaginary-axis test, the same midpoints and the same stopping rules, so that every system gets
the bracket the one-system kernel gives it.  What changes is the bookkeeping: the systems still
iterating are kept as stacks ``A[k]``, ``B[k]``, ... and each round is one stacked Hamiltonian
eigenvalue call (``numpy.linalg.eigvals`` loops over the stack inside LAPACK's ``geev``
driver) and one stacked frequency-response evaluation over every (system, midpoint) pair (in
modal form where that is accurate, see :class:`_Responses`), instead of a Python loop over
systems with small LAPACK calls.  A system leaves the stack when its Hamiltonian has no
imaginary eigenvalue (or at a numerically tangent crossing).
"""

from __future__ import annotations

import numpy as np

__all__ = ["freqresp_pairs", "hinf_stable_many"]

_MAX_ITER = 30  # as hinf_stable
_MODAL_COND = 1e4


def _t(X):
    return np.swapaxes(X, -1, -2)


def freqresp_pairs(A, B, C, D, which, omega):
    """``G_k(j omega_k)`` of system ``which[k]`` of a stack, for pairs (system, frequency).

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        Stacks ``(N, n, n)``, ``(N, n, m)``, ``(N, p, n)``, ``(N, p, m)`` (continuous time).
    which : numpy.ndarray of int
        System index of each pair, shape ``(K,)``.
    omega : numpy.ndarray
        Frequency of each pair [rad/s], shape ``(K,)``; ``inf`` gives ``D``.

    Returns
    -------
    numpy.ndarray
        Complex ``(K, p, m)``; ``inf`` where ``j omega`` is a pole, as
        :func:`hypergap.robust._ss.freqresp`.
    """
    which = np.asarray(which, dtype=int)
    omega = np.asarray(omega, dtype=float)
    n = A.shape[-1]
    out = np.array(D[which], dtype=complex)
    fin = np.isfinite(omega)
    if n == 0 or not np.any(fin):
        return out
    idx = which[fin]
    M = (1j * omega[fin])[:, None, None] * np.eye(n) - A[idx]
    try:
        out[fin] += C[idx] @ np.linalg.solve(M, B[idx].astype(complex))
    except np.linalg.LinAlgError:  # rare: a frequency hits a pole exactly; pair by pair
        for k in np.flatnonzero(fin):
            i = which[k]
            try:
                out[k] += C[i] @ np.linalg.solve(1j * omega[k] * np.eye(n) - A[i], B[i])
            except np.linalg.LinAlgError:
                out[k] = np.inf
    return out


def _gram_sigma(G):
    """Largest singular values of a stack ``(K, p, m)`` of complex matrices.

    From the largest eigenvalue of the smaller Gram matrix ``G* G`` or ``G G*`` (Hermitian
    eigenvalues, backward stable: ``sigma_max`` to a relative few ``eps``, Golub & Van Loan,
    *Matrix Computations*, 4th ed., 8.1 and 8.6), cheaper than a stacked SVD.
    """
    if G.shape[0] == 0:
        return np.zeros(0)
    if G.shape[1] == 1 or G.shape[2] == 1:
        return np.sqrt(np.sum(np.abs(G) ** 2, axis=(1, 2)))
    fin = np.all(np.isfinite(G), axis=(1, 2))  # not finite: a pole hit exactly, infinite gain
    G = np.where(fin[:, None, None], G, 0.0)
    Gh = np.conj(_t(G))
    gram = Gh @ G if G.shape[2] <= G.shape[1] else G @ Gh
    return np.where(fin, np.sqrt(np.maximum(np.linalg.eigvalsh(gram)[:, -1], 0.0)), np.inf)


class _Responses:
    """``sigma_max(G_i(j w))`` of a stack of stable systems at (system, frequency) pairs.

    Where ``A_i = V diag(lam) V^-1`` with a well-conditioned ``V`` (``||V||_F ||V^-1||_F <=
    _MODAL_COND``), ``G_i(j w) = D + (C V) diag(1 / (j w - lam)) (V^-1 B)``: each frequency then
    costs ``O(n p m)`` instead of an ``n x n`` solve, with an error ``<= cond(V) eps`` relative
    (Golub & Van Loan, 7.2.2; 1e4 keeps it below 1e-12).  Other systems are solved frequency
    by frequency (:func:`freqresp_pairs`).
    """

    def __init__(self, A, B, C, D):
        self.A, self.B, self.C, self.D = A, B, C, D
        lam, V = np.linalg.eig(A)
        modal = np.zeros(A.shape[0], dtype=bool)
        try:
            Vi = np.linalg.inv(V)
            cond = np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(Vi, axis=(1, 2))
            modal = np.isfinite(cond) & (cond <= _MODAL_COND)
        except np.linalg.LinAlgError:  # an exactly singular V somewhere: no modal form
            Vi = V
        self.poles, self.modal = lam, modal
        self.CV, self.ViB = C @ V, Vi @ B

    def sigma(self, which, omega):
        G = np.empty((which.size,) + self.D.shape[1:], dtype=complex)
        m = self.modal[which] & np.isfinite(omega)
        i = which[m]
        G[m] = self.D[i] + (self.CV[i] * (1.0 / (1j * omega[m][:, None] - self.poles[i]))[
            :, None, :]) @ self.ViB[i]
        G[~m] = freqresp_pairs(self.A, self.B, self.C, self.D, which[~m], omega[~m])
        return _gram_sigma(G)

    def rows(self, rows, W, valid):
        """``sigma_max`` of system ``rows[i]`` at ``W[i, j]`` where ``valid[i, j]``; ``-inf``
        elsewhere."""
        out = np.full(W.shape, -np.inf)
        ii, jj = np.nonzero(valid)
        out[ii, jj] = self.sigma(rows[ii], W[ii, jj])
        return out


def _imag_frequencies(ev, hscale):
    """Row by row the sorted distinct non-negative frequencies of (numerically) imaginary
    eigenvalues, padded with ``inf``, and their counts (as ``norms._imag_frequencies``)."""
    on = np.abs(ev.real) <= 1e-6 * (1.0 + np.abs(ev)) + 1e-10 * hscale[:, None]
    W = np.sort(np.where(on, np.round(np.abs(ev.imag), 14), np.inf), axis=1)
    dup = np.zeros(W.shape, dtype=bool)
    dup[:, 1:] = W[:, 1:] == W[:, :-1]
    W = np.sort(np.where(dup, np.inf, W), axis=1)
    return W, np.count_nonzero(np.isfinite(W), axis=1)


def hinf_stable_many(A, B, C, D, *, rtol=1e-6, atol=0.0, seed=None):
    """H-infinity norms of a stack of stable continuous realizations (no stability check).

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        Stacks ``(N, n, n)``, ``(N, n, m)``, ``(N, p, n)``, ``(N, p, m)``, each system stable.
    rtol : float
        Relative tolerance, as :func:`hypergap.robust.norms.hinf_stable`.
    atol : float
        Absolute floor on the test level (``<= 0``: the per-system default of ``hinf_stable``).
    seed : numpy.ndarray, optional
        ``(N, k)`` poles of each ``A`` (seeds of the lower bound); computed if ``None``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(lower, upper, peak_frequency)``, each ``(N,)``: ``lower <= ||G_i||_inf <= upper``,
        ``upper <= (1 + 2 rtol) lower`` (to within one more ``rtol`` step at a tangent
        crossing), frequency [rad/s] (``inf`` for a peak at infinity).

    Notes
    -----
    Bruinsma & Steinbuch (1990); the algorithm of ``hinf_stable`` on stacks (module notes).
    """
    N, n = A.shape[0], A.shape[-1]
    p, m = D.shape[-2:]
    dmax = np.linalg.svd(D, compute_uv=False)[:, 0] if p and m else np.zeros(N)
    if n == 0 or N == 0:
        return dmax.copy(), dmax.copy(), np.full(N, np.inf)
    resp = _Responses(A, B, C, D)
    seed = resp.poles if seed is None else np.asarray(seed)
    # w = 0, the pole magnitudes and the positive imaginary parts (masked where not positive;
    # hinf_stable leaves them out, and argmax takes the first of equal values either way)
    pos = seed.imag > 0
    w0 = np.concatenate([np.zeros((N, 1)), np.abs(seed), np.where(pos, seed.imag, 0.0)], axis=1)
    rows = np.arange(N)
    s0 = resp.rows(rows, w0, np.concatenate([np.ones((N, 1 + seed.shape[1]), dtype=bool), pos],
                                            axis=1))
    k = np.argmax(s0, axis=1)
    lb = s0[rows, k]
    wpk = w0[rows, k]
    at_inf = dmax >= lb
    lb = np.where(at_inf, dmax, lb)
    wpk = np.where(at_inf, np.inf, wpk)
    scale = np.maximum(1.0, np.abs(A).max(axis=(1, 2)))
    if atol <= 0.0:
        atol = 1e-14 * np.maximum.reduce([np.ones(N), np.abs(B).max(axis=(1, 2))
                                          * np.abs(C).max(axis=(1, 2)), dmax])
    else:
        atol = np.full(N, float(atol))
    DtC, DDt, DtD = _t(D) @ C, D @ _t(D), _t(D) @ D
    Ip, Im = np.eye(p), np.eye(m)
    upper = np.full(N, np.nan)
    act = rows
    for _ in range(_MAX_ITER):
        if act.size == 0:
            break
        gam = np.maximum((1.0 + 2.0 * rtol) * lb[act], atol[act])
        g2 = (gam * gam)[:, None, None]
        RiBt = np.linalg.solve(DtD[act] - g2 * Im, _t(B[act]))
        H11 = A[act] - _t(RiBt) @ DtC[act]  # R symmetric: (R^-1 B^T)^T = B R^-1
        H12 = -gam[:, None, None] * (B[act] @ RiBt)
        H21 = gam[:, None, None] * (_t(C[act]) @ np.linalg.solve(DDt[act] - g2 * Ip, C[act]))
        H = np.block([[H11, H12], [H21, -_t(H11)]])
        ev = np.linalg.eigvals(H)
        W, cnt = _imag_frequencies(ev, scale[act] + np.abs(H12).max(axis=(1, 2))
                                   + np.abs(H21).max(axis=(1, 2)))
        done = cnt == 0
        upper[act[done]] = gam[done]
        # midpoints of consecutive crossings, or the single crossing itself
        mids = np.where((cnt == 1)[:, None], W[:, :-1], 0.5 * (W[:, 1:] + W[:, :-1]))
        j = np.arange(mids.shape[1])[None, :]
        valid = ~done[:, None] & (j < np.maximum(cnt - 1, 1)[:, None])
        sm = resp.rows(act, mids, valid)
        best = np.argmax(sm, axis=1)
        rr = np.arange(act.size)
        smj = sm[rr, best]
        tangent = ~done & (smj <= lb[act] * (1.0 + rtol))
        # numerically tangent crossing: the peak is within rounding of gam (as hinf_stable)
        upper[act[tangent]] = gam[tangent] * (1.0 + rtol)
        go = ~done & ~tangent
        lb[act[go]] = smj[go]
        wpk[act[go]] = mids[rr[go], best[go]]
        act = act[go]
    if act.size:
        upper[act] = np.maximum((1.0 + 2.0 * rtol) * lb[act], atol[act])
    return lb, upper, wpk
