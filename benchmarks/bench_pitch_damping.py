"""Cost of the pitch-damping derivatives CL_q, Cm_q of the full model (issues 14 and 15).

On the default vehicle at 200 conditions (Mach 4-10, alpha -2 to 6 deg, delta_e +-20 deg,
20-35 km, phi 0-1):

* ``FullModel.evaluate`` without and with ``rates=True`` (the database's function samples the
  rates), per condition, for both rate methods: ``analytic`` (the default: the closed-form
  q_hat derivative from the same panel pass) and ``difference`` (the reference: one more
  inviscid rotating-panel evaluation);
* ``FullModel.rate_derivatives`` alone (what the flight model's damped adapter calls), against
  one viscous ``evaluate``.

Figures on process CPU time (one BLAS thread), so other jobs on the machine do not inflate them.
The target: the analytic rates cost at most a third of an evaluation more.
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time
from hypergap.model import FullModel, RateMethod

N = 200
TARGET = 4.0 / 3.0


def run() -> list[Measurement]:
    rng = np.random.default_rng(0)
    models = {r: FullModel.from_config(None, rate_method=r) for r in RateMethod}
    a = np.radians(rng.uniform(-2.0, 6.0, N))
    d = np.radians(rng.uniform(-20.0, 20.0, N))
    m = rng.uniform(4.0, 10.0, N)
    p = rng.uniform(0.0, 1.0, N)
    h = rng.uniform(20e3, 35e3, N)
    plain = models[RateMethod.ANALYTIC]
    t0 = best_cpu_time(lambda: plain.evaluate(a, d, m, p, h), repeat=3)
    label = f"FullModel, default vehicle x {N} conditions"
    out = [Measurement(f"{label}, evaluate (CPU per condition)", t0 / N * 1e3, "ms")]
    for method, model in models.items():
        t1 = best_cpu_time(lambda model=model: model.evaluate(a, d, m, p, h, rates=True),
                           repeat=3)
        t2 = best_cpu_time(lambda model=model: model.rate_derivatives(a, d, m), repeat=3)
        name = f"{label}, {method.value}"
        ratio = t1 / t0
        out += [
            Measurement(f"{name}: evaluate(rates=True) (CPU per condition)", t1 / N * 1e3,
                        "ms"),
            Measurement(f"{name}: rates=True / plain", ratio, "x",
                        f"<= {TARGET:.3g}" if method is RateMethod.ANALYTIC else "",
                        ratio <= TARGET if method is RateMethod.ANALYTIC else None),
            Measurement(f"{name}: rate_derivatives alone (CPU per condition)", t2 / N * 1e3,
                        "ms"),
            Measurement(f"{name}: rate_derivatives / evaluate", t2 / t0, "x"),
        ]
    return out


if __name__ == "__main__":
    for meas in run():
        print(meas)
