"""Altitude for a given dynamic pressure and Mach number, and altitude for a given density.

Dynamic pressure written with the Mach number, q = (gamma/2) p M^2 with gamma = 1.4, equals
(1/2) rho V^2 exactly in the U.S. Standard Atmosphere 1976, whose speed of sound is
a = sqrt(gamma p / rho) (US1976 Eqs. 42 and 50).  For a target q and Mach number the static
pressure is p* = 2 q / (gamma M^2); pressure decreases strictly with altitude, so the altitude
is the unique root of ln p(h) = ln p*.  It is found by a vectorized safeguarded Newton
iteration on ln p: the exact hydrostatic derivative d ln p / dh = -(rho/p) g0 (r0/(r0 + h))^2
(US1976 Eqs. 18 and 33) gives the Newton step, and a bracket [h_lo, h_hi] that always contains
the root replaces any step that leaves it by bisection, so the iteration converges for every
entry.

The forward direction, q at a (Mach, altitude), is
``hypergap.vocabulary.OperatingPoint.from_mach(mach, altitude).dynamic_pressure`` (the one
q = rho V^2 / 2 of the package).

The plain call returns the *geometric* altitude [m], which is what hypergap uses inside; the
paper's Table 3 quotes *geopotential* altitudes [m'] (23,408 m' for 95 kPa at Mach 6.5), so
``geopotential=True`` returns those instead (``hypergap.atmosphere.geopotential_altitude`` of
the geometric root).
"""

from __future__ import annotations

import numpy as np

from hypergap.atmosphere import (
    EARTH_RADIUS,
    GAMMA_AIR,
    MAX_ALTITUDE,
    geopotential_altitude,
    standard_atmosphere,
)
from hypergap.units import G0
from hypergap.validation import InputError, check_range

__all__ = [
    "GAMMA",
    "altitude_for_density",
    "altitude_for_dynamic_pressure",
    "density_gradient",
    "speed_of_sound_gradient",
]

GAMMA = GAMMA_AIR  #: ratio of specific heats used in q = (gamma/2) p M^2 (US 1976's 1.40)
_TOL = 1e-7  #: altitude tolerance of the root [m]
_MAX_ITER = 80


def _solve_decreasing(log_target: np.ndarray, fun, field: str) -> np.ndarray:
    """Root of log f(h) = log_target for a strictly decreasing f on [0, MAX_ALTITUDE].

    ``fun(h)`` returns (log f(h), d log f / dh) from one atmosphere evaluation.
    """
    lo = np.zeros_like(log_target)
    hi = np.full_like(log_target, MAX_ALTITUDE)
    f_lo = fun(lo)[0] - log_target
    f_hi = fun(hi)[0] - log_target
    bad = (f_lo < 0.0) | (f_hi > 0.0)
    if np.any(bad):
        raise InputError(
            field,
            f"{field}: {int(np.count_nonzero(bad))} of {bad.size} entries have no altitude in "
            f"the US1976 range [0, {MAX_ALTITUDE:.0f}] m",
        )
    # start at the altitude where a 7 km scale height would put the target
    h = np.clip(-7000.0 * f_lo, 0.0, MAX_ALTITUDE)
    for _ in range(_MAX_ITER):
        val, slope = fun(h)
        f = val - log_target
        lo = np.where(f > 0.0, h, lo)
        hi = np.where(f <= 0.0, h, hi)
        h_new = h - f / slope
        outside = ~((h_new > lo) & (h_new < hi))
        h_new = np.where(outside, 0.5 * (lo + hi), h_new)
        done = np.abs(h_new - h) < _TOL
        h = h_new
        if np.all(done):
            break
    return h


def _hydrostatic_factor(h: np.ndarray) -> np.ndarray:
    """g0 (r0 / (r0 + h))^2 = g0 dH/dh [m/s^2] (US1976 Eq. 18)."""
    return G0 * (EARTH_RADIUS / (EARTH_RADIUS + h)) ** 2


def altitude_for_dynamic_pressure(q, mach, *, geopotential: bool = False):
    """Altitude at which flight at a Mach number gives a dynamic pressure.

    Solves q = (gamma/2) p(h) M^2 (gamma = 1.4) for h on the U.S. Standard Atmosphere 1976.

    Parameters
    ----------
    q : float or array_like
        Dynamic pressure [Pa], > 0.
    mach : float or array_like
        Mach number [-], > 0; broadcast against ``q``.
    geopotential : bool, optional
        If True return the geopotential altitude [m'] (the paper's Table 3 convention)
        instead of the geometric altitude [m].

    Returns
    -------
    float or numpy.ndarray
        Geometric altitude [m] (or geopotential [m'] with ``geopotential=True``); a float for
        scalar input.

    Raises
    ------
    InputError
        If q or Mach is not positive, or the required pressure lies outside the US1976 range
        0-86 km.

    References
    ----------
    U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Eqs. 18, 33, 42, 50; Liu et al. 2023,
    Table 3 (altitudes of the ascent phases).
    """
    qv = check_range("q", q, 0.0, None, lo_open=True, unit="Pa")
    mv = check_range("mach", mach, 0.0, None, lo_open=True)
    scalar = np.ndim(qv) == 0 and np.ndim(mv) == 0
    qa, ma = np.broadcast_arrays(np.asarray(qv, float), np.asarray(mv, float))
    log_p = np.log(2.0 * qa / (GAMMA * ma**2)).astype(float)

    def fun(h):
        atm = standard_atmosphere(h)
        return np.log(atm.pressure), -atm.density / atm.pressure * _hydrostatic_factor(h)

    h = _solve_decreasing(np.atleast_1d(log_p), fun, "q")
    h = h.reshape(log_p.shape)
    if geopotential:
        h = geopotential_altitude(h)
    return float(h) if scalar else np.asarray(h)


def density_gradient(altitude, step: float = 2.0):
    """d rho / dh [kg/m^4] at geometric altitude, by a central difference of US1976.

    The step [m] is kept inside [0, 86 km] (one-sided at the ends).  Inside a layer the error
    is below 1e-9 relative for the default step.
    """
    h = np.asarray(altitude, dtype=float)
    lo = np.clip(h - step, 0.0, MAX_ALTITUDE)
    hi = np.clip(h + step, 0.0, MAX_ALTITUDE)
    d = (standard_atmosphere(hi).density - standard_atmosphere(lo).density) / (hi - lo)
    return float(d) if np.ndim(altitude) == 0 else d


def speed_of_sound_gradient(altitude, step: float = 2.0):
    """d a / dh [1/s] at geometric altitude, by a central difference of US1976."""
    h = np.asarray(altitude, dtype=float)
    lo = np.clip(h - step, 0.0, MAX_ALTITUDE)
    hi = np.clip(h + step, 0.0, MAX_ALTITUDE)
    d = (standard_atmosphere(hi).speed_of_sound - standard_atmosphere(lo).speed_of_sound) / (
        hi - lo
    )
    return float(d) if np.ndim(altitude) == 0 else d


def altitude_for_density(rho):
    """Geometric altitude [m] at which the US1976 density equals ``rho`` [kg/m^3].

    Used for the constant-q phase, where rho(h) = 2 q / V^2.  Density decreases strictly with
    altitude below 86 km, so the root is unique; same safeguarded Newton iteration as
    :func:`altitude_for_dynamic_pressure` with the derivative by central difference.
    """
    r = check_range("rho", rho, 0.0, None, lo_open=True, unit="kg/m^3")
    scalar = np.ndim(r) == 0
    log_r = np.log(np.atleast_1d(np.asarray(r, dtype=float)))

    def fun(h):
        rho = standard_atmosphere(h).density
        return np.log(rho), density_gradient(h) / rho

    h = _solve_decreasing(log_r, fun, "rho").reshape(np.shape(r))
    return float(h) if scalar else h
