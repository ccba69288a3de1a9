"""altitude_for_dynamic_pressure against the paper's Table 3 and US Standard Atmosphere 1976."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hypergap.guidance import altitude_for_density, altitude_for_dynamic_pressure
from hypergap.validation import InputError
from hypergap.vocabulary import OperatingPoint


@pytest.mark.parametrize(
    ("q", "mach", "h_ref"),
    [(95e3, 6.5, 23_408.0), (95e3, 7.8, 25_769.0), (85e3, 7.8, 26_495.0)],
)
def test_table3_geopotential_altitudes(q, mach, h_ref):
    # Source: Liu et al. 2023 (Appl. Sci. 13, 5189), Table 3: phase start altitudes, which
    # are geopotential on US1976 (measured: 23,408.03 / 25,769.42 / 26,494.73 m'). The issue
    # asks for 5 m; the table prints whole metres, so its rounding (0.5 m) is the real bound.
    assert abs(altitude_for_dynamic_pressure(q, mach, geopotential=True) - h_ref) <= 0.5


def test_us1976_table_pressure_at_25km():
    # Source: U.S. Standard Atmosphere 1976, Table I: p(25 km geometric) = 2549.2 Pa
    # (rounded to 0.1 Pa, i.e. +-0.13 m at rho g = 0.39 Pa/m).
    q = 0.5 * 1.4 * 2549.2 * 7.0**2
    assert abs(altitude_for_dynamic_pressure(q, 7.0) - 25_000.0) < 0.2


def test_geometric_is_default_and_vectorized():
    q = np.array([95e3, 95e3, 85e3])
    m = np.array([6.5, 7.8, 7.8])
    h = altitude_for_dynamic_pressure(q, m)
    hp = altitude_for_dynamic_pressure(q, m, geopotential=True)
    r0 = 6_356_766.0  # US1976 Eq. 18
    np.testing.assert_allclose(hp, r0 * h / (r0 + h), rtol=1e-12)
    assert h.shape == (3,) and np.all(h > hp)
    assert isinstance(altitude_for_dynamic_pressure(95e3, 6.5), float)


@settings(max_examples=40, deadline=None)
@given(st.floats(2e3, 2e5), st.floats(1.5, 15.0))
def test_round_trip(q, mach):
    # q between the dynamic pressures at 86 km and at sea level is always solvable; outside
    # it the call must be refused (tested below), so the property is conditioned on that range
    lo, hi = OperatingPoint.from_mach(mach, np.array([86_000.0, 0.0])).dynamic_pressure
    assume(lo < q < hi)
    h = altitude_for_dynamic_pressure(q, mach)
    assert abs(OperatingPoint.from_mach(mach, h).dynamic_pressure / q - 1.0) < 1e-10


def test_mach_form_equals_half_rho_v_squared():
    # (gamma/2) p M^2 = rho V^2 / 2 because a^2 = gamma p / rho in US 1976 (Eqs. 42 and 50):
    # the altitude solver's p* = 2 q / (gamma M^2) inverts the one q of hypergap.vocabulary
    from hypergap.atmosphere import GAMMA_AIR, standard_atmosphere

    h = np.array([0.0, 25e3, 60e3])
    op = OperatingPoint.from_mach(7.0, h)
    np.testing.assert_allclose(op.dynamic_pressure,
                               0.5 * GAMMA_AIR * standard_atmosphere(h).pressure * 49.0,
                               rtol=1e-13)


def test_density_inverse_round_trip():
    from hypergap.atmosphere import standard_atmosphere

    h = np.array([1_000.0, 23_494.5, 25_874.3, 60_000.0])
    np.testing.assert_allclose(altitude_for_density(standard_atmosphere(h).density), h,
                               atol=1e-5)


@pytest.mark.parametrize(("q", "mach"), [(0.0, 7.0), (-1.0, 7.0), (9e3, 0.0), (1e8, 1.0),
                                         (1e-3, 2.0)])
def test_refuses_bad_input(q, mach):
    with pytest.raises(InputError):
        altitude_for_dynamic_pressure(q, mach)
