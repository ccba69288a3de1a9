"""Small pieces of the pipeline: Bryson weights, trim trends, boundary bookkeeping."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from hypergap.atmosphere import standard_atmosphere
from hypergap.config import load_run_config
from hypergap.pipeline.outputs import _boundary, _dynamic_pressure_change, _sensitivity
from hypergap.pipeline.stages import bryson_weights, trim_trends


def test_bryson_weights_are_inverse_squares():
    # Bryson & Ho (1975), section 5.4: Q_ii = 1 / x_i,max^2, R_jj = 1 / u_j,max^2
    cfg = load_run_config()
    q, r = bryson_weights(cfg)
    c = cfg.control
    np.testing.assert_allclose(np.diag(q), [c.max_velocity_error_mps**-2,
                                            c.max_altitude_error_m**-2,
                                            c.max_velocity_integral**-2,
                                            c.max_altitude_integral**-2])
    np.testing.assert_allclose(np.diag(r), [(5 * math.pi / 180) ** -2, 0.2**-2])


def test_trim_trends_count_cells():
    mach = np.array([6.0, 7.0, 8.0])
    alt = np.array([25e3, 26e3])
    alpha = np.array([[3.0, 4.0], [2.0, 3.0], [1.0, 2.0]])  # up with h, down with M
    phi = np.array([[0.5, 0.4], [0.6, 0.5], [0.7, 0.6]])    # the opposite
    ok = np.ones_like(alpha, dtype=bool)
    ok[2, 1] = False                                          # an untrimmed point drops out
    alpha[2, 1] = -50.0                                       # (its value must not count)
    table = SimpleNamespace(ok=ok, alpha=alpha, delta_e=alpha, phi=phi, mach=mach,
                            altitude=alt)
    tr = trim_trends(table)
    assert tr["alpha"] == {"rises_with_altitude": 1.0, "falls_with_mach": 1.0}
    phi2 = phi.copy()
    phi2[0, 1] = 0.9                                          # one cell rises with altitude
    tr2 = trim_trends(SimpleNamespace(ok=ok, alpha=alpha, delta_e=alpha, phi=phi2))
    assert tr2["phi"]["rises_with_altitude"] == pytest.approx(1 / 2)
    assert tr["phi"]["rises_with_altitude"] == 0.0 and tr["phi"]["falls_with_mach"] == 0.0


META = {"velocity": 2000.0, "altitude": 25e3,
        "boundaries": {"altitude": {"increase": 800.0, "decrease": None, "precision": 1.0,
                                    "max_deviation": 5e3, "limited_by_trim": [False, True]},
                       "velocity": {"increase": 300.0, "decrease": 200.0, "precision": 0.5,
                                    "max_deviation": 800.0,
                                    "limited_by_trim": [False, False]}}}


def test_boundaries_from_cached_meta():
    alt = _boundary(META, "altitude")
    assert alt["value"] == 800.0 and alt["decrease"] is None  # null = not found (inf)
    assert _boundary(META, "velocity")["value"] == 200.0
    # q = rho V^2 / 2 with US 1976 density: +800 m and -200 m/s from the design point
    rho0, rho1 = (standard_atmosphere(h).density for h in (25e3, 25.8e3))
    assert _dynamic_pressure_change(META, "altitude") == pytest.approx(rho1 / rho0 - 1)
    assert _dynamic_pressure_change(META, "velocity") == pytest.approx((1800 / 2000) ** 2 - 1)


def test_sensitivity_uses_the_envelope_half_ranges():
    env = SimpleNamespace(altitude=(25e3, 29e3), velocity=(1800.0, 3000.0))
    s = _sensitivity(800.0, 210.0, env)
    assert s["altitude_boundary_normalized"] == pytest.approx(0.4)
    assert s["velocity_boundary_normalized"] == pytest.approx(0.35)
    assert s["more_sensitive_to"] == "velocity"
    assert _sensitivity(None, None, env)["more_sensitive_to"] is None
    assert _sensitivity(500.0, None, env)["more_sensitive_to"] == "altitude"


def test_finalize_replaces_the_previous_set_of_outputs(tmp_path):
    import json

    from hypergap.pipeline.outputs import finalize

    out = tmp_path / "out"
    staging = out / ".staging"
    (staging / "tables").mkdir(parents=True)
    (staging / "tables" / "a.csv").write_text("1")
    (staging / "tables" / "b.csv").write_text("2")
    finalize(staging, out, {"x": 1}, {"m": 1})
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(manifest["files"]) == ["results.json", "tables/a.csv", "tables/b.csv"]
    assert manifest["generator"] == "hypergap" and manifest["m"] == 1
    (out / "notes.txt").write_text("the user's own file")
    (staging / "tables").mkdir(parents=True)
    (staging / "tables" / "a.csv").write_text("3")
    finalize(staging, out, {"x": 2}, {"m": 2})
    assert (out / "tables" / "a.csv").read_text() == "3"
    assert not (out / "tables" / "b.csv").exists()      # stale output of the first run
    assert (out / "notes.txt").read_text() == "the user's own file"
    assert not staging.exists()
    assert json.loads((out / "results.json").read_text()) == {"x": 2}
