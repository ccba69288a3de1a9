"""Panel geometry against the flow, and the integration of pressure into coefficients.

Frame and signs (docs/architecture.md, Frames and signs): body frame x aft from the nose, y
starboard, z up.  The freestream flows along v = (cos a cos b, -sin b, sin a cos b) (for b = 0:
(cos a, 0, sin a), aft and up into the belly).  The pressure force is F = -q sum Cp_i n_i A_i with
outward normals n_i (integrating p - p_inf, so open or partially excluded surfaces add no spurious
force), and M = sum (r_i - r_ref) x F_i (Anderson, *Fundamentals of Aerodynamics*, 6th ed.,
2017, section 1.5: forces and moments from the surface pressure distribution).  Named
coefficients (:class:`PanelCoefficients`) as in :mod:`hypergap.aero.loads`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.mesh.reference import Reference
from hypergap.validation import InputError

__all__ = [
    "PanelCoefficients",
    "coefficients_from_body_vectors",
    "freestream_direction",
    "inclination_from_cosines",
    "integrate_loads",
    "load_weights",
    "local_inclination",
]


def freestream_direction(alpha, beta=0.0) -> np.ndarray:
    """Unit freestream direction in the body frame, shape (..., 3).

    Parameters
    ----------
    alpha : float or array_like
        Angle of attack [rad], positive nose up.
    beta : float or array_like
        Sideslip angle [rad], positive nose left of the wind (flow from starboard).
    """
    a = np.asarray(alpha, dtype=float)
    b = np.asarray(beta, dtype=float)
    a, b = np.broadcast_arrays(a, b)
    cb = np.cos(b)
    return np.stack([np.cos(a) * cb, -np.sin(b), np.sin(a) * cb], axis=-1)


def local_inclination(normals, freestream_dir) -> np.ndarray:
    """Local inclination theta of panels to the freestream [rad].

    sin(theta) = -n . v for outward unit normals n and unit freestream direction v: theta > 0
    on windward panels, < 0 on leeward ones, in [-pi/2, pi/2].

    Parameters
    ----------
    normals : array_like, shape (n, 3) or (..., n, 3)
        Outward unit normals (per-condition normals allowed, e.g. deflected elevons).
    freestream_dir : array_like, shape (3,) or (..., 3)
        Unit freestream direction(s), e.g. from :func:`freestream_direction`.

    Returns
    -------
    numpy.ndarray, shape (..., n)
    """
    n = np.asarray(normals, dtype=float)
    v = np.asarray(freestream_dir, dtype=float)
    if n.shape[-1] != 3 or v.shape[-1] != 3:
        raise InputError("normals", "normals and freestream_dir must have a last axis of 3")
    if n.ndim == 2:
        s = v @ n.T
    else:
        s = np.einsum("...nk,...k->...n", n, v)
    return inclination_from_cosines(s, out=s)


def inclination_from_cosines(dn, out=None) -> np.ndarray:
    """theta = arcsin(-d.n) [rad] from the products d.n of unit flow directions and outward
    unit normals (clipped to [-1, 1] against round-off); ``out`` may be ``dn`` itself."""
    s = np.negative(dn, out=out)
    np.clip(s, -1.0, 1.0, out=s)
    return np.arcsin(s, out=s)


def load_weights(normals, areas, centroids, reference: Reference) -> np.ndarray:
    """Per-panel weights W with [C_F, C_M] = Cp @ W, shape (..., n, 6).

    Columns 0-2: -n A / S (force coefficient along x, y, z); columns 3-5:
    -((r - r_ref) x n) A / (S l) with l = (b, c, b) (moment coefficients about x, y, z in the
    body frame, before the roll/yaw sign change of the conventional axes).
    """
    n = np.asarray(normals, dtype=float)
    a = np.asarray(areas, dtype=float)
    r = np.asarray(centroids, dtype=float) - np.asarray(reference.moment_point)
    na = n * (-a / reference.area)[..., None]
    lengths = np.array([reference.lateral_length, reference.length, reference.lateral_length])
    return np.concatenate([na, np.cross(r, na) / lengths], axis=-1)


def integrate_loads(cp, normals, areas, centroids, reference: Reference):
    """Force and moment coefficients of a pressure distribution.

    Parameters
    ----------
    cp : array_like, shape (..., n)
        Pressure coefficients (p - p_inf) / q_inf.
    normals : array_like, shape (n, 3) or (..., n, 3)
        Outward unit normals.
    areas : array_like, shape (n,) or (..., n)
        Panel areas [m^2].
    centroids : array_like, shape (n, 3) or (..., n, 3)
        Panel centroids [m].
    reference : Reference
        Reference area, lengths and moment point.

    Returns
    -------
    force : numpy.ndarray, shape (..., 3)
        F / (q S) along the body-frame axes (x aft, y starboard, z up).
    moment : numpy.ndarray, shape (..., 3)
        (M_x / (q S b), M_y / (q S c), M_z / (q S b)) about the moment point in the body frame;
        M_y > 0 is nose up.
    """
    cp = np.asarray(cp, dtype=float)
    w = load_weights(normals, areas, centroids, reference)
    if w.ndim == 2:
        out = cp @ w
    else:
        out = np.einsum("...n,...nk->...k", cp, w)
    return out[..., :3], out[..., 3:]


@dataclass(frozen=True)
class PanelCoefficients:
    """Named force and moment coefficients of a panel-load integration, wind and body axes (axes
    and signs as in the module docstring).  The flight model's four-coefficient set (CL, CD, Cm,
    CT) is :class:`hypergap.vocabulary.AeroCoefficients`.

    Attributes
    ----------
    CL, CD, Cm, CX, CY, CZ, Cl, Cn : numpy.ndarray
        Lift, drag, pitching moment (nose up), body-frame forces (x aft, y starboard, z up),
        rolling moment (right wing down) and yawing moment (nose right).
    """

    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CX: np.ndarray
    CY: np.ndarray
    CZ: np.ndarray
    Cl: np.ndarray
    Cn: np.ndarray


def coefficients_from_body_vectors(force, moment, alpha, beta=0.0) -> PanelCoefficients:
    """Named coefficients from the body-frame vectors of :func:`integrate_loads`.

    Parameters
    ----------
    force : array_like, shape (..., 3)
        F / (q S) along x (aft), y (starboard), z (up).
    moment : array_like, shape (..., 3)
        (M_x / (q S b), M_y / (q S c), M_z / (q S b)) in the body frame.
    alpha, beta : float or array_like
        Angle of attack and sideslip [rad], broadcast against ``force[..., 0]``.

    Returns
    -------
    PanelCoefficients
        CD along the freestream (cos a cos b, -sin b, sin a cos b), CL along (-sin a, 0, cos a),
        Cm = M_y, Cl = -M_x, Cn = -M_z (conventional body axes have x forward, z down).
    """
    f = np.asarray(force, dtype=float)
    m = np.asarray(moment, dtype=float)
    ca, sa = np.cos(alpha), np.sin(alpha)
    cb, sb = np.cos(beta), np.sin(beta)
    cx, cy, cz = f[..., 0], f[..., 1], f[..., 2]
    return PanelCoefficients(
        CL=-cx * sa + cz * ca,
        CD=cx * ca * cb - cy * sb + cz * sa * cb,
        Cm=m[..., 1].copy(),
        CX=cx.copy(),
        CY=cy.copy(),
        CZ=cz.copy(),
        Cl=-m[..., 0],
        Cn=-m[..., 2],
    )
