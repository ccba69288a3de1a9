"""Level-flight feasibility of the full model, solved by the one trim (hypergap.dynamics).

The trim is checked against the full model's own forces (not the flight model's equations of
motion): level, unaccelerated flight of the longitudinal point-mass equations (Stevens, Lewis &
Johnson, *Aircraft Control and Simulation*, 3rd ed., section 2.6, wind axes, thrust along the
body x axis) with gamma = q = 0 and all rates zero::

    L + T sin(alpha) = m g,    T cos(alpha) = D,    q S c Cm + z_T T = 0
"""

from __future__ import annotations

import numpy as np
import pytest

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, TrimBounds, TrimStatus, linearize, solve_trim
from hypergap.model import FullModel
from hypergap.units import G0

DEG = np.pi / 180.0
# the search box of the former model-level solver: alpha -4..15 deg, |delta_e| <= 30 deg
BOUNDS = TrimBounds(alpha=(-4.0 * DEG, 15.0 * DEG), delta_e=(-30.0 * DEG, 30.0 * DEG),
                    phi=(0.0, 2.0))


@pytest.fixture(scope="module")
def model(vehicle):
    return FullModel(vehicle)


@pytest.fixture(scope="module")
def flight(model):
    return FlightModel.from_full_model(model)


def _speed(mach, h):
    return mach * standard_atmosphere(h).speed_of_sound


def short_period_pair(flight, tp):
    """Eigenvalues of [[Z_a, 1], [M_a, 0]] at the trim: the alpha-q block without pitch
    damping (M_q = 0), lambda^2 - Z_a lambda - M_a = 0 (Etkin & Reid, *Dynamics of Flight*,
    3rd ed., section 6.4, short-period approximation)."""
    a = linearize(flight, tp).A
    z_a, m_a = a[2, 2], a[4, 2]
    return np.linalg.eigvals(np.array([[z_a, 1.0], [m_a, 0.0]])), m_a


def test_full_trim_satisfies_the_level_flight_equations(model, flight):
    mach = np.array([6.0, 8.0])
    alt = np.array([25e3, 27e3])
    sol = solve_trim(flight, _speed(mach, alt), alt, bounds=BOUNDS)
    assert all(s is TrimStatus.OK for s in sol.status), list(sol.message)
    r = model.evaluate(sol.alpha, sol.delta_e, mach, sol.phi, alt)
    w = model.vehicle_constants.mass * G0
    # tolerances: the trim stops at a scaled residual (force / weight) of 1e-9; the full
    # model's Mach from V / a(h) differs from the given Mach by rounding only
    np.testing.assert_allclose(r.lift + r.thrust * np.sin(sol.alpha), w, rtol=1e-6)
    np.testing.assert_allclose(r.thrust * np.cos(sol.alpha), r.drag, rtol=1e-5)
    np.testing.assert_allclose(r.total_pitching_moment, 0.0,
                               atol=1e-6 * w * model.vehicle_constants.reference_length)
    np.testing.assert_allclose(sol.excess_acceleration * model.vehicle_constants.mass, 0.0,
                               atol=1e-5 * w)


def test_fixed_phi_gives_the_excess_thrust(model, flight):
    v, h = _speed(8.0, 27e3), 27e3
    sol = solve_trim(flight, v, h, phi=0.8, bounds=BOUNDS)
    assert sol.status[0] is TrimStatus.OK, sol.message[0]
    assert sol.phi[0] == 0.8
    r = model.evaluate(sol.alpha[0], sol.delta_e[0], 8.0, 0.8, h)
    w = model.vehicle_constants.mass * G0
    # lift and moment balance at the fixed phi (Stevens, Lewis & Johnson section 2.6)
    assert float(r.lift + r.thrust * np.sin(sol.alpha[0])) == pytest.approx(w, rel=1e-6)
    excess = float(r.thrust * np.cos(sol.alpha[0]) - r.drag)
    assert sol.excess_acceleration[0] * model.vehicle_constants.mass == pytest.approx(
        excess, rel=1e-6, abs=1e-6 * w)
    # more fuel than the full trim needs: positive excess thrust
    full = solve_trim(flight, v, h, bounds=BOUNDS)
    assert full.status[0] is TrimStatus.OK
    assert (full.phi[0] < 0.8) == (excess > 0)


def test_short_period_pair_follows_the_sign_of_cm_alpha(model, flight):
    alt = np.array([26e3, 26e3])
    mach = np.array([6.0, 9.0])
    sol = solve_trim(flight, _speed(mach, alt), alt, bounds=BOUNDS)
    da = 1e-4
    for i in range(2):
        tp = sol.point(i)
        assert tp.ok, tp.message
        cma = float((model.evaluate(tp.alpha + da, tp.delta_e, mach[i], tp.phi, alt[i]).Cm
                     - model.evaluate(tp.alpha - da, tp.delta_e, mach[i], tp.phi, alt[i]).Cm)
                    / (2 * da))
        sp, m_a = short_period_pair(flight, tp)
        # M_a = (q S c Cm_alpha + z_T T_alpha) / I_y: the thrust term is small beside Cm_alpha
        assert (m_a > 0) == (cma > 0)
        if m_a > 0:
            assert np.all(np.abs(sp.imag) < 1e-12) and sp.real.max() > 0 > sp.real.min()
        else:
            assert np.all(sp.real <= 1e-12)
