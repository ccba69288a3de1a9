"""Normal and oblique shocks against NACA Report 1135 and exact identities.

Reference: Ames Research Staff, "Equations, Tables, and Charts for Compressible Flow",
NACA Report 1135, 1953 (gamma = 1.4): supersonic-flow table (normal shock), oblique-shock
charts and the closed form for maximum deflection; the M = 2, 10 deg values are those
of NACA 1135.  Table values carry 4 to 5 significant digits; tolerances
below are the table's rounding.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from hypergap.gasdynamics import (
    NormalShock,
    ObliqueShock,
    max_deflection_angle,
    normal_shock,
    oblique_shock,
    oblique_shock_pressure_coefficient,
    shock_angle_residual,
    sonic_deflection_angle,
)

DEG = np.pi / 180.0


def test_oblique_m2_theta10_naca1135():
    # NACA 1135 (oblique-shock tables), M1 = 2, delta = 10 deg: beta = 39.314 deg,
    # p2/p1 = 1.7066, M2 = 1.6405, rho2/rho1 = 1.4584, T2/T1 = 1.1702, p02/p01 = 0.9846.
    r = oblique_shock(2.0, 10.0 * DEG)
    assert isinstance(r, ObliqueShock)
    assert r.beta / DEG == pytest.approx(39.314, abs=5e-4)
    assert r.pressure_ratio == pytest.approx(1.7066, abs=5e-5)
    assert r.mach_downstream == pytest.approx(1.6405, abs=5e-5)
    assert r.density_ratio == pytest.approx(1.4584, abs=5e-5)
    assert r.temperature_ratio == pytest.approx(1.1702, abs=5e-5)
    assert r.total_pressure_ratio == pytest.approx(0.9846, abs=5e-5)
    assert r.attached is True
    # Cp referred to the freestream dynamic pressure: (p2/p1 - 1) * 2 / (gamma M^2)
    assert r.pressure_coefficient == pytest.approx((1.7066 - 1) * 2 / (1.4 * 4), abs=2e-5)


def test_oblique_m3_theta20_chart():
    # NACA 1135 oblique-shock charts (M1 = 3, delta = 20 deg), read to chart resolution:
    # beta = 37.8 deg (+-0.1), M2 = 1.99 (+-0.01).
    r = oblique_shock(3.0, 20.0 * DEG)
    assert r.beta / DEG == pytest.approx(37.8, abs=0.1)
    assert r.mach_downstream == pytest.approx(1.99, abs=0.01)


@pytest.mark.parametrize(
    ("mach", "theta_max_deg"),
    [(1.5, 12.11), (2.0, 22.97), (3.0, 34.07), (4.0, 38.77), (5.0, 41.12)],
)
def test_max_deflection_naca1135(mach, theta_max_deg):
    # NACA 1135 (chart and closed form): maximum deflection for an attached shock, gamma = 1.4.
    assert max_deflection_angle(mach) / DEG == pytest.approx(theta_max_deg, abs=6e-3)


@pytest.mark.parametrize("gamma", [1.1, 1.3, 1.4, 5.0 / 3.0, 3.0])
def test_max_deflection_hypersonic_limit(gamma):
    # Exact limit M -> infinity of the theta-beta-M relation: tan(theta) = sin 2b/(g + cos 2b),
    # maximized at cos 2b = -1/g, i.e. theta_max = arcsin(1/gamma).
    assert max_deflection_angle(1e8, gamma) == pytest.approx(np.arcsin(1.0 / gamma), rel=1e-9)


@pytest.mark.parametrize("gamma", [1.2, 1.4, 5.0 / 3.0])
@pytest.mark.parametrize("mach", [1.2, 2.0, 5.0, 20.0])
def test_max_deflection_is_the_maximum(mach, gamma):
    # Independent check: brute-force maximum of theta(beta) over a fine beta grid.
    beta = np.linspace(np.arcsin(1.0 / mach), np.pi / 2, 400_001)
    th = shock_angle_residual(mach, 0.0, beta, gamma)
    assert max_deflection_angle(mach, gamma) == pytest.approx(th.max(), abs=1e-10)


@pytest.mark.parametrize("gamma", [1.4, 5.0 / 3.0, 1.1])
@pytest.mark.parametrize("mach", [1.3, 2.0, 4.0, 10.0])
def test_sonic_deflection_gives_unit_downstream_mach(mach, gamma):
    # NACA 1135 closed form for M2 = 1: at theta_sonic the weak-shock downstream Mach number is 1.
    ts = sonic_deflection_angle(mach, gamma)
    assert ts < max_deflection_angle(mach, gamma)
    assert oblique_shock(mach, ts, gamma).mach_downstream == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize(
    ("mach", "m2", "p", "rho", "t", "p0"),
    [
        (2.0, 0.57735, 4.5000, 2.6667, 1.6875, 0.72087),
        (3.0, 0.47519, 10.333, 3.8571, 2.6790, 0.32834),
        (5.0, 0.41523, 29.000, 5.0000, 5.8000, 0.061716),
        (10.0, 0.38758, 116.50, 5.7143, 20.388, 0.0030448),
    ],
)
def test_normal_shock_naca1135(mach, m2, p, rho, t, p0):
    # NACA 1135, supersonic-flow table (normal-shock columns), gamma = 1.4.
    r = normal_shock(mach)
    assert isinstance(r, NormalShock)
    assert r.mach_downstream == pytest.approx(m2, rel=1e-4)
    assert r.pressure_ratio == pytest.approx(p, rel=1e-4)
    assert r.density_ratio == pytest.approx(rho, rel=1e-4)
    assert r.temperature_ratio == pytest.approx(t, rel=1e-4)
    assert r.total_pressure_ratio == pytest.approx(p0, rel=1e-4)


@pytest.mark.parametrize("gamma", [1.1, 1.4, 5.0 / 3.0])
def test_normal_shock_strong_limit(gamma):
    # Exact M -> infinity limits: rho2/rho1 -> (g+1)/(g-1), M2^2 -> (g-1)/(2g).
    r = normal_shock(1e7, gamma)
    assert r.density_ratio == pytest.approx((gamma + 1) / (gamma - 1), rel=1e-10)
    assert r.mach_downstream == pytest.approx(np.sqrt((gamma - 1) / (2 * gamma)), rel=1e-10)


def test_normal_shock_gamma_5_3_exact():
    # gamma = 5/3, M = 2: rho2/rho1 = (8/3*4)/(2/3*4 + 2) = 16/7 and p2/p1 = 1 + 5/4*3 = 19/4
    # (NACA 1135 normal-shock relations, evaluated exactly in rationals).
    r = normal_shock(2.0, 5.0 / 3.0)
    assert r.density_ratio == pytest.approx(16.0 / 7.0, rel=1e-14)
    assert r.pressure_ratio == pytest.approx(19.0 / 4.0, rel=1e-14)


@pytest.mark.parametrize("gamma", [1.4, 1.2, 5.0 / 3.0])
def test_oblique_equals_normal_shock_on_the_normal_component(gamma):
    # The oblique shock is a normal shock in M1 sin(beta) (NACA 1135 oblique-shock relations).
    r = oblique_shock(6.0, 0.3, gamma)
    n = normal_shock(6.0 * np.sin(r.beta), gamma)
    assert r.pressure_ratio == pytest.approx(n.pressure_ratio, rel=1e-13)
    assert r.density_ratio == pytest.approx(n.density_ratio, rel=1e-13)
    assert r.total_pressure_ratio == pytest.approx(n.total_pressure_ratio, rel=1e-12)
    assert r.mach_downstream * np.sin(r.beta - 0.3) == pytest.approx(n.mach_downstream, rel=1e-12)


def test_zero_deflection_is_a_mach_wave():
    r = oblique_shock(np.array([1.5, 3.0, 25.0]), 0.0)
    np.testing.assert_allclose(r.beta, np.arcsin(1 / np.array([1.5, 3.0, 25.0])), rtol=1e-14)
    np.testing.assert_allclose(r.pressure_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(r.density_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(r.temperature_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(r.total_pressure_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(r.mach_downstream, [1.5, 3.0, 25.0], rtol=1e-12)
    np.testing.assert_allclose(r.pressure_coefficient, 0.0, atol=1e-15)


@pytest.mark.parametrize("gamma", [1.05, 1.4, 5.0 / 3.0, 3.0])
def test_residual_below_1e12_everywhere(gamma):
    # |theta(beta) - theta| <= 1e-12 rad over M = 1.0001..1000 and theta in [0, theta_max],
    # including points within 1e-15 of detachment.
    mach = np.geomspace(1.0001, 1000.0, 150)[:, None]
    frac = np.concatenate([np.linspace(0, 1, 101), 1 - np.geomspace(1e-15, 1e-3, 13)])[None, :]
    theta = np.minimum(max_deflection_angle(mach, gamma) * frac, max_deflection_angle(mach, gamma))
    r = oblique_shock(mach, theta, gamma)
    assert np.all(r.attached)
    assert np.max(np.abs(shock_angle_residual(mach, theta, r.beta, gamma))) <= 1e-12


@pytest.mark.parametrize(("mach", "theta"), [(2.0, 0.1), (8.0, 0.5), (1.2, 0.05), (40.0, 0.7)])
def test_weak_root_matches_bracketed_solver(mach, theta):
    # Independent solution: Brent's method on the theta-beta-M relation between the Mach
    # angle and the angle of maximum deflection (the weak branch).
    m2 = mach * mach
    s2max = (0.6 * m2 - 1 + np.sqrt(2.4 * (0.15 * m2 * m2 + 0.2 * m2 + 1))) / (1.4 * m2)
    bmax = np.arcsin(np.sqrt(s2max))
    b = brentq(
        lambda x: shock_angle_residual(mach, theta, x),
        np.arcsin(1 / mach),
        bmax,
        xtol=1e-15,
        rtol=1e-15,
    )
    assert oblique_shock(mach, theta).beta == pytest.approx(b, abs=1e-12)


def test_detached_points_are_nan_and_flagged():
    theta = np.array([0.1, 0.65, 0.9])  # theta_max(M = 3) = 0.5947 rad
    r = oblique_shock(3.0, theta)
    np.testing.assert_array_equal(r.attached, [True, False, False])
    for field in (
        "beta",
        "pressure_ratio",
        "density_ratio",
        "temperature_ratio",
        "total_pressure_ratio",
        "mach_downstream",
        "pressure_coefficient",
    ):
        values = getattr(r, field)
        assert np.isfinite(values[0]), field
        assert np.all(np.isnan(values[1:])), field
    cp, att = oblique_shock_pressure_coefficient(3.0, theta)
    np.testing.assert_array_equal(att, r.attached)
    assert np.isnan(cp[1]) and cp[0] == r.pressure_coefficient[0]


def test_kernel_matches_full_result_and_broadcasts():
    mach = np.array([[2.0], [6.0], [15.0]])
    theta = np.linspace(0.0, 0.7, 9)[None, :]
    cp, att = oblique_shock_pressure_coefficient(mach, theta, 1.3)
    r = oblique_shock(mach, theta, 1.3)
    assert cp.shape == (3, 9) and att.shape == (3, 9)
    np.testing.assert_array_equal(att, r.attached)
    np.testing.assert_array_equal(cp, r.pressure_coefficient)
    scalar_cp, scalar_att = oblique_shock_pressure_coefficient(2.0, 0.1)
    assert isinstance(scalar_cp, float) and isinstance(scalar_att, bool)


def test_scalar_outputs_are_python_scalars():
    r = oblique_shock(2.0, 0.1)
    assert isinstance(r.beta, float) and isinstance(r.attached, bool)
    assert isinstance(normal_shock(2.0).pressure_ratio, float)
    assert isinstance(max_deflection_angle(2.0), float)
