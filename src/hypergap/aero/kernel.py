"""The per-chunk load kernel shared by :func:`hypergap.aero.panel_loads` and
:class:`hypergap.model.FullModel`: pressure (and friction) coefficients of a block of conditions.

Frames, signs and the rotation model are those of :mod:`hypergap.aero.loads` (module docstring
and :func:`~hypergap.aero.loads.panel_loads`, Notes); the inputs are not checked here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.aero.integration import load_weights, local_inclination
from hypergap.aero.pressure import PanelFlag, PanelMethod, _pressure_kernel
from hypergap.aero.viscous import ViscousSettings, friction_coefficients, friction_stress
from hypergap.mesh.reference import Reference
from hypergap.validation import InputError

__all__ = ["FrictionInputs", "panel_chunk_loads"]


@dataclass(frozen=True)
class FrictionInputs:
    """What the friction kernel needs for one chunk of conditions (see :mod:`.viscous`).

    Attributes
    ----------
    running_length : numpy.ndarray, shape (m, n)
        Running length of each panel [m] (:func:`hypergap.aero.viscous.running_lengths`).
    pressure, temperature : numpy.ndarray, shape (m, 1)
        Freestream static pressure [Pa] and temperature [K].
    gas_constant : float
        [J/(kg K)].
    settings : ViscousSettings
    """

    running_length: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    gas_constant: float
    settings: ViscousSettings


def panel_chunk_loads(normals, areas, centroids, dirs, mach, gamma, method: PanelMethod,
                      reference: Reference, *, weights=None, q_hat=None,
                      friction: FrictionInputs | None = None, include=None):
    """Pressure (and friction) coefficients of one chunk of conditions: the shared kernel of
    :func:`~hypergap.aero.loads.panel_loads` and :class:`hypergap.model.FullModel`
    (unchecked inputs).

    Parameters
    ----------
    normals, centroids : numpy.ndarray, shape (n, 3) or (m, n, 3)
        Outward unit normals and centroids [m].
    areas : numpy.ndarray, shape (n,) or (m, n)
        Areas [m^2].
    dirs : numpy.ndarray, shape (m, 3)
        Freestream directions.
    mach : numpy.ndarray, shape (m, 1)
        Freestream Mach numbers.
    gamma : float or numpy.ndarray, shape (m, 1)
    method : PanelMethod
    reference : Reference
    weights : numpy.ndarray, shape (n, 6), optional
        Precomputed :func:`load_weights` (fixed panels).
    q_hat : numpy.ndarray, shape (m,), optional
        Pitch rate q c / (2 V) (see :func:`~hypergap.aero.loads.panel_loads`, Notes).
    friction : FrictionInputs, optional
        Given: the friction coefficients are computed too.
    include : numpy.ndarray of bool, shape (n,), optional
        Panels to integrate (others get cp and flags but add nothing).

    Returns
    -------
    pressure : numpy.ndarray, shape (m, 6)
        Pressure force and moment coefficients (FAILED panels left out).
    friction : numpy.ndarray, shape (m, 6) or None
    cp : numpy.ndarray, shape (m, n)
        Pressure coefficients on the freestream dynamic pressure.
    flags : numpy.ndarray of int8, shape (m, n)
    """
    if q_hat is not None:
        r = np.asarray(centroids) - np.asarray(reference.moment_point)
        ycr = np.stack([r[..., 2], np.zeros(r.shape[:-1]), -r[..., 0]], axis=-1)  # y x r
        u = dirs[:, None, :] - (2.0 * q_hat / reference.length)[:, None, None] * ycr
        speed = np.linalg.norm(u, axis=-1)
        flow = u / speed[..., None]
        theta = np.arcsin(np.clip(-np.sum(flow * normals, axis=-1), -1.0, 1.0))
        mloc = mach * speed
        if np.any(mloc <= 1.0):
            raise InputError("q_hat", "q_hat makes the flow some panels see subsonic "
                                      f"(local Mach down to {float(mloc.min()):.4g})")
        cp_loc, flags = _pressure_kernel(mloc, theta, gamma, method)
        cp = cp_loc * speed**2
    else:
        flow = dirs
        theta = local_inclination(normals, dirs)
        mloc = mach
        cp_loc, flags = _pressure_kernel(mloc, theta, gamma, method)
        cp = cp_loc
    w = load_weights(normals, areas, centroids, reference) if weights is None else weights
    if include is not None:
        w = w * include[:, None]
    cpi = np.where(flags == PanelFlag.FAILED, 0.0, cp) if np.any(
        flags == PanelFlag.FAILED) else cp
    pressure = cpi @ w if w.ndim == 2 else np.einsum("mn,mnk->mk", cpi, w)
    fric = None
    if friction is not None:
        tau = friction_stress(mloc, gamma, cp_loc, flags, friction.running_length,
                              friction.pressure, friction.temperature, friction.gas_constant,
                              friction.settings)
        if q_hat is not None:
            tau = tau * speed**2
        if include is not None:
            tau = tau * include
        fric = friction_coefficients(tau, normals, areas, centroids, flow, reference)
    return pressure, fric, cp, flags
