"""Issue #16 pieces: gap-margin scheduling along an ascent, switched flight, boundaries three
ways, and the nu-gap between two models along the ascent.

Model: the published winged-cone fit (examples/winged_cone.toml, Wang & Stengel 2000) on the
ascent of ``bench_ascent``; the "other model" of the fidelity figure is the same fit with a
5 % lift change (``Perturbation``).  The pipeline's own stage times on the default vehicle are
in results.json ``timings`` ("surrogate fidelity", "scheduled control", "boundary
validation").  Run with ``python -m benchmarks ascent_robustness``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from benchmarks._harness import Measurement, best_time
from hypergap.analysis import Axis
from hypergap.analysis.boundaries import linear_stability_boundary, nonlinear_boundary
from hypergap.analysis.fidelity import loop_plants, model_gap
from hypergap.analysis.scheduling import schedule_ascent
from hypergap.dynamics import StateSet, TrimBounds, load_model, trim
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.flightcontrol import ActuatorLimits, Perturbation, design_lqi, simulate_ascent
from hypergap.guidance import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.robust import scale_controller
from hypergap.units import DEG
from hypergap.vocabulary import OperatingPoint

EXAMPLE = Path(__file__).parents[1] / "examples" / "winged_cone.toml"
DU, DY = [5 * DEG, 0.2], [5.0, DEG, 50.0, DEG, DEG]
N_POINTS = 30


def run() -> list[Measurement]:
    out = []
    model = load_model(EXAMPLE)
    q0 = OperatingPoint.from_mach(15.0, 33_528.0).dynamic_pressure
    plan = plan_ascent(model, (ConstantDynamicPressurePhase(q0, 14.0, 15.0),
                               ConstantMachPhase(15.0, 0.9 * q0), CruisePhase(20.0)))
    bounds = TrimBounds()
    idx = np.unique(np.linspace(0, plan.t.size - 1, N_POINTS).round().astype(int))
    cond = (plan.velocity[idx], plan.altitude[idx], plan.flight_path_angle[idx])
    guess = np.stack([plan.alpha[idx], plan.delta_e[idx], plan.phi[idx]], -1)
    res = {}

    def plants():
        res["lp"] = loop_plants(model, *cond, bounds=bounds, input_scale=DU, output_scale=DY,
                                guess=guess)

    t = best_time(plants, repeat=1)
    out.append(Measurement(f"loop_plants: vectorized trim + linearization, {idx.size} points",
                           t, "s"))

    def design_at(j):
        k = idx[j]
        a, b, c, _ = linearize_arrays(model, plan.states[k], plan.inputs[k],
                                      states=StateSet.CONTROL)
        lqi = design_lqi((a, b, c))
        return lqi, scale_controller(lqi.as_system(), DU, DY)

    def schedule():
        res["sch"] = schedule_ascent(plan.t[idx], res["lp"].plants, design_at, safety=0.1)

    t = best_time(schedule, repeat=1)
    sch = res["sch"]
    out.append(Measurement(f"schedule_ascent {idx.size} samples ({len(sch.controllers)} "
                           f"controllers, covered {sch.coverage.covered})", t, "s", "< 10 s",
                           t < 10.0))

    def fly():
        res["sim"] = simulate_ascent(model, plan, sch.switched, output_dt=0.5)

    t = best_time(fly, repeat=1)
    m = res["sim"].metrics
    out.append(Measurement(f"switched simulate_ascent {plan.duration:.0f} s", t, "s"))
    out.append(Measurement("  max |h error| switched", m.max_altitude_error, "m", "< 50 m",
                           m.completed and m.max_altitude_error < 50.0))

    other = Perturbation(CL=1.05).apply(model)
    t = best_time(lambda: model_gap(other, model, *cond, bounds=bounds, input_scale=DU,
                                    output_scale=DY, guess=guess), repeat=1)
    out.append(Measurement(f"model_gap two models, {idx.size} conditions", t, "s"))

    tp = trim(model, float(plan.velocity[0]), float(plan.altitude[0]), bounds=bounds,
              guess=guess[0])
    lqi, k = design_at(0)

    def plant_at(v, h):
        lp = loop_plants(model, [v], [h], bounds=bounds, input_scale=DU, output_scale=DY,
                         guess=guess[0])
        return lp.plants[0]

    t = best_time(lambda: res.setdefault("lin", linear_stability_boundary(
        plant_at, k, tp.velocity, tp.altitude, Axis.ALTITUDE, max_deviation=3000.0,
        step=150.0, precision=1.0)), repeat=1)
    lin = res["lin"]
    out.append(Measurement(f"linear_stability_boundary altitude ({lin.evaluations} plants)",
                           t, "s"))

    def nonlinear():
        res["nl"] = nonlinear_boundary(
            model, lqi, tp.velocity, tp.altitude, Axis.ALTITUDE, bounds=bounds,
            actuator=ActuatorLimits(), max_deviation=3000.0, step=150.0, precision=10.0,
            hold_time=120.0, guess=guess[0])

    t = best_time(nonlinear, repeat=1)
    nl = res["nl"]
    out.append(Measurement(f"nonlinear_boundary altitude ({nl.evaluations} flights of 120 s)",
                           t, "s", "< 60 s", t < 60.0))
    return out


if __name__ == "__main__":
    for m in run():
        print(m)
