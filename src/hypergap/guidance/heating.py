"""Stagnation-point convective heating along a planned ascent (Sutton-Graves correlation).

The stagnation-point heat flux of a blunt nose of radius R_n in Earth air is

    q_s = k sqrt(rho / R_n) V^3,   k = 1.7415e-4 kg^0.5 / m   (q_s in W/m^2)

(K. Sutton and R. A. Graves, "A general stagnation-point convective-heating equation for arbitrary
gas mixtures", NASA TR R-376, 1971; the SI constant for air).  It is a cold-wall, laminar,
equilibrium-boundary-layer correlation, adequate for conceptual sizing; the nose radius comes from
the vehicle file (``fuselage.nose_radius``).  Along an :class:`~hypergap.guidance.AscentPlan`,
rho is the US 1976 density at the plan's geometric altitude and V its velocity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.atmosphere import standard_atmosphere
from hypergap.validation import check_range

__all__ = ["SUTTON_GRAVES_EARTH", "HeatingHistory", "stagnation_heating",
           "sutton_graves_heat_flux"]

#: Sutton-Graves constant for Earth air [kg^0.5 / m] (NASA TR R-376, 1971): q [W/m^2] with
#: rho [kg/m^3], R_n [m], V [m/s].
SUTTON_GRAVES_EARTH = 1.7415e-4


def sutton_graves_heat_flux(density, velocity, nose_radius, *, k: float = SUTTON_GRAVES_EARTH
                            ) -> np.ndarray:
    """Stagnation-point heat flux q = k sqrt(rho / R_n) V^3 [W/m^2] (Sutton & Graves 1971).

    Parameters
    ----------
    density : array_like
        Free-stream density rho [kg/m^3], >= 0.
    velocity : array_like
        Flight speed V [m/s], >= 0.
    nose_radius : float
        Nose radius R_n [m], > 0.
    k : float
        Correlation constant [kg^0.5 / m]; default Earth air.

    Returns
    -------
    numpy.ndarray
        Heat flux [W/m^2], broadcast over ``density`` and ``velocity``.
    """
    inf = np.inf  # open upper bound: infinity is refused like NaN
    rho = check_range("density", density, 0.0, inf, hi_open=True, unit="kg/m^3")
    v = check_range("velocity", velocity, 0.0, inf, hi_open=True, unit="m/s")
    rn = check_range("nose_radius", nose_radius, 0.0, inf, lo_open=True, hi_open=True,
                     unit="m")
    kk = check_range("k", k, 0.0, inf, lo_open=True, hi_open=True, unit="kg^0.5/m")
    return kk * np.sqrt(np.asarray(rho, dtype=float) / rn) * np.asarray(v, dtype=float) ** 3


@dataclass(frozen=True)
class HeatingHistory:
    """Stagnation-point heat flux along an ascent.

    Attributes
    ----------
    t : numpy.ndarray
        Time [s] (the plan's samples).
    heat_flux : numpy.ndarray
        Sutton-Graves heat flux [W/m^2] at each sample.
    nose_radius : float
        R_n [m].
    peak_heat_flux : float
        Largest heat flux over the samples [W/m^2].
    time_of_peak : float
        Its time [s].
    heat_load : float
        Time integral of the heat flux (trapezoidal) [J/m^2].
    limit : float or None
        The limit checked [W/m^2] (``None``: no limit).
    met : bool
        ``peak_heat_flux <= limit`` (True without a limit).
    """

    t: np.ndarray
    heat_flux: np.ndarray
    nose_radius: float
    peak_heat_flux: float
    time_of_peak: float
    heat_load: float
    limit: float | None
    met: bool


def stagnation_heating(plan, nose_radius: float, *, limit: float | None = None,
                       k: float = SUTTON_GRAVES_EARTH) -> HeatingHistory:
    """Sutton-Graves heat flux along a planned ascent, its peak and an optional limit check.

    Parameters
    ----------
    plan : AscentPlan
        Uses ``t`` [s], ``velocity`` [m/s] and ``altitude`` (geometric) [m].
    nose_radius : float
        R_n [m], > 0.
    limit : float or None
        Largest acceptable heat flux [W/m^2] (> 0), or ``None`` / 0 for no limit.
    k : float
        Correlation constant [kg^0.5 / m].

    Returns
    -------
    HeatingHistory
    """
    t = np.asarray(plan.t, dtype=float)
    rho = np.asarray(standard_atmosphere(np.asarray(plan.altitude, dtype=float)).density)
    q = sutton_graves_heat_flux(rho, plan.velocity, nose_radius, k=k)
    if limit is not None:
        limit = float(check_range("limit", limit, 0.0, np.inf, hi_open=True, unit="W/m^2"))
        if limit == 0.0:
            limit = None
    i = int(np.argmax(q))
    peak = float(q[i])
    load = float(np.sum(0.5 * (q[1:] + q[:-1]) * np.diff(t))) if t.size > 1 else 0.0
    return HeatingHistory(t=t, heat_flux=q, nose_radius=float(nose_radius),
                          peak_heat_flux=peak, time_of_peak=float(t[i]), heat_load=load,
                          limit=limit, met=bool(limit is None or peak <= limit))
