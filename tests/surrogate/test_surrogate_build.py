"""Database (chunking, failures, cache), end-to-end build, CLI stage outputs.

Reference for the end-to-end check: an exactly polynomial "model" whose structure lies in the
candidate sets must come back with held-out VAF = 100 % to rounding (least squares reproduces
functions in the span of its basis exactly; Golub & Van Loan, 4th ed., sec. 5.3).
"""

from __future__ import annotations

import argparse
import csv
import json

import numpy as np
import pytest

from hypergap.cli.surrogate import register
from hypergap.surrogate.build import SurrogateSettings, bounds_array, build_surrogate
from hypergap.surrogate.database import build_database, build_databases, evaluate_function
from hypergap.surrogate.modelfile import read_model_file
from hypergap.validation import InputError
from hypergap.vocabulary import AeroCoefficients, VehicleConstants

DEG = np.pi / 180
BOUNDS = {"alpha": (-DEG, 7 * DEG), "delta_e": (-10 * DEG, 25 * DEG), "mach": (5.5, 10.5),
          "phi": (0.0, 1.2), "altitude": (22000.0, 31000.0)}
VEHICLE = VehicleConstants(63500.0, 8.6e6, 334.73, 24.38, 2.1, 0.5)
SMALL = SurrogateSettings(n_samples=160, n_validation=50, lhs_outer=2, screening_iterations=16,
                          n_bootstrap=20, target_vaf=100.0)


def poly_model(X):
    a, d, m, p, h = np.asarray(X).T
    return AeroCoefficients(
        CL=0.02 + 2.5 * a + 0.5 * d + 18.0 * a / m - 3.4 / m**2 + 0.03 * p,
        CD=0.007 + 6.3 * a**2 + 0.86 * d**2 + 0.79 / m**2,
        Cm=-0.17 + 1.2 * a - 0.89 * d + 4.4 * a / m,
        CT=0.05 + 1.7 * a - 0.02 * m + 1.4e-6 * h * p * (1.5 - 0.05 * m),
    )


def test_evaluate_function_chunks_and_flags_failures(monkeypatch):
    # one worker: the calls are recorded in this process (tests/test_workers.py checks that
    # two workers give the same database)
    monkeypatch.setattr("hypergap.workers.available_workers", lambda: 1)
    X = np.column_stack([np.linspace(0, 0.1, 10), np.zeros(10), np.full(10, 6.0),
                         np.full(10, 0.5), np.full(10, 25000.0)])
    calls = []

    def f(P):
        calls.append(len(P))
        out = np.tile(P[:, :1], (1, 4))
        out[P[:, 0] > 0.095] = np.nan                  # the last point fails numerically
        return out

    seen = []
    V, ok = evaluate_function(f, X, chunk_size=4, progress=lambda d, t: seen.append((d, t)))
    assert calls == [4, 4, 2] and seen == [(4, 10), (8, 10), (10, 10)]
    assert ok.tolist() == [True] * 9 + [False]
    assert np.all(np.isnan(V[9])) and np.allclose(V[:9, 0], X[:9, 0])

    def g(P):
        if np.any(P[:, 0] > 0.05):
            if len(P) > 1:
                raise FloatingPointError("overflow")
            raise ZeroDivisionError
        return np.ones((len(P), 4))

    V, ok = evaluate_function(g, X, chunk_size=5)
    assert ok.tolist() == [True] * 5 + [False] * 5    # only the failing points flagged


def test_database_cache_round_trip(tmp_path):
    X = np.random.default_rng(0).uniform(size=(30, 5)) + [0, 0, 5, 0, 0]
    n_calls = []

    def f(P):
        n_calls.append(1)
        return poly_model(P)

    a = build_database(f, X, cache_dir=tmp_path, cache_key="k")
    b = build_database(f, X, cache_dir=tmp_path, cache_key="k")
    c = build_database(f, X, cache_dir=tmp_path, cache_key="other")
    assert not a.from_cache and b.from_cache and not c.from_cache
    assert len(n_calls) == 2
    np.testing.assert_array_equal(a.values, b.values)
    assert a.coefficient("CT").shape == (30,)
    (tmp_path / f"database-{a.key}.npz").write_bytes(b"garbage")   # unreadable: recompute
    assert not build_database(f, X, cache_dir=tmp_path, cache_key="k").from_cache


def test_databases_built_together_equal_each_built_alone(tmp_path):
    """build_databases evaluates the chunks of several databases in one pool; each database
    must be what build_database gives alone: the same chunks (a response that depends on its
    chunk shows it), values, flags, keys and cache files, and per-database progress."""
    rng = np.random.default_rng(1)
    Xs = [rng.uniform(size=(n, 5)) + [0, 0, 5, 0, 0] for n in (23, 9, 17)]

    def chunky(P):  # depends on the whole chunk: any other chunking changes the values
        out = poly_model(P).as_array().T + P[:, :1].mean()
        out[P[:, 0] > 0.97] = np.nan
        return out

    alone = [build_database(chunky, X, chunk_size=4, cache_key=str(i)) for i, X in enumerate(Xs)]
    seen = [[], [], []]
    build_database(chunky, Xs[1], chunk_size=4, cache_key="1", cache_dir=tmp_path)  # cached
    together = build_databases([(chunky, X, str(i)) for i, X in enumerate(Xs)], chunk_size=4,
                               cache_dir=tmp_path,
                               progress=[lambda d, n, i=i: seen[i].append((d, n))
                                         for i in range(3)])
    for a, b in zip(alone, together):
        np.testing.assert_array_equal(a.values, b.values)
        np.testing.assert_array_equal(a.valid, b.valid)
        assert a.key == b.key
    assert [db.from_cache for db in together] == [False, True, False]
    assert seen[0] == [(4, 23), (8, 23), (12, 23), (16, 23), (20, 23), (23, 23)]
    assert seen[1] == [(9, 9)] and seen[2][-1] == (17, 17)
    assert len(list(tmp_path.glob("database-*.npz"))) == 3


def test_build_recovers_polynomial_model_and_reports_table():
    stages = set()
    r = build_surrogate(poly_model, BOUNDS, SMALL,
                        progress=lambda s, d, t: stages.add(s))
    assert stages == {"sampling", "database", "validation", "screening", "fitting"}
    selected = [row for row in r.table if row.structure == "selected"]
    assert [row.coefficient for row in selected] == ["CL", "CD", "Cm", "CT"]
    for row in selected:
        assert row.vaf == pytest.approx(100.0, abs=1e-9), row
        assert row.msr < 1e-9
    assert r.screening["Cm"].ranking[0] in (0, 1)     # alpha or delta_e dominate Cm
    mf = r.model_file(VEHICLE)
    X = r.validation.points
    np.testing.assert_allclose(mf.evaluate(*X.T).as_array(), poly_model(X).as_array(),
                               atol=1e-10)


def test_screening_func_samples_the_screening_points_only(tmp_path, monkeypatch):
    """``screening_func`` (the same four coefficients, e.g. without rates) is evaluated at the
    IFFD points and nowhere else; the screening and fits equal those of ``func`` alone."""
    monkeypatch.setattr("hypergap.workers.available_workers", lambda: 1)  # calls seen here
    seen = []

    def screening(X):
        seen.append(np.array(X))
        return poly_model(X)

    ref = build_surrogate(poly_model, BOUNDS, SMALL)
    r = build_surrogate(poly_model, BOUNDS, SMALL, screening_func=screening, cache_dir=tmp_path,
                        cache_key="k")
    n_iffd = sum(x.shape[0] for x in seen)
    assert n_iffd == SMALL.screening_iterations * 16   # the IFFD runs only (16 per iteration)
    for k in ("CL", "CD", "Cm", "CT"):
        np.testing.assert_array_equal(r.screening[k].ranking, ref.screening[k].ranking)
        assert r.fits[k].terms == ref.fits[k].terms
    assert len(list(tmp_path.glob("database-*.npz"))) == 3   # its own cache entry


def test_bounds_validation():
    with pytest.raises(InputError, match="mach"):
        bounds_array({**BOUNDS, "mach": (0.0, 5.0)})
    with pytest.raises(InputError, match="missing"):
        bounds_array({k: v for k, v in BOUNDS.items() if k != "phi"})
    with pytest.raises(InputError, match="unknown"):
        bounds_array({**BOUNDS, "beta": (0, 1)})


def test_cli_parser_registers_subcommand():
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["surrogate", "run.toml", "--out", "d", "--method", "trust-region"])
    assert args.config == "run.toml" and args.out == "d" and callable(args.handler)
    with pytest.raises(SystemExit):
        parser.parse_args(["surrogate", "--out", "d", "--method", "magic"])


def test_cli_handler_on_the_default_vehicle(tmp_path):
    """Integration: the subcommand on the packaged default vehicle (small sample counts)."""
    from hypergap.model.full import FullModel
    from hypergap.surrogate.metrics import fit_metrics

    cfg = tmp_path / "run.toml"
    cfg.write_text("[database]\nsamples = 80\nvalidation_samples = 30\n"
                   "[surrogate]\nscreening_iterations = 16\n")
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["surrogate", str(cfg), "--out", str(tmp_path / "o"), "--quiet"])
    assert args.handler(args) == 0
    for k in ("CL", "CD", "Cm", "CT"):
        assert (tmp_path / "o" / f"fit_{k}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert list(csv.DictReader((tmp_path / "o" / "table1.csv").open()))[0]["coefficient"] == "CL"
    mf = read_model_file(tmp_path / "o" / "model.toml")
    full = FullModel.from_config(None)
    assert mf.vehicle == full.vehicle_constants
    doc = json.loads((tmp_path / "o" / "table1.json").read_text())
    # the held-out metrics of the table, recomputed from the written file and the cached
    # held-out database (30 points), agree: write -> read -> evaluate is exact
    dbs = []
    for path in (tmp_path / "o" / ".cache" / "database").glob("*.npz"):
        with np.load(path) as d:
            dbs.append({k: d[k] for k in d.files})
    (val,) = [d for d in dbs if d["points"].shape[0] == 30]
    ok = val["valid"]
    got = mf.evaluate(*val["points"][ok].T).as_array()
    for j, name in enumerate(("CL", "CD", "Cm", "CT")):
        row = next(r for r in doc["table"]
                   if r["coefficient"] == name and r["structure"] == "selected")
        m = fit_metrics(val["values"][ok, j], got[j])
        assert m.vaf == pytest.approx(row["vaf"], rel=1e-12)
        assert m.rmse == pytest.approx(row["rmse"], rel=1e-9)
    assert mf.provenance["n_samples"] == 80


def test_cli_cache_key_is_the_vehicle_content_hash():
    """The key follows the vehicle text, the packaged default included (issue 12)."""
    import dataclasses
    from importlib import resources

    import hypergap
    from hypergap.config import load_run_config
    from hypergap.hashing import content_hash
    from hypergap.model.full import DEFAULT_RATE_METHOD
    from hypergap.pipeline.surrogate_stage import FULL_MODEL_REVISION, vehicle_hash

    cfg = load_run_config(None)
    default_text = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
    assert cfg.vehicle_text == default_text
    key = vehicle_hash(cfg)   # the database cache key of hypergap run and hypergap surrogate
    assert key == content_hash("vehicle", default_text, hypergap.__version__,
                               FULL_MODEL_REVISION, DEFAULT_RATE_METHOD.value)
    # the rate method is part of the key: the difference method's CL_q, Cm_q differ from the
    # analytic ones at its truncation, so the two never share a database
    assert key != content_hash("vehicle", default_text, hypergap.__version__,
                               FULL_MODEL_REVISION, "difference")
    edited = dataclasses.replace(cfg, vehicle_text=default_text.replace("length = 30.0",
                                                                       "length = 30.5"))
    assert edited.vehicle_text != default_text
    assert vehicle_hash(edited) != key


def test_cli_edited_vehicle_recomputes_the_database(tmp_path):
    """Integration: same cache folder, edited vehicle file -> new databases, new model file."""
    from importlib import resources

    text = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
    vehicle = tmp_path / "vehicle.toml"
    vehicle.write_text(text)
    cfg = tmp_path / "run.toml"
    cfg.write_text(f"[run]\nvehicle = '{vehicle}'\n[database]\nsamples = 60\n"
                   "validation_samples = 20\n[surrogate]\nscreening_iterations = 8\n")
    cache = tmp_path / "cache"
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))

    def run(out):
        args = parser.parse_args(["surrogate", str(cfg), "--out", str(tmp_path / out),
                                  "--cache", str(cache), "--quiet", "--no-plots"])
        assert args.handler(args) == 0
        return (sorted(p.name for p in (cache / "database").glob("*.npz")),
                read_model_file(tmp_path / out / "model.toml"))

    first, mf1 = run("a")
    again, _ = run("b")
    assert again == first  # unchanged vehicle: the cached databases are reused
    assert text.count("length = 30.0") == 1
    vehicle.write_text(text.replace("length = 30.0", "length = 31.0"))
    edited, mf2 = run("c")
    assert set(first) < set(edited)  # new databases beside the old ones
    assert mf2.vehicle != mf1.vehicle
