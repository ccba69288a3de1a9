"""The velocity-driven ascent plan (Liu et al. 2023, section 4.1) on a toy vehicle."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import TrimStatus, solve_trim
from hypergap.dynamics.eom import derivatives
from hypergap.guidance import (
    AscentInfeasible,
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.validation import InputError


def test_table3_analogue(toy_plan):
    # Source: Liu et al. 2023, Table 3 (geopotential start/end altitudes of the phases).
    s = toy_plan.summary
    assert [p.name for p in s] == ["constant dynamic pressure", "constant Mach", "cruise"]
    ref = [(23_408, 25_769, 6.5, 7.8), (25_769, 26_495, 7.8, 7.8), (26_495, 26_495, 7.8, 7.8)]
    for p, (h0, h1, m0, m1) in zip(s, ref):
        # the table prints whole metres: its rounding (0.5 m) bounds the difference
        assert abs(p.altitude_start_geopotential - h0) <= 0.5
        assert abs(p.altitude_end_geopotential - h1) <= 0.5
        assert abs(p.mach_start - m0) < 1e-9 and abs(p.mach_end - m1) < 1e-9


def test_phase_paths(toy_plan):
    p = toy_plan
    one, two = p.phase_index == 0, p.phase_index == 1
    np.testing.assert_allclose(p.dynamic_pressure[one], 95e3, rtol=1e-9)
    np.testing.assert_allclose(p.mach[two], 7.8, rtol=1e-12)
    assert np.all(np.diff(p.t) > 0)
    assert np.all(np.diff(p.velocity) >= -1e-9) and np.all(np.diff(p.altitude) >= -1e-6)


def test_kinematics_consistent(toy_plan):
    # h' = V sin(gamma) (paper Eq. 27-28) and V' = a_c, checked by differentiating the samples
    p = toy_plan
    hdot = np.gradient(p.altitude, p.t)
    vdot = np.gradient(p.velocity, p.t)
    np.testing.assert_allclose(hdot, p.velocity * np.sin(p.flight_path_angle), atol=2e-2)
    np.testing.assert_allclose(vdot, p.acceleration, atol=2e-3)


def test_gamma_rate_and_phi_limits(toy_plan):
    p = toy_plan
    assert p.flight_path_angle_rate.min() >= -0.04
    assert p.flight_path_angle_rate.max() <= 0.02
    assert np.all(np.abs(p.velocity * p.flight_path_angle_rate) <= 2.0 + 1e-9)
    assert p.phi.max() <= 1.0 and p.phi.min() >= 0.0


def test_junction_continuity(toy_plan):
    # Paper Eqs. 32-33: the end state of one phase is the start state of the next, with
    # a_c, gamma and gamma' continuous (all zero at a corner of the (V, h) path) and trimmed.
    p = toy_plan
    for k in (1, 2):
        j = int(np.argmax(p.phase_index == k))  # first sample of phase k
        i = j - 1
        for arr in (p.velocity, p.altitude, p.alpha, p.delta_e, p.phi, p.theta):
            # no jump: the step across the junction is like the steps on either side
            jump = abs(arr[j] - arr[i])
            local = max(abs(arr[i] - arr[i - 1]), abs(arr[j + 1] - arr[j]))
            assert jump <= 1.5 * local + 1e-9
        for arr, tol in ((p.flight_path_angle, 1e-5), (p.acceleration, 1e-3),
                         (p.flight_path_angle_rate, 1e-5)):
            assert abs(arr[i]) < tol and abs(arr[j]) < tol


def test_trim_schedule_satisfies_dynamics(toy, toy_plan):
    # the commanded trim flies the plan: V' = a_c, alpha' = 0, q' = 0 (paper Eq. 33)
    f = derivatives(toy, toy_plan.states, toy_plan.inputs)
    np.testing.assert_allclose(f[:, 1], toy_plan.acceleration, atol=1e-8)
    np.testing.assert_allclose(f[:, 2], 0.0, atol=1e-9)
    np.testing.assert_allclose(f[:, 4], 0.0, atol=1e-9)
    np.testing.assert_allclose(f[:, 0], toy_plan.velocity * np.sin(toy_plan.flight_path_angle),
                               atol=1e-9)


def test_full_thrust_margin_reaches_phi_max(toy):
    # a_cmax (paper Eq. 30): flying the whole excess thrust must need phi ~ phi_max on the
    # acceleration plateau of the constant-q phase.
    p = plan_ascent(toy, (ConstantDynamicPressurePhase(95e3, 6.5, 7.8),),
                    thrust_margin=0.999)
    assert 0.99 < p.phi.max() <= 1.0


def test_commanded_acceleration_caps_plateau(toy):
    p = plan_ascent(toy, (ConstantDynamicPressurePhase(95e3, 6.5, 7.8, acceleration=0.5),))
    assert abs(p.acceleration.max() - 0.5) < 1e-6
    assert p.duration > 800.0 / 1.0  # 399 m/s at <= 0.5 m/s^2


def test_not_enough_thrust_is_refused_with_mach(toy):
    from toy_vehicle import toy_model

    weak = toy_model(thrust_scale=0.7)  # runs out of thrust near Mach 7.2
    with pytest.raises(AscentInfeasible, match="not enough thrust at Mach") as err:
        plan_ascent(weak)
    e = err.value
    assert 6.5 < e.mach < 7.8 and e.shortfall > 0 and e.shortfall_unit == "N"
    # the reported Mach is where the excess thrust at phi = 1 vanishes
    from hypergap.guidance import altitude_for_dynamic_pressure

    h = altitude_for_dynamic_pressure(95e3, e.mach)
    v = e.mach * standard_atmosphere(h).speed_of_sound
    tr = solve_trim(weak, v, h, 0.0, phi=1.0, guess=(0.03, 0.0, 1.0))
    assert tr.status[0] is TrimStatus.OK, tr.message[0]
    assert abs(tr.excess_acceleration[0]) < 2e-3


def test_cruise_only_plan_is_level_trim(toy):
    p = plan_ascent(toy, (CruisePhase(duration=5.0, mach=7.0, altitude=25_000.0),))
    assert np.all(p.flight_path_angle == 0.0) and np.ptp(p.alpha) == 0.0
    f = derivatives(toy, p.states[0], p.inputs[0])
    np.testing.assert_allclose(f, 0.0, atol=1e-9)


@pytest.mark.parametrize("phases", [
    (ConstantMachPhase(7.8, 85e3),),
    (CruisePhase(10.0),),
    (ConstantDynamicPressurePhase(95e3, 6.5, 7.8), ConstantMachPhase(7.0, 85e3)),
    (ConstantDynamicPressurePhase(95e3, 6.5, 7.8), ConstantMachPhase(7.8, 99e3)),
    (ConstantDynamicPressurePhase(95e3, 6.5, 7.8), CruisePhase(5.0, mach=7.0)),
    (),
])
def test_inconsistent_phases_refused(toy, phases):
    with pytest.raises(InputError):
        plan_ascent(toy, phases)


@pytest.mark.parametrize("kwargs", [
    {"q": -1.0, "mach_start": 6.5, "mach_end": 7.8},
    {"q": 95e3, "mach_start": 7.8, "mach_end": 6.5},
    {"q": 95e3, "mach_start": 0.5, "mach_end": 7.8},
])
def test_phase_validation(kwargs):
    with pytest.raises(InputError):
        ConstantDynamicPressurePhase(**kwargs)


def test_plan_interpolation(toy_plan):
    p = toy_plan
    t = np.array([0.0, 100.3, p.duration])
    ref = p.reference_at(t)
    assert ref.shape == (3, 2)
    np.testing.assert_allclose(ref[0], [p.velocity[0], p.altitude[0]])
    np.testing.assert_allclose(p.state_at(p.t[5]), p.states[5])
    v, a = p.acceleration_profile(0)
    assert v.size == a.size and a.max() > 0


def test_failed_trim_points_are_restarted_from_neighbours(toy, toy_plan, monkeypatch):
    # the plan's batched trim restarts unconverged points from their converged neighbours
    import dataclasses

    import hypergap.dynamics.envelope as envelope
    import hypergap.guidance.ascent as ascent

    calls = {"n": 0}
    real = envelope.solve_trim

    def flaky(model, v, h, gam=0.0, *args, **kwargs):
        out = real(model, v, h, gam, *args, **kwargs)
        if np.size(v) == toy_plan.t.size and kwargs.get("phi") is None:
            calls["n"] += 1
            status, z = out.status.copy(), out.z.copy()
            status[1::7] = TrimStatus.NOT_CONVERGED  # pretend every 7th point failed
            z[1::7, 0] = 0.0
            sres = out.scaled_residual.copy()
            sres[1::7] = 1.0
            return dataclasses.replace(out, status=status, z=z, scaled_residual=sres)
        return out

    monkeypatch.setattr(envelope, "solve_trim", flaky)
    p = ascent.plan_ascent(toy)
    assert calls["n"] == 1
    np.testing.assert_allclose(p.alpha, toy_plan.alpha, atol=1e-10)


def test_gamma_rate_matches_paper_eq29(toy_plan):
    # Liu et al. Eq. 29 restated: from sin(gamma) = (1/V) h'(V) a_c,
    # gamma' = [h''(V) a_c^2 + h'(V) a_c' - h'(V) a_c^2 / V] / (V cos gamma),
    # with h(V) of the constant-q path differentiated independently (finite differences).
    from hypergap.guidance import altitude_for_density

    p = toy_plan
    sel = (p.phase_index == 0)
    v, a = p.velocity[sel], p.acceleration[sel]
    dv = 0.05

    def h_of(vv):
        return altitude_for_density(2.0 * 95e3 / vv**2)

    h1 = (h_of(v + dv) - h_of(v - dv)) / (2 * dv)
    h2 = (h_of(v + dv) - 2 * h_of(v) + h_of(v - dv)) / dv**2
    adot = np.gradient(a, p.t[sel])
    gdot = (h2 * a**2 + h1 * adot - h1 * a**2 / v) / (v * np.cos(p.flight_path_angle[sel]))
    inner = slice(2, -2)
    np.testing.assert_allclose(p.flight_path_angle_rate[sel][inner], gdot[inner], atol=2e-6)
    np.testing.assert_allclose(np.sin(p.flight_path_angle[sel]), h1 * a / v, atol=1e-7)


def test_constant_mach_acceleration_matches_paper_eq31(toy_plan):
    # Liu et al. Eq. 31 restated: at constant Mach, a_c = M V sin(gamma) da/dh
    p = toy_plan
    sel = p.phase_index == 1
    h = p.altitude[sel]
    dadh = (standard_atmosphere(h + 1.0).speed_of_sound
            - standard_atmosphere(h - 1.0).speed_of_sound) / 2.0
    expect = 7.8 * p.velocity[sel] * np.sin(p.flight_path_angle[sel]) * dadh
    np.testing.assert_allclose(p.acceleration[sel], expect, atol=1e-6)


@settings(max_examples=5, deadline=None)
@given(st.floats(70e3, 100e3), st.floats(6.0, 7.0), st.floats(0.2, 1.0),
       st.floats(0.02, 0.1))
def test_random_plans_respect_limits(toy, q, m0, dm, dq):
    from hypergap.guidance import ConstantDynamicPressurePhase as CQ

    phases = (CQ(q, m0, m0 + dm), ConstantMachPhase(m0 + dm, (1 - dq) * q), CruisePhase(1.0))
    p = plan_ascent(toy, phases, dt=0.5)
    lo, hi = p.gamma_rate_limits
    assert lo <= p.gamma_rate_range[0] and p.gamma_rate_range[1] <= hi
    assert np.all(np.abs(p.velocity * p.flight_path_angle_rate) <= 2.0 + 1e-9)
    assert p.max_phi <= 1.0
    assert abs(p.summary[-1].q_end - (1 - dq) * q) < 1e-6 * q
    assert abs(p.summary[0].mach_end - (m0 + dm)) < 1e-9


def test_plan_outside_model_domain_refused():
    # the winged-cone fit is valid for Mach 12-18 only: the paper's Mach 6.5 plan is refused
    from pathlib import Path

    from hypergap.dynamics import load_model

    cone = load_model(Path(__file__).parents[2] / "examples" / "winged_cone.toml")
    with pytest.raises(InputError, match="domain at Mach 6.5"):
        plan_ascent(cone)
