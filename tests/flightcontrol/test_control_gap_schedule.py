"""Gap-margin scheduling along a path and switching with bumpless transfer."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.dynamics.linearize import StateSet, linearize_arrays
from hypergap.flightcontrol import (
    ActuatorLimits,
    SwitchedLQI,
    cover_path,
    design_lqi,
    simulate_ascent,
)
from hypergap.guidance import CruisePhase, plan_ascent
from hypergap.validation import InputError


def b_closed(a, k):
    """b(1/(s - a), k) for a < k (closed form, Vinnicombe 2001 ch. 2; derivation in
    tests/analysis/test_analysis_boundaries.py)."""
    return min(abs(k - a) / np.sqrt(1 + a * a), 1.0) / np.sqrt(1 + k * k)


def nu_closed(a1, a2):
    """delta_nu(1/(s - a1), 1/(s - a2)) for a1 a2 > 0 (Vinnicombe 2001, ch. 3)."""
    return np.abs(a1 - a2) / np.sqrt((1 + a1 * a1) * (1 + a2 * a2))


def first_order_path(a):
    """Path of plants 1/(s - a_j); the controller at sample i is the static gain a_i + 1."""
    def certify(i):
        return b_closed(a[i], a[i] + 1.0), nu_closed(a[i], a[i:])
    return certify


@settings(max_examples=30, deadline=None)
@given(a_end=st.floats(0.2, 8.0), n=st.integers(5, 120), safety=st.floats(0.0, 0.5))
def test_cover_invariants(a_end, n, safety):
    a = np.linspace(0.1, a_end, n)
    cov = cover_path(n, first_order_path(a), safety=safety)
    assert cov.design_indices[0] == 0
    assert list(cov.design_indices) == sorted(set(cov.design_indices))
    # each sample's certified margin is the closed form of its active controller
    i_act = np.array(cov.design_indices)[cov.active]
    b = np.array([b_closed(a[i], a[i] + 1) for i in i_act])
    np.testing.assert_allclose(cov.certified_margin, b - nu_closed(a[i_act], a), atol=1e-15)
    if cov.covered:
        assert np.all(cov.certified_margin > safety * b)
        # the switch sample is certified by the outgoing controller too
        for k, j in enumerate(cov.switch_indices):
            i_prev = cov.design_indices[k]
            assert b_closed(a[i_prev], a[i_prev] + 1) - nu_closed(a[i_prev], a[j]) > \
                safety * b_closed(a[i_prev], a[i_prev] + 1)


def test_cover_counts_and_holes():
    # a constant path needs one controller
    cov = cover_path(10, first_order_path(np.full(10, 0.5)))
    assert cov.design_indices == (0,) and cov.covered
    assert cov.min_margin == pytest.approx(b_closed(0.5, 1.5), rel=1e-12)
    # a jump larger than any margin between two samples: a hole, reported
    a = np.array([0.1, 0.1, 50.0, 50.0])
    cov = cover_path(4, first_order_path(a))
    assert not cov.covered and cov.design_indices == (0, 1, 2)  # 1: last certified by K_0
    with pytest.raises(InputError, match="safety"):
        cover_path(4, first_order_path(a), safety=1.0)
    with pytest.raises(InputError, match="certify"):
        cover_path(4, lambda i: (0.5, np.zeros(2)))


@pytest.fixture(scope="module")
def two_designs(toy):
    plan = plan_ascent(toy, (CruisePhase(60.0, mach=7.0, altitude=25_000.0),))
    a, b, c, _ = linearize_arrays(toy, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    k1 = design_lqi((a, b, c))
    k2 = design_lqi((a, b, c), Q=np.diag([1 / 10.0**2, 1 / 100.0**2, 1 / 100.0**2,
                                          1 / 1000.0**2]))
    return plan, k1, k2


def test_bumpless_transfer_keeps_the_command_continuous(toy, two_designs):
    """Switch at t = 20 s during the response to a command step: with the integrator reset the
    commanded input is continuous (Hanus et al. 1987); the jump it removes is what the gain
    change applied to the same state would give."""
    plan, k1, k2 = two_designs

    def step(t):
        on = np.asarray(t, dtype=float) > 1.0
        return np.stack(np.broadcast_arrays(2.0 * on, 20.0 * on), axis=-1)

    act = ActuatorLimits(delta_e_rate=None)
    sw = SwitchedLQI(np.array([20.0]), (k1, k2))
    sim = simulate_ascent(toy, plan, sw, command_offset=step, output_dt=0.05, actuator=act)
    assert sim.completed
    j = int(np.argmin(np.abs(sim.t - 20.0)))
    du_sw = np.abs(sim.u_command[j + 1] - sim.u_command[j])
    du_typ = np.abs(sim.u_command[j] - sim.u_command[j - 1])
    # without the reset, K2 on the same state would jump by (K1 - K2) [x_p; x_e] + ...
    ref = simulate_ascent(toy, plan, k1, command_offset=step, output_dt=0.05, actuator=act,
                          t_end=20.0)
    xp = np.r_[ref.x[-1, 1] - ref.x_reference[-1, 1],
               (ref.x[-1, 3] - ref.x[-1, 2]) - (ref.x_reference[-1, 3] - ref.x_reference[-1, 2]),
               ref.x[-1, 0] - ref.x_reference[-1, 0], ref.x[-1, 2] - ref.x_reference[-1, 2],
               ref.x[-1, 4] - ref.x_reference[-1, 4]]
    jump = np.abs((k1.K_x - k2.K_x) @ np.r_[xp, ref.integrator[-1]]
                  + (k1.K_z - k2.K_z) @ np.array([2.0, 20.0]))
    assert np.all(jump > 20 * du_typ)  # the case is a real test: a large jump is avoided
    # continuous: the step across the switch is of the size of a regular 0.05 s step
    assert np.all(du_sw < 3 * du_typ + 1e-9)
    assert abs(sim.velocity_error[-1]) < 1e-2 and abs(sim.altitude_error[-1]) < 1e-1


def test_single_segment_equals_fixed_gains(toy, two_designs):
    plan, k1, _ = two_designs
    off = np.array([5.0, 0.5, 0.0, 0.0, 0.0])
    a = simulate_ascent(toy, plan, k1, initial_offset=off, output_dt=1.0)
    b = simulate_ascent(toy, plan, SwitchedLQI(np.zeros(0), (k1,)), initial_offset=off,
                        output_dt=1.0)
    np.testing.assert_allclose(b.x, a.x, rtol=0, atol=1e-9)  # same solver path: round-off


def test_switched_controller_bad_input(two_designs):
    _, k1, k2 = two_designs
    with pytest.raises(InputError, match="switch_times"):
        SwitchedLQI(np.array([5.0, 3.0]), (k1, k2, k1))
    with pytest.raises(InputError, match="controllers"):
        SwitchedLQI(np.zeros(0), ())
    with pytest.raises(InputError, match="switch_times"):
        SwitchedLQI(np.array([np.nan]), (k1, k2))
