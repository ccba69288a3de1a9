"""Stagnation-point heating (Sutton & Graves, NASA TR R-376, 1971) along a planned ascent."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere
from hypergap.guidance import stagnation_heating, sutton_graves_heat_flux
from hypergap.validation import InputError


def test_sutton_graves_hand_computation_with_us1976_state():
    # q = k sqrt(rho / R_n) V^3 with k = 1.7415e-4 kg^0.5/m (Sutton & Graves 1971) and the
    # US 1976 table density at 25 km geometric, rho = 0.040084 kg/m^3 (NOAA-S/T 76-1562,
    # Table I); V = 2000 m/s, R_n = 0.1 m:
    # sqrt(0.40084) = 0.6331193, q = 1.7415e-4 * 0.6331193 * 8e9 = 8.820618e5 W/m^2
    q = sutton_graves_heat_flux(0.040084, 2000.0, 0.1)
    assert q == pytest.approx(8.820618e5, rel=1e-6)  # 7 digits of the hand computation
    rho = standard_atmosphere(25000.0).density
    assert sutton_graves_heat_flux(rho, 2000.0, 0.1) == pytest.approx(8.820618e5, rel=1e-4)


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-5, 1.2), st.floats(100.0, 8000.0), st.floats(1e-3, 2.0))
def test_sutton_graves_scaling_laws(rho, v, rn):
    # invariants of the correlation: q ~ V^3, q ~ rho^(1/2), q ~ R_n^(-1/2)
    q = sutton_graves_heat_flux(rho, v, rn)
    assert sutton_graves_heat_flux(rho, 2 * v, rn) == pytest.approx(8 * q, rel=1e-12)
    assert sutton_graves_heat_flux(4 * rho, v, rn) == pytest.approx(2 * q, rel=1e-12)
    assert sutton_graves_heat_flux(rho, v, 4 * rn) == pytest.approx(q / 2, rel=1e-12)


def test_bad_inputs_refused_by_name():
    for kwargs, name in (({"nose_radius": 0.0}, "nose_radius"),
                         ({"nose_radius": float("nan")}, "nose_radius"),
                         ({"nose_radius": float("inf")}, "nose_radius"),
                         ({"density": -1.0}, "density"),
                         ({"velocity": float("inf")}, "velocity")):
        args = {"density": 0.04, "velocity": 2000.0, "nose_radius": 0.1, **kwargs}
        with pytest.raises(InputError, match=f"^{name} = .* outside the allowed range") as e:
            sutton_graves_heat_flux(**args)
        assert e.value.field == name


def test_heating_along_the_ascent_peak_and_limit(toy_plan):
    h = stagnation_heating(toy_plan, 0.08)
    rho = standard_atmosphere(toy_plan.altitude).density
    expect = 1.7415e-4 * np.sqrt(rho / 0.08) * toy_plan.velocity**3
    np.testing.assert_allclose(h.heat_flux, expect, rtol=1e-13)
    i = int(np.argmax(expect))
    assert h.peak_heat_flux == pytest.approx(expect[i], rel=1e-13)
    assert h.time_of_peak == toy_plan.t[i]
    assert h.limit is None and h.met
    # the time integral lies between min and max flux times the duration
    dur = toy_plan.t[-1] - toy_plan.t[0]
    assert expect.min() * dur <= h.heat_load <= expect.max() * dur
    above = stagnation_heating(toy_plan, 0.08, limit=1.01 * h.peak_heat_flux)
    below = stagnation_heating(toy_plan, 0.08, limit=0.99 * h.peak_heat_flux)
    assert above.met and not below.met
    assert stagnation_heating(toy_plan, 0.08, limit=0.0).limit is None  # 0 = no limit
    # a blunter nose lowers the peak as R_n^(-1/2)
    assert stagnation_heating(toy_plan, 0.32).peak_heat_flux == pytest.approx(
        h.peak_heat_flux / 2, rel=1e-12)
