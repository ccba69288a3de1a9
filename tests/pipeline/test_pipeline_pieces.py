"""Small pieces of the pipeline: Bryson weights, trim trends, boundary bookkeeping."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from hypergap.analysis import Axis, MarginBoundary
from hypergap.atmosphere import standard_atmosphere
from hypergap.config import load_run_config
from hypergap.pipeline.results import _boundary, dynamic_pressure_change, sensitivity
from hypergap.pipeline.stages import control_weights, table_points, trim_trends


def test_control_weights_are_bryson_inverse_squares():
    # Bryson & Ho (1975), section 5.4: Q_ii = 1 / x_i,max^2, R_jj = 1 / u_j,max^2
    cfg = load_run_config()
    q, r = control_weights(cfg)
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


ALT = MarginBoundary(Axis.ALTITUDE, 800.0, math.inf, 1.0, 5e3, (False, True), 12)
VEL = MarginBoundary(Axis.VELOCITY, 300.0, 200.0, 0.5, 800.0, (False, False), 9)


def test_boundaries_from_typed_results():
    alt = _boundary(ALT)
    assert alt["value"] == 800.0 and alt["decrease"] is None  # null = not found (inf)
    assert _boundary(VEL)["value"] == 200.0
    # q = rho V^2 / 2 with US 1976 density: +800 m and -200 m/s from the design point
    rho0, rho1 = (standard_atmosphere(h).density for h in (25e3, 25.8e3))
    assert dynamic_pressure_change(ALT, 2000.0, 25e3) == pytest.approx(rho1 / rho0 - 1)
    assert dynamic_pressure_change(VEL, 2000.0, 25e3) == pytest.approx((1800 / 2000) ** 2 - 1)


def test_table_points_of_the_default_envelope_are_the_papers_table2():
    # Liu et al. 2023, Table 2: Mach 6 / 25 km ... Mach 10 / 29 km, 1 km and Mach 1 apart
    pts = table_points(load_run_config())
    # flattened: pytest.approx does not compare nested tuples
    assert [x for m, h, _ in pts for x in (m, h)] == pytest.approx(
        [6.0, 25e3, 7.0, 26e3, 8.0, 27e3, 9.0, 28e3, 10.0, 29e3], abs=1e-9)
    assert pts[0][2] == pytest.approx((2.1645, 14.4488, 0.391))
    other = table_points(load_run_config(overrides={"envelope.mach": [13.0, 17.0],
                                                    "database.mach": [5.0, 18.0]}))
    assert all(p is None for _, _, p in other)


def test_sensitivity_uses_the_envelope_half_ranges():
    env = SimpleNamespace(altitude=(25e3, 29e3), velocity=(1800.0, 3000.0))
    s = sensitivity(800.0, 210.0, env)
    assert s["altitude_boundary_normalized"] == pytest.approx(0.4)
    assert s["velocity_boundary_normalized"] == pytest.approx(0.35)
    assert s["more_sensitive_to"] == "velocity"
    assert sensitivity(None, None, env)["more_sensitive_to"] is None
    assert sensitivity(500.0, None, env)["more_sensitive_to"] == "altitude"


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


def test_table2_trims_the_papers_points_at_mach_times_us1976_speed_of_sound():
    # V = M a(h) with a from US Standard Atmosphere 1976 (a = 298.39 m/s at 25 km geometric,
    # 301.05 m/s at 29 km, NOAA-S/T 76-1562 Table I); each row trimmed strictly inside the
    # bounds (status OK), and the vectorized sequence agrees with one scalar trim per point to
    # 1e-8 rad (the trim tolerance is a scaled residual of 1e-9, docs/dynamics.md)
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parents[1] / "guidance"))
    from toy_vehicle import toy_model

    from hypergap.dynamics import trim
    from hypergap.pipeline.stages import table2, trim_bounds

    model, cfg = toy_model(), load_run_config()
    rows = table2(model, cfg, modes=False)
    assert [r.mach for r in rows] == pytest.approx([6.0, 7.0, 8.0, 9.0, 10.0], abs=1e-12)
    assert rows[0].point.velocity == pytest.approx(6.0 * 298.39, rel=2e-5)
    assert rows[-1].point.velocity == pytest.approx(10.0 * 301.05, rel=2e-5)
    for r in rows:
        assert r.point.ok and r.modes is None and r.paper is not None
        one = trim(model, r.point.velocity, r.altitude, bounds=trim_bounds(cfg))
        assert np.allclose([r.point.alpha, r.point.delta_e, r.point.phi],
                           [one.alpha, one.delta_e, one.phi], atol=1e-8)
