"""Closed-form partials dCp/dM, dCp/dtheta of the panel pressure laws
(:mod:`hypergap.gasdynamics.partials`) against central differences of the existing kernels
and against exact limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hypergap import gasdynamics as gd
from hypergap.aero import PanelFlag, PanelMethod, panel_pressure_coefficients
from hypergap.aero.pressure import panel_pressure_partials

H = 1e-6  # relative step in M, absolute in theta [rad]
# Central differences: truncation ~ H^2 |f'''| ~ 1e-12; round-off ~ eps C / H ~ 1e-10 C with C
# the scale of the kernels' Cp, |Cp| + 2/(gamma M^2) (the laws compute Cp as a difference of
# terms of the size of 1/M^2: sin^2(beta) - 1/M^2, (p2/p1 - 1) 2/(gamma M^2)); so the partials
# are compared to 1e-7 of |partial| + C (C / M for the Mach partial).
TOL = 1e-7
MACH = st.floats(1.2, 25.0)


def _scale(cp, mach):
    return np.abs(cp) + 2.0 / (1.4 * mach * mach)


def _close(got, want, floor):
    return abs(got - want) <= TOL * (abs(want) + floor)


@settings(max_examples=200, deadline=None)
@given(mach=MACH, frac=st.floats(1e-3, 0.9))
def test_oblique_shock_partials_match_central_differences(mach, frac):
    """Implicit differentiation of the theta-beta-M relation (NACA 1135 eq. 139-148;
    Anderson, *Modern Compressible Flow*, sec. 4.3) against the kernel
    ``oblique_shock_pressure_coefficient``, attached, away from detachment (theta <= 0.9
    theta_max: dCp/dtheta has a square-root singularity at theta_max, where the difference's
    truncation grows like H^2 / gap^2.5: 1e-7 relative at a gap of 1e-3 rad)."""
    theta = frac * gd.max_deflection_angle(mach)
    cp, d_m, d_t, attached = gd.oblique_shock_cp_partials(mach, theta)
    assert attached
    f = gd.oblique_shock_pressure_coefficient
    n_m = (f(mach * (1 + H), theta)[0] - f(mach * (1 - H), theta)[0]) / (2 * H * mach)
    n_t = (f(mach, theta + H)[0] - f(mach, theta - H)[0]) / (2 * H)
    assert _close(d_m, n_m, _scale(cp, mach) / mach)
    assert _close(d_t, n_t, _scale(cp, mach))


@given(mach=MACH)
def test_oblique_shock_slope_at_zero_deflection_is_ackeret(mach):
    """Exact limit theta -> 0: dCp/dtheta = 2/sqrt(M^2 - 1), dCp/dM = 0 (Ackeret's linear
    theory; Anderson, *Modern Compressible Flow*, ch. 9)."""
    _, d_m, d_t, _ = gd.oblique_shock_cp_partials(mach, 0.0)
    assert d_t == pytest.approx(2.0 / math.sqrt(mach * mach - 1.0), rel=1e-12)
    assert abs(d_m) < 1e-12


@settings(max_examples=200, deadline=None)
@given(mach=MACH, theta=st.floats(1e-3, 0.5 * math.pi - 1e-3))
def test_newtonian_partials_match_central_differences(mach, theta):
    """Modified Newtonian with the Rayleigh pitot Cp_max (Lees 1955; NACA 1135) against
    ``modified_newtonian_cp``."""
    cp, d_m, d_t = gd.modified_newtonian_cp_partials(theta, mach)
    f = gd.modified_newtonian_cp
    n_m = (f(theta, mach * (1 + H)) - f(theta, mach * (1 - H))) / (2 * H * mach)
    n_t = (f(theta + H, mach) - f(theta - H, mach)) / (2 * H)
    assert _close(d_m, n_m, _scale(cp, mach) / mach)
    assert _close(d_t, n_t, _scale(cp, mach))


def test_newtonian_mach_slope_vanishes_hypersonically():
    """Cp_max -> (g+3)/(g+1) ((g+1)^2/(4g))^(g/(g-1)) = 1.8394 as M -> infinity (NACA 1135,
    Rayleigh pitot limit): its slope falls like M^-3, and the shadow gives 0."""
    _, d_m_20, _ = gd.modified_newtonian_cp_partials(0.5, 20.0)
    _, d_m_40, _ = gd.modified_newtonian_cp_partials(0.5, 40.0)
    assert d_m_40 / d_m_20 == pytest.approx(1.0 / 8.0, rel=0.02)
    assert gd.modified_newtonian_cp_partials(-0.3, 6.0) == (0.0, 0.0, 0.0)


@settings(max_examples=200, deadline=None)
@given(mach=MACH, frac=st.floats(1e-3, 1.0))
def test_expansion_partials_match_central_differences(mach, frac):
    """Prandtl-Meyer expansion (NACA 1135; Anderson, *Modern Compressible Flow*, sec. 4.14):
    dnu/dM and the isentropic p/p0, against ``prandtl_meyer_pressure_coefficient``, away from
    the vacuum limit (p2/p1 > 1e-6: the Cp recovered M2 keeps 1e-10 there)."""
    turn = frac * (gd.max_prandtl_meyer() - gd.prandtl_meyer(mach))
    cp, d_m, d_turn, vac = gd.prandtl_meyer_cp_partials(mach, turn)
    assume(not vac and 1.0 + 0.7 * mach * mach * cp > 1e-6)
    assume(turn > 1e-3)
    f = gd.prandtl_meyer_pressure_coefficient
    lo = f(mach, turn - H)
    assume(not lo[1] and not f(mach, turn + H)[1])
    n_m = (f(mach * (1 + H), turn)[0] - f(mach * (1 - H), turn)[0]) / (2 * H * mach)
    n_t = (f(mach, turn + H)[0] - lo[0]) / (2 * H)
    assert _close(d_m, n_m, _scale(cp, mach) / mach)
    assert _close(d_turn, n_t, _scale(cp, mach))


@given(mach=MACH)
def test_expansion_limits(mach):
    """Small turn: dCp/d(turn) -> -2/sqrt(M^2 - 1) (linear theory, Anderson ch. 9); vacuum
    Cp = -2/(g M^2): dCp/dM = 4/(g M^3) exactly, no turn dependence."""
    _, d_m, d_turn, _ = gd.prandtl_meyer_cp_partials(mach, 1e-9)
    assert d_turn == pytest.approx(-2.0 / math.sqrt(mach * mach - 1.0), rel=1e-6)
    assert abs(d_m) < 1e-6
    cp, d_m, d_turn, vac = gd.prandtl_meyer_cp_partials(mach, gd.max_prandtl_meyer())
    assert vac and d_turn == 0.0
    assert d_m == pytest.approx(4.0 / (1.4 * mach**3), rel=1e-14)


@settings(max_examples=60, deadline=None)
@given(mach=MACH, method=st.sampled_from(list(PanelMethod)))
def test_panel_pressure_partials_match_central_differences(mach, method):
    """Every branch of the panel kernel (``panel_pressure_partials``) against central
    differences of ``panel_pressure_coefficients`` over a sweep of inclinations, on the
    panels whose flag does not change within the steps (away from the branch switches) and
    not within 1e-2 rad of detachment (see above) or 1e-6 of vacuum pressure."""
    theta = np.linspace(-1.55, 1.55, 311)[None, :]
    m = np.array([[mach]])
    cp, flags, d_m, d_t = panel_pressure_partials(m, theta, 1.4, method)
    cpm, fm = panel_pressure_coefficients(m * (1 + H), theta, 1.4, method)
    cpp, fp = panel_pressure_coefficients(m * (1 - H), theta, 1.4, method)
    cta, fta = panel_pressure_coefficients(m, theta + H, 1.4, method)
    ctb, ftb = panel_pressure_coefficients(m, theta - H, 1.4, method)
    same = (fm == flags) & (fp == flags) & (fta == flags) & (ftb == flags)
    far = np.abs(theta - gd.max_deflection_angle(mach)) > 1e-2
    far &= (flags != PanelFlag.LEEWARD_EXPANSION) | (1.0 + 0.7 * mach**2 * cp > 1e-6)
    far &= np.abs(theta) > 1e-3
    ok = same & far
    assert np.count_nonzero(ok) > 200
    n_m = (cpm - cpp) / (2 * H * m)
    n_t = (cta - ctb) / (2 * H)
    c = _scale(cp, m)
    assert np.all(np.abs(d_m - n_m)[ok] <= TOL * (np.abs(n_m) + c / m)[ok])
    assert np.all(np.abs(d_t - n_t)[ok] <= TOL * (np.abs(n_t) + c)[ok])
    assert np.all(d_t[flags == PanelFlag.VACUUM] == 0.0)
    assert np.all(d_m[flags == PanelFlag.SHADOWED] == 0.0)


def test_parallel_panels_take_the_windward_limit():
    """theta == 0 exactly (PARALLEL): tangent wedge gives Ackeret's 2/beta (both sides agree),
    Newtonian 0."""
    beta = math.sqrt(35.0)
    _, flags, _, d_t = panel_pressure_partials(6.0, np.zeros(1), 1.4, "tangent_wedge_pm")
    assert flags[0] == PanelFlag.PARALLEL
    assert d_t[0] == pytest.approx(2.0 / beta, rel=1e-12)
    _, _, _, d_t = panel_pressure_partials(6.0, np.zeros(1), 1.4, "modified_newtonian_pm")
    assert d_t[0] == 0.0
