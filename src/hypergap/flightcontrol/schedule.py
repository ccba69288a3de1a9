"""Gain-scheduled LQI: fixed-point LQI designs on a (V, h) grid, gains interpolated.

Each grid plant gets its own :func:`hypergap.flightcontrol.lqi.design_lqi`; between grid points the
gains K_x, K_z are interpolated bilinearly in the normalized scheduling variables
dV = (2V - (V_max + V_min))/(V_max - V_min) and dh likewise (docs/architecture.md, paper
Eq. 24).  Bilinear interpolation is invariant under this affine map, so interpolating in
(dV, dh) equals interpolating in (V, h); outside the grid the gains are held at the edge.
The paper's analysis uses the fixed design-point gains (:class:`LQIController`); the
schedule is offered for comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import control
import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.linearize import StateSet, output_matrix, state_transform
from hypergap.flightcontrol.lqi import CONTROL_STATES, LQIController, design_lqi
from hypergap.validation import InputError, check_array

__all__ = ["ScheduledLQI", "design_lqi_schedule", "schedule_from_lpv_grid"]


def _axis(name: str, values) -> np.ndarray:
    arr = check_array(name, values, ndim=1)
    if arr.size < 1 or not np.all(np.isfinite(arr)) or np.any(np.diff(arr) <= 0):
        raise InputError(name, f"{name} must be finite and strictly increasing")
    return arr


def _weights(axis: np.ndarray, value: np.ndarray):
    """Lower index and fraction for linear interpolation on ``axis`` (clamped)."""
    if axis.size == 1:
        z = np.zeros(value.shape, dtype=int)
        return z, z, np.zeros(value.shape)
    v = np.clip(value, axis[0], axis[-1])
    i = np.clip(np.searchsorted(axis, v, side="right") - 1, 0, axis.size - 2)
    f = (v - axis[i]) / (axis[i + 1] - axis[i])
    return i, i + 1, f


@dataclass(frozen=True, eq=False)
class ScheduledLQI:
    """LQI gains on a (V, h) grid with bilinear interpolation.

    Attributes
    ----------
    velocities, altitudes : numpy.ndarray
        Grid axes [m/s], [m] (geometric).
    controllers : tuple of tuple of LQIController
        ``controllers[i][j]`` designed at (velocities[i], altitudes[j]).
    K_x_grid, K_z_grid : numpy.ndarray
        Gains, shapes (nV, nh, 2, 7) and (nV, nh, 2, 2).
    """

    velocities: np.ndarray
    altitudes: np.ndarray
    controllers: tuple
    K_x_grid: np.ndarray
    K_z_grid: np.ndarray

    def normalized(self, velocity, altitude) -> tuple[np.ndarray, np.ndarray]:
        """Scheduling variables (dV, dh) in [-1, 1] over the grid (paper Eq. 24)."""
        def norm(x, ax):
            span = ax[-1] - ax[0]
            return (2 * np.asarray(x, float) - (ax[-1] + ax[0])) / span if span > 0 else \
                np.zeros(np.shape(x))
        return norm(velocity, self.velocities), norm(altitude, self.altitudes)

    def gains_at(self, velocity, altitude) -> tuple[np.ndarray, np.ndarray]:
        """Interpolated (K_x, K_z), shapes (..., 2, 7) and (..., 2, 2)."""
        v = np.asarray(velocity, dtype=float)
        h = np.asarray(altitude, dtype=float)
        v, h = np.broadcast_arrays(v, h)
        i0, i1, fv = _weights(self.velocities, v)
        j0, j1, fh = _weights(self.altitudes, h)
        out = []
        for grid in (self.K_x_grid, self.K_z_grid):
            w = [((1 - fv) * (1 - fh), i0, j0), (fv * (1 - fh), i1, j0),
                 ((1 - fv) * fh, i0, j1), (fv * fh, i1, j1)]
            out.append(sum(wk[..., None, None] * grid[ik, jk] for wk, ik, jk in w))
        return out[0], out[1]

    def controller_at(self, i: int, j: int) -> LQIController:
        """The fixed-gain design at grid point (i, j)."""
        return self.controllers[i][j]

    def as_system(self, velocity: float, altitude: float) -> control.StateSpace:
        """Frozen-gain K(s) at a flight condition (same convention as
        :meth:`LQIController.as_system`)."""
        k_x, _ = self.gains_at(velocity, altitude)
        c_p = self.controllers[0][0].plant_C
        return control.ss(np.zeros((2, 2)), -c_p, k_x[:, 5:], k_x[:, :5],
                          states=["xe_V", "xe_h"], inputs=list(CONTROL_STATES),
                          outputs=["delta_e", "phi"])


@single_blas_threaded
def design_lqi_schedule(plants: Sequence[Sequence] | Callable, velocities: Sequence[float],
                        altitudes: Sequence[float], Q=None, R=None) -> ScheduledLQI:
    """LQI designs over a (V, h) grid.

    Parameters
    ----------
    plants : nested sequence or callable
        ``plants[i][j]`` (or ``plants(velocity, altitude)``): linear plant at
        (velocities[i], altitudes[j]) in the form accepted by :func:`design_lqi`.
    velocities, altitudes : sequence of float
        Strictly increasing grid axes [m/s], [m].
    Q, R : array_like, optional
        Weights, as in :func:`design_lqi` (the same at every point).
    """
    vs = _axis("velocities", velocities)
    hs = _axis("altitudes", altitudes)
    ctrls = []
    for i, v in enumerate(vs):
        row = []
        for j, h in enumerate(hs):
            p = plants(float(v), float(h)) if callable(plants) else plants[i][j]
            row.append(design_lqi(p, Q, R, design_velocity=float(v), design_altitude=float(h)))
        ctrls.append(tuple(row))
    kx = np.array([[c.K_x for c in row] for row in ctrls])
    kz = np.array([[c.K_z for c in row] for row in ctrls])
    return ScheduledLQI(velocities=vs, altitudes=hs, controllers=tuple(ctrls), K_x_grid=kx,
                        K_z_grid=kz)


@single_blas_threaded
def schedule_from_lpv_grid(grid, Q=None, R=None) -> ScheduledLQI:
    """LQI designs at the nodes of a gap-metric LPV grid (:class:`hypergap.lpv.grid.LPVGrid`).

    Uses the grid's ``velocity``, ``altitude`` node axes and its node matrices ``A``, ``B``
    (shapes (n_V, n_h, 5, 5), (n_V, n_h, 5, 2)); models in the FLIGHT state set are
    transformed to CONTROL (x_c = T x_f, A_c = T A T^-1, B_c = T B) and the outputs are
    [V, h] whatever the grid's outputs.

    Raises
    ------
    InputError
        If a node has no usable model (non-finite matrices, e.g. where the trim failed).
    """
    vs = np.asarray(grid.velocity, dtype=float).reshape(-1)
    hs = np.asarray(grid.altitude, dtype=float).reshape(-1)
    a = np.asarray(grid.A, dtype=float)
    b = np.asarray(grid.B, dtype=float)
    if a.shape[:2] != (vs.size, hs.size) or a.shape[2:] != (5, 5) or b.shape[2:] != (5, 2):
        raise InputError("grid", f"grid matrices of shape {a.shape}, {b.shape} do not match "
                         f"the node axes ({vs.size}, {hs.size})")
    states = StateSet(getattr(grid, "states", StateSet.CONTROL))
    if states is not StateSet.CONTROL:
        t = state_transform(StateSet.CONTROL) @ np.linalg.inv(state_transform(states))
        a = t @ a @ np.linalg.inv(t)
        b = t @ b
    c = output_matrix(("V", "h"), StateSet.CONTROL)
    bad = ~(np.all(np.isfinite(a), axis=(2, 3)) & np.all(np.isfinite(b), axis=(2, 3)))
    if np.any(bad):
        i, j = (int(k) for k in np.argwhere(bad)[0])
        raise InputError("grid", f"no linear model at node ({i}, {j}) (V = {vs[i]:.1f} m/s, "
                         f"h = {hs[j]:.0f} m)")
    return design_lqi_schedule(lambda v, h: (a[np.searchsorted(vs, v), np.searchsorted(hs, h)],
                                             b[np.searchsorted(vs, v), np.searchsorted(hs, h)],
                                             c), vs, hs, Q, R)
