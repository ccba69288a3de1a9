"""Equations of motion against hand-computed values and invariants."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.dynamics import FlightModel, derivatives, forces
from hypergap.validation import InputError
from hypergap.vocabulary import AeroCoefficients, VehicleConstants


class Constant:
    """CL, CD, Cm, CT constant: the EOM reduce to hand arithmetic."""

    def evaluate(self, alpha, delta_e, mach, phi, altitude):
        shape = np.broadcast(alpha, delta_e, mach, phi, altitude).shape
        return AeroCoefficients(*(np.full(shape, c) for c in (0.10, 0.012, 0.002, 0.03)))


VEH = VehicleConstants(mass=50000.0, pitch_inertia=5.0e6, reference_area=200.0,
                       reference_length=20.0, capture_area=10.0, thrust_offset=0.5)


def test_eom_matches_hand_computation_at_25km():
    # US Standard Atmosphere 1976, Table I at Z = 25,000 m geometric: rho = 4.0084e-2 kg/m^3,
    # T = 221.552 K, so a = sqrt(1.4 * 287.0531 * 221.552) = 298.389 m/s (US 1976, Table I).
    rho, a = 4.0084e-2, 298.389
    m = FlightModel(Constant(), VEH)
    h, v, alpha, theta, q = 25000.0, 2000.0, 0.05, 0.08, 0.01
    gamma = theta - alpha
    qbar = 0.5 * rho * v**2                                  # 80,168 Pa
    lift, drag = qbar * 200.0 * 0.10, qbar * 200.0 * 0.012
    thrust = qbar * 10.0 * 0.03
    moment = qbar * 200.0 * 20.0 * 0.002 + 0.5 * thrust
    g = 9.80665
    expected = np.array([
        v * np.sin(gamma),
        (thrust * np.cos(alpha) - drag) / 50000.0 - g * np.sin(gamma),
        -(thrust * np.sin(alpha) + lift) / (50000.0 * v) + q + g / v * np.cos(gamma),
        q,
        moment / 5.0e6,
    ])
    f = derivatives(m, [h, v, alpha, theta, q], [0.0, 0.5])
    # each rate to the 5-digit precision of the tabulated density, relative to the size of the
    # terms it is made of (alpha' is a small difference of ~0.016 rad/s terms)
    terms = np.array([abs(v), thrust / 5e4 + drag / 5e4 + g,
                      (thrust + lift) / (5e4 * v) + abs(q) + g / v, abs(q), moment / 5e6])
    np.testing.assert_array_less(np.abs(f - expected), 2e-5 * terms)
    fr = forces(m, [h, v, alpha, theta, q], [0.0, 0.5])
    assert fr.mach == pytest.approx(v / a, rel=2e-6)
    assert fr.dynamic_pressure == pytest.approx(qbar, rel=2e-5)
    assert fr.pitching_moment == pytest.approx(moment, rel=2e-5)


def test_vectorized_equals_pointwise(rich_model):
    rng = np.random.default_rng(1)
    n = 7
    x = np.column_stack([rng.uniform(21e3, 34e3, n), rng.uniform(1800, 3000, n),
                         rng.uniform(-0.05, 0.1, n), rng.uniform(-0.1, 0.1, n),
                         rng.uniform(-0.02, 0.02, n)])
    u = np.column_stack([rng.uniform(-0.2, 0.2, n), rng.uniform(0.1, 0.9, n)])
    f = derivatives(rich_model, x, u)
    assert f.shape == (n, 5)
    for i in range(n):
        np.testing.assert_allclose(f[i], derivatives(rich_model, x[i], u[i]), rtol=1e-13)
    # broadcasting one input over a (2, n) batch of states
    f2 = derivatives(rich_model, np.stack([x, x]), u[0])
    assert f2.shape == (2, n, 5)


@settings(max_examples=30, deadline=None)
@given(h=st.floats(20e3, 35e3), v=st.floats(1500, 3200), alpha=st.floats(-0.1, 0.2),
       theta=st.floats(-0.3, 0.3), q=st.floats(-0.1, 0.1))
def test_kinematic_rows(h, v, alpha, theta, q):
    m = FlightModel(Constant(), VEH)
    f = derivatives(m, [h, v, alpha, theta, q], [0.0, 0.5])
    assert f[0] == pytest.approx(v * np.sin(theta - alpha), rel=1e-12, abs=1e-12)
    assert f[3] == q


def test_bad_shapes_and_speed_rejected():
    m = FlightModel(Constant(), VEH)
    with pytest.raises(InputError):
        derivatives(m, [1, 2, 3], [0, 0])
    with pytest.raises(InputError):
        derivatives(m, [25e3, 2000, 0, 0, 0], [0])
    with pytest.raises(InputError):
        derivatives(m, [25e3, 0.0, 0, 0, 0], [0, 0])
    with pytest.raises(InputError):
        FlightModel(object(), VEH)
