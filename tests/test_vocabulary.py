"""The shared vocabulary (hypergap.vocabulary): named indices, operating points, q and Mach."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import GAS_CONSTANT_AIR, MAX_ALTITUDE, standard_atmosphere
from hypergap.dynamics import INPUT_NAMES, STATE_NAMES, StateSet
from hypergap.validation import InputError
from hypergap.vocabulary import (
    CONTROL_STATE_NAMES,
    ControlState,
    Input,
    OperatingPoint,
    State,
    dynamic_pressure,
    mach_number,
)


def test_indices_name_the_vectors_in_order():
    # Liu et al. (2023, Eq. 12): x = [h, V, alpha, theta, q], u = [delta_e, phi]; section 4.2: the
    # control-design set [V, gamma, h, alpha, q].
    assert [s.name for s in State] == ["H", "V", "ALPHA", "THETA", "Q"]
    assert [s.name.lower() for s in State] == [n.lower() for n in STATE_NAMES]
    assert [i.name.lower() for i in Input] == list(INPUT_NAMES)
    assert [c.name.lower() for c in ControlState] == [n.lower() for n in CONTROL_STATE_NAMES]
    assert StateSet.FLIGHT.names == STATE_NAMES and StateSet.CONTROL.names == CONTROL_STATE_NAMES


def test_us1976_25km_speed_of_sound_and_dynamic_pressure():
    # U.S. Standard Atmosphere 1976, Table I at Z = 25 km: T = 221.552 K, P = 2549.2 Pa,
    # rho = 4.0084e-2 kg/m^3, Cs = 298.39 m/s.  The table prints 5 significant digits, so
    # 1e-4 relative covers its rounding.
    op = OperatingPoint.from_mach(6.5, 25_000.0)
    assert float(op.velocity) == pytest.approx(6.5 * 298.39, rel=1e-4)
    assert float(op.mach) == pytest.approx(6.5, rel=1e-12)  # V / a undoes M a (round-off)
    assert float(op.dynamic_pressure) == pytest.approx(0.5 * 4.0084e-2 * (6.5 * 298.39) ** 2,
                                                       rel=3e-4)  # rho and Cs each to 1e-4


@settings(max_examples=60, deadline=None)
@given(h=st.floats(0.0, MAX_ALTITUDE), mach=st.floats(0.1, 25.0))
def test_dynamic_pressure_is_gamma_half_p_mach_squared(h, mach):
    # Exact identity for a perfect gas (Anderson, Modern Compressible Flow, 3rd ed., Eq. 3.10
    # with a^2 = gamma R T and p = rho R T): q = rho V^2 / 2 = (gamma / 2) p M^2.  Round-off
    # of a few operations only: 1e-12 relative.
    atm = standard_atmosphere(h)
    op = OperatingPoint.from_mach(mach, h)
    assert float(op.dynamic_pressure) == pytest.approx(0.7 * float(atm.pressure) * mach**2,
                                                       rel=1e-12)
    # a = sqrt(gamma R T) with the US 1976 R = R*/M0 = 287.053 J/(kg K) (below 80 km, where the
    # molecular weight is M0, T is the kinetic temperature)
    if h < 80_000.0:
        a = np.sqrt(1.4 * GAS_CONSTANT_AIR * float(atm.temperature))
        assert float(op.velocity) == pytest.approx(mach * a, rel=1e-12)


def test_arrays_broadcast():
    alpha = np.array([-0.1, 0.0, 0.2])
    op = OperatingPoint(altitude=np.array([20e3, 25e3, 30e3]), velocity=2000.0, alpha=alpha)
    assert np.shape(op.dynamic_pressure) == (3,) and np.shape(op.mach) == (3,)
    # density falls with altitude (US 1976), so q does at fixed V
    assert np.all(np.diff(op.dynamic_pressure) < 0.0)
    # q and M of the free functions agree with the definitions
    assert dynamic_pressure(0.04, 2000.0) == pytest.approx(0.5 * 0.04 * 2000.0**2, rel=1e-15)
    assert mach_number(2000.0, 300.0) == pytest.approx(2000.0 / 300.0, rel=1e-15)


@pytest.mark.parametrize("kw, field", [
    ({"altitude": 25e3, "velocity": float("nan")}, "velocity"),
    ({"altitude": 25e3, "velocity": -1.0}, "velocity"),
    ({"altitude": 25e3, "velocity": float("inf")}, "velocity"),
    ({"altitude": 1e6, "velocity": 2000.0}, "altitude"),
    ({"altitude": 25e3, "velocity": 2000.0, "alpha": 2.0}, "alpha"),
])
def test_bad_operating_point_names_the_field(kw, field):
    with pytest.raises(InputError, match=field):
        OperatingPoint(**kw)


def test_state_and_input_vectors_put_each_component_at_its_named_index():
    # the order x = [h, V, alpha, theta, q], u = [delta_e, phi] (docs/architecture.md)
    from hypergap.vocabulary import Input, State, input_vector, state_vector

    x = state_vector(altitude=[25e3, 26e3], velocity=2000.0, alpha=0.03, theta=0.05,
                     pitch_rate=1e-3)
    assert x.shape == (2, 5)
    assert np.array_equal(x[:, State.H], [25e3, 26e3]) and np.all(x[:, State.V] == 2000.0)
    assert np.all(x[:, State.ALPHA] == 0.03) and np.all(x[:, State.THETA] == 0.05)
    assert np.all(x[:, State.Q] == 1e-3)
    u = input_vector(delta_e=0.1, phi=[0.4, 0.5, 0.6])
    assert u.shape == (3, 2) and np.all(u[:, Input.DELTA_E] == 0.1)
    assert np.array_equal(u[:, Input.PHI], [0.4, 0.5, 0.6])
