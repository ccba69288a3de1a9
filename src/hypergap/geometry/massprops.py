"""Mass properties: given, or integrated from a skin areal density and a fill density.

Computed mode: a thin skin of areal density rho_s on every wetted face plus a uniform fill of
density rho_v.  Volume integrals use the signed tetrahedra (origin, v0, v1, v2) of the closed
surface; the second moments of a tetrahedron with one vertex at the origin are
``int x_a x_b dV = V/20 (sum_i p_ia p_ib + (sum_i p_ia)(sum_i p_ib))`` over its three other
vertices (Tonon, "Explicit exact formulas for the 3-D tetrahedron inertia tensor in terms of its
vertex coordinates", J. Math. Stat. 1(1), 2005).  The skin of each triangle is lumped at its
centroid.  The pitch inertia is I_y = int ((x - x_cg)^2 + (z - z_cg)^2) dm about the CG.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.geometry.config import MassConfig
from hypergap.validation import InputError, check_range

__all__ = ["MassProperties", "compute_mass_properties"]


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of gravity and pitch moment of inertia.

    Attributes
    ----------
    mass : float
        Vehicle mass [kg].
    cg : ndarray, shape (3,)
        Centre of gravity in the body frame [m].
    pitch_inertia : float
        I_y about the CG [kg m^2].
    """

    mass: float
    cg: np.ndarray
    pitch_inertia: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", check_range("mass.mass", self.mass, 0.0, None,
                                                     lo_open=True, unit="kg"))
        object.__setattr__(self, "pitch_inertia",
                           check_range("mass.pitch_inertia", self.pitch_inertia, 0.0, None,
                                       lo_open=True, unit="kg m^2"))
        cg = np.array(self.cg, dtype=float).reshape(3)
        cg.flags.writeable = False
        object.__setattr__(self, "cg", cg)


def _volume_moments(vertices: np.ndarray, faces: np.ndarray):
    p = vertices[faces]  # (f, 3 vertices, 3 coords)
    vol6 = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))
    vol = vol6 / 6.0
    s = p.sum(axis=1)
    first = (vol[:, None] * s / 4.0).sum(axis=0)
    second = np.einsum("f,fia,fib->ab", vol, p, p) + np.einsum("f,fa,fb->ab", vol, s, s)
    second /= 20.0
    return vol.sum(), first, second


def compute_mass_properties(cfg: MassConfig, vertices: np.ndarray, faces: np.ndarray,
                            wetted: np.ndarray) -> MassProperties:
    """Mass properties from the configuration and the (closed, outward) mesh.

    Parameters
    ----------
    cfg : MassConfig
        ``mode = "given"``: mass, (cg_x, 0, cg_z), pitch_inertia.  ``"computed"``: skin plus
        fill integrated over the mesh.
    vertices, faces : ndarray
        Undeflected vehicle mesh [m].
    wetted : ndarray of bool, shape (n_faces,)
        Faces that carry skin (not the engine capture/exit planes).
    """
    if cfg.mode == "given":
        # a CG outside the vehicle's bounding box is a typing error, not a design
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        for key, value, axis in (("cg_x", cfg.cg_x, 0), ("cg_z", cfg.cg_z, 2)):
            if not lo[axis] <= value <= hi[axis]:
                raise InputError(f"mass.{key}", f"mass.{key} = {value:g} m is outside the "
                                                f"vehicle's bounding box [{lo[axis]:.6g}, "
                                                f"{hi[axis]:.6g}] m")
        return MassProperties(cfg.mass, np.array([cfg.cg_x, 0.0, cfg.cg_z]), cfg.pitch_inertia)
    v, first, second = _volume_moments(vertices, faces)
    p = vertices[faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1) * wetted
    cen = p.mean(axis=1)
    ms = cfg.shell_density * area
    mv = cfg.volume_density
    mass = ms.sum() + mv * v
    check_range("mass.shell_density/volume_density (computed mass)", mass, 0.0, None,
                lo_open=True, unit="kg")
    cg = (ms @ cen + mv * first) / mass
    # second moments about the origin, then parallel-axis shift to the CG
    sxx = ms @ (cen[:, 0] ** 2) + mv * second[0, 0]
    szz = ms @ (cen[:, 2] ** 2) + mv * second[2, 2]
    iy = sxx + szz - mass * (cg[0] ** 2 + cg[2] ** 2)
    return MassProperties(float(mass), cg, float(iy))
