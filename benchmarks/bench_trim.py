"""Trim + linearize over a 41 x 41 envelope grid (issue target: < 5 s), and the LPV grid build.

Models: the default vehicle's surrogate (built here from the default geometry's full model with
a reduced sample count, 800 + 200 points; the build is not timed), a polynomial model file with
the term structure of Liu et al. (2023) Eq. (20) (9-12 terms
per coefficient: alpha, delta_e, cross terms, Mach^-1 and Mach^-2 terms, phi and h*phi terms;
illustrative coefficients, since the paper's text lost its signs) on the paper's envelope
Mach 6-10, 25-29 km; and the winged-cone example (examples/winged_cone.toml).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from benchmarks._harness import Measurement, best_time
from hypergap.dynamics import FlightModel, StateSet, linearize_envelope, load_model
from hypergap.lpv import Envelope, build_lpv_grid
from hypergap.surrogate.modelfile import ModelFile
from hypergap.surrogate.polynomial import Polynomial
from hypergap.vocabulary import VehicleConstants

TARGET_S = 5.0


def paper_structure_model() -> FlightModel:
    """Eq. (20)-shaped polynomial model with illustrative coefficients."""
    P = Polynomial.from_terms
    coefs = {
        "CL": P([(0.01, {}), (1.8, {"alpha": 1}), (0.4, {"delta_e": 1}), (0.3, {"mach": -1}),
                 (6.0, {"alpha": 1, "mach": -1}), (1.0, {"delta_e": 1, "mach": -1}),
                 (0.2, {"delta_e": 2}), (-0.3, {"mach": -2}), (0.01, {"phi": 1})]),
        "CD": P([(0.008, {}), (0.03, {"alpha": 1}), (-0.0004, {"delta_e": 1}),
                 (0.5, {"alpha": 1, "delta_e": 1}), (3.0, {"alpha": 2}), (0.5, {"delta_e": 2}),
                 (0.2, {"mach": -2}), (2.0, {"delta_e": 2, "mach": -2}),
                 (-0.004, {"phi": 1})]),
        "Cm": P([(0.002, {}), (0.05, {"alpha": 1}), (-0.06, {"delta_e": 1}),
                 (-0.05, {"alpha": 1, "delta_e": 1}), (0.4, {"alpha": 2}),
                 (-0.02, {"delta_e": 2}), (0.05, {"alpha": 1, "mach": -1}),
                 (-0.05, {"delta_e": 1, "mach": -1}), (0.01, {"mach": -2}),
                 (-0.002, {"phi": 1})]),
        "CT": P([(0.05, {}), (-0.004, {"mach": 1}), (0.05, {"alpha": 1}),
                 (-0.005, {"alpha": 1, "mach": 1}), (-0.1, {"alpha": 2}),
                 (0.0002, {"mach": 2}), (0.6, {"phi": 1}), (2.0e-6, {"altitude": 1, "phi": 1}),
                 (-0.02, {"mach": 1, "phi": 1}), (0.5, {"alpha": 1, "phi": 1}),
                 (0.001, {"mach": 2, "phi": 1})]),
    }
    veh = VehicleConstants(mass=60000.0, pitch_inertia=8.0e6, reference_area=300.0,
                           reference_length=25.0, capture_area=15.0, thrust_offset=0.8)
    dom = {"alpha": (-0.1, 0.2), "delta_e": (-0.4, 0.4), "mach": (5.0, 11.0),
           "phi": (0.0, 1.0), "altitude": (20000.0, 35000.0)}
    return FlightModel.from_model_file(ModelFile(name="Eq. 20 structure", vehicle=veh,
                                                 coefficients=coefs, domain=dom))


def _grid_case(model, machs, alts, label):
    out = {}

    def work():
        out["lin"] = linearize_envelope(model, machs, alts, states=StateSet.CONTROL)

    t = best_time(work, repeat=3)
    n_ok = int(out["lin"].table.ok.sum())
    return [
        Measurement(f"trim + linearize {machs.size}x{alts.size} grid, {label}", t, "s",
                    f"< {TARGET_S:g} s", t < TARGET_S),
        Measurement(f"trimmed OK of {machs.size * alts.size}, {label}", n_ok, "points"),
    ]


def default_vehicle_surrogate() -> FlightModel:
    """Surrogate of the default vehicle over Mach 5.5-10.5, 24-30 km (reduced samples)."""
    from hypergap.geometry.config import load_vehicle_config
    from hypergap.geometry.vehicle import build_vehicle
    from hypergap.model.full import FullModel
    from hypergap.surrogate.build import SurrogateSettings, build_surrogate

    full = FullModel(build_vehicle(load_vehicle_config()))

    def func(x):
        return full.evaluate(x[:, 0], x[:, 1], x[:, 2], x[:, 3], x[:, 4]).coefficients

    bounds = {"alpha": (-0.05, 0.15), "delta_e": (-0.5, 0.5), "mach": (5.5, 10.5),
              "phi": (0.0, 1.0), "altitude": (24000.0, 30000.0)}
    res = build_surrogate(func, bounds, SurrogateSettings(n_samples=800, n_validation=200,
                                                          compare_paper=False))
    return FlightModel.from_model_file(res.model_file(full.vehicle_constants,
                                                      name="default vehicle surrogate"))


def run() -> list[Measurement]:
    machs = np.linspace(6.0, 10.0, 41)
    alts = np.linspace(25000.0, 29000.0, 41)
    res = _grid_case(default_vehicle_surrogate(), machs, alts, "default vehicle surrogate")
    res += _grid_case(paper_structure_model(), machs, alts, "Eq. 20-structure model")
    wc = load_model(Path(__file__).resolve().parents[1] / "examples" / "winged_cone.toml")
    res += _grid_case(wc, np.linspace(13.0, 17.0, 41), np.linspace(30000.0, 36000.0, 41),
                      "winged cone")
    env = Envelope(velocity=(4300.0, 4900.0), altitude=(31000.0, 35000.0))
    grids = {}

    def lpv():
        grids["g"] = build_lpv_grid(wc, env, 0.1, "nu")

    t = best_time(lpv, repeat=1)
    g = grids["g"]
    res += [
        Measurement(f"LPV grid, nu-gap eps 0.1, winged cone -> {g.shape[0]}x{g.shape[1]} nodes, "
                    f"{g.n_gap_evaluations} gaps", t, "s"),
    ]
    return res
