"""Input/output scaling of plants and controllers (the nu-gap depends on units).

Convention (Skogestad & Postlethwaite, *Multivariable Feedback Control*, 2nd ed., 2005,
sec. 1.4): physical input ``u = Du u_hat`` and output ``y = Dy y_hat``, with ``Du``, ``Dy``
diagonal (e.g. the largest allowed input change and the largest allowed output error).  The
scaled plant is ``P_hat = Dy^-1 P Du`` and a controller for the physical loop ``u = -K y``
becomes ``K_hat = Du^-1 K Dy``, so ``P_hat K_hat = Dy^-1 P K Dy`` and the loop is unchanged.
Use one scaling for every plant of an envelope so that nu-gaps are comparable.
"""

from __future__ import annotations

import numpy as np

from hypergap.validation import InputError

from ._ss import Realization, as_realization, to_statespace

__all__ = ["scale_controller", "scale_plant", "scale_plants"]


def _scaling_matrix(name: str, S, k: int) -> np.ndarray:
    arr = np.asarray(S, dtype=float)
    if arr.ndim == 0:
        arr = np.full(k, float(arr))
    if arr.ndim == 1:
        if arr.size != k:
            raise InputError(name, f"{name} must have {k} entries, got {arr.size}")
        arr = np.diag(arr)
    if arr.shape != (k, k):
        raise InputError(name, f"{name} must be {k}x{k} (or a length-{k} vector), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, f"{name} has non-finite entries")
    sv = np.linalg.svd(arr, compute_uv=False)
    if sv[-1] <= 1e-14 * sv[0] or sv[0] == 0.0:
        raise InputError(name, f"{name} must be invertible (smallest singular value {sv[-1]:.3g})")
    return arr


def _apply(r: Realization, left: np.ndarray, right: np.ndarray):
    return to_statespace(Realization(r.A, r.B @ right, left @ r.C, left @ r.D @ right, r.dt))


def scale_plant(P, input_scaling, output_scaling):
    """Scaled plant ``P_hat = Dy^-1 P Du``.

    Parameters
    ----------
    P : control.StateSpace, control.TransferFunction or array_like
        Plant ``p x m`` in physical units.
    input_scaling : float, array_like (m,) or (m, m)
        ``Du``: physical input per unit scaled input [input units].
    output_scaling : float, array_like (p,) or (p, p)
        ``Dy``: physical output per unit scaled output [output units].

    Returns
    -------
    control.StateSpace
        The scaled plant (same sampling time).
    """
    r = as_realization(P, "P")
    p, m = r.D.shape
    Du = _scaling_matrix("input_scaling", input_scaling, m)
    Dy = _scaling_matrix("output_scaling", output_scaling, p)
    return _apply(r, np.linalg.inv(Dy), Du)


def scale_plants(A, B, C, D, input_scaling, output_scaling) -> list:
    """:func:`scale_plant` of many continuous-time plants of one size, given as stacks.

    Parameters
    ----------
    A, B : array_like
        ``(N, n, n)`` and ``(N, n, m)``.
    C, D : array_like
        ``(N, p, n)`` and ``(N, p, m)``, or ``(p, n)`` and ``(p, m)`` shared by all plants.
    input_scaling, output_scaling
        ``Du`` and ``Dy`` as in :func:`scale_plant`.

    Returns
    -------
    list of control.StateSpace
        ``Dy^-1 P_k Du`` for each plant, the arithmetic of :func:`scale_plant` done once on
        the stacks (one ``StateSpace`` built per plant instead of two).
    """
    arrs = {k: np.asarray(v, dtype=float) for k, v in zip("ABCD", (A, B, C, D))}
    for k, v in arrs.items():
        if not np.all(np.isfinite(v)):
            raise InputError(k, f"{k} has non-finite entries")
    p, m = arrs["D"].shape[-2:]
    Du = _scaling_matrix("input_scaling", input_scaling, m)
    Dy_inv = np.linalg.inv(_scaling_matrix("output_scaling", output_scaling, p))
    N = arrs["A"].shape[0]
    Bs = arrs["B"] @ Du
    Cs = np.broadcast_to(Dy_inv @ arrs["C"], (N, p, arrs["A"].shape[-1]))
    Ds = np.broadcast_to(Dy_inv @ arrs["D"] @ Du, (N, p, m))
    return [to_statespace(Realization(arrs["A"][k], Bs[k], Cs[k], Ds[k])) for k in range(N)]


def scale_controller(K, input_scaling, output_scaling):
    """Controller in scaled units ``K_hat = Du^-1 K Dy`` (plant scalings ``Du``, ``Dy``).

    Parameters
    ----------
    K : control.StateSpace, control.TransferFunction or array_like
        Controller ``m x p`` in physical units (maps plant outputs to plant inputs).
    input_scaling, output_scaling
        The plant's ``Du`` and ``Dy`` as in :func:`scale_plant`.

    Returns
    -------
    control.StateSpace
    """
    r = as_realization(K, "K")
    m, p = r.D.shape
    Du = _scaling_matrix("input_scaling", input_scaling, m)
    Dy = _scaling_matrix("output_scaling", output_scaling, p)
    return _apply(r, np.linalg.inv(Du), Dy)
