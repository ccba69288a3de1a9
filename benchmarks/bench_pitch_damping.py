"""Cost of the pitch-damping derivatives CL_q, Cm_q of the full model (issue 15).

On the default vehicle at 200 conditions (Mach 4-10, alpha -2 to 6 deg, delta_e +-20 deg,
20-35 km, phi 0-1):

* ``FullModel.evaluate`` without and with ``rates=True`` (the database's function samples the
  rates: one more inviscid rotating-panel evaluation per condition);
* ``FullModel.rate_derivatives`` alone (what the flight model's damped adapter calls: two
  inviscid panel evaluations), against one viscous ``evaluate``.

Figures on process CPU time (one BLAS thread), so other jobs on the machine do not inflate them.
The target: the rates cost at most half an evaluation more (the database's sampling time).
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time
from hypergap.model import FullModel

N = 200
TARGET = 1.5


def run() -> list[Measurement]:
    rng = np.random.default_rng(0)
    model = FullModel.from_config(None)
    a = np.radians(rng.uniform(-2.0, 6.0, N))
    d = np.radians(rng.uniform(-20.0, 20.0, N))
    m = rng.uniform(4.0, 10.0, N)
    p = rng.uniform(0.0, 1.0, N)
    h = rng.uniform(20e3, 35e3, N)
    t0 = best_cpu_time(lambda: model.evaluate(a, d, m, p, h), repeat=3)
    t1 = best_cpu_time(lambda: model.evaluate(a, d, m, p, h, rates=True), repeat=3)
    t2 = best_cpu_time(lambda: model.rate_derivatives(a, d, m), repeat=3)
    label = f"FullModel, default vehicle x {N} conditions"
    return [
        Measurement(f"{label}, evaluate (CPU)", t0 * 1e3, "ms"),
        Measurement(f"{label}, evaluate(rates=True) (CPU)", t1 * 1e3, "ms"),
        Measurement(f"{label}, rates=True / plain", t1 / t0, "x", f"<= {TARGET:g}",
                    t1 / t0 <= TARGET),
        Measurement(f"{label}, rate_derivatives alone (CPU)", t2 * 1e3, "ms"),
        Measurement(f"{label}, rate_derivatives / evaluate", t2 / t0, "x"),
    ]


if __name__ == "__main__":
    for meas in run():
        print(meas)
