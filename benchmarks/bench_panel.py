"""Panel-method throughput: panel evaluations (panels x flight conditions) per second.

Mesh: a closed ellipsoid (4 x 1 x 0.6 m semi-axes, geodesic, 81,920 triangles); 100 flight
conditions (Mach 2 to 12, alpha -10 to 20 deg), tangent wedge + Prandtl-Meyer.  Target from
issue 2: >= 5e6 evaluations per second on one core (run with OMP_NUM_THREADS=1).  The target is
checked on process CPU time (one thread: CPU time = one core's time, insensitive to other jobs
on the machine); wall-clock rates are listed too.  Peak traced memory of the call
(return_cp=False and True) and the process peak RSS are reported.
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time, best_time, max_rss_mib, peak_traced_mib
from hypergap.aero import PanelMethod, panel_loads
from hypergap.aero.primitives import ellipsoid
from hypergap.mesh import Reference

N_COND = 100
TARGET = 5e6


def _case():
    mesh = ellipsoid((4.0, 1.0, 0.6), 6)
    rng = np.random.default_rng(0)
    mach = rng.uniform(2.0, 12.0, N_COND)
    alpha = np.radians(rng.uniform(-10.0, 20.0, N_COND))
    ref = Reference(area=8.0, length=8.0, moment_point=(0.0, 0.0, 0.0))
    return mesh, mach, alpha, ref


def run() -> list[Measurement]:
    mesh, mach, alpha, ref = _case()
    n_eval = mesh.n_faces * N_COND
    out = []
    for method in (PanelMethod.TANGENT_WEDGE_PM, PanelMethod.MODIFIED_NEWTONIAN_PM):

        def call(method=method):
            return panel_loads(mesh, mach, alpha, reference=ref, method=method)

        t = best_time(call, repeat=3)
        t_cpu = best_cpu_time(call, repeat=3)
        label = f"panel_loads {method.value}: {mesh.n_faces} faces x {N_COND} conditions"
        rate = n_eval / t_cpu
        out.append(
            Measurement(
                f"{label} (per CPU second)",
                rate,
                "1/s",
                ">= 5e6",
                rate >= TARGET if method is PanelMethod.TANGENT_WEDGE_PM else None,
            )
        )
        out.append(Measurement(f"{label} (per wall second)", n_eval / t, "1/s"))
    peak = peak_traced_mib(lambda: panel_loads(mesh, mach, alpha, reference=ref))
    out.append(Measurement("peak traced memory, return_cp=False", peak, "MiB", "< 500", peak < 500))
    peak_cp = peak_traced_mib(lambda: panel_loads(mesh, mach, alpha, reference=ref, return_cp=True))
    out.append(
        Measurement("peak traced memory, return_cp=True", peak_cp, "MiB", "< 500", peak_cp < 500)
    )
    moved = mesh.vertices * 1.001
    t_move = best_cpu_time(lambda: mesh.with_vertices(moved), repeat=20)
    per50k = t_move * 1e3 * 50_000 / mesh.n_faces
    out.append(Measurement(f"with_vertices, {mesh.n_faces} faces (CPU)", t_move * 1e3, "ms"))
    out.append(
        Measurement("with_vertices, scaled to 50k faces (CPU)", per50k, "ms", "< 5", per50k < 5)
    )
    out.append(Measurement("process peak RSS", max_rss_mib(), "MiB"))
    return out


if __name__ == "__main__":
    for m in run():
        print(m)
