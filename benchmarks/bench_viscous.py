"""Cost of the viscous panel evaluation against the inviscid one (issue 15: at most 2x).

Two cases, each timed inviscid (no ``freestream``) and viscous (``freestream`` given, the
default :class:`~hypergap.aero.ViscousSettings`: transition at Re_x = 1e6, radiative-equilibrium
wall solved by Newton iterations):

* ``panel_loads`` on a closed ellipsoid (4 x 1 x 0.6 m, 20,480 triangles) at 100 conditions
  (Mach 2-12, alpha -10 to 20 deg, 20-40 km);
* ``FullModel.aero_coefficients`` of the default vehicle at 200 conditions (no rate
  derivatives), the path the database and the trims use.

Figures on process CPU time (one BLAS thread), so other jobs on the machine do not inflate them.
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time
from hypergap.aero import Freestream, panel_loads
from hypergap.aero.primitives import ellipsoid
from hypergap.mesh import Reference
from hypergap.model import FullModel

N_COND = 100
N_MODEL = 200
TARGET = 2.0


def run() -> list[Measurement]:
    rng = np.random.default_rng(0)
    mesh = ellipsoid((4.0, 1.0, 0.6), 5)
    mach = rng.uniform(2.0, 12.0, N_COND)
    alpha = np.radians(rng.uniform(-10.0, 20.0, N_COND))
    fs = Freestream.at_altitude(rng.uniform(20e3, 40e3, N_COND))
    ref = Reference(area=8.0, length=8.0, moment_point=(0.0, 0.0, 0.0))
    t_inv = best_cpu_time(lambda: panel_loads(mesh, mach, alpha, reference=ref), repeat=3)
    t_vis = best_cpu_time(lambda: panel_loads(mesh, mach, alpha, reference=ref, freestream=fs),
                          repeat=3)
    label = f"panel_loads, {mesh.n_faces} faces x {N_COND} conditions"
    out = [
        Measurement(f"{label}, inviscid (CPU)", t_inv * 1e3, "ms"),
        Measurement(f"{label}, viscous (CPU)", t_vis * 1e3, "ms"),
        Measurement(f"{label}, viscous / inviscid", t_vis / t_inv, "x", "<= 2",
                    t_vis / t_inv <= TARGET),
    ]
    model = FullModel.from_config(None)
    a = np.radians(rng.uniform(-2.0, 6.0, N_MODEL))
    d = np.radians(rng.uniform(-20.0, 20.0, N_MODEL))
    m = rng.uniform(4.0, 10.0, N_MODEL)
    h = rng.uniform(20e3, 35e3, N_MODEL)
    t_mi = best_cpu_time(lambda: model.aero_coefficients(a, d, m), repeat=3)
    t_mv = best_cpu_time(lambda: model.aero_coefficients(a, d, m, h), repeat=3)
    t_mr = best_cpu_time(lambda: model.aero_coefficients(a, d, m, h, rates=True), repeat=3)
    label = f"FullModel aero, default vehicle ({model.n_fixed_panels + model.n_moving_panels} " \
            f"faces) x {N_MODEL} conditions"
    out += [
        Measurement(f"{label}, inviscid (CPU)", t_mi * 1e3, "ms"),
        Measurement(f"{label}, viscous (CPU)", t_mv * 1e3, "ms"),
        Measurement(f"{label}, viscous / inviscid", t_mv / t_mi, "x", "<= 2",
                    t_mv / t_mi <= TARGET),
        Measurement(f"{label}, viscous + CL_q, Cm_q (CPU)", t_mr * 1e3, "ms"),
    ]
    return out


if __name__ == "__main__":
    for m in run():
        print(m)
