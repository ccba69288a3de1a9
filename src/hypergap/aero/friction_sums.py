"""Friction force and moment coefficients of panels from their wall shear stress.

The friction force of a panel is tau A along its tangent flow direction (the projection of the
local flow on the panel plane), integrated with the moments about the reference point as the
pressure loads are (Anderson, *Fundamentals of Aerodynamics*, 6th ed., 2017, section 1.5:
forces and moments from the surface pressure and shear distributions).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.aero.integration import load_weights
from hypergap.aero.scratch import current_pool

__all__ = ["FrictionGeometry", "friction_coefficients"]


@dataclass(frozen=True)
class FrictionGeometry:
    """Geometry terms of :func:`friction_coefficients` for fixed panels (set once per panel
    set): the moment arms r - r_ref (n, 3), [n, r x n] (n, 6) and A / S (n,)."""

    arm: np.ndarray
    normal_moment: np.ndarray
    area_ratio: np.ndarray

    @classmethod
    def of(cls, normals, areas, centroids, reference) -> FrictionGeometry:
        """The terms of panels (normals (n, 3), areas (n,), centroids (n, 3)) about the
        reference point."""
        r = np.asarray(centroids, dtype=float) - np.asarray(reference.moment_point)
        nm = np.ascontiguousarray(np.concatenate([normals, np.cross(r, normals)], axis=1))
        return cls(r, nm, np.asarray(areas) / reference.area)


def friction_coefficients(tau, normals, areas, centroids, dirs, reference, *,
                          geometry: FrictionGeometry | None = None, cosines=None,
                          weights=None) -> np.ndarray:
    """Friction force and moment coefficients [C_F, C_M] per condition, shape (m, 6).

    The friction force of a panel is tau A along its tangent flow direction
    t = (d - (d.n) n) / |d - (d.n) n| (none on panels normal to the flow); force and moment
    columns as in :func:`hypergap.aero.integration.load_weights` (moments about the reference point,
    body frame, divided by (b, c, b)).

    Parameters
    ----------
    tau : numpy.ndarray, shape (m, n)
        tau_w / q_inf of each panel.
    normals, centroids : numpy.ndarray, shape (n, 3) or (m, n, 3)
        Outward unit normals and centroids [m].
    areas : numpy.ndarray, shape (n,) or (m, n)
        Panel areas [m^2].
    dirs : numpy.ndarray, shape (m, 3) or (m, n, 3)
        Unit flow direction each panel sees.
    reference : Reference
    geometry : FrictionGeometry, optional
        The precomputed terms of fixed panels (``FrictionGeometry.of`` these panels).
    cosines : numpy.ndarray, shape (m, n), optional
        ``dirs @ normals.T`` if already computed (fixed panels; overwritten here).
    weights : numpy.ndarray, shape (m, n, 6), optional
        :func:`~hypergap.aero.integration.load_weights` of per-condition panels if already
        computed (their [n, r x n] terms, so no (m, n, 3) cross product here).

    Notes
    -----
    With one direction d per condition, t_i |t_i| = d - (d.n_i) n_i and |t_i| =
    sqrt(1 - (d.n_i)^2), so with s_i = tau_i A_i / (S |t_i|) the sums are
    F = d sum s_i - sum s_i (d.n_i) n_i and M = (sum s_i r_i) x d - sum s_i (d.n_i) (r_i x n_i):
    products over the panels, no (m, n, 3) temporaries for fixed panels; for per-condition
    panels the [n, r x n] sums are one product with the load weights (their A/S folded out)
    and sum s_i r_i = sum s_i c_i - r_ref sum s_i.
    """
    lengths = np.array([reference.lateral_length, reference.length, reference.lateral_length])
    if dirs.ndim == 2 and normals.ndim == 2 and np.ndim(centroids) == 2:
        geo = FrictionGeometry.of(normals, areas, centroids, reference) if geometry is None \
            else geometry
        dn = dirs @ normals.T if cosines is None else cosines  # (m, n)
        sc = _tangent_scale(tau, dn, geo.area_ratio)
        ssum = sc.sum(axis=1)
        sums = np.multiply(sc, dn, out=dn) @ geo.normal_moment  # sum s (d.n) [n, r x n]
        force = dirs * ssum[:, None] - sums[:, :3]
        mom = np.cross(sc @ geo.arm, dirs) - sums[:, 3:]
        return np.concatenate([force, mom / lengths], axis=-1)
    a_s = np.asarray(areas) / reference.area
    if dirs.ndim == 2:  # per-condition geometry (moving panels), one direction per condition
        dn = np.einsum("mnk,mk->mn", normals, dirs)
        w = load_weights(normals, areas, centroids, reference) if weights is None else weights
        p = _tangent_scale(tau, dn)  # tau / |t|
        sc = np.multiply(p, a_s)
        ssum = sc.sum(axis=1)
        # w = -[n, (r x n) / l] A / S: its product with p (d.n) is -[sum s (d.n) n, ... / l]
        sums = np.einsum("mn,mnk->mk", np.multiply(p, dn, out=dn), w)
        s_r = np.einsum("mn,mnk->mk", sc, centroids) - ssum[:, None] * np.asarray(
            reference.moment_point)  # sum s r
        force = dirs * ssum[:, None] + sums[:, :3]
        return np.concatenate([force, np.cross(s_r, dirs) / lengths + sums[:, 3:]], axis=-1)
    r = np.asarray(centroids) - np.asarray(reference.moment_point)
    dn = np.sum(dirs * normals, axis=-1)
    tang = dirs - dn[..., None] * normals
    norm = np.linalg.norm(tang, axis=-1)
    ok = norm > 1e-12
    scale = np.where(ok, tau * a_s / np.where(ok, norm, 1.0), 0.0)
    f = tang * scale[..., None]
    mom = np.cross(r, f).sum(axis=1) / lengths
    return np.concatenate([f.sum(axis=1), mom], axis=-1)


def _tangent_scale(tau, dn, a_s=None):
    """tau A/S / |t| with |t| = sqrt(1 - (d.n)^2) (unit d, n), 0 where |t| <= 1e-12 (tau / |t|
    without ``a_s``).

    The result and the temporary come from this thread's :mod:`hypergap.aero.scratch` pool
    when one is open (valid until the caller gives them back)."""
    ws = current_pool()
    shape = np.broadcast_shapes(np.shape(tau), np.shape(dn))
    t = np.multiply(dn, dn, out=ws.empty(shape))
    np.subtract(1.0, t, out=t)
    np.maximum(t, 0.0, out=t)
    np.sqrt(t, out=t)
    normal = np.flatnonzero(t <= 1e-12)
    if normal.size:
        t.reshape(-1)[normal] = 1.0
    sc = np.divide(tau, t, out=t)
    if a_s is not None:
        sc *= a_s
    if normal.size:
        sc.reshape(-1)[normal] = 0.0
    return sc
