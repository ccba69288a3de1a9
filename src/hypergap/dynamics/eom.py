"""Longitudinal equations of motion and their exact Jacobian (docs/architecture.md,
Flight-model equations).

States x = [h, V, alpha, theta, q] (geometric altitude [m], airspeed [m/s], angle of attack [rad],
pitch angle [rad], pitch rate [rad/s]); inputs u = [delta_e, phi] (elevon [rad], fuel
equivalence ratio [-]); gamma = theta - alpha.

Flat Earth (``EarthModel.FLAT``, the paper's equations, constant g)::

    h'     = V sin(gamma)
    V'     = (T cos(alpha) - D) / m - g sin(gamma)
    alpha' = -(T sin(alpha) + L) / (m V) + q + (g / V) cos(gamma)
    theta' = q
    q'     = M_y / I_y

These are the flat-Earth point-mass longitudinal equations of Liu et al. (2023, Eq. 12) and of
Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., section 2.6 (wind axes,
thrust along the body x axis).

Spherical, non-rotating Earth (``EarthModel.SPHERICAL``), r = R_E + h, g(r) = mu / r^2: the
flight-path equation of Vinh, Busemann & Culp (*Hypersonic and Planetary Entry Flight
Mechanics*, 1980, ch. 2, planar flight over a non-rotating sphere)
V gamma' = (L + T sin(alpha)) / m - (g - V^2 / r) cos(gamma) gives::

    h'     = r' = V sin(gamma)
    V'     = (T cos(alpha) - D) / m - g(r) sin(gamma)
    alpha' = -(T sin(alpha) + L) / (m V) + q + (g(r) / V - V / r) cos(gamma)
    theta' = q
    q'     = M_y / I_y

Here gamma and theta are measured from the *local horizontal* and q = theta' is the pitch rate
relative to it, as in the winged-cone equations of Wang & Stengel (J. Guid. Control Dyn. 23(4),
2000, eqs. 1-5: alpha' = q - gamma', q' = M_yy / I_yy).  With that choice a steady level flight
has q = 0 (trim is the same problem as on the flat Earth).  The body's inertial pitch rate is
q - (V / r) cos(gamma) (the local horizontal turns nose-down at V cos(gamma) / r); the exact
q' would add d/dt[(V / r) cos(gamma)] and the pitch damping would see the inertial rate.  Both
are neglected, as in the source: at 2 km/s and 30 km, V / r = 3.1e-4 rad/s, q_hat changes by
c_bar / (2 r) ~ 2e-6, and d/dt[(V / r) cos(gamma)] = V' / r ~ 2e-6 rad/s^2 at 1 g of thrust
excess.

Forces: L = qbar S CL, D = qbar S CD, T = qbar S_cap CT, M_y = qbar S c Cm + z_T T,
qbar = rho V^2 / 2, Mach = V / a(h), rho and a from US 1976 at the geometric altitude.  The
coefficients are evaluated at q_hat = q c_bar / (2 V) (pitch damping; a rate-dependent model
file, see :mod:`hypergap.dynamics.model`), so that e.g. Cm = Cm(alpha, delta_e, M, phi, h) +
Cm_q q_hat.

The Jacobian is assembled by the chain rule from the coefficient partials (exact for a
polynomial model file), dC/dq_hat (the q column: dC/dq = dC/dq_hat c_bar / (2 V); the V column
gains -dC/dq_hat q c_bar / (2 V^2)) and the atmosphere's altitude derivatives.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.dynamics.model import ALL_VARIABLES
from hypergap.validation import InputError, check_range
from hypergap.vocabulary import (
    INPUT_NAMES,
    STATE_NAMES,
    AeroCoefficients,
    EarthModel,
    Input,
    State,
    dynamic_pressure,
    mach_number,
)

__all__ = ["Forces", "derivatives", "derivatives_point", "derivatives_rows", "forces",
           "eom_jacobian", "STATE_NAMES", "INPUT_NAMES"]

#: Coefficient partials a trim iteration needs: alpha, delta_e, phi.
_TRIM_VARIABLES = (0, 1, 3)


@dataclass(frozen=True)
class Forces:
    """Forces and moment at one or many flight conditions (arrays broadcast over points).

    Attributes
    ----------
    lift, drag, thrust : numpy.ndarray
        L, D, T [N].
    pitching_moment : numpy.ndarray
        Total M_y = qbar S c Cm + z_T T [N m], positive nose up.
    mach : numpy.ndarray
        Flight Mach number [-].
    dynamic_pressure : numpy.ndarray
        qbar = rho V^2 / 2 [Pa].
    coefficients : AeroCoefficients
        The coefficients used.
    """

    lift: np.ndarray
    drag: np.ndarray
    thrust: np.ndarray
    pitching_moment: np.ndarray
    mach: np.ndarray
    dynamic_pressure: np.ndarray
    coefficients: AeroCoefficients


def _split(x, u):
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    if x.shape[-1:] != (5,):
        raise InputError("x", f"x must have last dimension 5 [h, V, alpha, theta, q], got "
                              f"shape {x.shape}")
    if u.shape[-1:] != (2,):
        raise InputError("u", f"u must have last dimension 2 [delta_e, phi], got shape {u.shape}")
    shape = np.broadcast_shapes(x.shape[:-1], u.shape[:-1])
    x = np.broadcast_to(x, shape + (5,))
    u = np.broadcast_to(u, shape + (2,))
    v = x[..., State.V]
    check_range("x[V]", v, 0.0, None, lo_open=True, unit="m/s")
    return x, u


def forces(model, x, u) -> Forces:
    """Aerodynamic and propulsive forces at states ``x`` (..., 5) and inputs ``u`` (..., 2).

    Parameters
    ----------
    model : FlightModel
    x : array_like
        States [h, V, alpha, theta, q] in [m, m/s, rad, rad, rad/s].
    u : array_like
        Inputs [delta_e, phi] in [rad, -].
    """
    return _forces(model, *_split(x, u))


def _forces(model, x: np.ndarray, u: np.ndarray) -> Forces:
    """:func:`forces` of states and inputs already checked and broadcast by ``_split``."""
    h, v, alpha = x[..., State.H], x[..., State.V], x[..., State.ALPHA]
    rho, a = model.atmosphere(h)
    mach = mach_number(v, a)
    qbar = dynamic_pressure(rho, v)
    veh = model.vehicle
    q_hat = x[..., State.Q] * veh.reference_length / (2.0 * v)
    c = model.evaluate(alpha, u[..., Input.DELTA_E], mach, u[..., Input.PHI], h, q_hat=q_hat)
    lift = qbar * veh.reference_area * np.asarray(c.CL)
    drag = qbar * veh.reference_area * np.asarray(c.CD)
    thrust = qbar * veh.capture_area * np.asarray(c.CT)
    moment = qbar * veh.reference_area * veh.reference_length * np.asarray(c.Cm) \
        + veh.thrust_offset * thrust
    return Forces(lift=lift, drag=drag, thrust=thrust, pitching_moment=moment, mach=mach,
                  dynamic_pressure=qbar, coefficients=c)


def derivatives(model, x, u) -> np.ndarray:
    """State derivatives f(x, u), shape (..., 5), vectorized over leading dimensions.

    Parameters
    ----------
    model : FlightModel
    x : array_like
        States [h, V, alpha, theta, q] in [m, m/s, rad, rad, rad/s], shape (..., 5).
    u : array_like
        Inputs [delta_e, phi] in [rad, -], shape (..., 2).

    Returns
    -------
    numpy.ndarray
        [h', V', alpha', theta', q'] in [m/s, m/s^2, rad/s, rad/s, rad/s^2].
    """
    return derivatives_rows(model, *_split(x, u))


def derivatives_rows(model, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """:func:`derivatives` of states (N, 5) and inputs (N, 2) already checked by the caller
    (float arrays of these shapes, finite, V > 0): the right-hand side of N stacked flights,
    which checks its states once per call.  The same computation without the checks and
    broadcasting of :func:`derivatives` (equal bit for bit)."""
    f = _forces(model, x, u)
    return _rates(model, x, f.lift, f.drag, f.thrust, f.pitching_moment)


def derivatives_point(model, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """:func:`derivatives` at one state, without its checks and broadcasting: the right-hand
    side of a simulation, which checks its state once per call (finite, V > 0).

    The same equations in the same order of operations on Python floats (the trigonometric
    functions are numpy's, as in :func:`derivatives`), and the coefficients of
    :meth:`FlightModel.evaluate_point`: for a model file the result equals
    :func:`derivatives` bit for bit (tests/dynamics/test_flight_eom_point.py).

    Parameters
    ----------
    model : FlightModel
    x : numpy.ndarray
        (5,) float state [h m, V m/s, alpha rad, theta rad, q rad/s], finite, V > 0.
    u : numpy.ndarray
        (2,) float inputs [delta_e rad, phi -], finite.

    Returns
    -------
    numpy.ndarray
        (5,) [h' m/s, V' m/s^2, alpha' rad/s, theta' rad/s, q' rad/s^2].
    """
    h, v, alpha, theta, q = x.tolist()
    de, phi = u.tolist()
    rho, a = model.atmosphere(h)
    rho, a = float(rho), float(a)
    veh = model.vehicle
    qbar = 0.5 * rho * v * v
    c_l, c_d, c_m, c_t = model.evaluate_point(np.array([alpha, de, v / a, phi, h]),
                                              q * veh.reference_length / (2.0 * v)).tolist()
    lift = qbar * veh.reference_area * c_l
    drag = qbar * veh.reference_area * c_d
    thrust = qbar * veh.capture_area * c_t
    moment = qbar * veh.reference_area * veh.reference_length * c_m \
        + veh.thrust_offset * thrust
    m = veh.mass
    if model.earth is EarthModel.FLAT:
        g, inv_r = model.g, 0.0
    else:
        g = model.gravitational_parameter / (model.earth_radius + h) ** 2
        inv_r = 1.0 / (model.earth_radius + h)
    gam = theta - alpha
    sg, cg = float(np.sin(gam)), float(np.cos(gam))
    sa, ca = float(np.sin(alpha)), float(np.cos(alpha))
    return np.array([v * sg, (thrust * ca - drag) / m - g * sg,
                     -(thrust * sa + lift) / (m * v) + q + (g / v - v * inv_r) * cg,
                     q, moment / veh.pitch_inertia])


def _gravity_terms(model, h, v):
    """g(h) [m/s^2], dg/dh [1/s^2] and the curvature rate 1 / r [1/m] (0 on the flat Earth)."""
    g = model.gravity(h)
    if model.earth is EarthModel.FLAT:
        zero = np.zeros_like(g)
        return g, zero, zero
    inv_r = 1.0 / (model.earth_radius + h)
    return g, -2.0 * g * inv_r, inv_r


def _rates(model, x, lift, drag, thrust, moment) -> np.ndarray:
    h, v, alpha, theta, q = (x[..., s] for s in State)
    m = model.vehicle.mass
    g, _, inv_r = _gravity_terms(model, h, v)
    gam = theta - alpha
    out = np.empty(np.broadcast_shapes(x.shape[:-1], np.shape(lift)) + (5,))
    out[..., State.H] = v * np.sin(gam)
    out[..., State.V] = (thrust * np.cos(alpha) - drag) / m - g * np.sin(gam)
    out[..., State.ALPHA] = -(thrust * np.sin(alpha) + lift) / (m * v) + q \
        + (g / v - v * inv_r) * np.cos(gam)
    out[..., State.THETA] = q
    out[..., State.Q] = moment / model.vehicle.pitch_inertia
    return out


def eom_jacobian(model, x, u, *, trim_columns: bool = False
                 ) -> tuple[np.ndarray, np.ndarray]:
    """f(x, u) and its Jacobian with respect to [x, u].

    Parameters
    ----------
    model : FlightModel
    x, u : array_like
        States [h, V, alpha, theta, q] (..., 5) and inputs [delta_e, phi] (..., 2).
    trim_columns : bool
        The iteration matrix of a trim: only the columns it uses (alpha, theta, q, delta_e,
        phi), the h and V columns NaN, and for a model with finite-difference partials by
        one-sided differences (3 stencil points and the centre instead of 11; the trim's roots
        do not depend on its iteration matrix).

    Returns
    -------
    f : numpy.ndarray
        Shape (..., 5).
    jac : numpy.ndarray
        Shape (..., 5, 7): d f_i / d z_j with z = [h, V, alpha, theta, q, delta_e, phi].
    """
    x, u = _split(x, u)
    h, v, alpha, theta, q = (x[..., s] for s in State)
    de, phi = u[..., Input.DELTA_E], u[..., Input.PHI]
    veh = model.vehicle
    m, iy = veh.mass, veh.pitch_inertia
    g, dg_dh, inv_r = _gravity_terms(model, h, v)
    rho, a, drho, da = model.atmosphere_derivatives(h)
    mach = mach_number(v, a)
    qbar = dynamic_pressure(rho, v)
    cbar2v = veh.reference_length / (2.0 * v)
    q_hat = q * cbar2v
    shape = x.shape[:-1]
    # (4, ...) and (4, ..., 5): one stacked evaluation for finite differences
    cv, gr = model.coefficients_and_gradient(alpha, de, mach, phi, h, q_hat=q_hat,
                                             variables=_TRIM_VARIABLES if trim_columns
                                             else ALL_VARIABLES, forward=trim_columns)
    cv = np.broadcast_to(cv, (4,) + shape)
    rd = np.broadcast_to(model.rate_derivatives(alpha, de, mach, phi, h), (4,) + shape)
    # partials of the coefficients w.r.t. (h, V, alpha, delta_e, phi, q)
    dmach_dh = -v / (a * a) * da
    dc = np.stack([
        gr[..., 2] * dmach_dh + gr[..., 4],   # h
        gr[..., 2] / a - rd * q_hat / v,      # V (Mach and q_hat = q c / (2 V))
        gr[..., 0],                           # alpha
        gr[..., 1],                           # delta_e
        gr[..., 3],                           # phi
        rd * cbar2v,                          # q
    ], axis=-1)                                # (4, ..., 6)
    zero = np.zeros_like(v)
    dq = np.stack([0.5 * v * v * drho, rho * v, zero, zero, zero, zero], axis=-1)  # (..., 6)
    area = np.array([veh.reference_area, veh.reference_area,
                     veh.reference_area * veh.reference_length, veh.capture_area])
    area = area.reshape((4,) + (1,) * len(shape))
    fk = qbar * area * cv                                           # (4, ...) L, D, Ma, T
    dfk = area[..., None] * (cv[..., None] * dq + qbar[..., None] * dc)  # (4, ..., 6)
    lift, drag, maero, thrust = fk
    d_l, d_d, d_ma, d_t = dfk
    moment = maero + veh.thrust_offset * thrust
    d_m = d_ma + veh.thrust_offset * d_t
    f = _rates(model, x, lift, drag, thrust, moment)

    gam = theta - alpha
    sg, cg = np.sin(gam), np.cos(gam)
    sa, ca = np.sin(alpha), np.cos(alpha)
    jac = np.zeros(shape + (5, 7))
    H, V, A, TH, Q, DE, PHI = range(7)
    z_of = {H: 0, V: 1, A: 2, DE: 3, PHI: 4, Q: 5}  # column -> index in the force partials
    # h' = V sin(gamma)
    jac[..., 0, V] = sg
    jac[..., 0, A] = -v * cg
    jac[..., 0, TH] = v * cg
    # V' = (T cos a - D)/m - g(h) sin(gamma)
    for col, k in z_of.items():
        jac[..., 1, col] = (d_t[..., k] * ca - d_d[..., k]) / m
    jac[..., 1, H] += -dg_dh * sg
    jac[..., 1, A] += -thrust * sa / m + g * cg
    jac[..., 1, TH] = -g * cg
    # alpha' = -(T sin a + L)/(m V) + q + (g(h)/V - V/r) cos(gamma), r = R_E + h
    grav = g / v - v * inv_r
    for col, k in z_of.items():
        jac[..., 2, col] = -(d_t[..., k] * sa + d_l[..., k]) / (m * v)
    jac[..., 2, H] += (dg_dh / v + v * inv_r * inv_r) * cg
    jac[..., 2, V] += (thrust * sa + lift) / (m * v * v) + (-g / (v * v) - inv_r) * cg
    jac[..., 2, A] += -thrust * ca / (m * v) + grav * sg
    jac[..., 2, TH] = -grav * sg
    jac[..., 2, Q] += 1.0
    # theta' = q
    jac[..., 3, Q] = 1.0
    # q' = M_y / I_y
    for col, k in z_of.items():
        jac[..., 4, col] = d_m[..., k] / iy
    return f, jac
