"""Ascent guidance, LQI design and the nonlinear closed-loop ascent (issue 8).

Model: the published winged-cone fit (examples/winged_cone.toml, Wang & Stengel 2000), flown
on an ascent inside its domain: constant q (the q of its published Mach 15, 33,528 m cruise)
from Mach 14 to 15, constant-Mach 15 climb to 0.9 q, 20 s cruise.  Run with
``python -m benchmarks ascent``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time, best_time, peak_traced_mib
from hypergap.dynamics import load_model
from hypergap.dynamics.eom import derivatives, derivatives_point
from hypergap.dynamics.linearize import StateSet, linearize_arrays
from hypergap.flightcontrol import ActuatorLimits, design_lqi, simulate_ascent
from hypergap.flightcontrol.simulate import _Loop, _Reference
from hypergap.guidance import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    altitude_for_dynamic_pressure,
    plan_ascent,
)
from hypergap.vocabulary import OperatingPoint

N_ALT = 100_000
EXAMPLE = Path(__file__).parents[1] / "examples" / "winged_cone.toml"


def run() -> list[Measurement]:
    out = []
    rng = np.random.default_rng(8)
    q = rng.uniform(20e3, 120e3, N_ALT)
    mach = rng.uniform(5.0, 15.0, N_ALT)
    t = best_time(lambda: altitude_for_dynamic_pressure(q, mach), repeat=3)
    out.append(Measurement(f"altitude_for_dynamic_pressure (n = {N_ALT:.0e})", t, "s",
                           "< 1 s", t < 1.0))
    model = load_model(EXAMPLE)
    q0 = OperatingPoint.from_mach(15.0, 33_528.0).dynamic_pressure
    phases = (ConstantDynamicPressurePhase(q0, 14.0, 15.0), ConstantMachPhase(15.0, 0.9 * q0),
              CruisePhase(20.0))
    plan = plan_ascent(model, phases)
    t = best_time(lambda: plan_ascent(model, phases), repeat=3)
    out.append(Measurement(f"plan_ascent, winged cone ({plan.t.size} samples, "
                           f"{plan.duration:.0f} s)", t, "s", "< 2 s", t < 2.0))
    out.append(Measurement("plan_ascent peak memory", peak_traced_mib(
        lambda: plan_ascent(model, phases)), "MiB"))
    a, b, c, _ = linearize_arrays(model, plan.states[0], plan.inputs[0], states=StateSet.CONTROL)
    t = best_time(lambda: design_lqi((a, b, c)), repeat=5)
    out.append(Measurement("design_lqi (7 states)", t, "s", "< 0.05 s", t < 0.05))
    k = design_lqi((a, b, c))
    for name, act in (("rate-limited elevon", ActuatorLimits()),
                      ("position limits only", ActuatorLimits(delta_e_rate=None))):
        sim = None

        def fly(act=act):
            nonlocal sim
            sim = simulate_ascent(model, plan, k, actuator=act, output_dt=0.5)

        t = best_time(fly, repeat=1)
        out.append(Measurement(f"simulate_ascent {plan.duration:.0f} s, {name}", t, "s",
                               "< 30 s", t < 30.0))
        m = sim.metrics
        out.append(Measurement(f"  max |h error| ({name})", m.max_altitude_error, "m", "< 50 m",
                               m.completed and m.max_altitude_error < 50.0))
        out.append(Measurement(f"  max |V error| ({name})", m.max_velocity_error, "m/s",
                               "< 5 m/s", m.completed and m.max_velocity_error < 5.0))
    # issue 14: the flight-time progress (an event function per accepted step) costs little
    plain = best_cpu_time(lambda: simulate_ascent(model, plan, k), repeat=2)
    counted = best_cpu_time(lambda: simulate_ascent(model, plan, k,
                                                    progress=lambda d, n: None), repeat=2)
    out.append(Measurement("simulate_ascent CPU time with / without progress", counted / plain,
                           "-", "< 1.1", counted / plain < 1.1))
    # issue 14: the one-point right-hand side against the vectorized equations at one point
    loop = _Loop(model, _Reference(plan), ActuatorLimits(), None, None, 2000.0)
    rhs = loop.rhs(k)
    y = np.concatenate([plan.states[5], [0.1, 1.0, plan.delta_e[5]]])
    x, u = plan.states[5], plan.inputs[5]
    n = 2000
    per_call = {name: best_cpu_time(lambda f=f: [f() for _ in range(n)], repeat=3) / n * 1e6
                for name, f in (("closed-loop right-hand side (one-point path)",
                                 lambda: rhs(10.0, y)),
                                ("derivatives_point, one state", lambda: derivatives_point(
                                    model, x, u)),
                                ("derivatives (vectorized) at one state", lambda: derivatives(
                                    model, x, u)))}
    for name, us in per_call.items():
        out.append(Measurement(f"{name}, CPU per call", us, "us"))
    return out
