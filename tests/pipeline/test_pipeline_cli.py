"""`hypergap run`: bad configs exit with status 2 naming the key; small runs write every output
and a rerun comes from the cache."""

import json
import re
import subprocess
import sys

import pytest

from hypergap.cli import main
from hypergap.fileio import LOCK_NAME

SMALL = """
[database]
samples = 80
validation_samples = 40

[surrogate]
screening_iterations = 8
target_vaf = 99.0
refinement_rounds = 1
refinement_samples = 8

[control]
schedule_points = 8

[envelope]
grid = [5, 4]

[lpv]
eps_max = 0.5

[ascent]
cruise_duration_s = 5.0

[robustness]
grid = [3, 3]
velocity_span_mps = 100.0
altitude_span_m = 400.0
altitude_precision_m = 5.0
velocity_precision_mps = 2.0
nonlinear_hold_s = 20.0
"""


def run_cli(args, cwd):
    return subprocess.run([sys.executable, "-m", "hypergap", *args], capture_output=True,
                          text=True, cwd=cwd, check=False)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("[database]\nsampels = 3\n", "database.sampels"),
        ("[lpv]\neps_max = 'big'\n", "lpv.eps_max"),
        ("[envelope]\nmach = [6.0, 100.0]\n", "envelope.mach"),
        ("[nonsense]\n", "[nonsense]"),
    ],
)
def test_bad_config_exits_2_with_one_line(tmp_path, text, needle):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(text)
    out = tmp_path / "out"
    proc = run_cli(["run", str(cfg), "--out", str(out)], tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert needle in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_unreadable_config_exits_2(tmp_path):
    proc = run_cli(["run", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "o")],
                   tmp_path)
    assert proc.returncode == 2 and "does not exist" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.slow
def test_small_run_writes_everything_and_reruns_from_cache(tmp_path, capsys):
    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    out = tmp_path / "out"
    code = main(["run", str(cfg), "--out", str(out), "--quiet"])
    results = json.loads((out / "results.json").read_text())
    assert code == 0 and results["failures"] == []
    for key in ("surrogate", "trim_table", "ascent", "robustness", "timings"):
        assert key in results
    # issue #16 keys (docs/results.md)
    assert {"max_nu_gap_along_ascent", "target", "met", "refinement_rounds",
            "samples_added"} <= set(results["surrogate_fidelity"])
    assert results["surrogate_fidelity"]["refinement_rounds"] <= 1
    sc = results["scheduled_control"]
    assert {"design_points", "covered", "min_gap_margin_along_ascent", "max_altitude_error_m",
            "max_velocity_error_mps"} <= set(sc)
    assert sc["design_points"][0]["t"] == 0.0
    for axis in ("altitude", "velocity"):
        b = results["boundary_validation"][axis]
        assert {"gap_margin", "linear_stability", "nonlinear"} <= set(b)
        assert all(len(b[k]) == 2 for k in ("gap_margin", "linear_stability", "nonlinear"))
    for k in ("CL", "CD", "Cm", "CT"):
        assert {"vaf", "rmse", "msr", "terms"} <= set(results["surrogate"][k])
    assert len(results["trim_table"]) == 5
    assert {"mach", "altitude_m", "alpha_deg", "delta_e_deg", "phi"} <= set(
        results["trim_table"][0])
    html = (out / "report.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "http://" not in html.split("<body>")[1]
    # issue 14: no Python complex reprs, column groups, every dropped point and finding said
    assert not re.search(r"\([-+]?[0-9.e+-]+[-+][0-9.e+-]*j\)", html)
    assert "<colgroup" in html and "[rad/s]" in html and "\u03b1 [deg]" in html
    assert "Trim envelope: " in html and "grid points trimmed" in html
    assert "Surrogate fidelity target " in html and "Gap-scheduled control: " in html
    assert "Boundary validation of the ascent-start controller" in html
    assert "Wall time of the run" in html and "peak memory" in html
    # the stages after the controllers ran side by side: their times overlap, the page says so
    assert "stages ran side by side in worker processes" in html
    manifest = json.loads((out / "manifest.json").read_text())
    side = {s["name"] for s in manifest["stages"] if s["side_by_side"]}
    assert {"closed-loop ascent", "scheduled control", "robustness (ascent start)"} <= side
    assert "Our phase altitudes equal the paper" in html  # the apostrophe is escaped
    for name in ("manifest.json", "model.toml", "mesh/vehicle.stl", "mesh/vehicle.vtu",
                 "tables/table1_surrogate.csv", "tables/table2_trim.csv",
                 "figures/cp_field.png"):
        assert (out / name).is_file(), name
    assert not (out / ".staging").exists()
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["config_hash"] and manifest["peak_memory_mib"] > 0
    first = {s["name"]: s for s in manifest["stages"]}
    assert first["surrogate"]["cached"] is False
    assert first["figures"]["cached"] is False  # issue 14: the report's figures are cached
    figures = {p.name: p.read_bytes() for p in (out / "figures").iterdir()}

    capsys.readouterr()
    # issue 14: a rerun with nothing changed finds the folder up to date and writes nothing;
    # --verbose lists every step of the run that wrote it, each as cached
    manifest_bytes = (out / "manifest.json").read_bytes()
    assert main(["run", str(cfg), "--out", str(out), "--verbose"]) == code
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert "up to date" in err
    for name in first:
        assert f"  {name}: cached" in lines, (name, err)
    assert " ..." not in err and "" not in lines  # nothing computed, no blank lines
    assert (out / "manifest.json").read_bytes() == manifest_bytes

    # an output deleted: the run rebuilds the outputs from the stage cache
    (out / "tables" / "table2_trim.csv").unlink()
    assert main(["run", str(cfg), "--out", str(out), "--verbose"]) == code
    err = capsys.readouterr().err
    assert "up to date" not in err and (out / "tables" / "table2_trim.csv").is_file()
    again = {s["name"]: s for s in json.loads((out / "manifest.json").read_text())["stages"]}
    lines = err.splitlines()
    for name, step in again.items():
        expected = f"  {name}: cached" if step["cached"] else None
        assert (expected in lines if expected else
                any(re.fullmatch(rf"  {re.escape(name)}: \d+\.\d\d s", x) for x in lines)), \
            (name, err)
    cached = {n for n, st in again.items() if st["cached"]}
    assert {"surrogate", "surrogate fidelity", "full-model trim", "closed-loop ascent",
            "scheduled control", "boundary validation", "robustness (ascent start)",
            "figures"} <= cached
    assert " ..." not in err and "" not in lines  # nothing computed, no blank lines
    assert again["surrogate"]["cached"] is True
    assert again["figures"]["cached"] is True and again["figures"]["key"] == \
        first["figures"]["key"]
    assert {p.name: p.read_bytes() for p in (out / "figures").iterdir()} == figures
    assert json.loads((out / "results.json").read_text())["surrogate"] == results["surrogate"]


def test_bad_vehicle_file_exits_2_naming_the_key(tmp_path):
    from importlib import resources

    text = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
    (tmp_path / "vehicle.toml").write_text(text.replace("[mass]", "[mass]\nmas = 1.0", 1))
    (tmp_path / "run.toml").write_text("[run]\nvehicle = 'vehicle.toml'\n")
    proc = run_cli(["run", "run.toml", "--out", "out"], tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "mass.mas" in proc.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_interrupted_run_leaves_no_outputs_and_resumes(tmp_path, monkeypatch):
    from hypergap.config import load_run_config
    from hypergap.pipeline import stages
    from hypergap.pipeline.run import run_pipeline
    from hypergap.pipeline.runner import Verbosity

    cfg_path = tmp_path / "small.toml"
    cfg_path.write_text(SMALL)
    cfg = load_run_config(cfg_path)
    out = tmp_path / "out"

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(stages, "robustness_study", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_pipeline(cfg, out, verbosity=Verbosity.QUIET)
    # nothing but the cache was written: no half set of outputs (the folder's lock file may
    # remain, depending on the filelock release)
    assert {p.name for p in out.iterdir()} - {LOCK_NAME} == {".cache"}
    monkeypatch.undo()
    summary = run_pipeline(cfg, out, verbosity=Verbosity.QUIET)
    manifest = json.loads((out / "manifest.json").read_text())
    cached = {s["name"]: s["cached"] for s in manifest["stages"]}
    # the stages completed before the interruption come from the cache (the robustness
    # studies start first among the side-by-side stages, so the interruption cancels those
    # not yet started: they are computed now)
    assert cached["surrogate"] and cached["surrogate fidelity"]
    assert not cached["robustness (ascent start)"]
    assert (out / "report.html").is_file() and summary.results["schema"] == "hypergap-results/1"


@pytest.mark.slow
def test_stage_failure_is_recorded_bad_input_and_bugs_propagate(tmp_path, monkeypatch, capsys):
    # issue 12: an infeasible ascent is reported (results.json, report, exit 3); an InputError
    # or any other exception raised in the same stage is never swallowed into `failures`.
    from hypergap.guidance import AscentInfeasible
    from hypergap.pipeline import stages
    from hypergap.validation import InputError

    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    out = tmp_path / "out"

    def infeasible(model, cfg):
        raise AscentInfeasible("not enough thrust at Mach 7.20 (shortfall 1.2e3 N)", mach=7.2)

    monkeypatch.setattr(stages, "make_plan", infeasible)
    assert main(["run", str(cfg), "--out", str(out), "--quiet"]) == 3
    results = json.loads((out / "results.json").read_text())
    assert results["failures"] == [{"stage": "ascent plan", "kind": "AscentInfeasible",
                                    "field": "phases",
                                    "reason": "not enough thrust at Mach 7.20 (shortfall "
                                              "1.2e3 N)"}]
    assert "not enough thrust at Mach 7.20" in (out / "report.html").read_text()
    assert json.loads((out / "manifest.json").read_text())["failures"] == results["failures"]
    assert "ascent plan could not complete" in capsys.readouterr().err
    first = (out / "results.json").read_text()

    def bad_input(model, cfg):
        raise InputError("ascent.phases", "ascent.phases: a bad value")

    monkeypatch.setattr(stages, "make_plan", bad_input)
    # the folder is up to date for the unchanged configuration and code: make the run compute
    monkeypatch.setattr("hypergap.pipeline.run.stored_run", lambda out, key: None)
    assert main(["run", str(cfg), "--out", str(out), "--quiet"]) == 2
    assert "ascent.phases" in capsys.readouterr().err
    assert (out / "results.json").read_text() == first    # the earlier outputs are untouched

    def bug(model, cfg):
        raise IndexError("a bug in a stage")

    monkeypatch.setattr(stages, "make_plan", bug)
    with pytest.raises(IndexError):
        main(["run", str(cfg), "--out", str(out), "--quiet"])


@pytest.mark.slow
def test_model_file_run_of_the_winged_cone_end_to_end(tmp_path):
    # issue 13: any coefficient model through the CLI.  Reference: the source's published
    # trim (Wang & Stengel 2000; examples/README.md) is level flight at Mach 15, 33.5 km with a
    # small positive alpha; the middle Table 2 point here is that condition.
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    out = tmp_path / "out"
    code = main(["run", "--model", str(root / "examples" / "winged_cone.toml"),
                 str(root / "examples" / "winged_cone_run.toml"), "--out", str(out), "--quiet"])
    results = json.loads((out / "results.json").read_text())
    assert code == 0 and results["failures"] == []
    assert results["surrogate"] is None and results["vehicle"]["name"].startswith("winged-cone")
    mid = results["trim_table"][2]
    assert (mid["mach"], mid["altitude_m"]) == pytest.approx((15.0, 33.5e3))
    assert mid["status"] == "OK" and 0.0 < mid["alpha_deg"] < 10.0   # inside the model domain
    assert mid["paper"] is None and mid["full_model"] is None
    assert results["ascent"]["completed"] and results["ascent"]["phases"]
    assert len(results["robustness"]["design_points"]) == 2
    html = (out / "report.html").read_text()
    assert "Not available for a model-file run" in html
    assert not (out / "mesh").exists() and (out / "model.toml").read_text().startswith("#")
