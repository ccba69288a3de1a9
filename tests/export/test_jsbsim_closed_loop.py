"""hypergap's LQI flies JSBSim: the first 30 s of the ascent, JSBSim stepped from Python.

The controller, plan and law are hypergap's own (the pipeline's stage functions and the law
of hypergap.flightcontrol.simulate); JSBSim integrates the exported aircraft.  Each JSBSim step
(120 Hz) reads the measured [h, V, alpha, theta = gamma + alpha, q], evaluates the law
(integrators by forward Euler at the same step) and writes fcs/elevator-pos-rad and
fcs/equivalence-ratio.
Requirements: those the run's report checks our own simulation against, max |h error| < 50 m
and max |V error| < 5 m/s (hypergap.pipeline.report_page).
"""

from __future__ import annotations

from pathlib import Path

import jsbsim
import numpy as np
import pytest

from hypergap.config import load_run_config
from hypergap.dynamics import FlightModel
from hypergap.export.jsbsim import effective_gravity, export_jsbsim
from hypergap.flightcontrol.simulate import _law, _Reference
from hypergap.pipeline import stages
from hypergap.surrogate.modelfile import read_model_file
from hypergap.units import FT

MODEL = Path(__file__).with_name("model_mach6.toml")
H_REQUIREMENT_M = 50.0
V_REQUIREMENT_MPS = 5.0


@pytest.mark.slow
def test_lqi_tracks_the_ascent_in_jsbsim(tmp_path):
    cfg = load_run_config(None)
    mf = read_model_file(MODEL)
    # the ascent starts at Mach 6.5, 95 kPa; our model flies it with the exported planet's
    # effective gravity at that start (the integrators absorb its 2 % change over 30 s)
    start = stages.make_plan(FlightModel.from_model_file(mf), cfg).states[0]
    model = FlightModel.from_model_file(mf, g=effective_gravity(start[1], start[0]))
    plan = stages.make_plan(model, cfg)
    x0, u0 = plan.states[0], plan.inputs[0]
    design = stages.design_controller(model, cfg, "ascent start", x0[1], x0[0], x0[3] - x0[2],
                                      guess=(x0[2], u0[0], u0[1]))
    ours = stages.simulate(model, plan, design, cfg)
    first = ours.t <= 30.0
    assert ours.t[first][-1] > 29.0

    export_jsbsim(mf, tmp_path)
    fdm = jsbsim.FGFDMExec(str(tmp_path))
    fdm.set_debug_level(0)
    fdm.disable_output()
    assert fdm.load_model("hypergap") and fdm.load_ic("trim", True)
    fdm["ic/h-sl-ft"] = x0[0] / FT
    fdm["ic/vt-fps"] = x0[1] / FT
    fdm["ic/alpha-rad"] = x0[2]
    fdm["ic/gamma-rad"] = x0[3] - x0[2]
    fdm["fcs/elevator-pos-rad"], fdm["fcs/equivalence-ratio"] = float(u0[0]), float(u0[1])
    assert fdm.run_ic()
    ref = _Reference(plan)
    (de_lo, de_hi), (ph_lo, ph_hi) = cfg.envelope.delta_e_limit, cfg.envelope.phi_limit
    dt = fdm.get_delta_t()
    xe = np.zeros(2)
    h_err, v_err, h = [], [], []
    while fdm.get_sim_time() < 30.0 - 1e-9:
        alpha = fdm["aero/alpha-rad"]
        x = np.array([fdm["position/h-sl-meters"], fdm["velocities/vt-fps"] * FT, alpha,
                      fdm["flight-path/gamma-rad"] + alpha, fdm["velocities/q-rad_sec"]])
        uc, xp, r, _ = _law(ref, design.controller, None, fdm.get_sim_time(), x, xe)
        h_err.append(xp[2])
        v_err.append(xp[0])
        h.append(x[0])
        fdm["fcs/elevator-pos-rad"] = float(np.clip(uc[0], de_lo, de_hi))
        fdm["fcs/equivalence-ratio"] = float(np.clip(uc[1], ph_lo, ph_hi))
        assert fdm.run()
        xe = xe + dt * (r - xp[[0, 2]])
    h_err, v_err = np.abs(h_err), np.abs(v_err)
    ours_h = np.abs(ours.altitude_error[first]).max()
    ours_v = np.abs(ours.velocity_error[first]).max()
    print(f"30 s of ascent: JSBSim max |h err| {h_err.max():.3g} m, |V err| {v_err.max():.3g} "
          f"m/s; hypergap's own simulation {ours_h:.3g} m, {ours_v:.3g} m/s")
    # a real climb was flown (the plan climbs at constant q while accelerating)
    assert h[-1] - h[0] > 50.0
    assert h_err.max() < H_REQUIREMENT_M and v_err.max() < V_REQUIREMENT_MPS
    assert ours_h < H_REQUIREMENT_M and ours_v < V_REQUIREMENT_MPS
