"""Reference solutions written for the tests, from the textbook relations (not project code).

* Oblique shock: the theta-beta-M relation and the normal-shock pressure jump of
  NACA Report 1135 (Ames Research Staff, 1953), Eqs. 138 and 128 (with M1 sin beta).
* Conical flow: the Taylor-Maccoll equation, integrated from the shock to the cone surface as in
  Anderson, *Modern Compressible Flow*, 3rd ed., Sec. 10.4 (tabulated in NACA 1135, Charts 5-6).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def _deflection(beta, mach, gamma):
    m2s = (mach * np.sin(beta)) ** 2
    return np.arctan(2.0 / np.tan(beta) * (m2s - 1.0) / (mach**2 * (gamma + np.cos(2 * beta)) + 2))


def shock_angle(theta, mach, gamma=1.4):
    """Weak oblique-shock angle beta [rad] for deflection theta [rad] (NACA 1135 Eq. 138)."""
    mu = np.arcsin(1.0 / mach)
    # the maximum deflection splits weak and strong branches
    grid = np.linspace(mu + 1e-9, np.pi / 2, 20001)
    bmax = grid[np.argmax(_deflection(grid, mach, gamma))]
    return brentq(lambda b: _deflection(b, mach, gamma) - theta, mu + 1e-12, bmax, xtol=1e-15)


def pressure_ratio(beta, mach, gamma=1.4):
    """p2/p1 across an oblique shock (NACA 1135 Eq. 128 with M1 sin beta)."""
    return 1.0 + 2.0 * gamma / (gamma + 1.0) * ((mach * np.sin(beta)) ** 2 - 1.0)


def wedge_cp(theta, mach, gamma=1.4):
    """Surface Cp of a 2-D wedge of half-angle theta [rad]: (p2/p1 - 1) / (gamma M^2 / 2)."""
    return (pressure_ratio(shock_angle(theta, mach, gamma), mach, gamma) - 1.0) / (
        0.5 * gamma * mach**2)


def _after_shock(beta, mach, gamma):
    mn1 = mach * np.sin(beta)
    mn2 = np.sqrt((1 + 0.5 * (gamma - 1) * mn1**2) / (gamma * mn1**2 - 0.5 * (gamma - 1)))
    delta = _deflection(beta, mach, gamma)
    return mn2 / np.sin(beta - delta), delta


def _cone_from_shock(beta, mach, gamma):
    """Cone half-angle and surface Mach for a conical shock at beta (Taylor-Maccoll)."""
    m2, delta = _after_shock(beta, mach, gamma)
    v = (2.0 / ((gamma - 1) * m2**2) + 1.0) ** -0.5  # V / V_max behind the shock
    y0 = [v * np.cos(beta - delta), -v * np.sin(beta - delta)]
    k = 0.5 * (gamma - 1)

    def rhs(th, y):
        vr, vt = y
        a = k * (1 - vr**2 - vt**2)
        vtt = (vt**2 * vr - a * (2 * vr + vt / np.tan(th))) / (a - vt**2)
        return [vt, vtt]

    def surface(th, y):
        return y[1]

    surface.terminal = True
    sol = solve_ivp(rhs, (beta, 1e-4), y0, events=surface, rtol=1e-11, atol=1e-13)
    th_c = float(sol.t_events[0][0])
    vc = float(sol.y_events[0][0][0])
    mc = np.sqrt(2.0 / (gamma - 1) * vc**2 / (1 - vc**2))
    return th_c, mc, m2


def cone_cp(theta_c, mach, gamma=1.4):
    """Surface Cp of a sharp cone of half-angle theta_c [rad] at zero incidence (Taylor-Maccoll)."""
    mu = np.arcsin(1.0 / mach)
    beta = brentq(lambda b: _cone_from_shock(b, mach, gamma)[0] - theta_c, mu + 1e-3,
                  theta_c + 0.6, xtol=1e-13)
    _, mc, m2 = _cone_from_shock(beta, mach, gamma)
    e = gamma / (gamma - 1)
    p2 = pressure_ratio(beta, mach, gamma)
    pc = p2 * ((1 + 0.5 * (gamma - 1) * m2**2) / (1 + 0.5 * (gamma - 1) * mc**2)) ** e
    return (pc - 1.0) / (0.5 * gamma * mach**2)
