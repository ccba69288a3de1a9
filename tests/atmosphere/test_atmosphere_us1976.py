"""U.S. Standard Atmosphere 1976 against the tables of the standard.

Reference: *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 / NASA-TM-X-74335, U.S.
Government Printing Office, Washington D.C., 1976, Part 4, Table I (geometric altitude,
metric units): temperature T [K], pressure P [Pa], density rho [kg/m^3], speed of sound Cs
[m/s], dynamic viscosity mu [N s/m^2].  The table prints 5 or 6 significant digits, so a
relative tolerance of 1e-4 covers its rounding (<= 5e-5) and nothing more.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import (
    EARTH_RADIUS,
    MAX_ALTITUDE,
    AtmosphereState,
    geometric_altitude,
    geopotential_altitude,
    standard_atmosphere,
)
from hypergap.validation import InputError

# (Z [m], T [K], P [Pa], rho [kg/m^3]) from Table I of the standard; at least one point in
# each of the seven layers (layer bases 0, 11, 20, 32, 47, 51, 71 km').
TABLE_I = [
    (0.0, 288.150, 1.01325e5, 1.2250),  # layer 1
    (5_000.0, 255.676, 5.4048e4, 7.3643e-1),  # layer 1
    (10_000.0, 223.252, 2.6500e4, 4.1351e-1),  # layer 1
    (15_000.0, 216.650, 1.2112e4, 1.9476e-1),  # layer 2 (isothermal)
    (20_000.0, 216.650, 5.5293e3, 8.8910e-2),  # layer 2
    (25_000.0, 221.552, 2.5492e3, 4.0084e-2),  # layer 3
    (30_000.0, 226.509, 1.1970e3, 1.8410e-2),  # layer 3
    (35_000.0, 236.513, 5.7459e2, 8.4634e-3),  # layer 4
    (40_000.0, 250.350, 2.8714e2, 3.9957e-3),  # layer 4
    (45_000.0, 264.164, 1.4910e2, 1.9663e-3),  # layer 4
    (50_000.0, 270.650, 7.9779e1, 1.0269e-3),  # layer 5 (isothermal)
    (55_000.0, 260.771, 4.2525e1, 5.6810e-4),  # layer 6
    (60_000.0, 247.021, 2.1958e1, 3.0968e-4),  # layer 6
    (65_000.0, 233.292, 1.0930e1, 1.6321e-4),  # layer 6
    (70_000.0, 219.585, 5.2209, 8.2829e-5),  # layer 6
    (75_000.0, 208.399, 2.3881, 3.9921e-5),  # layer 7
    (80_000.0, 198.639, 1.0525, 1.8458e-5),  # layer 7
]


@pytest.mark.parametrize(("z", "t", "p", "rho"), TABLE_I)
def test_table_i(z, t, p, rho):
    # Source: U.S. Standard Atmosphere 1976, Table I.
    s = standard_atmosphere(z)
    assert s.temperature == pytest.approx(t, rel=1e-4)
    assert s.pressure == pytest.approx(p, rel=1e-4)
    assert s.density == pytest.approx(rho, rel=1e-4)


def test_top_of_model_86km():
    # Source: U.S. Standard Atmosphere 1976, Table I at 86 km: T = 186.87 K (kinetic
    # temperature, with M/M0 = 0.999579 of Table 8; T_M would be 186.946 K, 4e-4 higher),
    # P = 3.7338e-1 Pa, rho = 6.958e-6 kg/m^3; and 85 km: P = 4.4568e-1 Pa, rho = 8.2196e-6.
    s = standard_atmosphere(86_000.0)
    assert s.temperature == pytest.approx(186.87, rel=1e-4)
    assert s.pressure == pytest.approx(0.37338, rel=1e-4)
    assert s.density == pytest.approx(6.958e-6, rel=1e-4)
    s85 = standard_atmosphere(85_000.0)
    assert s85.pressure == pytest.approx(0.44568, rel=1e-4)
    assert s85.density == pytest.approx(8.2196e-6, rel=1e-4)


def test_design_note_value_25km():
    # Table I of the standard at 25 km geometric.
    s = standard_atmosphere(25_000.0)
    assert s.temperature == pytest.approx(221.552, rel=1e-5)
    assert s.pressure == pytest.approx(2549.2, rel=1e-4)
    assert s.density == pytest.approx(0.040084, rel=1e-4)


@pytest.mark.parametrize(
    ("z", "a"),
    [
        (0.0, 340.294),  # sea level
        (20_000.0, 295.069),  # 20 km
        (85_000.0, 275.52),  # 85 km (Cs uses T_M, Eq. 50)
    ],
)
def test_speed_of_sound(z, a):
    # Source: U.S. Standard Atmosphere 1976, Part 4 tables, speed of sound Cs (Eq. 50).
    assert standard_atmosphere(z).speed_of_sound == pytest.approx(a, rel=1e-4)


@pytest.mark.parametrize(("z", "mu"), [(0.0, 1.7894e-5), (20_000.0, 1.4216e-5)])
def test_dynamic_viscosity(z, mu):
    # Source: U.S. Standard Atmosphere 1976, Part 4 tables, dynamic viscosity (Eq. 51).
    assert standard_atmosphere(z).dynamic_viscosity == pytest.approx(mu, rel=1e-4)


def test_layer_base_pressures():
    # Source: U.S. Standard Atmosphere 1976, Table 4: P_b at the layer bases H_b [m'].
    bases = [
        (11_000.0, 22_632.06),
        (20_000.0, 5_474.889),
        (32_000.0, 868.0187),
        (47_000.0, 110.9063),
        (51_000.0, 66.93887),
        (71_000.0, 3.956420),
        (84_852.0, 0.3733836),
    ]
    for hp, pb in bases:
        s = standard_atmosphere(geometric_altitude(hp))
        assert s.pressure == pytest.approx(pb, rel=2e-6), hp
        assert s.geopotential_altitude == pytest.approx(hp, abs=1e-6)


def test_geopotential_conversion():
    # Eq. 18 of the standard with r0 = 6,356,766 m: at Z = 86 km, H = 84.852 km' (Table 4).
    assert geopotential_altitude(86_000.0) == pytest.approx(84_852.05, abs=0.05)
    assert geometric_altitude(0.0) == 0.0
    z = np.linspace(0.0, MAX_ALTITUDE, 101)
    np.testing.assert_allclose(geometric_altitude(geopotential_altitude(z)), z, rtol=0, atol=1e-8)
    assert EARTH_RADIUS == 6_356_766.0


def test_scalar_and_array_outputs():
    s = standard_atmosphere(1000.0)
    assert isinstance(s, AtmosphereState)
    assert isinstance(s.pressure, float)
    z = np.array([[0.0, 1000.0], [2000.0, 3000.0]])
    a = standard_atmosphere(z)
    assert a.pressure.shape == (2, 2)
    assert a.pressure[0, 1] == s.pressure
    with pytest.raises(AttributeError):
        s.pressure = 1.0  # frozen


@pytest.mark.parametrize("bad", [-1.0, 86_000.5, float("nan"), 1e6])
def test_out_of_range_rejected(bad):
    with pytest.raises(InputError, match="altitude"):
        standard_atmosphere(bad)


def test_out_of_range_message_names_value_and_range():
    with pytest.raises(ValueError, match=r"90000 m is outside the allowed range \[0, 86000\]"):
        standard_atmosphere(90_000.0)
    with pytest.raises(InputError, match="1 of 3 entries.*first is -5"):
        standard_atmosphere([0.0, -5.0, 10.0])


def test_continuity_at_layer_boundaries():
    # The defining profile is continuous in T_M and P at every layer base.
    for hp in [11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0]:
        z = geometric_altitude(hp)
        lo = standard_atmosphere(z * (1 - 1e-12))
        hi = standard_atmosphere(z * (1 + 1e-12))
        assert lo.pressure == pytest.approx(hi.pressure, rel=1e-9)
        assert lo.temperature == pytest.approx(hi.temperature, rel=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    st.floats(0.0, MAX_ALTITUDE, allow_nan=False),
    st.floats(0.0, MAX_ALTITUDE, allow_nan=False),
)
def test_monotone_pressure_and_density(z1, z2):
    lo, hi = sorted((z1, z2))
    a, b = standard_atmosphere(lo), standard_atmosphere(hi)
    assert b.pressure <= a.pressure
    assert b.density <= a.density * (1 + 1e-15)
    # ideal-gas law with the molecular-scale temperature (Eq. 42), R*/M0 = 287.0531 J/(kg K)
    t_m = a.speed_of_sound**2 / (1.4 * 8314.32 / 28.9644)
    assert a.pressure == pytest.approx(a.density * 8314.32 / 28.9644 * t_m, rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.floats(-5e3, 1e6, allow_nan=False))  # the standard's domain, -5 km to 1000 km
def test_altitude_round_trip(z):
    assert geometric_altitude(geopotential_altitude(z)) == pytest.approx(z, rel=1e-12, abs=1e-7)
