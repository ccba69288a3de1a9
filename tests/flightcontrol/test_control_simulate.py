"""Nonlinear closed-loop ascent (flight model + LQI scheduled on the plan) on the toy vehicle."""

import numpy as np
import pytest

from hypergap.dynamics.linearize import StateSet, linearize_arrays
from hypergap.flightcontrol import (
    ActuatorLimits,
    Perturbation,
    design_lqi,
    simulate_ascent,
)
from hypergap.guidance import CruisePhase, plan_ascent
from hypergap.units import DEG
from hypergap.validation import InputError


@pytest.fixture(scope="module")
def cruise(toy):
    plan = plan_ascent(toy, (CruisePhase(100.0, mach=7.0, altitude=25_000.0),))
    a, b, c, _ = linearize_arrays(toy, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    return plan, design_lqi((a, b, c))


def test_trim_with_zero_command_stays_at_trim(toy, cruise):
    plan, k = cruise
    tight = [1e-4, 1e-5, 1e-9, 1e-9, 1e-9, 1e-4, 1e-4, 1e-9]
    sim = simulate_ascent(toy, plan, k, t_end=20.0, atol=tight)
    assert sim.completed
    assert sim.metrics.max_altitude_error < 1e-6 and sim.metrics.max_velocity_error < 1e-6
    np.testing.assert_allclose(sim.x, plan.states[: sim.t.size], atol=1e-7)
    np.testing.assert_allclose(sim.u, plan.inputs[: sim.t.size], atol=1e-9)
    np.testing.assert_allclose(sim.integrator, 0.0, atol=1e-6)


def test_nonlinear_command_step_settles(toy, cruise):
    # +2 m/s and +20 m command offsets at t = 1 s: integral action removes the error
    plan, k = cruise

    def step(t):
        on = np.asarray(t, dtype=float) > 1.0
        return np.stack(np.broadcast_arrays(2.0 * on, 20.0 * on), axis=-1)

    sim = simulate_ascent(toy, plan, k, command_offset=step, output_dt=1.0,
                          actuator=ActuatorLimits(delta_e_rate=None))
    assert sim.completed and sim.metrics.saturated_fraction == 0.0
    assert abs(sim.velocity_error[-1]) < 1e-3 and abs(sim.altitude_error[-1]) < 1e-2
    np.testing.assert_allclose(sim.reference[-1], plan.reference_at(plan.duration) + [2, 20])
    assert sim.t.size == 101


def test_constant_disturbance_rejected(toy, cruise):
    plan, k = cruise
    sim = simulate_ascent(toy, plan, k, disturbances=lambda t: np.array([0, -0.05, 0, 0, 0]),
                          output_dt=1.0, actuator=ActuatorLimits(delta_e_rate=None))
    assert sim.metrics.max_velocity_error > 1e-2  # the disturbance did act ...
    assert abs(sim.velocity_error[-1]) < 1e-4  # ... and the integrators removed it
    assert abs(sim.altitude_error[-1]) < 1e-2


def test_short_ascent_meets_targets(toy, toy_plant_and_plan):
    plant, plan = toy_plant_and_plan
    k = design_lqi(plant)
    sim = simulate_ascent(toy, plan, k)
    m = sim.metrics
    assert m.completed and m.meets(altitude_error=50.0, velocity_error=5.0)
    act = ActuatorLimits()
    assert act.delta_e[0] <= sim.u[:, 0].min() and sim.u[:, 0].max() <= act.delta_e[1]
    assert 0.0 <= m.min_phi and m.max_phi <= 1.0
    assert m.max_abs_delta_e_rate <= act.delta_e_rate + 1e-6


def test_perturbed_model_scales_coefficients(toy):
    p = Perturbation(CL=1.1, CD=0.9, CT=0.95, Cm_offset=1e-3, mass=1.05)
    flown = p.apply(toy)
    args = (0.03, 0.2, 7.0, 0.6, 25e3)
    c0, c1 = toy.evaluate(*args), flown.evaluate(*args)
    assert c1.CL == pytest.approx(1.1 * c0.CL) and c1.CD == pytest.approx(0.9 * c0.CD)
    assert c1.CT == pytest.approx(0.95 * c0.CT) and c1.Cm == pytest.approx(c0.Cm + 1e-3)
    assert flown.vehicle.mass == pytest.approx(1.05 * toy.vehicle.mass)


def test_perturbed_run_still_tracks(toy, cruise):
    plan, k = cruise
    sim = simulate_ascent(toy, plan, k, perturbation=Perturbation(CD=1.05, CL=0.97),
                          output_dt=1.0, actuator=ActuatorLimits(delta_e_rate=None))
    assert sim.completed and sim.metrics.max_altitude_error < 50.0
    assert abs(sim.altitude_error[-1]) < 5.0


def test_unstable_open_loop_aborts(toy, cruise):
    plan, _ = cruise

    class NoControl:
        def gains_at(self, velocity, altitude):
            return np.zeros((2, 7)), np.zeros((2, 2))

    sim = simulate_ascent(toy, plan, NoControl(), initial_offset=[0, 0, 1e-3, 1e-3, 0])
    assert not sim.completed and "aborted" in sim.message


def test_saturation_reported(toy, cruise):
    plan, k = cruise
    tight = ActuatorLimits(delta_e=(plan.delta_e[0] - 0.2 * DEG, plan.delta_e[0] + 0.2 * DEG))
    sim = simulate_ascent(toy, plan, k, actuator=tight, t_end=10.0,
                          initial_offset=[30.0, 0, 0, 0, 0])
    assert sim.metrics.saturated_fraction > 0.0
    assert np.all(np.abs(sim.u[:, 0] - plan.delta_e[0]) <= 0.2 * DEG + 1e-9)


@pytest.mark.parametrize("kwargs", [
    {"delta_e": (0.2, -0.2)}, {"delta_e_rate": -1.0}, {"phi": (-0.1, 1.0)},
    {"time_constant": 0.0},
])
def test_actuator_validation(kwargs):
    with pytest.raises(InputError):
        ActuatorLimits(**kwargs)


def test_simulation_input_validation(toy, cruise):
    plan, k = cruise
    with pytest.raises(InputError):
        simulate_ascent(toy, plan, object())
    with pytest.raises(InputError):
        simulate_ascent(toy, plan, k, initial_offset=[1.0, 2.0])
    with pytest.raises(InputError):
        Perturbation(CL=0.0)


def test_scheduled_controller_flies_the_plan(toy, toy_plant_and_plan):
    from hypergap.flightcontrol import design_lqi_schedule, trimmed_plant

    _, plan = toy_plant_and_plan
    sched = design_lqi_schedule(lambda v, h: trimmed_plant(toy, v, h),
                                [plan.velocity[0], plan.velocity[-1] + 1.0],
                                [plan.altitude[0], plan.altitude[-1] + 1.0])
    sim = simulate_ascent(toy, plan, sched, output_dt=1.0)
    assert sim.metrics.meets(altitude_error=50.0, velocity_error=5.0)


def test_progress_counts_flight_time_and_changes_nothing(toy, toy_plant_and_plan, cruise):
    # issue 14: the progress callback only observes; the same solver steps must give the same
    # floats bit for bit (exact equality is the property under test, not a tolerance choice)
    plant, plan = toy_plant_and_plan
    k = design_lqi(plant)
    seen = []
    sim = simulate_ascent(toy, plan, k, progress=lambda d, n: seen.append((d, n)))
    ref = simulate_ascent(toy, plan, k)
    for name in ("t", "x", "u", "integrator", "altitude_error", "velocity_error"):
        assert np.array_equal(getattr(sim, name), getattr(ref, name)), name
    total = int(np.ceil(plan.duration))
    done = [d for d, _ in seen]
    assert {n for _, n in seen} == {total} and done == sorted(set(done))  # each second once
    assert done[0] == 0 and done[-1] == total and len(done) > total // 2

    class NoControl:  # no feedback on the statically unstable toy: the run aborts early
        def gains_at(self, velocity, altitude):
            return np.zeros((2, 7)), np.zeros((2, 2))

    seen.clear()
    aborted = simulate_ascent(toy, cruise[0], NoControl(), initial_offset=[0, 0, 1e-3, 1e-3, 0],
                              progress=lambda d, n: seen.append((d, n)))
    assert not aborted.completed
    assert seen[-1] == (100, 100) and seen[-2][0] < 100  # the bar still ends
