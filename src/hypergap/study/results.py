"""The study's outputs: table (Parquet, CSV), summary with sensitivity indices, best designs.

Sensitivity indices (``study.json`` ``sensitivity``), per metric whose every sample is finite:

* ``sobol``: first-order S1 and total-order ST indices with 95 % bootstrap intervals
  (Saltelli 2002; Saltelli et al. 2010, Comput. Phys. Commun. 181, 259; SALib
  ``SALib.analyze.sobol``);
* ``morris``: mu* (mean absolute elementary effect) and sigma (Morris 1991; Campolongo et al.
  2007; SALib ``SALib.analyze.morris``).

* ``lhs`` and ``grid``: standardized regression coefficients SRC_i = b_i s(x_i) / s(y) of
  the least-squares fit y ~ b_0 + sum_i b_i x_i, with its coefficient of determination R^2
  (for independent inputs sum_i SRC_i^2 = R^2, and SRC_i^2 is the share of the variance of y
  that x_i explains linearly; it is meaningful when R^2 is near 1), and Spearman's rank
  correlation rho_i of x_i with y, which measures monotone, not only linear, dependence
  (Saltelli et al. 2008, *Global Sensitivity Analysis: The Primer*, Wiley, section 1.2.5;
  Helton & Davis 2003, Reliab. Eng. Syst. Saf. 81, 23, section 6; Spearman 1904).
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np

from hypergap.fileio import atomic_write_bytes, atomic_write_text
from hypergap.study.config import Method, StudyConfig
from hypergap.study.design import MORRIS_LEVELS, salib_problem, set_toml_value, variant_text
from hypergap.study.evaluate import Status, metric_columns

__all__ = ["best_designs", "regression_indices", "sensitivity", "summary", "table_columns",
           "write_table", "write_variants"]

#: Metrics ranked for the best designs: larger is better.
RANK_BY = "ncsm_ascent_start"


def _stage_column(stage: str) -> str:
    return "seconds_" + stage.replace(" ", "_")


def table_columns(study: StudyConfig, rows: list[dict]) -> list[str]:
    """Column order: parameters, status, message, metrics, seconds, per-stage seconds."""
    stages = []
    for r in rows:
        stages += [s for s in r.get("timings", {}) if s not in stages]
    return [*study.names, "status", "message", *metric_columns(study), "seconds", "cpu_seconds",
            *(_stage_column(s) for s in stages)]


def _column_values(rows: list[dict], name: str) -> list:
    if name.startswith("seconds_"):
        out = []
        for r in rows:
            t = {_stage_column(k): v for k, v in r.get("timings", {}).items()}
            out.append(float(t.get(name, math.nan)))
        return out
    return [r.get(name) for r in rows]


def write_table(study: StudyConfig, rows: list[dict], out: Path) -> list[str]:
    """Write ``study.parquet`` and ``study.csv`` atomically (one row per sample)."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    cols = table_columns(study, rows)
    arrays = {}
    for c in cols:
        vals = _column_values(rows, c)
        if c in ("status", "message"):
            arrays[c] = pa.array([str(v) for v in vals], type=pa.string())
        else:
            arrays[c] = pa.array([math.nan if v is None else float(v) for v in vals],
                                 type=pa.float64())
    table = pa.table(arrays)
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    atomic_write_bytes(out / "study.parquet", sink.getvalue().to_pybytes())
    buf = io.BytesIO()
    pacsv.write_csv(table, buf)
    atomic_write_bytes(out / "study.csv", buf.getvalue())
    return cols


def _matrix(rows: list[dict], names) -> np.ndarray:
    return np.array([[float(r[k]) for k in names] for r in rows], dtype=float)


def regression_indices(x: np.ndarray, y: np.ndarray, names) -> dict:
    """SRC, Spearman's rho and R^2 of samples ``x`` (n, d) and output ``y`` (n,) (module
    docstring); ``{"skipped": reason}`` when the design cannot determine them.
    """
    from scipy.stats import rankdata

    n, d = x.shape
    if n < d + 2:
        return {"skipped": f"{n} samples: regression indices of {d} parameters need at "
                           f"least {d + 2}"}
    sx, sy = x.std(axis=0), y.std()
    varied = sx > 0.0  # exact: a parameter held at one value has no effect to estimate
    a = np.column_stack([np.ones(n), x[:, varied]])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    resid = y - a @ coef
    r2 = 1.0 - float(resid @ resid) / float(((y - y.mean()) ** 2).sum())
    b = np.zeros(d)
    b[varied] = coef[1:]
    src = b * sx / sy
    ry = rankdata(y)
    out: dict = {"r_squared": r2}
    for j, name in enumerate(names):
        rx = rankdata(x[:, j])
        rho = float(np.corrcoef(rx, ry)[0, 1]) if varied[j] else 0.0
        out[name] = {"SRC": float(src[j]), "spearman": rho}
    return out


def sensitivity(study: StudyConfig, rows: list[dict]) -> dict:
    """Sensitivity indices per metric (see the module docstring)."""
    problem = salib_problem(study)
    x = _matrix(rows, study.names)
    out: dict = {}
    for metric in metric_columns(study):
        y = np.array([math.nan if r.get(metric) is None else float(r[metric]) for r in rows])
        if not np.all(np.isfinite(y)):
            out[metric] = {"skipped": f"{int(np.sum(~np.isfinite(y)))} of {y.size} samples "
                                      "without a finite value"}
            continue
        if np.ptp(y) == 0.0:  # exact: a constant output has no variance to apportion
            out[metric] = {"skipped": "constant over the samples"}
            continue
        if study.method in (Method.LHS, Method.GRID):
            out[metric] = regression_indices(x, y, study.names)
            continue
        if study.method is Method.SOBOL:
            from SALib.analyze import sobol

            res = sobol.analyze(problem, y, calc_second_order=False, seed=study.seed)
            keys = ("S1", "S1_conf", "ST", "ST_conf")
        else:
            from SALib.analyze import morris

            res = morris.analyze(problem, x, y, num_levels=MORRIS_LEVELS, seed=study.seed)
            keys = ("mu_star", "mu_star_conf", "sigma")
        out[metric] = {name: {k: float(res[k][j]) for k in keys}
                       for j, name in enumerate(study.names)}
    return out


def best_designs(study: StudyConfig, rows: list[dict]) -> list[dict]:
    """The ``study.best`` ok rows of largest NCSM at the ascent start (ties: lower index)."""
    ok = [r for r in rows if r["status"] == Status.OK.value
          and r.get(RANK_BY) is not None and math.isfinite(r[RANK_BY])]
    ok.sort(key=lambda r: (-r[RANK_BY], r["index"]))
    return ok[: study.best]


def write_variants(study: StudyConfig, rows: list[dict], out: Path) -> list[dict]:
    """Vehicle file and run configuration of each row in ``OUT/variants``; the commands."""
    folder = out / "variants"
    made = []
    for r in rows:
        values = {k: r[k] for k in study.names}
        name = f"{r['index']:05d}"
        atomic_write_text(folder / f"{name}.toml", variant_text(study.vehicle_text, values))
        run_text = set_toml_value(study.run.text, "run", "vehicle", json.dumps(f"{name}.toml"))
        atomic_write_text(folder / f"{name}-run.toml", run_text)
        cmd = (f"hypergap run {folder / (name + '-run.toml')} "
               f"--out {folder / (name + '-out')}")
        made.append({"index": r["index"], "values": values, "vehicle": str(folder / f"{name}.toml"),
                     "command": cmd})
    return made


def _stats(values) -> dict | None:
    y = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if y.size == 0:
        return None
    return {"min": float(y.min()), "median": float(np.median(y)), "max": float(y.max()),
            "count": int(y.size)}


def summary(study: StudyConfig, rows: list[dict], *, computed: int, seconds: float,
            workers: int, best: list[dict], sens: dict) -> dict:
    """The content of ``study.json``."""
    counts = {s.value: sum(r["status"] == s.value for r in rows) for s in Status}
    feasible = [r for r in rows if r["status"] == Status.OK.value
                and (r.get(RANK_BY) is None or not math.isfinite(r[RANK_BY]) or r[RANK_BY] > 0)]
    secs = [r["seconds"] for r in rows if r.get("seconds") is not None
            and math.isfinite(r["seconds"])]
    cpu = [r["cpu_seconds"] for r in rows if r.get("cpu_seconds") is not None
           and math.isfinite(r["cpu_seconds"])]
    return {
        "method": study.method.value, "samples": len(rows), "seed": study.seed,
        "surrogate": study.surrogate, "metrics": [m.value for m in study.metrics],
        "parameters": [{"key": p.key, "low": p.low, "high": p.high} for p in study.parameters],
        "status_counts": counts, "feasible": len(feasible),
        "computed_this_run": computed, "wall_seconds": seconds, "workers": workers,
        "sample_seconds": _stats(secs), "sample_cpu_seconds": _stats(cpu),
        "metric_ranges": {c: _stats([r.get(c) for r in rows]) for c in metric_columns(study)},
        "sensitivity": sens, "best_designs": best,
        "failures": [{"index": r["index"], "status": r["status"], "message": r["message"]}
                     for r in rows if r["status"] != Status.OK.value],
    }
