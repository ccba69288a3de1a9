"""State-space plumbing: LTI objects to arrays, minimal realization, bilinear map, responses.

Everything in :mod:`hypergap.robust` works on plain numpy realizations ``(A, B, C, D)`` of
continuous-time systems.  Discrete-time systems are mapped to continuous time by the
Cayley (bilinear, unit-step) transform ``z = (1 + s)/(1 - s)``, which maps the unit circle onto
the imaginary axis, the open unit disc onto the open left half plane and preserves the value of
the frequency response point by point (``G_c(j tan(theta/2)) = G_d(exp(j theta))``).  H-infinity
norms, chordal distances, winding numbers, nu-gaps, gaps and ``b(P, K)`` are therefore unchanged
(Vinnicombe, *Uncertainty and Feedback*, 2001, sec. 1.5; Zhou, Doyle & Glover, *Robust and
Optimal Control*, 1996, sec. 21.1).
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.signal as ssig

from hypergap.validation import InputError, StageFailure

from ._balance import system_scaling

__all__ = [
    "IllPosedError",
    "Realization",
    "as_realization",
    "cayley_c2d",
    "cayley_d2c",
    "freqresp",
    "minimal",
    "to_statespace",
]


class IllPosedError(StageFailure):
    """A robust-control problem that has no (well-defined) solution for the given input.

    Raised, for example, when a plant realization has uncontrollable or unobservable modes on
    the imaginary axis that cannot be removed, when a Riccati equation has no stabilizing
    solution, or when a discrete plant has a pole at z = -1.  A
    :class:`~hypergap.validation.StageFailure`, not an ``InputError``: the plant is a valid
    plant, the problem posed on it has no solution.  Plants of different dimensions or
    sampling times are bad input (:class:`~hypergap.validation.InputError`).

    Parameters
    ----------
    field : str
        Name of the plant or argument concerned.
    message : str
        Why the problem is ill-posed.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message, field=field)


class Realization:
    """A bare continuous- or discrete-time realization ``(A, B, C, D, dt)``.

    ``dt`` is ``0.0`` for continuous time and the sampling time [s] for discrete time.
    Lightweight (``__slots__``, no validation) because it sits on the hot path.
    """

    __slots__ = ("A", "B", "C", "D", "dt")

    def __init__(self, A, B, C, D, dt=0.0):
        self.A = A
        self.B = B
        self.C = C
        self.D = D
        self.dt = dt

    @property
    def nstates(self) -> int:
        return self.A.shape[0]

    @property
    def ninputs(self) -> int:
        return self.D.shape[1]

    @property
    def noutputs(self) -> int:
        return self.D.shape[0]


def _dt_of(sys) -> float:
    dt = getattr(sys, "dt", 0)
    if dt is None or dt is False or dt == 0:
        return 0.0
    if dt is True:
        return 1.0
    return float(dt)


def _tf_to_arrays(sys):
    """MIMO transfer function to a (non-minimal) realization, element by element."""
    p, m = sys.noutputs, sys.ninputs
    blocks_a, blocks_b, blocks_c = [], [], []
    D = np.zeros((p, m))
    for i in range(p):
        for j in range(m):
            num = np.atleast_1d(np.asarray(sys.num[i][j], dtype=float))
            den = np.atleast_1d(np.asarray(sys.den[i][j], dtype=float))
            if not np.any(num):
                continue
            num = np.trim_zeros(num, "f")
            den = np.trim_zeros(den, "f")
            if num.size > den.size:
                raise InputError(
                    "P", f"transfer function element ({i}, {j}) is improper (more zeros than poles)"
                )
            a, b, c, d = ssig.tf2ss(num, den)
            D[i, j] = float(np.ravel(d)[0]) if np.size(d) else 0.0
            k = a.shape[0]
            if k == 0:
                continue
            bb = np.zeros((k, m))
            bb[:, j] = np.ravel(b)
            cc = np.zeros((p, k))
            cc[i, :] = np.ravel(c)
            blocks_a.append(a)
            blocks_b.append(bb)
            blocks_c.append(cc)
    if blocks_a:
        A = sla.block_diag(*blocks_a)
        B = np.vstack(blocks_b)
        C = np.hstack(blocks_c)
    else:
        A, B, C = np.zeros((0, 0)), np.zeros((0, m)), np.zeros((p, 0))
    return A, B, C, D


def as_realization(sys, name: str = "P") -> Realization:
    """Convert a python-control ``StateSpace``/``TransferFunction``, an array or a scalar.

    Parameters
    ----------
    sys : control.StateSpace, control.TransferFunction, array_like or float
        The system.  An array or a scalar is a static gain (continuous time).
    name : str
        Argument name used in error messages.

    Returns
    -------
    Realization
        Float arrays; ``dt = 0`` for continuous time.

    Raises
    ------
    InputError
        For an unsupported type, an improper transfer function or non-finite entries.
    """
    if isinstance(sys, Realization):
        return sys
    if hasattr(sys, "A") and hasattr(sys, "B") and hasattr(sys, "C") and hasattr(sys, "D"):
        A = np.asarray(sys.A, dtype=float)
        B = np.asarray(sys.B, dtype=float)
        C = np.asarray(sys.C, dtype=float)
        D = np.asarray(sys.D, dtype=float)
        n = A.shape[0] if A.ndim == 2 else 0
        A = A.reshape(n, n)
        B = B.reshape(n, -1) if n else np.zeros((0, D.shape[1]))
        C = C.reshape(-1, n) if n else np.zeros((D.shape[0], 0))
        dt = _dt_of(sys)
    elif hasattr(sys, "num") and hasattr(sys, "den"):
        A, B, C, D = _tf_to_arrays(sys)
        dt = _dt_of(sys)
    else:
        try:
            D = np.atleast_2d(np.asarray(sys, dtype=float))
        except (TypeError, ValueError) as exc:
            raise InputError(
                name, f"{name} must be a StateSpace, TransferFunction or array, got {type(sys)}"
            ) from exc
        if D.ndim != 2:
            raise InputError(name, f"{name} as a static gain must be 2-D, got shape {D.shape}")
        A = np.zeros((0, 0))
        B = np.zeros((0, D.shape[1]))
        C = np.zeros((D.shape[0], 0))
        dt = 0.0
    for label, arr in (("A", A), ("B", B), ("C", C), ("D", D)):
        if not np.all(np.isfinite(arr)):
            raise InputError(name, f"{name}: matrix {label} has non-finite entries")
    return Realization(A, B, C, D, dt)


def to_statespace(r: Realization):
    """python-control ``StateSpace`` of a realization (built lazily: import only here)."""
    import control

    if r.dt:
        return control.ss(r.A, r.B, r.C, r.D, r.dt)
    return control.ss(r.A, r.B, r.C, r.D)


# --------------------------------------------------------------------------------------------
# bilinear (Cayley) transform
# --------------------------------------------------------------------------------------------


def cayley_d2c(r: Realization, name: str = "P") -> Realization:
    """Discrete realization to the continuous one with ``G_c(s) = G_d((1 + s)/(1 - s))``.

    ``A_c = (I + A)^-1 (A - I)``, ``B_c = sqrt(2) (I + A)^-1 B``, ``C_c = sqrt(2) C (I + A)^-1``,
    ``D_c = D - C (I + A)^-1 B``.  A pole at ``z = -1`` maps to ``s = infinity`` and is refused.
    """
    n = r.A.shape[0]
    if n == 0:
        return Realization(r.A, r.B, r.C, r.D, 0.0)
    Ip = np.eye(n) + r.A
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sla.LinAlgWarning)
        lu = sla.lu_factor(Ip, check_finite=False)
    if np.min(np.abs(np.diag(lu[0]))) <= 1e-12 * max(1.0, np.abs(Ip).max()):
        raise IllPosedError(name, f"{name} has a pole at z = -1 (the Nyquist frequency)")
    iB = sla.lu_solve(lu, r.B)
    iA = sla.lu_solve(lu, r.A - np.eye(n))
    Ct = sla.lu_solve(lu, r.C.T, trans=1).T
    s2 = np.sqrt(2.0)
    return Realization(iA, s2 * iB, s2 * Ct, r.D - r.C @ iB, 0.0)


def cayley_c2d(r: Realization, dt: float) -> Realization:
    """Inverse of :func:`cayley_d2c`: ``G_d(z) = G_c((z - 1)/(z + 1))``, sampling time ``dt``."""
    n = r.A.shape[0]
    if n == 0:
        return Realization(r.A, r.B, r.C, r.D, dt)
    Im = np.eye(n) - r.A
    lu = sla.lu_factor(Im, check_finite=False)
    iB = sla.lu_solve(lu, r.B)
    iA = sla.lu_solve(lu, np.eye(n) + r.A)
    Ct = sla.lu_solve(lu, r.C.T, trans=1).T
    s2 = np.sqrt(2.0)
    return Realization(iA, s2 * iB, s2 * Ct, r.D + r.C @ iB, dt)


def to_continuous(r: Realization, name: str = "P") -> Realization:
    """Continuous-time equivalent used internally (identity for continuous systems)."""
    return cayley_d2c(r, name) if r.dt else r


def warp_to_continuous(omega, dt: float):
    """Physical frequency [rad/s] to the frequency of the Cayley-equivalent system [rad/s]."""
    omega = np.asarray(omega, dtype=float)
    if not dt:
        return omega
    half = np.mod(omega * dt, 2.0 * np.pi) / 2.0
    with np.errstate(over="ignore"):
        out = np.tan(half)
    return np.where(np.abs(half - np.pi / 2) < 1e-15, np.inf, out)


def warp_from_continuous(nu, dt: float):
    """Inverse of :func:`warp_to_continuous` (maps ``inf`` to the Nyquist frequency)."""
    if not dt:
        return nu
    return 2.0 * np.arctan(nu) / dt


# --------------------------------------------------------------------------------------------
# minimal realization (orthogonal staircase, Van Dooren 1981 / Varga 1990)
# --------------------------------------------------------------------------------------------


def _controllable_part_siso(A, B, C, tol):
    """Single-input staircase: the controller-Hessenberg form.

    A Householder reflection ``H0`` maps ``b`` to ``-+||b|| e1``; the Hessenberg reduction
    ``Q^T (H0 A H0) Q`` (LAPACK ``gehrd``, whose ``Q`` fixes ``e1``) is then exactly the
    column-by-column staircase of the multi-input case, with block ranks ``|h[k+1, k]| > tol``
    (Van Dooren, IEEE TAC 26, 1981; Golub & Van Loan, *Matrix Computations*, 4th ed., 5.1.2
    and 7.4.3), in two LAPACK calls instead of ``n`` Python steps.
    """
    x = B[:, 0]
    nx = float(np.sqrt(x @ x))
    if nx <= tol:
        return A[:0, :0], B[:0, :], C[:, :0]
    v = x.copy()
    v[0] += nx if x[0] >= 0.0 else -nx
    v *= np.sqrt(2.0 / (v @ v))  # H0 = I - v v^T
    A1 = A - np.outer(v, v @ A)
    A1 -= np.outer(A1 @ v, v)
    Hs, Q = sla.hessenberg(A1, calc_q=True, check_finite=False)
    sub = np.abs(np.diagonal(Hs, -1))
    small = np.flatnonzero(sub <= tol)
    k = int(small[0]) + 1 if small.size else A.shape[0]
    b = np.zeros((A.shape[0], 1))
    b[0, 0] = -nx if x[0] >= 0.0 else nx
    c = (C - np.outer(C @ v, v)) @ Q
    return Hs[:k, :k], b[:k], c[:, :k]


def _controllable_part(A, B, C, tol):
    """Orthogonal controllability staircase; returns the controllable subsystem."""
    n = A.shape[0]
    if B.shape[1] == 1 and n > 1:
        return _controllable_part_siso(A, B, C, tol)
    k = 0
    blk = B
    A = A.copy()
    B = B.copy()
    C = C.copy()
    while k < n:
        if blk.shape[1] == 0:
            break
        U, s, _ = np.linalg.svd(blk, full_matrices=True)
        r = int(np.count_nonzero(s > tol))
        if r == 0:
            break
        # rotate the trailing coordinates
        A[k:, :] = U.T @ A[k:, :]
        A[:, k:] = A[:, k:] @ U
        B[k:, :] = U.T @ B[k:, :]
        C[:, k:] = C[:, k:] @ U
        blk = A[k + r :, k : k + r]
        k += r
    return A[:k, :k], B[:k, :], C[:, :k]


def minimal(r: Realization, rtol: float = 1e-10) -> Realization:
    """Minimal realization by balancing and two orthogonal staircase reductions.

    The state is first scaled by a diagonal similarity that balances the whole system matrix
    ``[[A, B], [C, 0]]`` (:func:`hypergap.robust._balance.system_scaling`; balancing ``A`` alone
    leaves nearly decoupled states, such as an altitude integrator, arbitrarily scaled); then
    the uncontrollable and the unobservable parts are removed by the staircase algorithm
    (Van Dooren, IEEE TAC 26, 1981; Varga, 1990), with rank decisions at
    ``rtol * n * max(1, ||A||_1)`` on unit-norm columns of ``B`` and rows of ``C`` (so that
    small input or output units do not hide modes).

    Parameters
    ----------
    r : Realization
        Any realization (continuous or discrete).
    rtol : float
        Relative rank tolerance.

    Returns
    -------
    Realization
        A realization with the same transfer function and no hidden modes (to ``rtol``).
    """
    A, B, C, D = r.A, r.B, r.C, r.D
    n = A.shape[0]
    if n == 0:
        return r
    sca = system_scaling(A, B, C)
    A = A * (1.0 / sca)[:, None] * sca[None, :]
    B = B / sca[:, None]
    C = C * sca[None, :]
    # rank decisions on unit-norm input columns and output rows (input/output scaling does not
    # change controllability or observability; undone below)
    bn = np.linalg.norm(B, axis=0)
    bn[bn == 0.0] = 1.0
    cn = np.linalg.norm(C, axis=1)
    cn[cn == 0.0] = 1.0
    B = B / bn[None, :]
    C = C / cn[:, None]
    scale = max(1.0, np.linalg.norm(A, 1))
    tol = rtol * scale * max(1, n)
    Ab, Bb, Cb = A, B * bn[None, :], C * cn[:, None]
    A, B, C = _controllable_part(A, B, C, tol)
    if A.shape[0]:
        At, Ct, Bt = _controllable_part(A.T, C.T, B.T, tol)
        A, B, C = At.T, Bt.T, Ct.T
    if A.shape[0] == n:
        # already minimal: keep the (balanced) original coordinates, which are often better
        # conditioned for the Riccati equations than the staircase's rotated ones
        return Realization(Ab, Bb, Cb, D.copy(), r.dt)
    B = B * bn[None, :]
    C = C * cn[:, None]
    return Realization(A, B, C, D.copy(), r.dt)


# --------------------------------------------------------------------------------------------
# frequency responses (batched, no Python loop over frequencies)
# --------------------------------------------------------------------------------------------


def freqresp(A, B, C, D, omega):
    """``G(j omega) = D + C (j omega I - A)^-1 B`` for a vector of frequencies.

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        Continuous-time realization.
    omega : array_like
        Frequencies [rad/s], shape ``(k,)``; ``inf`` gives ``D``.

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``(k, p, m)``.  Points where ``j omega`` is a pole are ``inf``
        (never a silent NaN); callers that need values there use the graph symbols instead.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    k = omega.size
    p, m = D.shape
    n = A.shape[0]
    out = np.empty((k, p, m), dtype=complex)
    out[:] = D
    if n == 0:
        return out
    fin = np.isfinite(omega)
    if not np.any(fin):
        return out
    w = omega[fin]
    M = (1j * w)[:, None, None] * np.eye(n) - A
    try:
        X = np.linalg.solve(M, np.broadcast_to(B.astype(complex), (w.size, n, m)))
        out[fin] += C @ X
    except np.linalg.LinAlgError:
        idx = np.flatnonzero(fin)
        for i, wi in zip(idx, w):  # rare: a frequency hits a pole exactly
            try:
                out[i] += C @ np.linalg.solve(1j * wi * np.eye(n) - A, B)
            except np.linalg.LinAlgError:
                out[i] = np.inf
    return out
