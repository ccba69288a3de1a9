"""``hypergap export jsbsim``: JSBSim (an independent 6-DOF simulator) flies the exported model.

Earth model (stated): the exported planet is a non-rotating sphere, R = 6,356,766 m,
GM = g0 R^2, J2 = 0; the trim is computed in hypergap's flat-Earth equations with the effective
gravity g(h) - V^2/(R + h) (exact vertical balance of level flight on that sphere).  What is left
is the turning of the local horizontal, V/(R + h) = 2.8e-4 rad/s at Mach 6, 25 km.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsbsim
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hypergap.cli import main
from hypergap.dynamics import derivatives
from hypergap.export.jsbsim import (
    PLANET_RADIUS,
    effective_gravity,
    export_jsbsim,
    trim_for_jsbsim,
)
from hypergap.surrogate.modelfile import read_model_file
from hypergap.units import FT, LBF

MODEL = Path(__file__).with_name("model_mach6.toml")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("jsb")
    rc = main(["export", "jsbsim", "--model", str(MODEL), "--out", str(out)])
    assert rc == 0
    return out


def load(root: Path):
    """What an outside script does: only DIR, trim.json and the documented property names."""
    t = json.loads((root / "trim.json").read_text())
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.disable_output()
    assert fdm.load_model("hypergap")
    assert fdm.load_ic("trim", True)
    fdm["fcs/elevator-pos-rad"] = t["delta_e_rad"]
    fdm["fcs/equivalence-ratio"] = t["phi"]
    assert fdm.run_ic()
    fdm["fcs/elevator-pos-rad"] = t["delta_e_rad"]
    fdm["fcs/equivalence-ratio"] = t["phi"]
    return fdm, t


def state(fdm):
    return (fdm["position/h-sl-meters"], fdm["velocities/vt-fps"] * FT, fdm["aero/alpha-rad"],
            fdm["velocities/q-rad_sec"])


def hold_trim(root: Path, seconds: float = 2.0):
    """Fly the trim of ``root`` in JSBSim for ``seconds`` and check the issue #18 bounds:
    |dh| < 2 m, |dV| < 0.5 m/s, |d alpha| < 0.1 deg.  Returns (h0, V0, alpha0) and the
    history of :func:`state`."""
    fdm, _ = load(root)
    h0, v0, a0, _ = state(fdm)
    hist = []
    while fdm.get_sim_time() < seconds - 1e-9:
        assert fdm.run()
        hist.append(state(fdm))
    hist = np.array(hist)
    assert np.max(np.abs(hist[:, 0] - h0)) < 2.0
    assert np.max(np.abs(hist[:, 1] - v0)) < 0.5
    assert np.max(np.abs(hist[:, 2] - a0)) < math.radians(0.1)
    return (h0, v0, a0), hist


def test_files_and_trim_json(exported):
    for rel in ("aircraft/hypergap/hypergap.xml", "aircraft/hypergap/trim.xml", "trim.json",
                "output.xml"):
        assert (exported / rel).is_file()
    t = json.loads((exported / "trim.json").read_text())
    for key in ("mach", "altitude_m", "velocity_mps", "alpha_rad", "delta_e_rad", "phi",
                "gamma_rad"):
        assert math.isfinite(t[key])
    assert t["mach"] == pytest.approx(6.0, rel=1e-12)
    assert t["altitude_m"] == pytest.approx(25_000.0, rel=1e-12)
    # US 1976 at 25 km: a = sqrt(1.4 * 287.05287 * 221.552) = 298.39 m/s
    assert t["velocity_mps"] == pytest.approx(6.0 * 298.389, rel=1e-5)


def test_functions_are_the_polynomials(exported):
    # JSBSim's force functions at its own state equal q S C of the model file at that state
    # (exact translation: agreement to double round-off, 1e-12 relative), and JSBSim's
    # dynamic pressure agrees with US 1976 (our atmosphere) to 1e-4 (its constants' rounding).
    # Compared right after run_ic: JSBSim evaluates its functions at the start of a step, so
    # after run() the properties of the state are one integration step ahead of the forces.
    fdm, t = load(exported)
    mf = read_model_file(MODEL)
    alpha, de = fdm["aero/alpha-rad"], fdm["fcs/elevator-pos-rad"]
    mach, h = fdm["velocities/mach"], fdm["position/h-sl-ft"] * FT
    c = mf.evaluate(alpha, de, mach, t["phi"], h)
    qbar_psf = fdm["aero/qbar-psf"]
    # JSBSim converts the metric attributes with constants rounded to ~9 digits
    s_ft2, c_ft = fdm["metrics/Sw-sqft"], fdm["metrics/cbarw-ft"]
    assert s_ft2 == pytest.approx(mf.vehicle.reference_area / FT**2, rel=1e-8)
    assert c_ft == pytest.approx(mf.vehicle.reference_length / FT, rel=1e-8)
    assert fdm["aero/hypergap/lift-lbs"] == pytest.approx(qbar_psf * s_ft2 * c.CL, rel=1e-12)
    assert fdm["aero/hypergap/drag-lbs"] == pytest.approx(qbar_psf * s_ft2 * c.CD, rel=1e-12)
    assert fdm["aero/hypergap/pitch-lbsft"] == pytest.approx(
        qbar_psf * s_ft2 * c_ft * c.Cm, rel=1e-12)
    assert fdm["propulsion/hypergap/thrust-lbs"] == pytest.approx(
        qbar_psf * mf.vehicle.capture_area / FT**2 * c.CT, rel=1e-12)
    from hypergap.atmosphere import standard_atmosphere

    rho = float(standard_atmosphere(h).density)
    v = fdm["velocities/vt-fps"] * FT
    assert qbar_psf * (LBF / FT**2) == pytest.approx(0.5 * rho * v**2, rel=1e-4)
    # the planet: g = GM / r^2 (to JSBSim's M -> FT conversion constants, 1e-8)
    assert fdm["accelerations/gravity-ft_sec2"] * FT == pytest.approx(
        9.80665 * (PLANET_RADIUS / (PLANET_RADIUS + h)) ** 2, rel=1e-8)


def test_trim_holds_in_jsbsim(exported):
    # Issue #18 bounds over 2 s: |dh| < 2 m, |dV| < 0.5 m/s, |d alpha| < 0.1 deg.
    (h0, v0, a0), hist = hold_trim(exported)
    # and much tighter than the bounds (measured 0.06 m, 6 mm/s, 0.008 deg): the residual is
    # the curvature term V t / r that the flat trim does not see
    v_over_r = v0 / (PLANET_RADIUS + h0)
    assert np.max(np.abs(hist[:, 2] - a0)) < 2.0 * v_over_r * 2.0


def _doublet(t, trim_de, amp):
    return trim_de + (amp if 0.5 <= t < 1.5 else (-amp if 1.5 <= t < 2.5 else 0.0))


def test_doublet_matches_hypergap_simulation(exported):
    # A 1 deg elevon doublet (+1 deg on [0.5, 1.5) s, -1 deg on [1.5, 2.5) s) from trim, 3 s.
    # hypergap: the EOM of hypergap.dynamics (flat Earth, g = g_eff) integrated by solve_ivp
    # (RK45, rtol 1e-10); JSBSim: its own 6-DOF integration at 960 Hz.  Tolerance: 1 % of the
    # peak alpha and q excursions plus the curvature offset V t / r of the local horizontal
    # (the one modelled difference); measured errors are printed for the report.
    mf = read_model_file(MODEL)
    trim_pt, model = trim_for_jsbsim(mf)
    amp = math.radians(1.0)
    fdm, t = load(exported)
    # JSBSim's default 120 Hz Adams-Bashforth steps smear the elevon steps (alpha peak 0.036
    # deg lower than at 1920 Hz): run at 960 Hz so the comparison sees the models, not the step
    fdm.set_dt(1.0 / 960.0)
    times, js = [0.0], [state(fdm)]
    while fdm.get_sim_time() < 3.0 - 1e-9:
        # the elevon for the coming step, from the time at its start (zero-order hold)
        fdm["fcs/elevator-pos-rad"] = _doublet(fdm.get_sim_time() + 1e-9, t["delta_e_rad"], amp)
        assert fdm.run()
        times.append(fdm.get_sim_time())
        js.append(state(fdm))
    times, js = np.array(times), np.array(js)

    x0 = np.array([trim_pt.altitude_m, trim_pt.velocity_mps, trim_pt.alpha_rad,
                   trim_pt.alpha_rad, 0.0])
    edges = [0.0, 0.5, 1.5, 2.5, 3.0]
    ours_t, ours_x = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        u = np.array([_doublet(0.5 * (a + b), trim_pt.delta_e_rad, amp), trim_pt.phi])
        sol = solve_ivp(lambda _t, x, u=u: derivatives(model, x, u), (a, b), x0,
                        rtol=1e-10, atol=1e-12, dense_output=True)
        sel = (times >= a) & (times <= b)
        ours_t.append(times[sel])
        ours_x.append(sol.sol(times[sel]).T)
        x0 = sol.y[:, -1]
    ours_t = np.concatenate(ours_t)
    ours_x = np.concatenate(ours_x)
    _, idx = np.unique(ours_t, return_index=True)
    ours_x = ours_x[idx]
    assert ours_x.shape[0] == times.size

    alpha_err = np.max(np.abs(js[:, 2] - ours_x[:, 2]))
    q_err = np.max(np.abs(js[:, 3] - ours_x[:, 4]))
    alpha_peak = np.max(np.abs(ours_x[:, 2] - trim_pt.alpha_rad))
    q_peak = np.max(np.abs(ours_x[:, 4]))
    assert alpha_peak > math.radians(0.05) and q_peak > math.radians(0.1)  # a real response
    v_over_r = trim_pt.velocity_mps / (PLANET_RADIUS + trim_pt.altitude_m)
    print(f"doublet: max |alpha err| {math.degrees(alpha_err):.4g} deg of peak "
          f"{math.degrees(alpha_peak):.4g} deg; max |q err| {math.degrees(q_err):.4g} deg/s of "
          f"peak {math.degrees(q_peak):.4g} deg/s")
    assert alpha_err < 0.01 * alpha_peak + v_over_r * 3.0
    assert q_err < 0.01 * q_peak + v_over_r


def test_effective_gravity_limits():
    # exact limits: at V = 0 it is g0 R^2 / r^2; at the circular-orbit speed sqrt(GM / r) it is 0
    r = PLANET_RADIUS + 25e3
    assert effective_gravity(0.0, 25e3) == pytest.approx(9.80665 * (PLANET_RADIUS / r) ** 2,
                                                         rel=1e-14)
    v_orbit = math.sqrt(9.80665 * PLANET_RADIUS**2 / r)
    assert abs(effective_gravity(v_orbit, 25e3)) < 1e-12


@pytest.mark.parametrize(
    "args, needle",
    [
        (["run.toml"], "does not exist"),
        (["--model", str(MODEL), "--mach", "nan"], "--mach"),
        (["--model", str(MODEL), "--mach", "30"], "[1.5, 25]"),
        (["--model", str(MODEL), "--altitude-km", "inf"], "--altitude-km"),
        (["--model", str(MODEL), "--mach", "15"], "does not trim"),
        (["--model", "/nonexistent/model.toml"], "model.toml"),
    ],
)
def test_cli_bad_input_exits_2(tmp_path, capsys, args, needle):
    rc = main(["export", "jsbsim", *args, "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and needle in err


def test_export_refuses_a_non_model(tmp_path):
    from hypergap.validation import InputError

    with pytest.raises(InputError, match="ModelFile"):
        export_jsbsim({"CL": 1}, tmp_path)


# --- hypergap export jsbsim CONFIG: the pipeline's surrogate stage, exported ------------------

#: A small run configuration (few database samples: the fit is coarse, but it is a model, and
#: the checks below hold for any model): the trim condition comes from its [export] table.
SMALL_RUN = """\
[database]
samples = 60
validation_samples = 20

[surrogate]
screening_iterations = 8
max_terms = 12

[export]
mach = 6.5
altitude_km = 26.0
"""


@pytest.fixture(scope="module")
def config_export(tmp_path_factory):
    d = tmp_path_factory.mktemp("cfg")
    cfg = d / "small.toml"
    cfg.write_text(SMALL_RUN)
    rc = main(["export", "jsbsim", str(cfg), "--out", str(d / "jsb"), "--cache",
               str(d / "cache"), "--quiet"])
    assert rc == 0
    return d, cfg


def _trim(root: Path) -> dict:
    return json.loads((root / "trim.json").read_text())


def test_config_route_trims_at_the_configured_condition(config_export):
    d, _ = config_export
    t = _trim(d / "jsb")
    # the configured numbers pass through a float parse and a km -> m scaling only
    assert t["mach"] == pytest.approx(6.5, rel=1e-15)
    assert t["altitude_m"] == pytest.approx(26_000.0, rel=1e-15)
    assert not (d / "jsb" / ".cache").exists()       # --cache was used, not OUT/.cache


def test_config_route_shares_the_surrogate_stage_and_its_cache(config_export, capsys):
    d, cfg = config_export
    cache = str(d / "cache")
    # `hypergap surrogate` (the stage `hypergap run` runs) finds the stage export computed
    capsys.readouterr()
    assert main(["surrogate", str(cfg), "--out", str(d / "sur"), "--cache", cache,
                 "--no-plots", "--verbose"]) == 0
    assert "surrogate: cached" in capsys.readouterr().err
    # a flag overrides the [export] table, and the trim condition is not part of the key
    assert main(["export", "jsbsim", str(cfg), "--mach", "7", "--out", str(d / "jsb7"),
                 "--cache", cache, "--verbose"]) == 0
    assert "surrogate: cached" in capsys.readouterr().err
    assert _trim(d / "jsb7")["mach"] == pytest.approx(7.0, rel=1e-15)
    # the surrogate command's model file, exported with --model at the same condition, gives
    # the same trim: one model (the TOML round trip is exact, so only the Newton iteration's
    # last-digit noise is allowed: rel 1e-9)
    assert main(["export", "jsbsim", "--model", str(d / "sur" / "model.toml"), "--mach", "6.5",
                 "--altitude-km", "26", "--out", str(d / "jsb2"), "--quiet"]) == 0
    a, b = _trim(d / "jsb"), _trim(d / "jsb2")
    for key in ("velocity_mps", "alpha_rad", "delta_e_rad", "phi", "gravity_mps2"):
        assert a[key] == pytest.approx(b[key], rel=1e-9, abs=1e-12), key


def test_config_route_trim_is_an_equilibrium_in_jsbsim(config_export):
    # JSBSim (an independent simulator) at trim.xml with the trim controls: the only rate left
    # is the stated Earth-model difference, the turning of the local horizontal: alpha-dot =
    # V/(R + h) (docs/jsbsim.md), and h-dot = 0.  Not the 2-s hold of the --model test: the
    # vehicle is open-loop unstable (the default run's own model drifts 0.07 deg in alpha in
    # 2 s and departs within 10 s), and this coarse 60-sample fit more so (0.105 deg in 2 s).
    d, _ = config_export
    fdm, t = load(d / "jsb")
    assert fdm.run()
    v_over_r = t["velocity_mps"] / (PLANET_RADIUS + t["altitude_m"])
    # one JSBSim step (120 Hz): measured 8e-5 relative; 1e-3 leaves room for the step's
    # pitch acceleration (measured 6e-6 rad/s^2, i.e. 5e-8 rad/s per step)
    assert fdm["aero/alphadot-rad_sec"] == pytest.approx(v_over_r, rel=1e-3)
    assert abs(fdm["velocities/h-dot-fps"] * FT) < 1e-3          # [m/s]; measured 4e-7
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1e-4        # measured 6e-6


def test_the_printed_jsbsim_command_flies_as_written(tmp_path):
    # the README's two commands, as a user types them: a relative --out, then the `jsbsim`
    # executable (PyPI jsbsim, the test extra) with the command the export printed
    import os
    import shlex
    import shutil
    import subprocess
    import sys

    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[2] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.run([sys.executable, "-m", "hypergap", "export", "jsbsim", "--model",
                           str(MODEL), "--out", "jsb"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    line = next(x for x in proc.stdout.splitlines() if x.startswith("fly it: "))
    argv = shlex.split(line[len("fly it: "):])
    assert argv[0] == "jsbsim" and shutil.which("jsbsim"), "the jsbsim executable"
    run = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    with open(tmp_path / "jsb" / "hypergap.csv") as f:
        header = f.readline().strip().split(",")
    rows = np.loadtxt(tmp_path / "jsb" / "hypergap.csv", delimiter=",", skiprows=1)
    h = rows[:, header.index("/fdm/jsbsim/position/h-sl-meters")]
    assert rows[-1, header.index("Time")] == pytest.approx(2.0, abs=0.05)  # --end=2, 20 Hz
    assert np.max(np.abs(h - h[0])) < 2.0                      # issue #18's altitude bound


def test_rate_terms_and_the_local_correction_fly_in_jsbsim(tmp_path):
    # a format-3 model (pitch-rate terms and a corridor correction around the trim): JSBSim's
    # force functions at a pitching state equal q S C(x, q_hat) of the model file, C with
    # every part (exact translation, 1e-12 relative as above)
    from hypergap.surrogate.modelfile import dumps_model_file

    from ._models import model_with_rates_and_correction

    mf = model_with_rates_and_correction()
    path = tmp_path / "model3.toml"
    path.write_text(dumps_model_file(mf))
    assert read_model_file(path).correction is not None
    out = tmp_path / "jsb"
    assert main(["export", "jsbsim", "--model", str(path), "--out", str(out)]) == 0
    t = json.loads((out / "trim.json").read_text())
    fdm = jsbsim.FGFDMExec(str(out))
    fdm.set_debug_level(0)
    fdm.disable_output()
    assert fdm.load_model("hypergap") and fdm.load_ic("trim", True)
    fdm["ic/q-rad_sec"] = 0.02
    fdm["fcs/elevator-pos-rad"] = t["delta_e_rad"]
    fdm["fcs/equivalence-ratio"] = t["phi"]
    assert fdm.run_ic()
    q, v = fdm["velocities/q-rad_sec"], fdm["velocities/vt-fps"]
    assert q == pytest.approx(0.02, rel=1e-6)
    q_hat = q * fdm["metrics/cbarw-ft"] / (2.0 * v)
    assert fdm["aero/hypergap/q-hat"] == pytest.approx(q_hat, rel=1e-12)
    alpha, de = fdm["aero/alpha-rad"], fdm["fcs/elevator-pos-rad"]
    mach, h = fdm["velocities/mach"], fdm["position/h-sl-ft"] * FT
    c = mf.evaluate(alpha, de, mach, t["phi"], h, q_hat=q_hat)
    plain = mf.evaluate(alpha, de, mach, t["phi"], h)  # the rate terms matter at this q
    assert abs(float(c.Cm) - float(plain.Cm)) > 1e-5
    corr = mf.correction.values(alpha, de, mach, t["phi"], h)  # and the correction is active
    assert abs(float(corr[..., 3])) > 1e-4
    qs = fdm["aero/qbar-psf"] * fdm["metrics/Sw-sqft"]
    assert fdm["aero/hypergap/lift-lbs"] == pytest.approx(qs * c.CL, rel=1e-12)
    assert fdm["aero/hypergap/drag-lbs"] == pytest.approx(qs * c.CD, rel=1e-12)
    assert fdm["aero/hypergap/pitch-lbsft"] == pytest.approx(
        qs * fdm["metrics/cbarw-ft"] * c.Cm, rel=1e-12)
    assert fdm["propulsion/hypergap/thrust-lbs"] == pytest.approx(
        fdm["aero/qbar-psf"] * mf.vehicle.capture_area / FT**2 * c.CT, rel=1e-12)
