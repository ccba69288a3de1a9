"""Full aero-propulsive model: 2,000 flight conditions on the default vehicle (< 10 s, 1 core).

Conditions: Latin-hypercube-like random draws over alpha -2..8 deg, delta_e -20..20 deg,
Mach 4..10, phi 0..1, 24..30 km, every one with its own delta_e (so the elevon panels are
rebuilt per condition).  Also times the 1-D scramjet alone and the model construction.
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time, best_time, peak_traced_mib

N_CONDITIONS = 2000


def _conditions(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    deg = np.pi / 180.0
    return (
        rng.uniform(-2.0, 8.0, n) * deg,
        rng.uniform(-20.0, 20.0, n) * deg,
        rng.uniform(4.0, 10.0, n),
        rng.uniform(0.0, 1.0, n),
        rng.uniform(24e3, 30e3, n),
    )


def run() -> list[Measurement]:
    from hypergap.model import FullModel
    from hypergap.propulsion import scramjet_performance

    t_build = best_time(lambda: FullModel.from_config(None), repeat=1)
    model = FullModel.from_config(None)
    a, d, m, p, h = _conditions(N_CONDITIONS)
    t_eval = best_time(lambda: model.evaluate(a, d, m, p, h), repeat=3)
    t_eng = best_time(lambda: scramjet_performance(model.flowpath, m, a, p, h), repeat=3)
    mem = peak_traced_mib(lambda: model.evaluate(a, d, m, p, h))
    # issue 14: a trim's start lattice (5 alpha x 5 delta_e x 5 phi at one Mach, altitude)
    # through the flight model, whose adapter computes the panels once per distinct
    # (alpha, delta_e, mach, altitude), against FullModel.evaluate on all 125 conditions
    from hypergap.dynamics import FlightModel

    deg = np.pi / 180.0
    la, ld, lp = (g.ravel() for g in np.meshgrid(np.linspace(-2, 8, 5) * deg,
                                                  np.linspace(-20, 20, 5) * deg,
                                                  np.linspace(0.0, 1.0, 5), indexing="ij"))
    lm, lh = np.full(la.size, 7.0), np.full(la.size, 27e3)
    flight = FlightModel.from_full_model(model)
    t_lat = best_cpu_time(lambda: flight.evaluate(la, ld, lm, lp, lh), repeat=2)
    t_all = best_cpu_time(lambda: model.evaluate(la, ld, lm, lp, lh), repeat=2)
    panels = model.n_fixed_panels + model.n_moving_panels
    return [
        Measurement(f"FullModel.evaluate, {N_CONDITIONS} conditions, {panels} panels "
                    f"({model.n_moving_panels} moving)", t_eval, "s", "< 10 s", t_eval < 10.0),
        Measurement(f"scramjet_performance, {N_CONDITIONS} conditions", t_eng, "s"),
        Measurement("FullModel.from_config (default vehicle)", t_build, "s"),
        Measurement(f"FullModel.evaluate peak traced memory, {N_CONDITIONS} conditions", mem,
                    "MiB"),
        Measurement("trim lattice (125 conditions, 25 distinct aerodynamic): FlightModel "
                    "CPU", t_lat, "s", f"< {t_all / 3:.3g} s (1/3 of FullModel.evaluate)",
                    t_lat < t_all / 3),
        Measurement("trim lattice, FullModel.evaluate on all 125 conditions: CPU", t_all, "s"),
    ]
