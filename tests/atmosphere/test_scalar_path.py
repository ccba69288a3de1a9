"""The one-point path of ``standard_atmosphere`` (Python floats) gives what the array path
gives, at every altitude of the standard's range (hypothesis), and refuses the same inputs."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import MAX_ALTITUDE, standard_atmosphere
from hypergap.validation import InputError

FIELDS = ("altitude", "geopotential_altitude", "temperature", "pressure", "density",
          "speed_of_sound", "dynamic_viscosity")
#: Layer bases of US 1976 Table 4 (geopotential, converted to geometric below) and the start of
#: the molecular-weight correction at 80 km geometric: where a one-ulp layer mix-up would show.
EDGES = [0.0, 11019.1, 20063.1, 32161.9, 47350.1, 51412.5, 71802.0, 80000.0, MAX_ALTITUDE]


@settings(max_examples=300, deadline=None, database=None)
@given(z=st.one_of(st.floats(0.0, MAX_ALTITUDE), st.sampled_from(EDGES)))
def test_scalar_path_equals_the_array_path(z):
    one = standard_atmosphere(z)
    many = standard_atmosphere(np.array([z, z]))
    for f in FIELDS:
        a, b = getattr(one, f), getattr(many, f)[0]
        assert isinstance(a, float)
        # the same equations in float64: equal to a few ulp (libm vs numpy's exp/pow)
        assert a == pytest.approx(b, rel=4e-16 * 8, abs=0.0), f


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, -1.0, MAX_ALTITUDE + 1.0])
def test_scalar_path_refuses_what_the_array_path_refuses(bad):
    with pytest.raises(InputError, match="altitude"):
        standard_atmosphere(bad)
    with pytest.raises(InputError, match="altitude"):
        standard_atmosphere(np.array([bad]))
