"""Trim with path rates: accelerated, climbing and curving flight (the ascent's trim).

Reference for the balances: the wind-axis force equations of the longitudinal point-mass
model (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., section 2.6;
Etkin & Reid, *Dynamics of Flight*, 3rd ed., section 4.9), thrust along the body x axis::

    m V'       = T cos(alpha) - D - m g sin(gamma)
    m V gamma' = L + T sin(alpha) - m g cos(gamma)
    M_y        = I_y q' = 0

They are evaluated here from the forces (``hypergap.dynamics.forces``), independently of the
rate equations that the solver uses. Tolerances: the trim stops at a scaled residual (force /
weight) of 1e-9, so each balance holds to ~1e-9 m g.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import (
    TrimStatus,
    derivatives,
    forces,
    solve_trim,
    trim,
    trim_points,
    trim_sequence,
)
from hypergap.validation import InputError

H = 26000.0
V = 7.0 * float(standard_atmosphere(H).speed_of_sound)


def _balances(model, sol):
    """(along-path, normal, moment) imbalances / (m g) [-] of the wind-axis equations."""
    x = np.stack([sol.altitude, sol.velocity, sol.alpha, sol.gamma + sol.alpha,
                  sol.gamma_rate], axis=-1)
    f = forces(model, x, sol.z[:, 1:])
    m, g = model.vehicle.mass, model.g
    along = f.thrust * np.cos(sol.alpha) - f.drag - m * g * np.sin(sol.gamma) \
        - m * sol.acceleration
    normal = f.lift + f.thrust * np.sin(sol.alpha) - m * g * np.cos(sol.gamma) \
        - m * sol.velocity * sol.gamma_rate
    return (along / (m * g), normal / (m * g),
            f.pitching_moment / (m * g * model.vehicle.reference_length))


@pytest.mark.parametrize("acc, gdot, gam", [
    (1.5, 0.0, 0.0),           # level acceleration
    (0.0, 0.0, np.deg2rad(3.0)),  # steady climb
    (0.5, 0.002, np.deg2rad(1.0)),  # accelerating pull-up
    (-0.5, -0.003, np.deg2rad(2.0)),  # decelerating push-over
])
def test_path_trim_balances_the_wind_axis_forces(rich_model, acc, gdot, gam):
    sol = solve_trim(rich_model, V, H, gam, acceleration=acc, gamma_rate=gdot)
    assert sol.status[0] is TrimStatus.OK, sol.message[0]
    for imbalance in _balances(rich_model, sol):
        assert abs(imbalance[0]) < 1e-8
    # the excess specific force is the along-path demand a_c + g sin(gamma)
    assert sol.excess_acceleration[0] == pytest.approx(acc + rich_model.g * np.sin(gam),
                                                       abs=1e-8 * rich_model.g)


def test_pitch_rate_equals_the_path_rate(rich_model):
    # q = gamma'_c and alpha' = 0: the flight-path angle turns at the commanded rate
    gdot = 0.002
    tp = trim(rich_model, V, H, np.deg2rad(1.0), acceleration=0.3, gamma_rate=gdot)
    assert tp.ok, tp.message
    assert tp.state[4] == gdot
    f = derivatives(rich_model, tp.state, tp.input)
    theta_dot, alpha_dot = f[3], f[2]
    assert theta_dot - alpha_dot == pytest.approx(gdot, abs=1e-12)    # gamma' = theta' - alpha'
    assert f[1] == pytest.approx(0.3, abs=1e-8)
    assert f[4] == pytest.approx(0.0, abs=1e-9)


@settings(max_examples=10, deadline=None)
@given(acc=st.floats(-1.0, 1.0), gdot=st.floats(-0.003, 0.003),
       gam_deg=st.floats(-2.0, 4.0), dacc=st.floats(0.05, 0.5))
def test_path_trims_hold_and_more_acceleration_needs_more_fuel(rich_model, acc, gdot, gam_deg,
                                                              dacc):
    gam = np.deg2rad(gam_deg)
    sol = solve_trim(rich_model, V, H, gam, acceleration=[acc, acc + dacc], gamma_rate=gdot)
    assert all(s is TrimStatus.OK for s in sol.status), list(sol.message)
    for imbalance in _balances(rich_model, sol):
        assert np.all(np.abs(imbalance) < 1e-8)
    # T cos(alpha) - D = m (a_c + g sin gamma): a larger a_c needs more thrust, i.e. more phi
    assert sol.phi[1] > sol.phi[0]


def test_fixed_phi_is_the_inverse_of_the_free_trim(rich_model):
    # holding phi at the value a path trim needs for a_c returns that trim, and its excess
    # specific force is a_c + g sin(gamma) (an exact identity of the two formulations)
    acc, gdot, gam = 0.8, 0.001, np.deg2rad(2.0)
    free = solve_trim(rich_model, V, H, gam, acceleration=acc, gamma_rate=gdot)
    held = solve_trim(rich_model, V, H, gam, gamma_rate=gdot, phi=free.phi,
                      guess=(0.02, 0.0, 0.0))
    assert held.status[0] is TrimStatus.OK, held.message[0]
    assert held.phi[0] == free.phi[0]
    np.testing.assert_allclose(held.z[0, :2], free.z[0, :2], atol=1e-9)
    assert held.excess_acceleration[0] == pytest.approx(acc + rich_model.g * np.sin(gam),
                                                        abs=1e-7)


def test_fixed_phi_without_a_guess_uses_the_lattice(rich_model):
    # the 5 x 5 lattice over (alpha, delta_e) finds the same thrust-limited trim
    v = np.array([V, 1.05 * V])
    with_guess = solve_trim(rich_model, v, H, phi=1.0, guess=(0.02, 0.0, 1.0))
    lattice = solve_trim(rich_model, v, H, phi=1.0)
    assert all(s is TrimStatus.OK for s in lattice.status), list(lattice.message)
    np.testing.assert_allclose(lattice.z, with_guess.z, atol=1e-9)
    # more fuel than level flight needs: positive excess
    assert np.all(lattice.excess_acceleration > 0.0)


def test_sequence_equals_single_trims(rich_model):
    acc = np.array([0.0, 0.5, 1.0])
    gdot = np.array([0.0, 0.001, -0.001])
    sol = trim_sequence(rich_model, V, H, 0.01, acceleration=acc, gamma_rate=gdot)
    for i in range(3):
        tp = trim(rich_model, V, H, 0.01, acceleration=acc[i], gamma_rate=gdot[i])
        np.testing.assert_allclose(sol.z[i], [tp.alpha, tp.delta_e, tp.phi], atol=1e-10)
    pts = trim_points(rich_model, V, H)
    assert pts[0].acceleration == 0.0 and pts[0].gamma_rate == 0.0 and pts[0].ok


@pytest.mark.parametrize("kwargs, field", [
    ({"guess": (0.0, 0.2)}, "guess"),
    ({"guess": (0.0, float("nan"), 0.5)}, "guess"),
    ({"guess": [[0.0, 0.0, 0.5]] * 2}, "guess"),
    ({"acceleration": float("inf")}, "acceleration"),
    ({"gamma_rate": float("nan")}, "gamma_rate"),
])
def test_bad_path_trim_arguments_name_the_field(rich_model, kwargs, field):
    with pytest.raises(InputError) as err:
        trim(rich_model, V, H, **kwargs)
    assert err.value.field == field
    assert field in str(err.value)


def test_bad_fixed_phi_refused(rich_model):
    for bad in (-0.1, float("nan")):
        with pytest.raises(InputError) as err:
            solve_trim(rich_model, V, H, phi=bad)
        assert err.value.field == "phi"
