"""U.S. Standard Atmosphere, 1976 (lower atmosphere, 0 to 86 km geometric altitude).

The model follows the defining equations of *U.S. Standard Atmosphere, 1976*
(NOAA-S/T 76-1562, NASA-TM-X-74335, U.S. Government Printing Office, 1976), Part 1:

- seven layers of linear molecular-scale temperature ``T_M(H)`` in geopotential altitude
  ``H`` up to 84.852 km' (Table 4 of the standard), with exact base pressures obtained by
  integrating the hydrostatic equation layer by layer (Eqs. 33a, 33b);
- geopotential altitude ``H = r0 Z / (r0 + Z)`` with r0 = 6,356,766 m (Eq. 18);
- the molecular-weight ratio ``M/M0`` of Table 8 between 80 and 86 km geometric altitude,
  linearly interpolated, so that kinetic temperature ``T = T_M M/M0`` (Eq. 21);
- density ``rho = P M0 / (R* T_M)`` (Eq. 42), speed of sound
  ``a = sqrt(gamma R* T_M / M0)`` (Eq. 50) and dynamic viscosity by Sutherland's law
  ``mu = beta T^1.5 / (T + S)`` (Eq. 51).

All functions are vectorized: a scalar in gives floats out, an array in gives arrays out.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from hypergap.units import G0  # standard gravity [m/s^2], US1976 Table 2 (one definition)
from hypergap.validation import check_range

__all__ = [
    "AtmosphereState",
    "EARTH_RADIUS",
    "GAS_CONSTANT_AIR",
    "MAX_ALTITUDE",
    "MAX_GEOPOTENTIAL_ALTITUDE",
    "STANDARD_ALTITUDE_RANGE",
    "geometric_altitude",
    "geopotential_altitude",
    "standard_atmosphere",
]

# --- defining constants of the standard (Table 2 and Section 1.2) ---------------------------
R_STAR = 8314.32  #: universal gas constant [J/(kmol K)] (US1976 value)
M0 = 28.9644  #: sea-level mean molecular weight [kg/kmol]
EARTH_RADIUS = 6_356_766.0  #: effective Earth radius r0 [m]
GAMMA_AIR = 1.40  #: ratio of specific heats of air used for the speed of sound
SUTHERLAND_BETA = 1.458e-6  #: Sutherland constant beta [kg/(s m K^0.5)]
SUTHERLAND_S = 110.4  #: Sutherland temperature S [K]
P0 = 101_325.0  #: sea-level pressure [Pa]
T0 = 288.15  #: sea-level temperature [K]
GAS_CONSTANT_AIR = R_STAR / M0  #: specific gas constant of air, R*/M0 [J/(kg K)]

#: Layer base geopotential altitudes H_b [m'] (Table 4) and the top of the last layer.
_H_BASE = np.array([0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0])
_H_TOP = 84_852.0
#: Molecular-scale temperature gradients L_b [K/m'] (Table 4).
_LAPSE = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3])

MAX_GEOPOTENTIAL_ALTITUDE = _H_TOP  #: top of the model [m']
MAX_ALTITUDE = 86_000.0  #: top of the model, geometric [m]
#: Geometric altitudes covered by the standard as a whole, -5 km to 1000 km (Table I and the
#: upper-atmosphere tables of U.S. Standard Atmosphere, 1976); :func:`geometric_altitude`
#: refuses geopotential altitudes outside their image under Eq. (18) [m].
STANDARD_ALTITUDE_RANGE = (-5_000.0, 1_000_000.0)
_H_RANGE = tuple(EARTH_RADIUS * z / (EARTH_RADIUS + z) for z in STANDARD_ALTITUDE_RANGE)

#: Table 8 of the standard: M/M0 at geometric altitudes 80.0 ... 86.0 km in 0.5 km steps.
_MW_Z = np.arange(80_000.0, 86_000.0 + 1.0, 500.0)
_MW_RATIO = np.array(
    [
        1.000000,
        0.999996,
        0.999989,
        0.999971,
        0.999941,
        0.999909,
        0.999870,
        0.999829,
        0.999786,
        0.999741,
        0.999694,
        0.999641,
        0.999579,
    ]
)

_GMR = G0 * M0 / R_STAR  # hydrostatic constant g0 M0 / R* [K/m']


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    """Base molecular-scale temperatures and pressures of the seven layers (Eqs. 23, 33)."""
    t_b = np.empty(7)
    p_b = np.empty(7)
    t_b[0], p_b[0] = T0, P0
    for i in range(6):
        dh = _H_BASE[i + 1] - _H_BASE[i]
        t_b[i + 1] = t_b[i] + _LAPSE[i] * dh
        if _LAPSE[i] == 0.0:
            p_b[i + 1] = p_b[i] * np.exp(-_GMR * dh / t_b[i])
        else:
            p_b[i + 1] = p_b[i] * (t_b[i] / t_b[i + 1]) ** (_GMR / _LAPSE[i])
    return t_b, p_b


_T_BASE, _P_BASE = _layer_bases()


@dataclass(frozen=True)
class AtmosphereState:
    """State of the U.S. Standard Atmosphere 1976 at given altitudes.

    Attributes
    ----------
    altitude : float or numpy.ndarray
        Geometric altitude Z [m].
    geopotential_altitude : float or numpy.ndarray
        Geopotential altitude H [m'].
    temperature : float or numpy.ndarray
        Kinetic temperature T [K].
    pressure : float or numpy.ndarray
        Static pressure P [Pa].
    density : float or numpy.ndarray
        Density rho [kg/m^3].
    speed_of_sound : float or numpy.ndarray
        Speed of sound a [m/s].
    dynamic_viscosity : float or numpy.ndarray
        Dynamic viscosity mu [Pa s].
    """

    altitude: float | np.ndarray
    geopotential_altitude: float | np.ndarray
    temperature: float | np.ndarray
    pressure: float | np.ndarray
    density: float | np.ndarray
    speed_of_sound: float | np.ndarray
    dynamic_viscosity: float | np.ndarray

    @property
    def kinematic_viscosity(self) -> float | np.ndarray:
        """Kinematic viscosity mu/rho [m^2/s]."""
        return self.dynamic_viscosity / self.density


def geopotential_altitude(h):
    """Geopotential altitude from geometric altitude, ``H = r0 h / (r0 + h)``.

    Parameters
    ----------
    h : float or array_like
        Geometric altitude [m], greater than ``-r0``.

    Returns
    -------
    float or numpy.ndarray
        Geopotential altitude [m'].

    References
    ----------
    U.S. Standard Atmosphere, 1976, Eq. (18), r0 = 6,356,766 m.
    """
    z = check_range("altitude", h, -EARTH_RADIUS, None, lo_open=True, unit="m")
    return EARTH_RADIUS * z / (EARTH_RADIUS + z)


def geometric_altitude(H):
    """Geometric altitude from geopotential altitude, ``h = r0 H / (r0 - H)``.

    Parameters
    ----------
    H : float or array_like
        Geopotential altitude [m'] within the standard's domain, the image under Eq. (18) of
        the geometric altitudes :data:`STANDARD_ALTITUDE_RANGE` (-5 km to 1000 km), i.e.
        about -5,003.9 m' to 864,071 m'.

    Returns
    -------
    float or numpy.ndarray
        Geometric altitude [m].

    Raises
    ------
    InputError
        If any entry is NaN or outside that range (the formula diverges at ``H = r0`` and
        gives nonsense far below the ground, e.g. -6.3e6 m for H = -1e9 m').

    References
    ----------
    U.S. Standard Atmosphere, 1976, Eq. (18) solved for Z.
    """
    hp = check_range("geopotential_altitude", H, _H_RANGE[0], _H_RANGE[1], unit="m'")
    return EARTH_RADIUS * hp / (EARTH_RADIUS - hp)


def _out(x: np.ndarray, scalar: bool):
    return float(x) if scalar else x


_H_BASE_LIST = [float(x) for x in _H_BASE]


def _standard_atmosphere_point(z: float) -> AtmosphereState:
    """:func:`standard_atmosphere` at one altitude in range, in Python floats (the same
    equations and constants; a few microseconds instead of the array path's overhead)."""
    hp = EARTH_RADIUS * z / (EARTH_RADIUS + z)
    i = min(max(bisect.bisect_right(_H_BASE_LIST, hp) - 1, 0), 6)
    lapse, t_b, p_b = float(_LAPSE[i]), float(_T_BASE[i]), float(_P_BASE[i])
    dh = hp - _H_BASE_LIST[i]
    t_m = t_b + lapse * dh
    pressure = (p_b * math.exp(-_GMR * dh / t_b) if lapse == 0.0 else
                p_b * (t_b / t_m) ** (_GMR / lapse))
    mw = 1.0 if z < _MW_Z[0] else float(np.interp(z, _MW_Z, _MW_RATIO))
    temperature = t_m * mw
    return AtmosphereState(
        altitude=z, geopotential_altitude=hp, temperature=temperature, pressure=pressure,
        density=pressure * M0 / (R_STAR * t_m),
        speed_of_sound=math.sqrt(GAMMA_AIR * R_STAR * t_m / M0),
        dynamic_viscosity=SUTHERLAND_BETA * temperature**1.5 / (temperature + SUTHERLAND_S))


def standard_atmosphere(h) -> AtmosphereState:
    """U.S. Standard Atmosphere 1976 at geometric altitude(s) 0 to 86,000 m.

    Parameters
    ----------
    h : float or array_like
        Geometric altitude [m], in [0, 86000].

    Returns
    -------
    AtmosphereState
        Frozen result; fields are floats for scalar input, arrays of the input shape otherwise.

    Raises
    ------
    InputError
        If any altitude is NaN or outside [0, 86000] m (the message names the value and range).

    References
    ----------
    U.S. Standard Atmosphere, 1976, NOAA/NASA/USAF, Eqs. (18), (21), (23), (33a), (33b),
    (42), (50), (51) and Tables 4 and 8.
    """
    z = check_range("altitude", h, 0.0, MAX_ALTITUDE, unit="m")
    scalar = np.ndim(z) == 0
    if scalar:  # one point (trim and simulation loops): the same equations on floats
        return _standard_atmosphere_point(float(z))
    z = np.asarray(z, dtype=float)
    hp = EARTH_RADIUS * z / (EARTH_RADIUS + z)
    # Layer index: the last layer whose base lies at or below H (H <= 84.852 km by range).
    i = np.searchsorted(_H_BASE, hp, side="right") - 1
    i = np.clip(i, 0, 6)
    lapse = _LAPSE[i]
    t_b = _T_BASE[i]
    p_b = _P_BASE[i]
    dh = hp - _H_BASE[i]
    t_m = t_b + lapse * dh
    iso = lapse == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        safe_lapse = np.where(iso, 1.0, lapse)
        p_grad = p_b * (t_b / t_m) ** (_GMR / safe_lapse)
    p_iso = p_b * np.exp(-_GMR * dh / t_b)
    pressure = np.where(iso, p_iso, p_grad)
    mw = np.interp(z, _MW_Z, _MW_RATIO, left=1.0, right=_MW_RATIO[-1])
    temperature = t_m * mw
    density = pressure * M0 / (R_STAR * t_m)
    speed = np.sqrt(GAMMA_AIR * R_STAR * t_m / M0)
    mu = SUTHERLAND_BETA * temperature**1.5 / (temperature + SUTHERLAND_S)
    return AtmosphereState(
        altitude=_out(z, scalar),
        geopotential_altitude=_out(hp, scalar),
        temperature=_out(temperature, scalar),
        pressure=_out(pressure, scalar),
        density=_out(density, scalar),
        speed_of_sound=_out(speed, scalar),
        dynamic_viscosity=_out(mu, scalar),
    )
