"""The one-time right-hand side of ``simulate_ascent`` equals the vectorized law, actuators and
equations of motion bit for bit: the reference spline at one time (``_Reference.at`` against
``scipy.interpolate.CubicSpline``), the LQI law (``_law_point`` against ``_law``), and the whole
right-hand side against one assembled from the vectorized pieces (hypothesis over times and
states; rate-limited and position-limited elevons, command offsets, disturbances and a
perturbed model)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.dynamics import FlightModel
from hypergap.dynamics.eom import derivatives
from hypergap.dynamics.linearize import StateSet, linearize_arrays
from hypergap.flightcontrol import ActuatorLimits, Perturbation, design_lqi
from hypergap.flightcontrol.simulate import _law, _law_point, _Loop, _Reference
from hypergap.guidance import ConstantDynamicPressurePhase, CruisePhase, plan_ascent
from hypergap.vocabulary import ControlState


def _model_file_model():
    """The rich polynomial model of the dynamics tests (a model file with Mach^-1, phi and
    altitude terms: the model-file one-point path) with a pitch-damping term."""
    spec = importlib.util.spec_from_file_location(
        "dynamics_conftest", Path(__file__).parents[1] / "dynamics" / "conftest.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return FlightModel.from_model_file(mod.rich_model_file())


@pytest.fixture(scope="module")
def setup(toy):
    plan = plan_ascent(toy, (ConstantDynamicPressurePhase(95e3, 6.5, 6.6), CruisePhase(5.0)))
    a, b, c, _ = linearize_arrays(toy, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    return plan, _Reference(plan), design_lqi((a, b, c))


def _state(rng, plan, width):
    k = int(rng.integers(0, plan.t.size))
    y = np.concatenate([plan.states[k] + rng.normal(size=5) * [20.0, 5.0, 1e-3, 1e-3, 1e-3],
                        rng.normal(size=2) * [10.0, 50.0]])
    if width == 8:
        y = np.append(y, plan.delta_e[k] + rng.normal() * 0.05)
    return y


@settings(max_examples=40, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_reference_at_one_time_is_the_spline(setup, seed):
    plan, ref, _ = setup
    rng = np.random.default_rng(seed)
    # inside, on the samples, and outside (clipped to the plan)
    times = np.concatenate([rng.uniform(-2.0, plan.duration + 2.0, 20),
                            plan.t[rng.integers(0, plan.t.size, 5)], [0.0, plan.duration]])
    for t in times:
        xr, ur = ref(t)
        xa, ua = ref.at(float(t))
        np.testing.assert_array_equal(xa, xr)
        np.testing.assert_array_equal(ua, ur)


def _reference_rhs(loop, ctrl, t, y):
    """The right-hand side assembled from the vectorized pieces (the previous code path)."""
    x, xe = y[:5], y[5:7]
    uc, xp, r, _ = _law(loop.ref, ctrl, loop.offset, t, x, xe)
    de_c, u = loop.applied(y, uc)
    dx = derivatives(loop.flown, x, u)
    if loop.disturbances is not None:
        dx = dx + np.asarray(loop.disturbances(t), dtype=float)
    out = [dx, r - xp[[ControlState.V, ControlState.H]]]
    if loop.rate_limited:
        act = loop.act
        out.append([np.clip((de_c - y[7]) / act.time_constant, -act.delta_e_rate,
                            act.delta_e_rate)])
    return np.concatenate(out)


_MODEL_FILE = _model_file_model()


@settings(max_examples=30, deadline=None, database=None)
@given(seed=st.integers(0, 2**31 - 1), rate_limited=st.booleans(), extras=st.booleans(),
       model_file=st.booleans())
def test_point_rhs_is_the_vectorized_rhs(toy, setup, seed, rate_limited, extras, model_file):
    plan, ref, k = setup
    rng = np.random.default_rng(seed)
    act = ActuatorLimits() if rate_limited else ActuatorLimits(delta_e_rate=None)
    # the toy's own coefficient class (the evaluate() fallback) or a model file flown on the
    # toy's plan (the states stay inside its domain: Mach 6.5-6.6, 20-35 km)
    base = _MODEL_FILE if model_file else toy
    flown = Perturbation(CL=1.03, CT=0.97, Cm_offset=1e-3).apply(base) if extras else base

    def offset(t):
        return np.stack(np.broadcast_arrays(0.5 * np.sin(t), 3.0 * np.cos(t)), axis=-1)

    def disturbance(t):
        return np.array([0.1, 0.01, 1e-4, 0.0, -1e-4]) * np.sin(t)

    loop = _Loop(flown, ref, act, disturbance if extras else None,
                 offset if extras else None, 2000.0)
    rhs = loop.rhs(k)
    for _ in range(5):
        t = float(rng.uniform(0.0, plan.duration))
        y = _state(rng, plan, 8 if rate_limited else 7)
        np.testing.assert_array_equal(rhs(t, y), _reference_rhs(loop, k, t, y))
        uc, xp, r = _law_point(ref, k, loop.offset, t, y)
        uc_v, xp_v, r_v, _ = _law(ref, k, loop.offset, t, y[:5], y[5:7])
        for got, want in ((uc, uc_v), (xp, xp_v), (r, r_v)):
            np.testing.assert_array_equal(got, want)


def test_a_diverged_state_gives_zero_rates(toy, setup):
    plan, ref, k = setup
    rhs = _Loop(toy, ref, ActuatorLimits(), None, None, 2000.0).rhs(k)
    y = _state(np.random.default_rng(0), plan, 8)
    y[1] = np.nan
    np.testing.assert_array_equal(rhs(1.0, y), np.zeros(8))
