"""One-point paths of the model file (the right-hand side of a simulation): PolynomialSet,
LocalCorrection and ModelFile ``*_point`` methods equal their vectorized counterparts bit for
bit (hypothesis over random polynomials, windows and points), keep the window's exact limits
(1 on the plateau, 0 beyond the ramps), and refuse a Mach <= 0 under a negative Mach power."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate.correction import LocalCorrection
from hypergap.surrogate.modelfile_format import ModelFile
from hypergap.surrogate.polynomial import Polynomial
from hypergap.surrogate.polynomial_set import PolynomialSet
from hypergap.validation import InputError
from hypergap.vocabulary import COEFFICIENT_NAMES, VehicleConstants


def _random_polynomial(rng, n_terms, negative_mach=True):
    powers = set()
    while len(powers) < n_terms:
        powers.add((int(rng.integers(0, 3)), int(rng.integers(0, 3)),
                    int(rng.integers(-2 if negative_mach else 0, 3)), int(rng.integers(0, 3)),
                    int(rng.integers(0, 2))))
    return Polynomial(rng.normal(size=n_terms), np.array(sorted(powers)).reshape(-1, 5))


def _point(rng):
    return np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.3, 0.3), rng.uniform(2.0, 12.0),
                     rng.uniform(0.0, 1.0), rng.uniform(0.0, 4.0e4)])


def _correction(rng):
    center = _point(rng)
    half = np.array([0.02, 0.05, 0.5, 0.1, 2000.0])
    ramp = np.array([0.03, 0.1, 1.0, 0.2, 2500.0])
    coefs = {k: _random_polynomial(rng, int(rng.integers(1, 6)), negative_mach=False)
             for k in COEFFICIENT_NAMES[:int(rng.integers(1, 5))]}
    return LocalCorrection(center, half, ramp, coefs)


@settings(max_examples=80, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1), k=st.integers(1, 8))
def test_polynomial_set_point_is_bit_identical(seed, k):
    rng = np.random.default_rng(seed)
    pset = PolynomialSet.of([_random_polynomial(rng, int(rng.integers(0, 7))) for _ in range(k)])
    for _ in range(5):
        x = _point(rng)
        # the same powers, products in the same order and the same matrix product: exact
        np.testing.assert_array_equal(pset.evaluate_point(x), pset.evaluate(*x))


@settings(max_examples=60, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_correction_point_is_bit_identical(seed):
    rng = np.random.default_rng(seed)
    corr = _correction(rng)
    reach = corr.half_width + 1.3 * corr.ramp  # plateau, ramps and beyond
    for _ in range(8):
        x = corr.center + rng.uniform(-1.0, 1.0, 5) * reach
        x[3] = abs(x[3])
        np.testing.assert_array_equal(corr.values_point(x), corr.values(*x))


def test_correction_point_window_limits():
    # exact limits of the smoothstep window: w = 1 on the plateau, 0 beyond the ramps
    rng = np.random.default_rng(3)
    corr = _correction(rng)
    q = corr._set.evaluate_point(np.zeros(5))
    np.testing.assert_array_equal(corr.values_point(corr.center.copy()), q)
    beyond = corr.center.copy()
    beyond[2] += corr.half_width[2] + corr.ramp[2] * 1.01
    assert not np.any(corr.values_point(beyond))


@settings(max_examples=40, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1), with_correction=st.booleans())
def test_model_file_point_is_bit_identical(seed, with_correction):
    rng = np.random.default_rng(seed)
    veh = VehicleConstants(mass=6e4, pitch_inertia=8e6, reference_area=300.0,
                           reference_length=25.0, capture_area=15.0, thrust_offset=0.8)
    mf = ModelFile("random", veh, {k: _random_polynomial(rng, 5) for k in COEFFICIENT_NAMES},
                   rate_coefficients={"Cm": _random_polynomial(rng, 3),
                                      "CL": _random_polynomial(rng, 2)},
                   correction=_correction(rng) if with_correction else None)
    for _ in range(5):
        x = _point(rng)
        q_hat = float(rng.uniform(-1e-3, 1e-3))
        c = mf.evaluate(*x, q_hat=q_hat)
        np.testing.assert_array_equal(mf.evaluate_point(x, q_hat),
                                      np.array([c.CL, c.CD, c.Cm, c.CT]))


def test_point_refuses_a_nonpositive_mach_under_a_negative_power():
    pset = PolynomialSet.of([Polynomial([1.0], [[0, 0, -1, 0, 0]])])
    with pytest.raises(InputError, match="mach"):
        pset.evaluate_point(np.array([0.0, 0.0, 0.0, 0.5, 1e4]))
    # without a negative power, Mach 0 is an ordinary point
    ok = PolynomialSet.of([Polynomial([2.0], [[0, 0, 1, 0, 0]])])
    np.testing.assert_array_equal(ok.evaluate_point(np.array([0.1, 0.0, 0.0, 0.5, 1e4])), [0.0])
