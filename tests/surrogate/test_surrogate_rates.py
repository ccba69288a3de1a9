"""Rate derivatives CL_q, Cm_q (dC/dq_hat) carried from the database into the model file.

The stand-in plays the full model of the viscous/rate panel method: its result has the fields
``CL_q`` and ``Cm_q`` (the ``FullModelResult`` interface).  Reference: rate derivatives in the
span of the candidate basis are reproduced exactly by least squares (Golub & Van Loan, 4th ed.,
sec. 5.3), so the held-out VAF is 100 % to rounding.
"""

from dataclasses import dataclass

import numpy as np
import pytest

from hypergap.dynamics import FlightModel
from hypergap.dynamics.eom import eom_jacobian
from hypergap.model import RateDerivatives
from hypergap.surrogate.build import build_surrogate
from hypergap.surrogate.database import build_database
from hypergap.surrogate.modelfile import dumps_model_file, loads_model_file
from hypergap.vocabulary import AeroCoefficients

from .test_surrogate_build import BOUNDS, SMALL, VEHICLE, poly_model


@dataclass(frozen=True)
class StandInResult:
    """The fields of a full-model result that the database reads."""

    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CT: np.ndarray
    CL_q: np.ndarray
    Cm_q: np.ndarray


def cl_q(a, m):
    return 2.1 + 3.0 * a + 6.0 / m                                    # in the CL candidates


def cm_q(a, m):
    return -0.25 + 0.3 * a - 6.8 * a * a - 1.5 / m                   # in the Cm candidates


def stand_in(X):
    c = poly_model(X)
    a, _, m, _, _ = np.asarray(X).T
    return StandInResult(c.CL, c.CD, c.Cm, c.CT, cl_q(a, m), cm_q(a, m))


def test_database_keeps_and_caches_the_rates(tmp_path):
    X = np.array([[0.02, 0.0, 6.0, 0.5, 25000.0], [0.05, 0.1, 8.0, 0.8, 27000.0]])
    db = build_database(stand_in, X, cache_dir=tmp_path, cache_key="k")
    np.testing.assert_allclose(db.rate("Cm_q"), cm_q(X[:, 0], X[:, 2]), rtol=1e-15)
    again = build_database(stand_in, X, cache_dir=tmp_path, cache_key="k")
    assert again.from_cache
    np.testing.assert_array_equal(again.rates, db.rates)
    plain = build_database(poly_model, X)   # a result without CL_q, Cm_q: no rates
    assert plain.rates is None


def test_surrogate_fits_the_rates_into_the_model_file():
    r = build_surrogate(stand_in, BOUNDS, SMALL)
    assert set(r.rate_fits) == {"CL_q", "Cm_q"}
    for fit in r.rate_fits.values():
        assert fit.metrics.vaf == pytest.approx(100.0, abs=1e-6)
    mf = loads_model_file(dumps_model_file(r.model_file(VEHICLE)))
    assert mf.has_rate_terms
    a, m = np.array([0.01, 0.08]), np.array([6.0, 9.5])
    rd = mf.rate_derivatives(a, 0.0, m, 0.5, 25000.0)
    np.testing.assert_allclose(rd[0], cl_q(a, m), rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(rd[2], cm_q(a, m), rtol=1e-8, atol=1e-10)
    np.testing.assert_array_equal(rd[[1, 3]], 0.0)
    # the flight model sees the damping: dq'/dq = qbar S c Cm_q (c / 2V) / I_y
    fm = FlightModel.from_model_file(mf)
    assert fm.rate_dependent
    h, v, a0 = 25000.0, 2000.0, 0.03
    _, jac = eom_jacobian(fm, [h, v, a0, a0, 0.0], [0.0, 0.5])
    rho, snd = fm.atmosphere(h)
    cmq = float(mf.rate_derivatives(a0, 0.0, v / snd, 0.5, h)[2])
    expect = 0.5 * rho * v * v * VEHICLE.reference_area * VEHICLE.reference_length * cmq \
        * VEHICLE.reference_length / (2 * v) / VEHICLE.pitch_inertia
    assert jac[4, 4] == pytest.approx(float(expect), rel=1e-12)
    # without rates in the database the model file has none (the format-1 content)
    plain = build_surrogate(poly_model, BOUNDS, SMALL)
    assert not plain.rate_fits and not plain.model_file(VEHICLE).has_rate_terms


def test_full_model_adapter_uses_the_rate_derivatives():
    # FlightModel.from_full_model uses FullModel.rate_derivatives(alpha, delta_e, mach) when the
    # model has it (the DampedFullModel protocol); a model without it is rate-independent
    class Plain:
        domain = None
        vehicle_constants = VEHICLE

        def evaluate(self, a, d, m, p, h):
            X = np.stack(np.broadcast_arrays(*(np.asarray(v, float) for v in (a, d, m, p, h))),
                         axis=-1).reshape(-1, 5)
            r = stand_in(X)
            shape = np.broadcast(a, d, m, p, h).shape

            @dataclass(frozen=True)
            class Res:
                coefficients: AeroCoefficients

            return Res(AeroCoefficients(*(np.reshape(getattr(r, k), shape)
                                          for k in ("CL", "CD", "Cm", "CT"))))

    class Full(Plain):
        calls = 0

        def rate_derivatives(self, a, d, m):
            Full.calls += 1
            return RateDerivatives(CL_q=cl_q(np.asarray(a), np.asarray(m)),
                                   Cm_q=cm_q(np.asarray(a), np.asarray(m)),
                                   valid=np.ones(np.shape(a), dtype=bool))

    assert not FlightModel.from_full_model(Plain()).rate_dependent
    fm = FlightModel.from_full_model(Full())
    assert fm.rate_dependent
    c0 = fm.evaluate(0.03, 0.0, 7.0, 0.5, 26000.0)
    c1 = fm.evaluate(0.03, 0.0, 7.0, 0.5, 26000.0, q_hat=0.01)
    assert float(c1.Cm - c0.Cm) == pytest.approx(0.01 * cm_q(0.03, 7.0), rel=1e-12)
    assert float(c1.CL - c0.CL) == pytest.approx(0.01 * cl_q(0.03, 7.0), rel=1e-12)
    np.testing.assert_allclose(fm.rate_derivatives(0.03, 0.0, 7.0, 0.5, 26000.0),
                               [cl_q(0.03, 7.0), 0.0, cm_q(0.03, 7.0), 0.0], rtol=1e-14)
    assert Full.calls == 1   # the condition's rates are cached
