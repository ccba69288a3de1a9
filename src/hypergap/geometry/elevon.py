"""Elevon deflection: rigid rotation of the elevon vertices about their hinge lines.

Rodrigues' rotation formula (e.g. Goldstein, "Classical Mechanics", 3rd ed., Sec. 4.9):
``v' = v cos d + (u x v) sin d + u (u . v)(1 - cos d)`` for a unit axis u through a point a and
``v = p - a``.  Each hinge axis is oriented with a positive y component, so that a positive
deflection (right-hand rotation) moves the trailing edge down on both wings (docs/architecture.md,
Frames and signs: delta_e positive trailing edge down).  Vectorized over many deflections.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.validation import InputError

__all__ = ["HingeSet", "MAX_DEFLECTION"]

#: Largest |delta_e| for which the deflected mesh is guaranteed valid [rad].
MAX_DEFLECTION = np.radians(30.0)


@dataclass(frozen=True)
class HingeSet:
    """The moving vertices and their hinge axes.

    Attributes
    ----------
    indices : ndarray of int, shape (n_moving,)
        Mesh vertex indices that move with the elevons.
    points : ndarray, shape (n_moving, 3)
        Their undeflected coordinates [m].
    axis_point : ndarray, shape (n_moving, 3)
        A point of the hinge line of each moving vertex [m].
    axis_dir : ndarray, shape (n_moving, 3)
        Unit direction of that hinge line (positive y component) [-].
    """

    indices: np.ndarray
    points: np.ndarray
    axis_point: np.ndarray
    axis_dir: np.ndarray

    def rotate(self, delta_e) -> np.ndarray:
        """Coordinates of the moving vertices at deflections ``delta_e``.

        Parameters
        ----------
        delta_e : float or array_like, shape (m,)
            Elevon deflections, positive trailing edge down [rad]; |delta_e| <= 30 deg.

        Returns
        -------
        ndarray, shape (m, n_moving, 3) (or (n_moving, 3) for a scalar) [m]
        """
        d = np.asarray(delta_e, dtype=float)
        scalar = d.ndim == 0
        d = np.atleast_1d(d)
        if d.ndim != 1:
            raise InputError("delta_e", f"delta_e must be a scalar or 1-D, got shape {d.shape}")
        bad = ~np.isfinite(d) | (np.abs(d) > MAX_DEFLECTION + 1e-12)
        if np.any(bad):
            raise InputError("delta_e", f"delta_e: {int(bad.sum())} of {d.size} entries outside "
                                        f"[-30, 30] deg; first is "
                                        f"{np.degrees(d[bad][0]):.6g} deg")
        v = self.points - self.axis_point
        u = self.axis_dir
        uxv = np.cross(u, v)
        uuv = u * np.einsum("ij,ij->i", u, v)[:, None]
        c = np.cos(d)[:, None, None]
        s = np.sin(d)[:, None, None]
        out = self.axis_point + c * v + s * uxv + (1.0 - c) * uuv
        return out[0] if scalar else out
