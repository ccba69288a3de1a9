"""Polynomial evaluation and exact gradients.

References: the exact derivative rule d/dx x^p = p x^(p-1) (any calculus text); gradients are
checked against central differences, whose truncation error is O(h^2) (Abramowitz & Stegun
25.3.21), so a relative agreement of ~1e-7 with h ~ 1e-5 relative is expected.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate.polynomial import Polynomial, monomial_matrix
from hypergap.validation import InputError

# The structure of the paper's CL fit (Liu et al. 2023, Eq. 20) with made-up coefficients.
CL_LIKE = Polynomial.from_terms([
    (0.0182, {}), (2.5138, {"alpha": 1}), (0.5255, {"delta_e": 1}), (0.3347, {"mach": -1}),
    (17.9879, {"alpha": 1, "mach": -1}), (2.4639, {"delta_e": 1, "mach": -1}),
    (0.2754, {"delta_e": 2}), (-3.4, {"mach": -2}), (0.0324, {"phi": 1}),
    (1.5e-6, {"altitude": 1, "phi": 1}), (2.0e-10, {"altitude": 2}),
])


def _hand_cl(a, d, m, f, h):
    return (0.0182 + 2.5138 * a + 0.5255 * d + 0.3347 / m + 17.9879 * a / m + 2.4639 * d / m
            + 0.2754 * d**2 - 3.4 / m**2 + 0.0324 * f + 1.5e-6 * h * f + 2.0e-10 * h**2)


def test_evaluate_matches_hand_expression_and_broadcasts():
    a = np.linspace(-0.05, 0.15, 7)[:, None]
    m = np.linspace(4.0, 10.0, 3)[None, :]
    got = CL_LIKE.evaluate(a, 0.1, m, 0.5, 25000.0)
    assert got.shape == (7, 3)
    np.testing.assert_allclose(got, _hand_cl(a, 0.1, m, 0.5, 25000.0), rtol=1e-14, atol=1e-15)


def test_gradient_exact_against_hand_derivatives():
    a, d, m, f, h = 0.07, -0.1, 6.5, 0.4, 23408.0
    g = CL_LIKE.gradient(a, d, m, f, h)
    hand = [
        2.5138 + 17.9879 / m,
        0.5255 + 2.4639 / m + 2 * 0.2754 * d,
        -0.3347 / m**2 - 17.9879 * a / m**2 - 2.4639 * d / m**2 + 2 * 3.4 / m**3,
        0.0324 + 1.5e-6 * h,
        1.5e-6 * f + 4.0e-10 * h,
    ]
    np.testing.assert_allclose(g, hand, rtol=1e-13)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.1, 0.2), st.floats(-0.3, 0.3), st.floats(3.0, 12.0), st.floats(0.0, 1.0),
       st.floats(15000.0, 40000.0))
def test_gradient_matches_central_differences(a, d, m, f, h):
    x = np.array([a, d, m, f, h])
    g = CL_LIKE.gradient(*x)
    steps = 1e-5 * np.maximum(np.abs(x), [1e-2, 1e-2, 1.0, 1e-2, 1e3])
    for k in range(5):
        xp, xm = x.copy(), x.copy()
        xp[k] += steps[k]
        xm[k] -= steps[k]
        fd = (CL_LIKE.evaluate(*xp) - CL_LIKE.evaluate(*xm)) / (2 * steps[k])
        assert abs(fd - g[k]) <= 1e-6 * (abs(g[k]) + 1e-3)


def test_gradient_shape_and_zero_polynomial():
    g = CL_LIKE.gradient(np.zeros((2, 3)), 0.0, 5.0, 0.1, 2e4)
    assert g.shape == (2, 3, 5)
    z = Polynomial.zero()
    assert z.n_terms == 0
    np.testing.assert_array_equal(z.evaluate(np.ones(4), 0, 5, 0, 0), np.zeros(4))
    assert z.gradient(np.ones(4), 0, 5, 0, 0).shape == (4, 5)


def test_terms_are_readable_and_scaled_is_consistent():
    t = CL_LIKE.terms[4]
    assert t.coefficient == 17.9879 and dict(t.powers) == {"alpha": 1, "mach": -1}
    assert t.monomial_text() == "alpha*mach^-1"
    assert CL_LIKE.terms[0].monomial_text() == "1"
    f = np.array([0.2, 0.3, 10.0, 1.0, 3.0e4])
    q = CL_LIKE.scaled(f)
    x = np.array([0.05, 0.02, 7.0, 0.5, 27000.0])
    assert q.evaluate(*(x / f)) == pytest.approx(CL_LIKE.evaluate(*x), rel=1e-14)


def test_monomial_matrix_matches_evaluate():
    rng = np.random.default_rng(1)
    X = rng.uniform([-0.1, -0.3, 4, 0, 2e4], [0.2, 0.3, 10, 1, 3e4], size=(50, 5))
    A = monomial_matrix(CL_LIKE.powers, X)
    np.testing.assert_allclose(A @ CL_LIKE.coefficients, CL_LIKE.evaluate(*X.T), rtol=1e-14)


def test_validation_refuses_bad_input():
    with pytest.raises(InputError, match="only mach may have negative"):
        Polynomial([1.0], [[-1, 0, 0, 0, 0]])
    with pytest.raises(InputError, match="duplicate"):
        Polynomial([1.0, 2.0], [[1, 0, 0, 0, 0], [1, 0, 0, 0, 0]])
    with pytest.raises(InputError, match="shape"):
        Polynomial([1.0], [[1, 0, 0]])
    with pytest.raises(InputError, match="integers"):
        Polynomial([1.0], [[0.5, 0, 0, 0, 0]])
    with pytest.raises(InputError, match="finite"):
        Polynomial([np.nan], [[1, 0, 0, 0, 0]])
    with pytest.raises(InputError, match="unknown variable 'beta'"):
        Polynomial.from_terms([(1.0, {"beta": 1})])
    with pytest.raises(InputError, match="mach"):
        CL_LIKE.evaluate(0.0, 0.0, [5.0, 0.0], 0.0, 0.0)


def test_frozen_arrays():
    with pytest.raises(ValueError):
        CL_LIKE.coefficients[0] = 1.0


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.1, 0.2), st.floats(-0.3, 0.3), st.floats(4.0, 10.0), st.floats(0.0, 1.0),
       st.floats(2e4, 3e4))
def test_one_point_evaluation_matches_the_hand_expression(a, d, m, f, h):
    """Invariant of the vectorized evaluation: a single 0-d point (the trim and simulation
    calls) agrees with the hand-written expansion of the same polynomial to rounding (1e-13
    relative to the sum of |terms|, a few ulp per term for 11 terms)."""
    got = CL_LIKE.evaluate(a, d, m, f, h)
    assert np.shape(got) == ()
    terms = np.abs(monomial_matrix(CL_LIKE.powers, np.array([[a, d, m, f, h]]))[0]
                   * CL_LIKE.coefficients)
    assert abs(float(got) - _hand_cl(a, d, m, f, h)) <= 1e-13 * float(np.sum(terms))


def test_unused_variable_and_constant_polynomial():
    """A variable no term uses does not enter (x^0 = 1, also for NaN); a constant polynomial
    broadcasts to the inputs' shape; the zero polynomial is 0."""
    p = Polynomial.from_terms([(2.0, {"alpha": 1}), (1.5, {})])
    np.testing.assert_allclose(p.evaluate(0.25, np.nan, 7.0, np.nan, np.nan), 2.0, rtol=1e-15)
    c = Polynomial.from_terms([(3.0, {})])
    got = c.evaluate(np.zeros(4), 0.0, 7.0, 0.0, 0.0)
    assert got.shape == (4,)
    np.testing.assert_allclose(got, 3.0, rtol=1e-15)
    np.testing.assert_allclose(Polynomial.zero().evaluate(np.ones(3), 0, 7, 0, 0), 0.0, atol=1e-15)
