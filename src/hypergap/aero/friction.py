"""Flat-plate skin friction of a compressible boundary layer (laminar and turbulent).

:func:`flat_plate_skin_friction` returns the local skin-friction coefficient
cf = tau_w / (rho_e u_e^2 / 2) based on the boundary-layer edge conditions:

* laminar -- Eckert's reference temperature (Eckert, J. Aeronaut. Sci. 22(8), 1955; Anderson,
  *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., AIAA 2006, section 6.9):
  T*/T_e = 0.5 + 0.039 M_e^2 + 0.5 T_w/T_e and the Blasius law evaluated at T*:
  cf = 0.664 sqrt(C*) / sqrt(Re_x) with the Chapman-Rubesin factor
  C* = rho* mu* / (rho_e mu_e) = (T_e / T*) (mu(T*) / mu(T_e)) (same pressure across the layer);
* turbulent -- the van Driest II transformation (van Driest, J. Aeronaut. Sci. 18(3), 1951;
  White, *Viscous Fluid Flow*, 3rd ed., McGraw-Hill 2006, section 7-8.3; Hopkins & Inouye,
  AIAA J. 9(6), 1971) of the incompressible law cf_inc = 0.455 / ln^2(0.06 Re_x)
  (White 2006, Eq. 6-78)::

      m = (gamma - 1)/2 M_e^2,   T_aw/T_e = 1 + r m  (recovery factor r = 0.89)
      a = sqrt(r m T_e/T_w),     b = T_aw/T_w - 1
      A = (2 a^2 - b) / sqrt(b^2 + 4 a^2),   B = b / sqrt(b^2 + 4 a^2)
      F_c = r m / (asin A + asin B)^2,        F_Rtheta = mu_e / mu_w,   F_Rx = F_Rtheta / F_c
      cf = cf_inc(F_Rx Re_x) / F_c

Viscosity by Sutherland's law with the US Standard Atmosphere 1976 constants
(:data:`hypergap.atmosphere.SUTHERLAND_BETA`, :data:`~hypergap.atmosphere.SUTHERLAND_S`), so the
viscosity of the edge and of the freestream come from one law.
"""

from __future__ import annotations

import enum

import numpy as np

from hypergap.aero.scratch import FRESH
from hypergap.atmosphere import SUTHERLAND_BETA, SUTHERLAND_S
from hypergap.validation import as_enum, check_range

__all__ = [
    "BoundaryLayerRegime",
    "TURBULENT_RECOVERY_FACTOR",
    "flat_plate_skin_friction",
    "sutherland_viscosity",
]

#: Recovery factor of the van Driest II transformation (White 2006, section 7-8.3: r = 0.89).
TURBULENT_RECOVERY_FACTOR = 0.89


class BoundaryLayerRegime(enum.Enum):
    """State of the boundary layer."""

    LAMINAR = "laminar"
    TURBULENT = "turbulent"


def sutherland_viscosity(temperature):
    """Dynamic viscosity of air by Sutherland's law, mu = beta T^1.5 / (T + S) [Pa s].

    Parameters
    ----------
    temperature : float or array_like
        Temperature [K].

    References
    ----------
    U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Eq. 51: beta = 1.458e-6
    kg/(s m K^0.5), S = 110.4 K.
    """
    t = np.asarray(temperature, dtype=float)
    return _sutherland(t, FRESH)


def _sutherland(t, ws):
    """Sutherland's law on the array ``t`` (result from ``ws``, see :mod:`.scratch`)."""
    out = ws.empty(t.shape)
    np.sqrt(t, out=out)
    out *= t
    out *= SUTHERLAND_BETA
    mark = ws.mark()
    den = np.add(t, SUTHERLAND_S, out=ws.empty(t.shape))
    out /= den
    ws.release(mark)
    return out


def _eckert_laminar(me2, re_x, t_e, t_w, mu_e=None, ws=FRESH):
    """Eckert's reference-temperature laminar cf from the edge Mach number squared ``me2``:
    T* = T_e (0.5 + 0.039 M_e^2) + 0.5 T_w, cf = 0.664 sqrt(C* / Re_x),
    C* = (T_e / T*) (mu(T*) / mu_e)."""
    shape = np.broadcast_shapes(*(np.shape(v) for v in (me2, re_x, t_e, t_w)))
    out = ws.empty(shape)
    mark = ws.mark()
    t_star = np.multiply(me2, 0.039, out=ws.empty(shape))
    t_star += 0.5
    t_star *= t_e
    half = np.multiply(t_w, 0.5, out=ws.empty(shape))
    t_star += half
    mu_e = _sutherland(np.broadcast_to(t_e, shape), ws) if mu_e is None else mu_e
    c_star = _sutherland(t_star, ws)  # mu(T*)
    c_star *= t_e
    c_star /= t_star
    c_star /= mu_e
    np.divide(c_star, re_x, out=out)
    np.sqrt(out, out=out)
    out *= 0.664
    ws.release(mark)
    return out


def _van_driest_ii(mach, re_x, t_e, t_w, gamma, mu_e=None):
    """van Driest II (White 2006, section 7-8.3): cf from the transformed plate."""
    f_c, re_t = van_driest_ii_transform(mach, re_x, t_e, t_w, gamma, mu_e)
    ln = np.log(0.06 * re_t)
    return 0.455 / (ln * ln * f_c)


def _van_driest_ii_half_angle(sqrt_rm, ratio, ws=FRESH):
    """Half the van Driest II angle, (asin A + asin B) / 2 = atan(sqrt(r m) s / (1 + s)),
    s = sqrt(T_e/T_w), from sqrt(r m) and T_e/T_w (flat or broadcastable arrays; result from
    ``ws``).

    With a = sqrt(r m) s, b = T_aw/T_w - 1 = (1 + r m) s^2 - 1 and D^2 = b^2 + 4 a^2 one has
    sqrt(1 - A^2) = 2 a s / D and sqrt(1 - B^2) = 2 a / D, so the sum phi = asin A + asin B
    has sin phi = 2a (2a^2 - b + b s) / D^2 and cos phi = (4 a^2 s - (2a^2 - b) b) / D^2.
    The half-angle identity tan(phi/2) = sin phi / (1 + cos phi) (valid for every phi in
    (-pi, pi), no quadrant test) then factors: 2a^2 - b + b s = (1 + s) P and
    D^2 + 4 a^2 s - (2a^2 - b) b = 2 (1 + s)^2 P with P = r m s^2 + (1 - s)^2 > 0, so
    tan(phi/2) = a / (1 + s).  At the adiabatic wall (s^2 = 1/(1 + r m)) it is
    atan(sqrt(r m)) / 2, the closed form of :func:`hypergap.aero.viscous._van_driest_ii_adiabatic`.
    One atan, one sqrt, three arithmetic passes (the textbook form of White 2006, section
    7-8.3, is the reference of ``tests/aero/test_aero_friction.py``).
    """
    shape = np.broadcast_shapes(np.shape(sqrt_rm), np.shape(ratio))
    out = ws.empty(shape)
    mark = ws.mark()
    s = np.sqrt(ratio, out=out)
    den = np.add(s, 1.0, out=ws.empty(shape))
    s *= sqrt_rm
    s /= den
    ws.release(mark)
    return np.arctan(s, out=s)


def _van_driest_ii_fc(rm, sqrt_rm, ratio, ws=FRESH):
    """F_c = r m / (asin A + asin B)^2 of van Driest II from r m, sqrt(r m) and T_e/T_w
    (White 2006, section 7-8.3), the angle by :func:`_van_driest_ii_half_angle`."""
    h = _van_driest_ii_half_angle(sqrt_rm, ratio, ws)
    h *= h
    h *= 4.0
    return np.divide(rm, h, out=h)


def van_driest_ii_transform(mach, re_x, t_e, t_w, gamma, mu_e=None):
    """The van Driest II factors: F_c and the transformed Reynolds number F_Re Re_x.

    cf F_c = 0.455 / ln^2(0.06 F_Re Re_x) with F_Re = (mu_e / mu_w) / F_c (White 2006,
    section 7-8.3): ``F_Re Re_x`` is the Reynolds number of the equivalent incompressible
    plate, the argument of the incompressible law.
    """
    rm = TURBULENT_RECOVERY_FACTOR * 0.5 * (gamma - 1.0) * mach * mach
    f_c = _van_driest_ii_fc(np.asarray(rm), np.sqrt(rm), np.asarray(t_e / t_w))
    mu_e = sutherland_viscosity(t_e) if mu_e is None else mu_e
    return f_c, re_x * (mu_e / sutherland_viscosity(t_w)) / f_c


def flat_plate_skin_friction(
    mach,
    reynolds_x,
    temperature,
    wall_temperature,
    *,
    gamma=1.4,
    regime: BoundaryLayerRegime | str = "laminar",
):
    """Local skin-friction coefficient of a flat-plate boundary layer, on edge conditions.

    Parameters
    ----------
    mach : float or array_like
        Edge Mach number M_e [-], > 0 (finite).
    reynolds_x : float or array_like
        Local Reynolds number rho_e u_e x / mu_e [-]: laminar > 0, turbulent > 1e3 (the
        incompressible law 0.455/ln^2(0.06 Re_x) is a fit for Re_x from about 1e5 to 1e10 and
        is singular at Re_x = 1/0.06).
    temperature : float or array_like
        Edge static temperature T_e [K], > 0.
    wall_temperature : float or array_like
        Wall temperature T_w [K], > 0.
    gamma : float or array_like
        Ratio of specific heats [-], > 1.
    regime : BoundaryLayerRegime or str
        ``"laminar"`` (Eckert reference temperature) or ``"turbulent"`` (van Driest II).

    Returns
    -------
    float or numpy.ndarray
        cf = tau_w / (rho_e u_e^2 / 2) [-], broadcast shape of the inputs.

    Raises
    ------
    InputError
        For NaN, infinite or out-of-range inputs (the field, value and range are named) or an
        unknown ``regime``.

    References
    ----------
    Eckert (1955) and Anderson (2006, section 6.9) for the laminar reference temperature;
    White, *Viscous Fluid Flow*, 3rd ed., 2006, section 7-8.3 and Eq. 6-78 for van Driest II.
    """
    regime = as_enum("regime", regime, BoundaryLayerRegime)
    m = check_range("mach", mach, 0.0, np.inf, lo_open=True, hi_open=True)
    re_lo = 0.0 if regime is BoundaryLayerRegime.LAMINAR else 1e3
    re = check_range("reynolds_x", reynolds_x, re_lo, np.inf, lo_open=True, hi_open=True)
    te = check_range("temperature", temperature, 0.0, np.inf, lo_open=True, hi_open=True,
                     unit="K")
    tw = check_range("wall_temperature", wall_temperature, 0.0, np.inf, lo_open=True,
                     hi_open=True, unit="K")
    g = check_range("gamma", gamma, 1.0, np.inf, lo_open=True, hi_open=True)
    if regime is BoundaryLayerRegime.LAMINAR:
        out = _eckert_laminar(np.asarray(m) ** 2, np.asarray(re), np.asarray(te), np.asarray(tw))
    else:
        out = _van_driest_ii(np.asarray(m), np.asarray(re), np.asarray(te), np.asarray(tw),
                             np.asarray(g))
    return float(out) if np.ndim(out) == 0 else out
