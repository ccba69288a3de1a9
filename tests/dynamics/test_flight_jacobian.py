"""Exact Jacobians (analytic from the polynomial) against central differences."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.dynamics import derivatives
from hypergap.dynamics.eom import eom_jacobian
from hypergap.dynamics.model import DerivativeMethod, FlightModel
from hypergap.vocabulary import AeroCoefficients

STEPS = np.array([0.5, 1e-3, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6])  # h, V, alpha, theta, q, de, phi
POINTS = [
    ([25000.0, 1900.0, 0.03, 0.05, 0.01], [0.05, 0.4]),
    ([30500.0, 2700.0, -0.02, 0.01, -0.02], [-0.1, 0.8]),
    ([22000.0, 2100.0, 0.12, 0.02, 0.0], [0.2, 0.2]),
]


def _fd(central_jacobian, model, x, u):
    z0 = np.concatenate([x, u])
    return central_jacobian(lambda z: derivatives(model, z[:5], z[5:]), z0, STEPS)


@pytest.mark.parametrize("x,u", POINTS)
def test_analytic_jacobian_matches_central_differences(rich_model, central_jacobian, x, u):
    f, jac = eom_jacobian(rich_model, x, u)
    np.testing.assert_allclose(f, derivatives(rich_model, x, u), rtol=1e-14)
    fd = _fd(central_jacobian, rich_model, np.array(x), np.array(u))
    scale = np.max(np.abs(fd), axis=1, keepdims=True)
    # central differences are accurate to ~1e-7 relative here (step^2 truncation, round-off)
    np.testing.assert_allclose(jac, fd, rtol=0, atol=1e-6 * float(np.max(scale)))
    np.testing.assert_allclose(jac / scale, fd / scale, atol=1e-6)


def test_vectorized_jacobian(rich_model):
    x = np.array([p[0] for p in POINTS])
    u = np.array([p[1] for p in POINTS])
    _, jac = eom_jacobian(rich_model, x, u)
    for i, (xi, ui) in enumerate(POINTS):
        np.testing.assert_allclose(jac[i], eom_jacobian(rich_model, xi, ui)[1], rtol=1e-13,
                                   atol=1e-300)


class ComplexSafe:
    """Numpy-only coefficients (complex-safe): same form as the rich test model's terms."""

    def evaluate(self, a, de, mach, phi, h):
        return AeroCoefficients(
            0.01 + 1.8 * a + 0.4 * de + 6.0 * a / mach + 0.01 * phi,
            0.008 + 0.03 * a + 3.0 * a**2 + 0.5 * de**2 + 0.2 / mach**2 - 0.004 * phi,
            0.002 + 0.05 * a - 0.06 * de + 0.4 * a**2 + 0.05 * a / mach - 0.002 * phi,
            0.05 - 0.004 * mach + 0.6 * phi + 2.0e-6 * h * phi + 0.5 * a * phi)


def test_fallback_derivative_paths_agree(rich_model, rich_model_fd):
    assert rich_model.derivative_method == DerivativeMethod.ANALYTIC
    assert rich_model_fd.derivative_method == DerivativeMethod.CENTRAL_DIFFERENCE
    cs = FlightModel(ComplexSafe(), rich_model_fd.vehicle, complex_safe=True)
    assert cs.derivative_method == DerivativeMethod.COMPLEX_STEP
    for x, u in POINTS:
        ja = eom_jacobian(rich_model, x, u)[1]
        jf = eom_jacobian(rich_model_fd, x, u)[1]
        jc = eom_jacobian(cs, x, u)[1]
        scale = np.max(np.abs(ja), axis=1, keepdims=True)
        np.testing.assert_allclose(jf / scale, ja / scale, atol=1e-7)
        np.testing.assert_allclose(jc / scale, ja / scale, atol=1e-12)


class StrictPhi:
    """Refuses phi < 0 and |delta_e| > 0.3 (declared in hard_limits), like the full model."""

    hard_limits = {"delta_e": (-0.3, 0.3)}

    def __init__(self, mf):
        self.mf = mf

    def evaluate(self, a, de, mach, phi, h):
        if np.any(np.asarray(phi) < 0) or np.any(np.abs(np.asarray(de)) > 0.3):
            raise ValueError("outside the accepted range")
        return self.mf.evaluate(a, de, mach, phi, h)


def test_central_differences_stay_inside_physical_limits(rich_model, rich_model_fd):
    strict = FlightModel(StrictPhi(rich_model_fd.coefficients.mf), rich_model_fd.vehicle)
    x, u = [25000.0, 1900.0, 0.03, 0.05, 0.01], [0.05, 0.0]   # phi = 0 exactly
    ja = eom_jacobian(rich_model, x, u)[1]
    js = eom_jacobian(strict, x, u)[1]                        # one-sided in phi, no error
    scale = np.maximum(np.max(np.abs(ja), axis=1, keepdims=True), 1e-300)
    np.testing.assert_allclose(js / scale, ja / scale, atol=1e-7)
    for de in (0.3, -0.3):                                   # on the declared hard limits
        ja = eom_jacobian(rich_model, x, [de, 0.5])[1]
        js = eom_jacobian(strict, x, [de, 0.5])[1]
        scale = np.maximum(np.max(np.abs(ja), axis=1, keepdims=True), 1e-300)
        np.testing.assert_allclose(js / scale, ja / scale, atol=1e-7)


class FakeFullModel:
    """Stands in for hypergap.model.FullModel: evaluate() returns a result object."""

    def __init__(self, mf):
        self.mf = mf
        self.vehicle_constants = mf.vehicle

    def evaluate(self, *args):
        class Result:
            pass

        r = Result()
        r.coefficients = self.mf.evaluate(*args)
        r.vehicle_constants = self.vehicle_constants
        return r


def test_from_full_model_wraps_result_objects(rich_model, rich_model_fd):
    fm = FlightModel.from_full_model(FakeFullModel(rich_model_fd.coefficients.mf))
    assert fm.derivative_method == DerivativeMethod.CENTRAL_DIFFERENCE
    assert fm.vehicle == rich_model.vehicle
    x, u = POINTS[0]
    np.testing.assert_allclose(derivatives(fm, x, u), derivatives(rich_model, x, u), rtol=1e-15)


@settings(max_examples=15, deadline=None)
@given(h=st.floats(21000.0, 34000.0), v=st.floats(1700.0, 3100.0), a=st.floats(-0.08, 0.18),
       th=st.floats(-0.2, 0.2), q=st.floats(-0.05, 0.05), de=st.floats(-0.35, 0.35),
       phi=st.floats(0.05, 0.95))
def test_jacobian_invariant_over_the_domain(rich_model, central_jacobian, h, v, a, th, q, de,
                                            phi):
    x, u = np.array([h, v, a, th, q]), np.array([de, phi])
    ja = eom_jacobian(rich_model, x, u)[1]
    fd = _fd(central_jacobian, rich_model, x, u)
    scale = np.maximum(np.max(np.abs(fd), axis=1, keepdims=True), 1e-300)
    np.testing.assert_allclose(ja / scale, fd / scale, atol=1e-6)


def test_full_model_adapter_declares_the_full_model_input_ranges(rich_model_fd):
    fm = FlightModel.from_full_model(FakeFullModel(rich_model_fd.coefficients.mf))
    limits = fm.coefficients.hard_limits
    assert set(limits) == {"alpha", "delta_e", "mach", "phi", "altitude"}
    assert all(lo < hi for lo, hi in limits.values())
    assert limits["phi"][0] == 0.0
