"""PolynomialSet: k polynomials on the union of their monomials give each polynomial's own
value (hypothesis over random polynomials and points), and refuse what Polynomial refuses."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate.polynomial import Polynomial
from hypergap.surrogate.polynomial_set import PolynomialSet
from hypergap.validation import InputError


def _random_polynomial(rng, n_terms):
    powers = set()
    while len(powers) < n_terms:
        powers.add((int(rng.integers(0, 3)), int(rng.integers(0, 3)), int(rng.integers(-2, 3)),
                    int(rng.integers(0, 3)), int(rng.integers(0, 2))))
    return Polynomial(rng.normal(size=n_terms), np.array(sorted(powers)).reshape(-1, 5))


@settings(max_examples=60, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1), k=st.integers(1, 8), n=st.integers(0, 5))
def test_each_column_is_its_polynomial(seed, k, n):
    rng = np.random.default_rng(seed)
    polys = [_random_polynomial(rng, int(rng.integers(0, 7))) for _ in range(k)]
    pset = PolynomialSet.of(polys)
    shape = () if n == 0 else (n,)
    x = (rng.uniform(-0.2, 0.2, shape), rng.uniform(-0.3, 0.3, shape),
         rng.uniform(2.0, 12.0, shape), rng.uniform(0.0, 1.0, shape),
         rng.uniform(0.0, 4.0e4, shape))
    got = pset.evaluate(*x)
    assert got.shape == shape + (k,)
    for i, p in enumerate(polys):
        want = p.evaluate(*x)
        # the same sum of the same products, in another order: equal to rounding
        scale = np.sum(np.abs(p.coefficients)) * 4.0e4 ** 2 * 12.0 ** 2 + 1.0
        np.testing.assert_allclose(got[..., i], want, rtol=1e-12, atol=1e-13 * scale)
    grad = pset.gradient(*x)
    assert grad.shape == shape + (k, 5)
    for i, p in enumerate(polys):
        want = p.gradient(*x)  # Polynomial's own analytic gradient, term by term
        scale = np.sum(np.abs(p.coefficients)) * 4.0e4 ** 2 * 12.0 ** 3 + 1.0
        np.testing.assert_allclose(grad[..., i, :], want, rtol=1e-12, atol=1e-13 * scale)


def test_the_union_of_monomials_is_stored_once():
    a = Polynomial([1.0, 2.0], [[1, 0, 0, 0, 0], [0, 0, -1, 0, 0]])
    b = Polynomial([3.0], [[1, 0, 0, 0, 0]])
    pset = PolynomialSet.of([a, b, Polynomial.zero()])
    assert pset.powers.shape == (2, 5) and pset.size == 3
    np.testing.assert_allclose(pset.evaluate(0.1, 0.0, 2.0, 0.0, 0.0), [0.1 + 1.0, 0.3, 0.0])
    with pytest.raises(InputError, match="mach"):
        pset.evaluate(0.1, 0.0, 0.0, 0.0, 0.0)
