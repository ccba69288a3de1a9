"""LQI design (Liu et al. 2023, Eqs. 34-38) against closed forms and independent solvers."""

import control
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from hypergap.flightcontrol import (
    LQIController,
    augmented_system,
    design_lqi,
    design_lqi_schedule,
)
from hypergap.validation import InputError, StageFailure


def decoupled_plant():
    """V' = u1, h' = u2 (two single integrators); gamma, alpha, q stable and uncontrolled."""
    a = np.diag([0.0, -1.0, 0.0, -2.0, -3.0])
    b = np.zeros((5, 2))
    b[0, 0] = 1.0
    b[2, 1] = 1.0
    c = np.zeros((2, 5))
    c[0, 0] = c[1, 2] = 1.0
    return a, b, c


def test_double_integrator_closed_form():
    # Source: the LQR of the double integrator w1' = w2, w2' = v with Q = diag(a, b), R = r has
    # K = [sqrt(a/r), sqrt(b/r + 2 sqrt(a/r))] (Anderson & Moore, Optimal Control: Linear
    # Quadratic Methods, 1990, ch. 3 worked example; Bryson & Ho 1975).  With w1 = x_e,
    # w2 = -x and v = -u this is each LQI channel of the decoupled plant:
    # K_x[x] = sqrt(q_e/r + 2 sqrt(q_i/r)), K_x[x_e] = -sqrt(q_i/r).
    q = np.array([4.0, 9.0, 2.0, 0.5])
    r = np.array([0.5, 3.0])
    k = design_lqi(decoupled_plant(), q, r)
    for ch, (col, ie) in enumerate(((0, 5), (2, 6))):
        qe, qi, rr = q[ch], q[ch + 2], r[ch]
        assert k.K_x[ch, col] == pytest.approx(np.sqrt(qe / rr + 2 * np.sqrt(qi / rr)),
                                               rel=1e-10)
        assert k.K_x[ch, ie] == pytest.approx(-np.sqrt(qi / rr), rel=1e-10)
    np.testing.assert_allclose(k.K_x[:, [1, 3, 4]], 0.0, atol=1e-10)
    assert k.K_x[0, 6] == pytest.approx(0.0, abs=1e-12)


def test_python_control_integral_action_has_opposite_sign(toy_plant_and_plan):
    # python-control lqr(..., integral_action=C) integrates z' = +C x (its documentation);
    # MATLAB lqi integrates r - y.  With z = -x_e and a diagonal Q the gains must agree on
    # the plant states and be opposite on the integrators.
    (a, b, c), _ = toy_plant_and_plan
    k = design_lqi((a, b, c))
    qx = k.H.T @ k.Q @ k.H
    sys = control.ss(a, b, c, np.zeros((2, 2)))
    k_pc, _, _ = control.lqr(sys, qx, k.R, integral_action=c)
    np.testing.assert_allclose(k_pc[:, :5], k.K_x[:, :5], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(k_pc[:, 5:], -k.K_x[:, 5:], rtol=1e-6, atol=1e-9)


def test_riccati_residual_and_stability(toy_plant_and_plan):
    (a, b, c), _ = toy_plant_and_plan
    k = design_lqi((a, b, c))
    qx = k.H.T @ k.Q @ k.H
    quad = k.P @ k.B @ np.linalg.solve(k.R, k.B.T) @ k.P
    res = k.A.T @ k.P + k.P @ k.A - quad + qx
    assert np.max(np.abs(res)) < 1e-10 * np.max(np.abs(quad))
    assert np.all(k.closed_loop_poles.real < 0)
    assert k.K_x.shape == (2, 7) and k.K_z.shape == (2, 2)


def test_feedforward_is_limit_of_finite_horizon_costate(toy_plant_and_plan):
    # Independent check of Eq. 38: integrate the finite-horizon tracking equations backwards
    # (Kirk, Optimal Control Theory, 1970, sec. 5.2; Anderson & Moore 1990, sec. 4.2)
    #   dP/dtau = PA + A'P - P B R^-1 B' P + H'QH,  ds/dtau = (A - B R^-1 B' P)' s + H'QM + PG
    # from P = 0, s = 0; for a long horizon R^-1 B' s -> K_z.
    (a, b, c), _ = toy_plant_and_plan
    k = design_lqi((a, b, c))
    n = 7
    rb = np.linalg.solve(k.R, k.B.T)
    qx = k.H.T @ k.Q @ k.H

    def rhs(tau, y):
        p = y[: n * n].reshape(n, n)
        s = y[n * n:].reshape(n, 2)
        dp = p @ k.A + k.A.T @ p - p @ k.B @ rb @ p + qx
        ds = (k.A - k.B @ rb @ p).T @ s + k.H.T @ k.Q @ k.M + p @ k.G
        return np.concatenate([dp.ravel(), ds.ravel()])

    sol = solve_ivp(rhs, (0.0, 80.0), np.zeros(n * n + 2 * n), method="LSODA", rtol=1e-10,
                    atol=1e-12)
    p_t = sol.y[: n * n, -1].reshape(n, n)
    s_t = sol.y[n * n:, -1].reshape(n, 2)
    np.testing.assert_allclose(p_t, k.P, rtol=1e-6, atol=1e-8 * np.abs(k.P).max())
    np.testing.assert_allclose(rb @ s_t, k.K_z, rtol=1e-5, atol=1e-9)


@pytest.mark.parametrize("plant_kind", ["toy", "decoupled"])
def test_step_in_commands_settles_with_zero_error(plant_kind, toy_plant_and_plan):
    # A step in V_r and in h_r on the linear LQI closed loop settles with zero steady-state
    # error (integral action); checked by simulating the loop, not from the DC gain formula.
    if plant_kind == "toy":
        k = design_lqi(toy_plant_and_plan[0])  # default weights
    else:
        k = design_lqi(decoupled_plant(), np.ones(4), np.ones(2))
    cl = k.closed_loop()
    t = np.linspace(0.0, 600.0, 6001)
    for j, step in enumerate((10.0, 100.0)):  # 10 m/s in V_r, 100 m in h_r
        r = np.zeros((2, t.size))
        r[j] = step
        y = control.forced_response(cl, t, r).outputs
        np.testing.assert_allclose(y[j, -1], step, rtol=1e-6)
        assert abs(y[1 - j, -1]) < 1e-6 * step
    np.testing.assert_allclose(control.dcgain(cl), np.eye(2), atol=1e-9)


def test_controller_system_convention(toy_plant_and_plan):
    # K(s) with u = -K y (negative feedback) around P = loop_plant(): the closed loop has
    # the poles of A - B K_x.
    (a, b, c), _ = toy_plant_and_plan
    k = design_lqi((a, b, c))
    loop = control.feedback(k.loop_plant(), k.as_system(), sign=-1)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(loop.A)),
                               np.sort_complex(k.closed_loop_poles), rtol=1e-8, atol=1e-10)
    ks = k.as_system()
    assert ks.ninputs == 5 and ks.noutputs == 2 and ks.nstates == 2


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_random_plants_track(seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(5, 5))
    b = rng.normal(size=(5, 2))
    c = rng.normal(size=(2, 5))
    a_aug, b_aug, _, _, _ = augmented_system(a, b, c)
    ctrb = np.hstack([np.linalg.matrix_power(a_aug, i) @ b_aug for i in range(7)])
    if np.linalg.svd(ctrb, compute_uv=False)[-1] < 1e-6:
        return
    k = design_lqi((a, b, c), np.ones(4), np.ones(2))
    assert np.all(k.closed_loop_poles.real < 0)
    np.testing.assert_allclose(control.dcgain(k.closed_loop()), np.eye(2), atol=1e-7)
    # K_z solves (P B R^-1 B' - A') s = H'QM + PG with K_z = R^-1 B' s
    s = scipy.linalg.solve(k.P @ k.B @ np.linalg.solve(k.R, k.B.T) - k.A.T,
                           k.H.T @ k.Q @ k.M + k.P @ k.G)
    np.testing.assert_allclose(np.linalg.solve(k.R, k.B.T) @ s, k.K_z, rtol=1e-8, atol=1e-10)


@pytest.mark.parametrize(("plant", "q", "r"), [
    ((np.eye(4), np.ones((4, 2)), np.ones((2, 4))), None, None),
    ("decoupled", [1, 1, 1], None),
    ("decoupled", None, [1.0, -1.0]),
    ("decoupled", None, [[1.0, 2.0], [0.0, 1.0]]),
])
def test_bad_designs_refused(plant, q, r):
    with pytest.raises(InputError):
        design_lqi(decoupled_plant() if plant == "decoupled" else plant, q, r)


def test_unstabilizable_plant_is_a_stage_failure_not_bad_input():
    # B = 0 with an unstable mode: no stabilizing Riccati solution exists (Kwakernaak & Sivan
    # 1972, Thm 3.7: the ARE has a stabilizing solution iff (A, B) is stabilizable).  The
    # input is a valid plant; the design cannot complete: StageFailure, not InputError.
    plant = (np.diag([1.0, 0, 0, 0, 0]), np.zeros((5, 2)), np.eye(2, 5))
    with pytest.raises(StageFailure) as err:
        design_lqi(plant)
    assert not isinstance(err.value, InputError)


def test_named_plant_checked():
    a, b, c = decoupled_plant()
    wrong = control.ss(a, b, c, np.zeros((2, 2)), states=["h", "V", "alpha", "theta", "q"])
    with pytest.raises(InputError, match="CONTROL"):
        design_lqi(wrong)
    ok = control.ss(a, b, c, np.zeros((2, 2)), states=["V", "gamma", "h", "alpha", "q"],
                    outputs=["V", "h"])
    assert isinstance(design_lqi(ok), LQIController)


def test_schedule_interpolates_gains():
    a, b, c = decoupled_plant()

    def plant(v, h):  # gain of the V channel grows with V, of the h channel with h
        return a, b * np.array([[v / 2000.0, 0], [0, 0], [0, h / 25e3], [0, 0], [0, 0]]).sum(
            axis=1, keepdims=True) * (b != 0), c

    sched = design_lqi_schedule(plant, [2000.0, 2400.0], [24e3, 26e3])
    c00 = sched.controller_at(0, 0)
    kx, kz = sched.gains_at(2000.0, 24e3)
    np.testing.assert_allclose(kx, c00.K_x)
    np.testing.assert_allclose(kz, c00.K_z)
    mid, _ = sched.gains_at(2200.0, 25e3)
    avg = np.mean([sched.controller_at(i, j).K_x for i in (0, 1) for j in (0, 1)], axis=0)
    np.testing.assert_allclose(mid, avg, rtol=1e-12)
    edge, _ = sched.gains_at(9999.0, 1e5)  # held at the edge
    np.testing.assert_allclose(edge, sched.controller_at(1, 1).K_x)
    dv, dh = sched.normalized(2400.0, 24e3)
    assert dv == pytest.approx(1.0) and dh == pytest.approx(-1.0)
    kv, _ = sched.gains_at(np.array([2000.0, 2100.0]), np.array([24e3, 24e3]))
    assert kv.shape == (2, 2, 7)
    k_s = sched.as_system(2000.0, 24e3)  # frozen gains: same K(s) as the node design
    np.testing.assert_allclose(k_s.D, c00.as_system().D)
    np.testing.assert_allclose(k_s.C, c00.as_system().C)
    np.testing.assert_allclose(k_s.B, c00.as_system().B)


def test_design_on_plan_and_trimmed_plant(toy, toy_plant_and_plan):
    from hypergap.flightcontrol import design_lqi_on_plan, plan_plant, trimmed_plant

    (a, _, _), plan = toy_plant_and_plan
    k = design_lqi_on_plan(toy, plan)
    np.testing.assert_allclose(k.plant_A, a)
    assert k.design_velocity == pytest.approx(plan.velocity[0])
    p = plan_plant(toy, plan)
    assert list(p.state_labels) == ["V", "gamma", "h", "alpha", "q"]
    # level trim at the plan's start is the plan's first trim point
    pt = trimmed_plant(toy, plan.velocity[0], plan.altitude[0])
    np.testing.assert_allclose(pt.A, a, rtol=1e-5, atol=1e-9)
    sched = design_lqi_schedule(lambda v, h: trimmed_plant(toy, v, h), [1900.0, 2000.0],
                                [23e3, 24e3])
    assert sched.K_x_grid.shape == (2, 2, 2, 7)


def test_schedule_from_lpv_grid_like(toy):
    # an object with the LPVGrid fields; FLIGHT-state models are transformed to CONTROL
    from types import SimpleNamespace

    from hypergap.dynamics import trim
    from hypergap.dynamics.linearize import StateSet, linearize_arrays
    from hypergap.flightcontrol import schedule_from_lpv_grid, trimmed_plant

    vs, hs = np.array([1950.0, 2050.0]), np.array([23.5e3, 24.5e3])
    a = np.empty((2, 2, 5, 5))
    b = np.empty((2, 2, 5, 2))
    for i, v in enumerate(vs):
        for j, h in enumerate(hs):
            tp = trim(toy, v, h)
            a[i, j], b[i, j], _, _ = linearize_arrays(toy, tp.state, tp.input,
                                                      states=StateSet.FLIGHT)
    grid = SimpleNamespace(velocity=vs, altitude=hs, A=a, B=b, states=StateSet.FLIGHT)
    sched = schedule_from_lpv_grid(grid)
    direct = design_lqi(trimmed_plant(toy, vs[1], hs[0]))
    np.testing.assert_allclose(sched.controller_at(1, 0).K_x, direct.K_x, rtol=1e-6, atol=1e-12)
    a[0, 1] = np.nan
    with pytest.raises(InputError, match="node"):
        schedule_from_lpv_grid(SimpleNamespace(velocity=vs, altitude=hs, A=a, B=b,
                                               states=StateSet.FLIGHT))
