"""Partial derivatives dCp/dM and dCp/dtheta of the panel-method pressure laws, in closed form.

For the analytic pitch-rate derivatives of the panel loads (docs/pitch-damping.md): each law's
partials follow from the value the existing kernel already computed (its Cp), so no second
shock or Prandtl-Meyer solve is needed.

* **Attached oblique shock** (weak solution).  With ``u = cot(beta)``, ``tau = tan(theta)`` the
  theta-beta-M relation (NACA Report 1135, eq. 139-148; Anderson, *Modern Compressible Flow*,
  3rd ed., sec. 4.3, eq. 4.17) is the cubic ``P(u) = u^3 + B tau u^2 - (M^2 - 1) u + A tau = 0``
  (:mod:`hypergap.gasdynamics.shocks`); implicit differentiation gives
  ``du/dtau = -(B u^2 + A)/P'(u)`` and ``du/d(M^2) = -((g+1)/2 tau u^2 - u + (g-1)/2 tau)/P'(u)``
  with ``P'(u) = 3u^2 + 2 B tau u - (M^2 - 1)`` (> 0 at the weak root, 0 at detachment), and
  ``Cp = 4/(g+1) (sin^2 beta - 1/M^2)``, ``sin^2 beta = 1/(1 + u^2)``.  ``u`` is recovered
  from Cp.  At theta = 0 this gives Ackeret's ``dCp/dtheta = 2/sqrt(M^2 - 1)``.
* **Modified Newtonian** ``Cp = Cp_max(M) sin^2 theta`` (Lees 1955) with the Rayleigh pitot
  ``Cp_max`` (NACA 1135): ``dCp/dtheta = Cp_max sin 2 theta``, ``dCp/dM = Cp_max'(M) sin^2 theta``,
  ``Cp_max'`` from the logarithmic derivative of the pitot ratio.
* **Prandtl-Meyer expansion** by ``turn = -theta`` from M (NACA 1135; Anderson, *Modern
  Compressible Flow*, sec. 4.14): ``nu(M2) = nu(M) + turn``, ``dnu/dM = sqrt(M^2-1)/(M X)`` with
  ``X = 1 + (g-1)/2 M^2``, and the isentropic ``p2/p1 = (X1/X2)^(g/(g-1))``; hence
  ``d ln(p2/p1)/dtheta = g M2^2/sqrt(M2^2 - 1)`` and
  ``d ln(p2/p1)/dM = (g/X1) (M - M2^2 sqrt(M^2-1) / (M sqrt(M2^2-1)))``.  M2 is recovered from
  Cp through the isentropic ratio.  In vacuum ``Cp = -2/(g M^2)``: ``dCp/dM = 4/(g M^3)``,
  ``dCp/dtheta = 0``.
"""

from __future__ import annotations

import numpy as np

from hypergap.gasdynamics._common import (
    as_output,
    check_angle,
    check_gamma,
    check_mach,
    is_scalar,
)
from hypergap.gasdynamics.expansion import prandtl_meyer_pressure_coefficient
from hypergap.gasdynamics.newtonian import _cp_max, _pitot_ratio, modified_newtonian_cp
from hypergap.gasdynamics.shocks import oblique_shock_pressure_coefficient

__all__ = [
    "modified_newtonian_cp_partials",
    "oblique_shock_cp_partials",
    "prandtl_meyer_cp_partials",
]


# --------------------------------------------------------------------------------------------
# unchecked kernels (broadcast float arrays; Cp from the existing kernels)


def _shock_partials(m, sin_t, cos_t, cp, g):
    """(dCp/dM, dCp/dtheta) of the attached weak oblique shock from its Cp (theta given by
    its sine and cosine)."""
    m2 = m * m
    inv_m2 = 1.0 / m2
    s2 = cp * (0.25 * (g + 1.0))
    s2 += inv_m2  # sin^2(beta)
    u2 = 1.0 / s2
    u2 -= 1.0
    np.maximum(u2, 0.0, out=u2)
    u = np.sqrt(u2)  # cot(beta) of the weak root
    tau = sin_t / cos_t
    b = 1.0 + 0.5 * (g + 1.0) * m2
    btu = b * tau
    dp_du = 2.0 * btu
    dp_du *= u
    dp_du += 3.0 * u2
    dp_du -= m2 - 1.0
    # d sin^2(beta)/du / dP/du, times 4/(g+1)
    k = s2 * s2
    k *= u
    k *= -8.0 / (g + 1.0)
    k /= dp_du
    dt = b * u2
    dt += 1.0 + 0.5 * (g - 1.0) * m2
    dt /= -(cos_t * cos_t)  # dP/dtau dtau/dtheta, negated
    dt *= k
    dm = 0.5 * (g + 1.0) * tau
    dm *= u2
    dm -= u
    dm += 0.5 * (g - 1.0) * tau
    dm *= -2.0 * m
    dm *= k
    dm += (8.0 / (g + 1.0)) * inv_m2 / m
    return dm, dt


def _cp_max_derivative(m, g):
    """dCp_max/dM of the Rayleigh pitot Cp_max = (p02/p1 - 1) 2/(g M^2)."""
    m2 = m * m
    ratio = _pitot_ratio(m, g)
    dln = (g / (g - 1.0) * (2.0 / m - 8.0 * g * m / (4.0 * g * m2 - 2.0 * (g - 1.0)))
           + 4.0 * g * m / (1.0 - g + 2.0 * g * m2))
    return 2.0 / (g * m2) * (ratio * dln - 2.0 * (ratio - 1.0) / m)


def _newtonian_partials(cpmax, dcpmax, sin_t, cos_t):
    """(dCp/dM, dCp/dtheta) of modified Newtonian Cp = Cp_max sin^2 theta (theta >= 0), from
    Cp_max(M) and dCp_max/dM."""
    s2 = sin_t * sin_t
    dt = 2.0 * sin_t
    dt *= cos_t
    dt *= cpmax
    s2 *= dcpmax
    return s2, dt


def _expansion_partials(m, cp, g):
    """(dCp/dM, dCp/dtheta) of a Prandtl-Meyer expansion (theta = -turn < 0) from its Cp."""
    m2 = m * m
    # p2/p1; kept above 0 against round-off next to the vacuum limit (pr -> 0), where the
    # partials tend to the vacuum's (the pr-weighted terms vanish like pr^(1 - (g-1)/(2g)))
    pr = cp * (0.5 * g * m2)
    pr += 1.0
    np.maximum(pr, 1e-300, out=pr)
    k = 0.5 * (g - 1.0)
    x1 = 1.0 + k * m2
    mm2 = np.log(pr)
    mm2 *= -(g - 1.0) / g
    np.exp(mm2, out=mm2)  # (p2/p1)^(-(g-1)/g) = X2/X1 (exp-log: SIMD, faster than pow)
    mm2 *= x1
    mm2 -= 1.0
    mm2 *= 1.0 / k  # M2^2
    root2 = mm2 - 1.0
    np.sqrt(root2, out=root2)
    c = 2.0 / (g * m2)
    c *= pr
    dt = g * mm2
    dt /= root2
    dt *= c
    dm = mm2 * np.sqrt(m2 - 1.0)
    dm /= m * root2
    np.subtract(m, dm, out=dm)
    dm *= g / x1
    dm *= c
    dm -= 2.0 * cp / m
    return dm, dt


def _vacuum_partials(m, g):
    """(dCp/dM, dCp/dtheta) of the vacuum limit Cp = -2/(g M^2)."""
    return 4.0 / (g * m * m * m), np.zeros(np.shape(m))


# --------------------------------------------------------------------------------------------
# public API


def _arrays(*xs):
    """The arguments as float arrays of their broadcast shape, at least 1-D (the kernels work
    in place), and that shape."""
    shape = np.broadcast_shapes(*(np.shape(x) for x in xs))
    return [np.array(np.broadcast_to(np.asarray(x, dtype=float), shape), ndmin=1)
            for x in xs], shape


def _shaped(x, shape, scalar):
    return as_output(np.reshape(x, shape), scalar)


def oblique_shock_cp_partials(mach, theta, gamma=1.4):
    """Weak oblique-shock Cp and its partial derivatives in Mach number and deflection.

    Parameters
    ----------
    mach : float or array_like
        Upstream Mach number [-], > 1.
    theta : float or array_like
        Deflection [rad], in [0, pi/2].
    gamma : float or array_like, optional
        Ratio of specific heats [-], > 1.

    Returns
    -------
    cp : float or numpy.ndarray
        Cp [-] (:func:`~hypergap.gasdynamics.oblique_shock_pressure_coefficient`); NaN where
        detached.
    dcp_dmach : float or numpy.ndarray
        dCp/dM at fixed theta [-]; NaN where detached.
    dcp_dtheta : float or numpy.ndarray
        dCp/dtheta at fixed M [1/rad]; NaN where detached.
    attached : bool or numpy.ndarray

    References
    ----------
    NACA Report 1135, eq. 139-148 (theta-beta-M relation, differentiated implicitly);
    Anderson, *Modern Compressible Flow*, 3rd ed., sec. 4.3.
    """
    m = check_mach(mach)
    t = check_angle("theta", theta, 0.0, 0.5 * np.pi)
    g = check_gamma(gamma)
    cp, attached = oblique_shock_pressure_coefficient(m, t, g)
    (ma, ta, cpa, ga), shape = _arrays(m, t, cp, g)
    dm, dt = _shock_partials(ma, np.sin(ta), np.cos(ta), cpa, ga)
    scalar = is_scalar(m, t, g)
    return cp, _shaped(dm, shape, scalar), _shaped(dt, shape, scalar), attached


def modified_newtonian_cp_partials(theta, mach, gamma=1.4):
    """Modified Newtonian Cp and its partial derivatives in Mach number and inclination.

    Parameters
    ----------
    theta : float or array_like
        Inclination [rad], in [-pi/2, pi/2] (0 in the shadow, theta <= 0).
    mach : float or array_like
        Freestream Mach number [-], > 1.
    gamma : float or array_like, optional
        Ratio of specific heats [-], > 1.

    Returns
    -------
    cp, dcp_dmach, dcp_dtheta : float or numpy.ndarray
        Cp [-], dCp/dM [-], dCp/dtheta [1/rad] (all 0 in the shadow).

    References
    ----------
    Lees (1955); Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., ch. 3;
    NACA Report 1135 (Rayleigh pitot formula).
    """
    t = check_angle("theta", theta, -0.5 * np.pi, 0.5 * np.pi)
    m = check_mach(mach)
    g = check_gamma(gamma)
    cp = modified_newtonian_cp(t, m, g)
    (ta, ma, ga), shape = _arrays(t, m, g)
    tp = np.maximum(ta, 0.0)
    dm, dt = _newtonian_partials(_cp_max(ma, ga), _cp_max_derivative(ma, ga), np.sin(tp),
                                 np.cos(tp))
    scalar = is_scalar(t, m, g)
    return cp, _shaped(dm, shape, scalar), _shaped(dt, shape, scalar)


def prandtl_meyer_cp_partials(mach, turn_angle, gamma=1.4):
    """Prandtl-Meyer expansion Cp and its partial derivatives in Mach number and turn angle.

    Parameters
    ----------
    mach : float or array_like
        Upstream Mach number [-], > 1.
    turn_angle : float or array_like
        Expansion angle [rad], >= 0 (a leeward panel's -theta).
    gamma : float or array_like, optional
        Ratio of specific heats [-], > 1.

    Returns
    -------
    cp : float or numpy.ndarray
        Cp [-] (:func:`~hypergap.gasdynamics.prandtl_meyer_pressure_coefficient`).
    dcp_dmach : float or numpy.ndarray
        dCp/dM at a fixed turn [-].
    dcp_dturn : float or numpy.ndarray
        dCp/d(turn) [1/rad] (= -dCp/dtheta; 0 in vacuum).
    vacuum : bool or numpy.ndarray

    References
    ----------
    NACA Report 1135 (Prandtl-Meyer function, isentropic p/p0); Anderson, *Modern
    Compressible Flow*, 3rd ed., sec. 4.14.
    """
    m = check_mach(mach)
    t = check_angle("turn_angle", turn_angle, 0.0, None)
    g = check_gamma(gamma)
    cp, vac = prandtl_meyer_pressure_coefficient(m, t, g)
    (ma, cpa, ga, vac_a), shape = _arrays(m, cp, g, vac)
    with np.errstate(divide="ignore", invalid="ignore"):
        dm, dt = _expansion_partials(ma, cpa, ga)
    vm, vt = _vacuum_partials(ma, ga)
    vac_a = vac_a > 0.5
    dm, dt = np.where(vac_a, vm, dm), np.where(vac_a, vt, dt)
    scalar = is_scalar(m, t, g)
    return cp, _shaped(dm, shape, scalar), _shaped(-dt, shape, scalar), vac
