"""U.S. Standard Atmosphere 1976 against an independent implementation and the 80-86 km tables.

References
----------
- ``ambiance`` (PyPI, A. Dettmann, "A full implementation of the ICAO standard atmosphere
  1993"), an implementation nobody on this team wrote.  ICAO Doc 7488/3 coincides with the
  U.S. Standard Atmosphere 1976 up to 80 km geopotential (81.02 km geometric, ambiance's upper
  limit); ambiance uses the molecular-scale temperature throughout, so above 80 km geometric
  it differs from the 1976 kinetic temperature by 1 - M/M0 <= 1.1e-5 (Table 8).
- *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 / NASA-TM-X-74335, Part 4, Table I
  (geometric altitude, metric units), 80 to 86 km in 0.5 km steps, as tabulated in the
  Public Domain Aeronautical Software "big table" of the standard: molecular-scale
  temperature T_M [K], pressure P [Pa], density rho [kg/m^3]; and Table 8, the mean
  molecular-weight ratio M/M0 between 80 and 86 km.
"""

import numpy as np
import pytest
from ambiance import Atmosphere
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere

#: ambiance's upper limit [m] (80 km geopotential).
AMBIANCE_TOP = 81_020.0

#: Table I rounding is 5 significant digits (<= 5e-5 relative); both models are double
#: precision, so 1e-4 is the judged tolerance and nothing is loosened past it.
REL = 1e-4

#: (Z [m], T_M [K], P [Pa], rho [kg/m^3]) from Table I, 80 ... 86 km.
TABLE_I_80_86 = [
    (80_000.0, 198.639, 1.0524, 1.8458e-5),
    (80_500.0, 197.663, 9.6761e-1, 1.7054e-5),
    (81_000.0, 196.688, 8.8923e-1, 1.5750e-5),
    (81_500.0, 195.713, 8.1687e-1, 1.4540e-5),
    (82_000.0, 194.739, 7.5009e-1, 1.3418e-5),
    (82_500.0, 193.764, 6.8848e-1, 1.2378e-5),
    (83_000.0, 192.790, 6.3167e-1, 1.1414e-5),
    (83_500.0, 191.815, 5.7930e-1, 1.0521e-5),
    (84_000.0, 190.841, 5.3105e-1, 9.6940e-6),
    (84_500.0, 189.867, 4.8660e-1, 8.9282e-6),
    (85_000.0, 188.893, 4.4568e-1, 8.2196e-6),
    (85_500.0, 187.920, 4.0802e-1, 7.5641e-6),
    (86_000.0, 186.946, 3.7338e-1, 6.9580e-6),
]

#: Table 8 of the standard: M/M0 at the same altitudes.
TABLE_8_MW = [
    1.000000,
    0.999996,
    0.999989,
    0.999971,
    0.999941,
    0.999909,
    0.999870,
    0.999829,
    0.999786,
    0.999741,
    0.999694,
    0.999641,
    0.999579,
]

R_STAR, M0, GAMMA = 8314.32, 28.9644, 1.40  # Table 2 of the standard


def _check_against_ambiance(z: np.ndarray) -> None:
    ours = standard_atmosphere(z)
    ref = Atmosphere(z)
    pairs = {
        "temperature": (ours.temperature, ref.temperature),
        "pressure": (ours.pressure, ref.pressure),
        "density": (ours.density, ref.density),
        "speed_of_sound": (ours.speed_of_sound, ref.speed_of_sound),
        "dynamic_viscosity": (ours.dynamic_viscosity, ref.dynamic_viscosity),
        "kinematic_viscosity": (ours.kinematic_viscosity, ref.kinematic_viscosity),
        "geopotential_altitude": (ours.geopotential_altitude, ref.H),
    }
    for name, (a, b) in pairs.items():
        a = np.atleast_1d(a)
        b = np.atleast_1d(b)
        # Geopotential altitude is 0 at sea level: compare it absolutely there (1 cm).
        err = np.abs(a - b) / np.maximum(np.abs(b), 100.0 if name == "geopotential_altitude" else 0)
        assert np.all(err <= REL), f"{name}: max rel. error {err.max():.2e} at {z[err.argmax()]} m"


def test_every_quantity_matches_ambiance_0_to_81km():
    # Source: ambiance (independent implementation of the ICAO/US 1976 lower atmosphere).
    z = np.linspace(0.0, AMBIANCE_TOP, 2_027)
    _check_against_ambiance(z)


@settings(max_examples=60, deadline=None)
@given(st.floats(min_value=0.0, max_value=AMBIANCE_TOP, allow_nan=False))
def test_matches_ambiance_at_any_altitude(z):
    # Source: ambiance, as above; any altitude of its range.
    _check_against_ambiance(np.array([z]))


@pytest.mark.parametrize(("row", "mw"), list(zip(TABLE_I_80_86, TABLE_8_MW, strict=True)))
def test_table_i_80_to_86km(row, mw):
    # Source: U.S. Standard Atmosphere 1976, Table I (80-86 km) and Table 8 (M/M0).
    z, t_m, p, rho = row
    s = standard_atmosphere(z)
    assert s.pressure == pytest.approx(p, rel=REL)
    assert s.density == pytest.approx(rho, rel=REL)
    # Kinetic temperature T = T_M M/M0 (Eq. 21); at 86 km Table I prints T = 186.87 K.
    assert s.temperature == pytest.approx(t_m * mw, rel=REL / 10)
    # Speed of sound uses T_M (Eq. 50), viscosity the kinetic T (Eq. 51).
    assert s.speed_of_sound == pytest.approx(np.sqrt(GAMMA * R_STAR * t_m / M0), rel=REL)
    t = t_m * mw
    assert s.dynamic_viscosity == pytest.approx(1.458e-6 * t**1.5 / (t + 110.4), rel=REL)


def test_kinetic_temperature_below_molecular_scale_above_80km():
    # Source: Table 8 of the standard: M/M0 < 1 above 80 km, so T < T_M; at 86 km the
    # difference is 1 - 0.999579 = 4.2e-4 (Table I: T = 186.87 K, T_M = 186.946 K).
    s = standard_atmosphere(86_000.0)
    t_m = s.speed_of_sound**2 * M0 / (GAMMA * R_STAR)
    assert s.temperature / t_m == pytest.approx(0.999579, abs=2e-6)
    assert s.temperature == pytest.approx(186.87, rel=REL)
