"""``derivatives_point`` (the one-state right-hand side of a simulation) and
``derivatives_rows`` (N stacked flights) equal ``derivatives`` bit for bit on a model file
(flat and spherical Earth, hypothesis over states and inputs), ``derivatives_point`` matches it
to rounding through the generic ``evaluate`` fallback, and keeps two exact limits of the
equations of motion with no aerodynamic force."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.dynamics import FlightModel
from hypergap.dynamics.eom import derivatives, derivatives_point, derivatives_rows
from hypergap.surrogate.modelfile import ModelFile
from hypergap.surrogate.polynomial import Polynomial
from hypergap.vocabulary import COEFFICIENT_NAMES, EarthModel, State

from .conftest import NoGradient, rich_model_file

_MODELS = {earth: FlightModel.from_model_file(rich_model_file(), earth=earth)
           for earth in EarthModel}


def _state(rng):
    x = np.array([rng.uniform(20e3, 35e3), rng.uniform(1500.0, 3300.0), rng.uniform(-0.1, 0.2),
                  rng.uniform(-0.2, 0.3), rng.uniform(-0.05, 0.05)])
    return x, np.array([rng.uniform(-0.4, 0.4), rng.uniform(0.0, 1.0)])


@settings(max_examples=60, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1), earth=st.sampled_from(list(EarthModel)))
def test_point_derivatives_are_bit_identical(seed, earth):
    rng = np.random.default_rng(seed)
    model = _MODELS[earth]
    for _ in range(5):
        x, u = _state(rng)
        # the same operations in the same order on the same coefficients: exact
        np.testing.assert_array_equal(derivatives_point(model, x, u), derivatives(model, x, u))


def test_row_derivatives_are_bit_identical():
    # the stacked flights' path (checked rows, no broadcasting), on column views of a
    # (N, 8) state as held_flights passes them
    rng = np.random.default_rng(11)
    y = np.array([np.concatenate([*_state(rng), [0.0]]) for _ in range(7)])
    for model in _MODELS.values():
        np.testing.assert_array_equal(derivatives_rows(model, y[:, :5], y[:, 5:7]),
                                      derivatives(model, y[:, :5], y[:, 5:7]))


def test_point_derivatives_of_a_coefficient_object_without_point_path(rich_model_fd):
    rng = np.random.default_rng(5)
    for _ in range(20):
        x, u = _state(rng)
        # evaluate() at one point instead of evaluate_point: equal to rounding (the float
        # conversions of 0-d arrays are exact; numpy scalars and floats share IEEE arithmetic)
        np.testing.assert_allclose(derivatives_point(rich_model_fd, x, u),
                                   derivatives(rich_model_fd, x, u), rtol=1e-14, atol=1e-18)
    assert not hasattr(NoGradient, "evaluate_point")


def _unpowered(earth):
    zero = {k: Polynomial.zero() for k in COEFFICIENT_NAMES}
    mf = rich_model_file()
    return FlightModel.from_model_file(ModelFile("no forces", mf.vehicle, zero), earth=earth)


def test_circular_orbit_keeps_the_flight_path():
    # Vinh, Busemann & Culp (1980, ch. 2): with no lift or thrust, V gamma' = -(g - V^2/r)
    # cos(gamma) vanishes at the circular speed V = sqrt(mu / r): level flight stays level,
    # alpha' = q - gamma' = q, and V' = -g sin(gamma) = 0
    model = _unpowered(EarthModel.SPHERICAL)
    h = 30_000.0
    r = model.earth_radius + h
    v = np.sqrt(model.gravitational_parameter / r)
    x = np.array([h, v, 0.02, 0.02, 1e-3])
    f = derivatives_point(model, x, np.array([0.0, 0.0]))
    np.testing.assert_allclose(f[State.ALPHA], 1e-3, rtol=1e-12)  # cancellation of g and V^2/r
    assert f[State.V] == 0.0 and f[State.H] == 0.0 and f[State.Q] == 0.0


def test_flat_earth_ballistic_flight():
    # no forces on the flat Earth: h' = V sin(gamma), V' = -g sin(gamma),
    # alpha' = q + (g / V) cos(gamma) (the paper's Eq. 12 with L = D = T = M = 0)
    model = _unpowered(EarthModel.FLAT)
    h, v, alpha, theta, q = 25_000.0, 2000.0, 0.03, 0.13, 0.01
    gam = theta - alpha
    f = derivatives_point(model, np.array([h, v, alpha, theta, q]), np.array([0.1, 0.5]))
    want = [v * np.sin(gam), -model.g * np.sin(gam), q + model.g / v * np.cos(gam), q, 0.0]
    np.testing.assert_allclose(f, want, rtol=1e-15, atol=1e-18)
