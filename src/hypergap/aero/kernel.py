"""The one chunked panel evaluation shared by :func:`hypergap.aero.panel_loads` and
:class:`hypergap.model.FullModel` (:func:`chunked_loads` over a :class:`PanelGroup`), and its
per-chunk kernel :func:`panel_chunk_loads`: pressure (and friction) coefficients of a block of
conditions.

Frames, signs and the rotation model are those of :mod:`hypergap.aero.loads` (module docstring
and :func:`~hypergap.aero.loads.panel_loads`, Notes); the inputs are not checked here.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hypergap.aero.friction_sums import FrictionGeometry, friction_coefficients
from hypergap.aero.integration import inclination_from_cosines, load_weights, local_inclination
from hypergap.aero.pressure import (
    N_FLAGS,
    PanelFlag,
    PanelMethod,
    _pressure_kernel,
    _pressure_partials,
)
from hypergap.aero.running_length import RunningLengths
from hypergap.aero.scratch import current_pool, scratch_scope
from hypergap.aero.viscous import ViscousSettings, friction_stress
from hypergap.mesh.reference import Reference
from hypergap.validation import InputError, as_enum

__all__ = ["ChunkSums", "FrictionInputs", "FrictionState", "PanelGroup", "RateMethod",
           "chunked_loads", "panel_chunk_loads", "panel_chunk_rates"]


class RateMethod(enum.Enum):
    """How the pitch-rate derivatives dC/dq_hat of the pressure loads are computed."""

    #: Closed form at q_hat = 0 from the same panel pass (:func:`panel_chunk_rates`).
    ANALYTIC = "analytic"
    #: One-sided difference: a second rotating-panel evaluation at q_hat = step (the reference).
    DIFFERENCE = "difference"

    @classmethod
    def coerce(cls, value: RateMethod | str) -> RateMethod:
        """Accept a member or its string value (any case)."""
        return as_enum("rate_method", value if isinstance(value, cls) else str(value).lower(), cls)


@dataclass(frozen=True)
class FrictionInputs:
    """What the friction kernel needs for one chunk of conditions (see :mod:`.viscous`).

    Attributes
    ----------
    running_length : numpy.ndarray, shape (m, n)
        Running length of each panel [m] (:func:`hypergap.aero.running_length.running_lengths`).
    pressure, temperature : numpy.ndarray, shape (m, 1)
        Freestream static pressure [Pa] and temperature [K].
    gas_constant : float
        [J/(kg K)].
    settings : ViscousSettings
    geometry : FrictionGeometry, optional
        Precomputed geometry terms of fixed panels (:func:`friction_coefficients`).
    """

    running_length: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    gas_constant: float
    settings: ViscousSettings
    geometry: FrictionGeometry | None = None


@dataclass(frozen=True)
class FrictionState:
    """What the friction kernel needs over all the conditions of :func:`chunked_loads`.

    Attributes
    ----------
    lengths : RunningLengths
        Leading points of the mesh components (set once per mesh).
    pressure, temperature : numpy.ndarray, shape (m,)
        Freestream static pressure [Pa] and temperature [K] of each condition.
    gas_constant : float
        [J/(kg K)].
    settings : ViscousSettings
    """

    lengths: RunningLengths
    pressure: np.ndarray
    temperature: np.ndarray
    gas_constant: float
    settings: ViscousSettings


@dataclass(frozen=True)
class PanelGroup:
    """Panels evaluated together over the conditions: fixed geometry, or rebuilt per chunk.

    Attributes
    ----------
    faces : numpy.ndarray of int or None
        Mesh indices of the panels (for the running length); ``None``: all faces, in order.
    geometry : tuple of numpy.ndarray or None
        Fixed (normals (n, 3), areas (n,), centroids (n, 3)) [-, m^2, m]; ``None`` with
        ``moving``.
    weights : numpy.ndarray, shape (n, 6), or None
        :func:`load_weights` of the fixed geometry.
    moving : callable or None
        ``moving(i0, i1)`` -> (normals, areas, centroids) of shapes (k, n, 3), (k, n),
        (k, n, 3) for the conditions i0:i1 (e.g. deflected elevons).
    include : numpy.ndarray of bool, shape (n,), or None
        Panels integrated (others get cp and flags but add nothing); ``None``: all.
    cost : int
        Condition x panel elements one condition counts for in the chunk size (default n).
    """

    faces: np.ndarray | None
    geometry: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    weights: np.ndarray | None = None
    moving: Callable[[int, int], tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None
    include: np.ndarray | None = None
    cost: int = 1

    @classmethod
    def fixed(cls, normals, areas, centroids, reference: Reference, *, faces=None,
              include=None) -> PanelGroup:
        """A group of fixed panels, with their load weights."""
        return cls(faces, (normals, areas, centroids),
                   load_weights(normals, areas, centroids, reference), include=include,
                   cost=max(int(normals.shape[0]), 1))


@dataclass(frozen=True)
class ChunkSums:
    """Per-condition results of :func:`chunked_loads`.

    Attributes
    ----------
    pressure : numpy.ndarray, shape (m, 6)
        Pressure force and moment coefficients (body frame; FAILED panels left out).
    friction : numpy.ndarray, shape (m, 6), or None
        Friction coefficients (with ``friction``).
    rate : numpy.ndarray, shape (m, 6), or None
        Derivatives dC/dq_hat of the pressure coefficients at q_hat = 0 (with ``rates``).
    failed : numpy.ndarray of bool, shape (m,)
        A (integrated) panel of the condition is FAILED (in either evaluation), or its rate
        derivatives are not finite.
    counts : numpy.ndarray of int, shape (m, N_FLAGS), or None
        Integrated panels per :class:`PanelFlag` (with ``count_flags``).
    cp : numpy.ndarray, shape (m, n), or None
        Pressure coefficients of every panel (with ``return_cp``).
    flags : numpy.ndarray of int8, shape (m, n), or None
        :class:`PanelFlag` of every panel (with ``return_cp``).
    """

    pressure: np.ndarray
    friction: np.ndarray | None
    rate: np.ndarray | None
    failed: np.ndarray
    counts: np.ndarray | None
    cp: np.ndarray | None
    flags: np.ndarray | None


def _pitch_rate_field(centroids, reference: Reference) -> np.ndarray:
    """w = -(2 / c) (y x r): the local flow velocity per unit q_hat over V of a panel at
    ``centroids`` (r from the moment point) when the vehicle pitches at q_hat = q c / (2 V)
    (quasi-steady rotation, Etkin & Reid, *Dynamics of Flight*, ch. 5); shape of
    ``centroids``."""
    r = np.asarray(centroids) - np.asarray(reference.moment_point)
    scale = -2.0 / reference.length
    return np.stack([scale * r[..., 2], np.zeros(r.shape[:-1]), -scale * r[..., 0]], axis=-1)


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
    dn = None
    if q_hat is not None:
        u = dirs[:, None, :] + q_hat[:, None, None] * _pitch_rate_field(centroids, reference)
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
        flow, mloc = dirs, mach
        if friction is not None and normals.ndim == 2:
            dn = dirs @ normals.T  # d.n once: inclinations and friction tangents share it
            theta = inclination_from_cosines(dn)
        else:
            theta = local_inclination(normals, dirs)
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
        ws = current_pool()  # tau from the scratch pool of the evaluation, if one is open
        mark = ws.mark()
        tau = friction_stress(mloc, gamma, cp_loc, flags, friction.running_length,
                              friction.pressure, friction.temperature, friction.gas_constant,
                              friction.settings, out=ws.empty(cp_loc.shape))
        if q_hat is not None:
            tau *= speed**2
        if include is not None:
            tau *= include
        fric = friction_coefficients(tau, normals, areas, centroids, flow, reference,
                                     geometry=friction.geometry, cosines=dn,
                                     weights=w if w.ndim == 3 and flow.ndim == 2 else None)
        ws.release(mark)
    return pressure, fric, cp, flags


def panel_chunk_rates(normals, centroids, dirs, mach, gamma, method: PanelMethod,
                      reference: Reference, cp, flags, weights, *, include=None):
    """Pitch-rate derivatives dC/dq_hat at q_hat = 0 of the pressure coefficients of one
    chunk, in closed form from the unrotated pass's ``cp`` and ``flags`` (unchecked inputs).

    Each panel sees the local flow u = d + q_hat w, w = -(2/c) (y x r) (r from the moment
    point; the rotation model of :func:`~hypergap.aero.loads.panel_loads`, Notes), and
    cp = cp_loc(M |u|, theta) |u|^2 with sin(theta) = -u.n/|u|.  At q_hat = 0
    (|d| = 1)::

        d|u|/dq_hat   = d.w
        dtheta/dq_hat = -(w.n - (d.n)(d.w)) / cos(theta)
        dcp/dq_hat    = (dcp/dM M + 2 cp) d.w + dcp/dtheta dtheta/dq_hat

    with the pressure law's partials (:func:`hypergap.aero.pressure.panel_pressure_partials`);
    integrated with the load weights like the loads.  A panel at theta = -pi/2 (normal along
    the flow, cos(theta) = 0) has no first-order change of theta: 0.

    Parameters
    ----------
    normals, centroids : numpy.ndarray, shape (n, 3) or (m, n, 3)
        Outward unit normals and centroids [m].
    dirs : numpy.ndarray, shape (m, 3)
        Freestream directions.
    mach : numpy.ndarray, shape (m, 1)
    gamma : float or numpy.ndarray, shape (m, 1)
    method : PanelMethod
    reference : Reference
    cp : numpy.ndarray, shape (m, n)
        Pressure coefficients of the unrotated pass (:func:`panel_chunk_loads`).
    flags : numpy.ndarray of int8, shape (m, n)
        Their :class:`PanelFlag` values.
    weights : numpy.ndarray, shape (n, 6) or (m, n, 6)
        :func:`load_weights` of the panels.
    include : numpy.ndarray of bool, shape (n,), optional
        Panels integrated.

    Returns
    -------
    numpy.ndarray, shape (m, 6)
        dC/dq_hat of the six pressure force and moment coefficients (FAILED panels add 0).

    References
    ----------
    Etkin & Reid, *Dynamics of Flight*, 3rd ed., ch. 5 (quasi-steady rotation); the partials:
    NACA Report 1135, Anderson, *Modern Compressible Flow*, 3rd ed., sec. 4.3, 4.14.
    """
    wv = _pitch_rate_field(centroids, reference)
    if normals.ndim == 2:
        dn = dirs @ normals.T
        dw = dirs @ wv.T
    else:
        dn = np.einsum("mnk,mk->mn", normals, dirs)
        dw = np.einsum("mnk,mk->mn", wv, dirs)
    # dtheta/dq_hat numerator -(w.n - (d.n)(d.w)); sin(theta) = -d.n as the unrotated pass
    num = dn * dw
    num -= np.sum(wv * normals, axis=-1)
    sin_t = np.negative(dn, out=dn)
    np.clip(sin_t, -1.0, 1.0, out=sin_t)
    cos_t = sin_t * sin_t
    np.subtract(1.0, cos_t, out=cos_t)
    np.sqrt(cos_t, out=cos_t)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        d_m, d_t = _pressure_partials(mach, sin_t, cos_t, gamma, method, cp, flags)
    dtheta = np.divide(num, cos_t, out=np.zeros_like(num), where=cos_t > 1e-12)
    dtheta *= d_t
    d_m *= mach
    d_m += 2.0 * cp
    d_m *= dw
    dcp = np.add(d_m, dtheta, out=d_m)
    bad = flags == PanelFlag.FAILED  # cp NaN: left out, as from the loads
    if np.any(bad):
        dcp[bad] = 0.0
    w = weights if include is None else weights * include[:, None]
    return dcp @ w if w.ndim == 2 else np.einsum("mn,mnk->mk", dcp, w)


def _count_flags(flags: np.ndarray) -> np.ndarray:
    """Number of panels per :class:`PanelFlag` in each row of ``flags`` (m, n) -> (m, N_FLAGS)."""
    m = flags.shape[0]
    rows = np.arange(m, dtype=np.int64)[:, None] * N_FLAGS
    return np.bincount((flags + rows).ravel(), minlength=m * N_FLAGS).reshape(m, N_FLAGS)


def chunked_loads(group: PanelGroup, dirs, mach, gamma, method: PanelMethod,
                  reference: Reference, *, chunk_elements: int,
                  friction: FrictionState | None = None, q_hat=None,
                  rates: RateMethod | None = None, rate_step: float | None = None,
                  count_flags: bool = False, return_cp: bool = False) -> ChunkSums:
    """:func:`panel_chunk_loads` over chunks of about ``chunk_elements`` condition x panel
    elements: the one chunked evaluation of :func:`~hypergap.aero.loads.panel_loads` and
    :class:`hypergap.model.FullModel` (unchecked inputs).

    Parameters
    ----------
    group : PanelGroup
        The panels.
    dirs : numpy.ndarray, shape (m, 3)
        Freestream directions.
    mach : numpy.ndarray, shape (m,)
        Freestream Mach numbers.
    gamma : float or numpy.ndarray, shape (m,)
        Ratio of specific heats (one value for all conditions is passed on as a scalar).
    method : PanelMethod
    reference : Reference
    chunk_elements : int
        Condition x panel elements per chunk (bounds the temporaries).
    friction : FrictionState, optional
        Given: the friction coefficients too.
    q_hat : numpy.ndarray, shape (m,), optional
        Pitch rate of the conditions (rotating panels).
    rates : RateMethod, optional
        Also the derivatives dC/dq_hat of the pressure loads at q_hat = 0 (not with
        ``q_hat``): ANALYTIC in closed form from the same pass (:func:`panel_chunk_rates`;
        a non-finite derivative marks the condition failed), DIFFERENCE by a one-sided
        difference with ``rate_step`` (one more inviscid evaluation; a panel that turns
        FAILED there marks the condition failed).
    rate_step : float, optional
        Step in q_hat of the DIFFERENCE method [-] (finite, nonzero; negative: backward).
    count_flags : bool
        Count the integrated panels per flag.
    return_cp : bool
        Keep every panel's cp and flag.

    Returns
    -------
    ChunkSums
    """
    ncond = mach.size
    if rates is not None and q_hat is not None:
        raise InputError("q_hat", "the rate derivatives are taken at q_hat = 0 (no q_hat)")
    if rates is RateMethod.DIFFERENCE and not (rate_step is not None and np.isfinite(rate_step)
                                               and rate_step != 0.0):
        raise InputError("rate_step", f"rate_step = {rate_step!r} must be a finite nonzero "
                                      "number for the difference rate method")
    if np.ndim(gamma) and np.all(gamma == gamma[0]):
        gamma = float(gamma[0])
    npan = group.cost if group.geometry is None else group.geometry[0].shape[0]
    out = ChunkSums(np.empty((ncond, 6)), None if friction is None else np.empty((ncond, 6)),
                    None if rates is None else np.empty((ncond, 6)),
                    np.zeros(ncond, dtype=bool),
                    np.zeros((ncond, N_FLAGS), dtype=np.int64) if count_flags else None,
                    np.empty((ncond, npan)) if return_cp else None,
                    np.empty((ncond, npan), dtype=np.int8) if return_cp else None)
    step = max(1, chunk_elements // max(group.cost, 1))
    inc = group.include
    fgeo = None if friction is None or group.geometry is None else FrictionGeometry.of(
        *group.geometry, reference)
    with scratch_scope():  # the friction temporaries reuse one pool over the chunks
        for i0 in range(0, ncond, step):
            i1 = min(ncond, i0 + step)
            if group.moving is None:
                geom, w = group.geometry, group.weights
            else:
                geom = group.moving(i0, i1)
                w = load_weights(*geom, reference)
            d, m = dirs[i0:i1], mach[i0:i1, None]
            g = gamma if np.ndim(gamma) == 0 else gamma[i0:i1, None]
            fr = None
            if friction is not None:
                fr = FrictionInputs(friction.lengths(geom[2], d, group.faces),
                                    friction.pressure[i0:i1, None],
                                    friction.temperature[i0:i1, None], friction.gas_constant,
                                    friction.settings, fgeo)
            pres, fric, cp, flags = panel_chunk_loads(
                *geom, d, m, g, method, reference, weights=w,
                q_hat=None if q_hat is None else q_hat[i0:i1], friction=fr, include=inc)
            out.pressure[i0:i1] = pres
            if fric is not None:
                out.friction[i0:i1] = fric
            integrated = flags if inc is None else flags[:, inc]
            if count_flags:
                out.counts[i0:i1] = _count_flags(integrated)
                out.failed[i0:i1] = out.counts[i0:i1, PanelFlag.FAILED] > 0
            else:
                out.failed[i0:i1] = (integrated == PanelFlag.FAILED).any(axis=1)
            if return_cp:
                out.cp[i0:i1] = cp
                out.flags[i0:i1] = flags
            if rates is RateMethod.ANALYTIC:
                out.rate[i0:i1] = panel_chunk_rates(geom[0], geom[2], d, m, g, method,
                                                    reference, cp, flags, w, include=inc)
                # a non-finite derivative (a panel exactly at detachment) is reported
                out.failed[i0:i1] |= ~np.isfinite(out.rate[i0:i1]).all(axis=1)
            elif rates is RateMethod.DIFFERENCE:
                pq, _, _, fq = panel_chunk_loads(*geom, d, m, g, method, reference, weights=w,
                                                 q_hat=np.full(i1 - i0, rate_step), include=inc)
                out.rate[i0:i1] = (pq - pres) / rate_step
                fq = fq if inc is None else fq[:, inc]
                out.failed[i0:i1] |= (fq == PanelFlag.FAILED).any(axis=1)
    return out
