"""The flight model of a FullModel (``FlightModel.from_full_model``) computes its panel
aerodynamics once per distinct (alpha, delta_e, mach, altitude): on a trim's start lattice
(alpha x delta_e x phi) the coefficients equal ``FullModel.evaluate``'s to rounding, the
structure this relies on (CL, CD, Cm independent of phi; C_T of delta_e) holds, and bad input
is still refused naming the field."""

from __future__ import annotations

import numpy as np
import pytest

from hypergap.dynamics import FlightModel
from hypergap.model.full import FullModel
from hypergap.validation import InputError

DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def models(vehicle):
    full = FullModel(vehicle)
    return full, FlightModel.from_full_model(full)


def _lattice():
    a, d, p = np.meshgrid(np.linspace(-2, 6, 3) * DEG, np.linspace(-10, 10, 3) * DEG,
                          np.linspace(0.0, 1.0, 3), indexing="ij")
    return a.ravel(), d.ravel(), np.full(a.size, 7.0), p.ravel(), np.full(a.size, 26_000.0)


def test_lattice_coefficients_equal_the_full_model(models):
    full, fm = models
    x = _lattice()
    want = full.evaluate(*x).coefficients
    got = fm.evaluate(*x)
    for k in ("CL", "CD", "Cm", "CT"):
        # the panel sums are chunked by the number of conditions (9 distinct instead of 27):
        # equal to rounding, a few ulp of the coefficients' size
        np.testing.assert_allclose(getattr(got, k), getattr(want, k), rtol=1e-12, atol=1e-15)
    # a broadcast shape comes back in that shape
    grid = [np.reshape(v, (3, 9)) for v in x]
    assert np.shape(fm.evaluate(*grid).CL) == (3, 9)


def test_aerodynamics_do_not_depend_on_phi_nor_thrust_on_the_elevon(models):
    full, _ = models
    a, m, h = 3 * DEG, 7.0, 26_000.0
    lo = full.evaluate(a, -5 * DEG, m, 0.2, h).coefficients
    hi_phi = full.evaluate(a, -5 * DEG, m, 0.9, h).coefficients
    hi_de = full.evaluate(a, 8 * DEG, m, 0.2, h).coefficients
    for k in ("CL", "CD", "Cm"):
        np.testing.assert_allclose(getattr(hi_phi, k), getattr(lo, k), rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(hi_de.CT, lo.CT, rtol=1e-14, atol=1e-16)
    assert not np.isclose(float(hi_phi.CT), float(lo.CT))  # phi does move the thrust


def test_bad_input_on_a_lattice_names_the_field(models):
    _, fm = models
    a, d, m, p, h = _lattice()
    with pytest.raises(InputError, match="phi"):
        fm.evaluate(a, d, m, np.where(p > 0.5, 11.0, p), h)
    with pytest.raises(InputError, match="alpha"):
        fm.evaluate(a + 1.0, d, m, p, h)
    with pytest.raises(InputError, match="phi"):
        fm.evaluate(a, d, m, np.where(p > 0.5, np.nan, p), h)
