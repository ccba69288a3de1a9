"""Closed-loop realization of a plant with a controller, for the robust-stability cross-check.

The check is deliberately independent of :mod:`hypergap.robust`: it forms the closed-loop state
matrix of the feedback interconnection directly and looks at its eigenvalues.
"""

from __future__ import annotations

import control
import numpy as np

from hypergap.validation import InputError

__all__ = ["closed_loop_matrices", "closed_loop_matrix", "closed_loop_poles",
           "is_internally_stable", "loops_stable"]


def _abcd(sys) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    ss = control.ss(sys)
    return (np.atleast_2d(ss.A), np.atleast_2d(ss.B), np.atleast_2d(ss.C), np.atleast_2d(ss.D))


def closed_loop_matrix(plant, controller, sign: int = -1) -> np.ndarray:
    """State matrix of the loop y = P u, u = sign * K y (``sign=-1``: negative feedback).

    Parameters
    ----------
    plant, controller : control.StateSpace or control.TransferFunction
        P with m inputs and p outputs, K with p inputs and m outputs (continuous time).
    sign : {-1, +1}
        Feedback sign; -1 is MATLAB's ``ncfmargin`` convention u = -K y.

    Returns
    -------
    numpy.ndarray
        The (n_P + n_K) square closed-loop state matrix.

    Notes
    -----
    With x' = A x + B u, y = C x + D u and x_k' = A_k x_k + B_k y, u = s (C_k x_k + D_k y):
    (I - s D_k D) u = s (C_k x_k + D_k C x), which must be invertible (a well-posed loop).
    Zhou, Doyle & Glover, *Robust and Optimal Control* (1996), section 5.3.
    """
    a, b, c, d = _abcd(plant)
    return closed_loop_matrices(a[None], b[None], c[None], d[None], controller, sign)[0]


def closed_loop_matrices(a, b, c, d, controller, sign: int = -1) -> np.ndarray:
    """:func:`closed_loop_matrix` of many plants of one size with one controller.

    Parameters
    ----------
    a, b, c, d : numpy.ndarray
        Stacked plant realizations, ``(N, n, n)``, ``(N, n, m)``, ``(N, p, n)``, ``(N, p, m)``.
    controller : control.StateSpace or control.TransferFunction
        K with p inputs and m outputs.
    sign : {-1, +1}
        Feedback sign, as in :func:`closed_loop_matrix`.

    Returns
    -------
    numpy.ndarray
        ``(N, n + n_K, n + n_K)`` closed-loop state matrices (the formula of
        :func:`closed_loop_matrix`, Zhou, Doyle & Glover 1996, section 5.3, on stacks).
    """
    if sign not in (-1, 1):
        raise InputError("sign", f"sign = {sign!r} must be -1 or +1")
    ak, bk, ck, dk = _abcd(controller)
    m, p = b.shape[-1], c.shape[-2]
    if ck.shape[0] != m or bk.shape[1] != p:
        raise InputError(
            "controller",
            f"controller has {bk.shape[1]} inputs and {ck.shape[0]} outputs; the plant needs "
            f"{p} inputs (its outputs) and {m} outputs (its inputs)",
        )
    lhs = np.eye(m) - sign * dk @ d
    if np.any(np.linalg.cond(lhs) > 1e12):
        raise InputError("controller", "the feedback loop is ill-posed: I - s Dk D is singular")
    e = np.linalg.inv(lhs)
    # u = Fx x + Fk xk
    fx = sign * e @ dk @ c
    fk = sign * e @ ck
    top = np.concatenate([a + b @ fx, b @ fk], axis=-1)
    bottom = np.concatenate([bk @ (c + d @ fx), ak + bk @ d @ fk], axis=-1)
    return np.concatenate([top, bottom], axis=-2)


def closed_loop_poles(plant, controller, sign: int = -1) -> np.ndarray:
    """Eigenvalues of :func:`closed_loop_matrix`."""
    return np.linalg.eigvals(closed_loop_matrix(plant, controller, sign))


def is_internally_stable(plant, controller, sign: int = -1, tol: float = 1e-9) -> bool:
    """True when every closed-loop pole has real part < -tol (a minimal-enough realization).

    Internal stability of the interconnection of stabilizable, detectable realizations is
    equivalent to the closed-loop state matrix being Hurwitz (Zhou, Doyle & Glover, Lemma 5.2).
    """
    return bool(np.all(closed_loop_poles(plant, controller, sign).real < -tol))


def loops_stable(plants, controller, *, sign: int = -1, tol: float = 1e-9) -> np.ndarray:
    """:func:`is_internally_stable` of each plant with one controller.

    The state-space plants of one size are checked in one stacked closed-loop matrix
    (:func:`closed_loop_matrices`) and eigenvalue call, any other plant one by one.

    Returns
    -------
    numpy.ndarray of bool
        Per plant, in the order given.
    """
    out = np.zeros(len(plants), dtype=bool)
    groups: dict[tuple, list[int]] = {}
    for i, P in enumerate(plants):
        if all(hasattr(P, f) for f in "ABCD"):
            groups.setdefault(tuple(np.shape(getattr(P, f)) for f in "ABCD"), []).append(i)
        else:
            out[i] = is_internally_stable(P, controller, sign=sign, tol=tol)
    for (shape_a, *_), idx in groups.items():
        if len(shape_a) != 2 or shape_a[0] == 0:  # static gains: one by one
            out[idx] = [is_internally_stable(plants[i], controller, sign=sign, tol=tol)
                        for i in idx]
            continue
        a, b, c, d = (np.array([np.asarray(getattr(plants[i], f), dtype=float) for i in idx])
                      for f in "ABCD")
        ev = np.linalg.eigvals(closed_loop_matrices(a, b, c, d, controller, sign))
        out[idx] = np.all(ev.real < -tol, axis=1)
    return out
