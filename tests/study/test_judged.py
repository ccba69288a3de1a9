"""Issue #17, judged: a ``grid`` study of the default vehicle at its own values reproduces
``hypergap run``'s NCSM at the ascent start with ``surrogate = true`` (the run's own chain:
database, surrogate, nu-gap refinement, ascent plan, trim, LQI) and reports the full model's
NCSM without it.

Both sides run on one reduced run configuration (the small database and budgets of
``tests/pipeline/test_pipeline_cli.py``, read from there): the run's whole pipeline then costs
about 90 s of CPU (10 min wall at load 11), the surrogate sample about 28 s of CPU.
The reference of the first check is ``hypergap run`` itself (its ``results.json``); that of the
second is the independent full-model chain written out here from the library's trim,
linearization and NCSM functions at the point where the paper's constant-q climb starts
(Mach ``ascent.mach_start`` at ``ascent.dynamic_pressure``, Liu et al. 2023 Table 3).
"""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import pytest

from hypergap.atmosphere import standard_atmosphere
from hypergap.cli import main
from hypergap.dynamics import FlightModel
from hypergap.geometry import build_vehicle, load_vehicle_config
from hypergap.guidance.dynamic_pressure import altitude_for_dynamic_pressure
from hypergap.model import FullModel
from hypergap.pipeline import stages
from hypergap.study.config import parse_study_config
from hypergap.study.evaluate import evaluate_sample


def _small_run() -> str:
    """The reduced run configuration of the pipeline's own end-to-end test (one copy)."""
    path = Path(__file__).parents[1] / "pipeline" / "test_pipeline_cli.py"
    spec = importlib.util.spec_from_file_location("hypergap_test_pipeline_cli", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.SMALL


# the default vehicle's own sweep (default_vehicle.toml: wing.leading_edge_sweep_deg = 55)
STUDY = """
[study]
method = "grid"
run = "run.toml"
surrogate = {surrogate}
metrics = ["design", "ncsm"]
[[parameter]]
key = "wing.leading_edge_sweep_deg"
values = [55.0]
"""

#: The issue's tolerance on the NCSM b(P, K) [-] (b of the default run is about 0.08).
NCSM_TOL = 1e-3


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    folder = tmp_path_factory.mktemp("judged")
    (folder / "run.toml").write_text(_small_run())
    return folder


def _study(folder, surrogate: bool):
    path = folder / f"study-{surrogate}.toml"
    path.write_text(STUDY.format(surrogate=str(surrogate).lower()))
    return parse_study_config(path.read_text(), source=str(path), base=folder)


def test_the_default_sweep_is_the_default_vehicle_s_own():
    assert math.isclose(load_vehicle_config(None).wing.leading_edge_sweep, math.radians(55.0),
                        rel_tol=1e-12)


@pytest.mark.slow
def test_surrogate_study_reproduces_the_run_s_ncsm(small):
    assert main(["run", str(small / "run.toml"), "--out", str(small / "out"), "--quiet"]) == 0
    results = json.loads((small / "out" / "results.json").read_text())
    run_ncsm = results["robustness"]["ncsm_design_point"]
    row = evaluate_sample(_study(small, True), 0, {"wing.leading_edge_sweep_deg": 55.0})
    assert row["status"] == "ok", row["message"]
    assert abs(row["ncsm_ascent_start"] - run_ncsm) < NCSM_TOL
    # the same design point as the run's ascent start (its plan's first sample)
    start = results["robustness"]["design_points"][0]
    assert row["design_velocity_mps"] == pytest.approx(start["velocity_mps"], abs=1e-6)
    assert row["design_altitude_m"] == pytest.approx(start["altitude_m"], abs=1e-3)


@pytest.mark.slow
def test_full_model_study_reports_the_full_model_ncsm(small):
    study = _study(small, False)
    row = evaluate_sample(study, 0, {"wing.leading_edge_sweep_deg": 55.0})
    assert row["status"] == "ok", row["message"]
    cfg = study.run
    model = FlightModel.from_full_model(FullModel(build_vehicle(load_vehicle_config(None))),
                                        earth=cfg.run.earth)
    h0 = float(altitude_for_dynamic_pressure(cfg.ascent.dynamic_pressure, cfg.ascent.mach_start))
    v0 = cfg.ascent.mach_start * float(standard_atmosphere(h0).speed_of_sound)
    # the definition of the point: q = rho V^2 / 2 at that Mach (US Standard Atmosphere 1976)
    rho = float(standard_atmosphere(h0).density)
    assert 0.5 * rho * v0**2 == pytest.approx(cfg.ascent.dynamic_pressure, rel=1e-6)
    design = stages.design_controller(model, cfg, "ascent start", v0, h0)
    want = stages.design_ncsm(model, cfg, design)
    # the trim is the same deterministic solve on both sides: 1e-9 is rounding only
    assert row["ncsm_ascent_start"] == pytest.approx(want, abs=1e-9)
    assert 0.0 < row["ncsm_ascent_start"] < 1.0  # b(P, K) of a stabilizing loop (Vinnicombe)
