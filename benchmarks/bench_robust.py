"""Speed of hypergap.robust: nu-gap and b(P, K) for 6-state, 2-input, 2-output plants.

Targets (issue 6): >= 500 nu-gap evaluations per second on one core, and a 1,681-plant
(41 x 41) nu-gap-to-reference sweep plus b(P, K) for each plant in < 10 s.  Issue 14: the
sweeps (stacked kernels, ``hypergap.robust._stacked``) >= 4x less CPU than the same map by the
one-plant kernels (``nu_gap`` and ``ncf_margin`` per plant, the reference), same values, on
the synthetic family and on a 41 x 41 map of the winged-cone fit (examples/winged_cone.toml).

The plants form a smooth two-parameter family ``A(dV, dh) = A0 + dV A1 + dh A2`` with an exact
pole at s = 0 (the first state is an integrator, as the altitude state of a flight model), and
the controller is an observer-based (LQG) controller with 6 states designed for the centre
plant, so every b(P, K) needs a 12-state closed loop.  Run with ``OMP_NUM_THREADS=1`` for
one-core figures: ``OMP_NUM_THREADS=1 python -m benchmarks robust``.
"""

from __future__ import annotations

from pathlib import Path

import control
import numpy as np
import scipy.linalg as sla

from benchmarks._harness import Measurement, cpu_and_wall
from hypergap.analysis import robustness_map
from hypergap.analysis.plant_family import PlantScaling, grid_plants, scaled_controller
from hypergap.dynamics import StateSet, TrimBounds, load_model, trim
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.flightcontrol import design_lqi
from hypergap.robust import ncf_margin, ncf_margins, nu_gap, nu_gap_pairs, nu_gap_to
from hypergap.robust._sweeps import MINIMAL


def _family(n_side: int = 41, seed: int = 6):
    rng = np.random.default_rng(seed)
    n, m, p = 6, 2, 2
    A0 = rng.standard_normal((n, n))
    A0 -= (np.max(np.real(np.linalg.eigvals(A0))) + 0.3) * np.eye(n)
    A0[:, 0] = 0.0  # the integrator state feeds nothing: exact pole at 0
    A0[0, 1] = 1.0
    A1 = 0.15 * rng.standard_normal((n, n))
    A2 = 0.15 * rng.standard_normal((n, n))
    A1[:, 0] = A2[:, 0] = 0.0
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    D = np.zeros((p, m))
    grid = np.linspace(-1.0, 1.0, n_side)
    plants = [control.ss(A0 + dv * A1 + dh * A2, B, C, D) for dv in grid for dh in grid]
    ref = control.ss(A0, B, C, D)
    return ref, plants


def _lqg(P):
    A, B, C = P.A, P.B, P.C
    n, m = B.shape
    p = C.shape[0]
    X = sla.solve_continuous_are(A, B, np.eye(n), np.eye(m))
    F = -B.T @ X
    Y = sla.solve_continuous_are(A.T, C.T, np.eye(n), np.eye(p))
    H = Y @ C.T
    return control.ss(A + B @ F - H @ C, H, -F, np.zeros((m, p)))


EXAMPLE = Path(__file__).parents[1] / "examples" / "winged_cone.toml"


def _flight_map():
    """A 41 x 41 gap-margin map of the winged-cone fit (Wang & Stengel 2000) about Mach 15,
    33.5 km: the scaled loop plants (5 states, 2 x 5) and the design LQI (2 states)."""
    model = load_model(EXAMPLE)
    bounds = TrimBounds()
    tp = trim(model, 4590.0, 33_528.0, bounds=bounds)
    a, b, c, _ = linearize_arrays(model, tp.state[None], tp.input[None],
                                  states=StateSet.CONTROL)
    lqi = design_lqi((a[0], b[0], c))
    deg = np.pi / 180.0
    scaling = PlantScaling(np.array([5 * deg, 0.2]), np.array([5.0, deg, 50.0, deg, deg]))
    vel = np.linspace(4590.0 - 300.0, 4590.0 + 300.0, 41)
    alt = np.linspace(33_528.0 - 1500.0, 33_528.0 + 1500.0, 41)
    plants, status = grid_plants(model, bounds, scaling, vel, alt)
    k = scaled_controller(lqi, scaling)
    design = plants[20][20]
    return dict(plant_at=lambda v, h: design, controller=k, design_velocity=4590.0,
                design_altitude=33_528.0, velocities=vel, altitudes=alt, plants=plants,
                trim_status=status)


def _map_one_by_one(m) -> dict:
    """The same map by the one-plant kernels (the reference): nu_gap and ncf_margin per
    plant, stability from is_internally_stable."""
    from hypergap.analysis.closed_loop import is_internally_stable

    design, k = m["plant_at"](0, 0), m["controller"]
    flat = [p for row in m["plants"] for p in row if p is not None]
    return dict(nu=np.array([nu_gap(P, design).value for P in flat]),
                b=np.array([ncf_margin(P, k).value for P in flat]),
                stable=np.array([is_internally_stable(P, k) for P in flat]))


def run() -> list[Measurement]:
    ref, plants = _family()
    K = _lqg(ref)
    pairs = plants[:200]  # nu_gap(ref, P): the reference's factors come from the cache
    n = len(plants)

    c_pair, w_pair = cpu_and_wall(lambda: [nu_gap(ref, P, tol=1e-4) for P in pairs], 3)
    c_pair6, _ = cpu_and_wall(lambda: [nu_gap(ref, P) for P in pairs])
    fresh = plants[300:701]
    c_fresh, _ = cpu_and_wall(
        lambda: [nu_gap(fresh[i], fresh[i + 1], tol=1e-4) for i in range(0, 400, 2)], 1
    )
    c_b, _ = cpu_and_wall(lambda: [ncf_margin(P, K, tol=1e-4) for P in pairs])
    out: dict = {}

    def sweep():
        MINIMAL.clear()  # no minimal realizations remembered from an earlier round
        out["nu"] = nu_gap_to(ref, plants, tol=1e-4)
        out["b"] = ncf_margins(plants, K, tol=1e-4)

    c_sweep, w_sweep = cpu_and_wall(sweep, 1)
    c_nu, _ = cpu_and_wall(lambda: (MINIMAL.clear(), nu_gap_to(ref, plants, tol=1e-4)), 1)
    c_pairs, _ = cpu_and_wall(lambda: (MINIMAL.clear(), nu_gap_pairs(plants[:-1], plants[1:],
                                                                      tol=1e-4)), 1)

    def one_by_one():
        out["nu1"] = [nu_gap(P, ref, tol=1e-4).value for P in plants]
        out["b1"] = [ncf_margin(P, K, tol=1e-4).value for P in plants]

    c_one, _ = cpu_and_wall(one_by_one, 1)
    dev = max(float(np.max(np.abs(np.asarray(out["nu"].values) - out["nu1"]))),
              float(np.max(np.abs(out["b"].values - np.array(out["b1"])))))
    ok = int(np.count_nonzero(np.asarray(out["nu"].status) == 0))
    stable = int(np.count_nonzero(out["b"].stable))
    rate = len(pairs) / c_pair

    fm = _flight_map()
    got: dict = {}

    def stacked_map():
        MINIMAL.clear()
        got["map"] = robustness_map(**fm)

    c_map, w_map = cpu_and_wall(stacked_map, 1)
    c_map1, _ = cpu_and_wall(lambda: got.setdefault("one", _map_one_by_one(fm)), 1)
    rm, one = got["map"], got["one"]
    have = np.isfinite(rm.nu_gap.ravel())
    dev_map = max(float(np.max(np.abs(rm.nu_gap.ravel()[have] - one["nu"]))),
                  float(np.max(np.abs(rm.ncsm.ravel()[have] - one["b"]))))
    same_stable = bool(np.array_equal(rm.stable.ravel()[have], one["stable"]))
    return [
        Measurement(f"winged-cone 41x41 map ({int(have.sum())} plants): robustness_map, CPU",
                    c_map, "s"),
        Measurement("  same, wall clock (machine shared)", w_map, "s"),
        Measurement("  same map by the one-plant kernels, CPU", c_map1, "s"),
        Measurement("  CPU ratio one-plant / stacked", c_map1 / c_map, "x", ">= 4",
                    c_map1 / c_map >= 4.0),
        Measurement("  largest |difference| of nu and b (tol 1e-6)", dev_map, "-",
                    "<= 2e-6, same stability", dev_map <= 2e-6 and same_stable),
        Measurement(
            "nu_gap(P1, P2) 6 states 2x2 tol 1e-4, one-core CPU", rate, "1/s", ">= 500", rate >= 500
        ),
        Measurement("  same, wall clock (machine shared)", len(pairs) / w_pair, "1/s"),
        Measurement("nu_gap(P1, P2) tol 1e-6, one-core CPU", len(pairs) / c_pair6, "1/s"),
        Measurement(
            "nu_gap(P1, P2) two new plants each call (no cache), CPU", 200 / c_fresh, "1/s"
        ),
        Measurement("ncf_margin(P, K) 6+6 states tol 1e-4, one-core CPU", len(pairs) / c_b, "1/s"),
        Measurement(
            f"nu_gap_to {n} plants tol 1e-4, one-core CPU",
            n / c_nu,
            "1/s",
            ">= 500",
            n / c_nu >= 500,
        ),
        Measurement(f"nu_gap_pairs {n - 1} neighbour pairs tol 1e-4, one-core CPU",
                    (n - 1) / c_pairs, "1/s"),
        Measurement(
            f"41x41 sweep nu_gap_to + ncf_margins ({ok} ok, {stable} stable), CPU",
            c_sweep,
            "s",
            "< 10 s",
            c_sweep < 10.0,
        ),
        Measurement("  same, wall clock (machine shared)", w_sweep, "s"),
        Measurement("  same map by the one-plant kernels (nu_gap, ncf_margin per plant), CPU",
                    c_one, "s"),
        Measurement("  CPU ratio one-plant / stacked", c_one / c_sweep, "x", ">= 4",
                    c_one / c_sweep >= 4.0),
        Measurement("  largest |difference| of nu and b, stacked vs one-plant", dev, "-",
                    "<= 2e-4 (2 tol)", dev <= 2e-4),
    ]


if __name__ == "__main__":
    for m in run():
        print(m)
