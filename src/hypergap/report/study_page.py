"""``study.html`` of ``hypergap study``: scatter matrix, sensitivity bars, feasible region,
best designs.  Takes plain rows and the ``study.json`` summary (no study objects), so that the
report layer stays below the study package."""

from __future__ import annotations

import math

import numpy as np

from hypergap.report.figures import plt, png_bytes
from hypergap.report.html import Figure, HtmlReport, Table
from hypergap.report.numbers import eng

__all__ = ["study_html"]


def _values(rows, key) -> np.ndarray:
    return np.array([math.nan if r.get(key) is None else float(r[key]) for r in rows])


def _scatter_matrix(rows, params, metrics) -> bytes:
    n_m, n_p = len(metrics), len(params)
    fig, axes = plt.subplots(n_m, n_p, figsize=(2.6 * n_p + 0.6, 2.1 * n_m + 0.6),
                             squeeze=False)
    ok = np.array([r["status"] == "ok" for r in rows])
    for i, m in enumerate(metrics):
        y = _values(rows, m)
        for j, p in enumerate(params):
            ax = axes[i, j]
            x = _values(rows, p)
            ax.scatter(x[ok], y[ok], s=9, c="#2a6")
            bad = ~ok
            if bad.any():
                lo = np.nanmin(y) if np.isfinite(y).any() else 0.0
                ax.scatter(x[bad], np.full(bad.sum(), lo), s=12, marker="x", c="#c22")
            if i == n_m - 1:
                ax.set_xlabel(p, fontsize=8)
            if j == 0:
                ax.set_ylabel(m, fontsize=8)
            ax.tick_params(labelsize=7)
            ax.ticklabel_format(useOffset=False, axis="both")
    fig.tight_layout()
    return png_bytes(fig)


def _constant_metrics(rows, metrics) -> dict[str, float]:
    """Metrics with one value over every sample that has one (not worth a row of plots)."""
    out = {}
    for m in metrics:
        y = _values(rows, m)
        y = y[np.isfinite(y)]
        # exact: a metric is constant when every sample computed the same value (e.g. a
        # coverage of 1, or a parameter the study did not vary), not merely a similar one
        if y.size and np.all(y == y[0]):
            out[m] = float(y[0])
    return out


#: Indices drawn per method (``study.json`` ``sensitivity``; lhs and grid: regression-based).
_INDEX_KEYS = {"sobol": ("S1", "ST"), "morris": ("mu_star", "sigma")}
_INDEX_LABEL = {"sobol": "Sobol first-order S1 and total-order ST",
                "morris": "Morris mu* and sigma"}


def _sensitivity_bars(sens: dict, params, method: str) -> bytes | None:
    usable = {m: v for m, v in sens.items() if "skipped" not in v}
    if not usable:
        return None
    keys = _INDEX_KEYS.get(method, ("SRC", "spearman"))
    n_cols = min(3, len(usable))
    n_rows = math.ceil(len(usable) / n_cols)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(3.6 * n_cols + 0.4, 2.9 * n_rows + 0.3),
                             squeeze=False)
    for ax in axes.flat[len(usable):]:
        ax.set_visible(False)
    x = np.arange(len(params))
    for ax, (metric, by_param) in zip(axes.flat, usable.items()):
        for k, key in enumerate(keys):
            vals = [by_param[p][key] for p in params]
            ax.bar(x + (k - 0.5) * 0.38, vals, width=0.38, label=key)
        ax.set_xticks(x, [p.split(".")[-1] for p in params], rotation=30, ha="right",
                      fontsize=7)
        r2 = by_param.get("r_squared")
        ax.set_title(metric if r2 is None else f"{metric} (R² = {r2:.2f})", fontsize=8)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.legend(fontsize=7)
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    return png_bytes(fig)


def _feasible(rows, params, metric) -> bytes | None:
    if len(params) < 2:
        return None
    x, y = _values(rows, params[0]), _values(rows, params[1])
    z = _values(rows, metric)
    ok = np.array([r["status"] == "ok" for r in rows]) & np.isfinite(z)
    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    sc = ax.scatter(x[ok], y[ok], c=z[ok], s=28, cmap="viridis")
    if ok.any():
        fig.colorbar(sc, ax=ax, label=metric)
    if (~ok).any():
        ax.scatter(x[~ok], y[~ok], marker="x", c="#c22", s=30,
                   label=f"failed or no {metric} ({int((~ok).sum())})")
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.14), frameon=False)
    ax.set_xlabel(params[0])
    ax.set_ylabel(params[1])
    fig.tight_layout()
    return png_bytes(fig)


def study_html(rows: list[dict], summary: dict, params: list[str], metrics: list[str],
               variants: list[dict]) -> str:
    """The self-contained HTML page of a study.

    Parameters
    ----------
    rows : list of dict
        Table rows (parameter values, status, message, metrics).
    summary : dict
        ``study.json``.
    params, metrics : list of str
        Parameter keys and metric columns.
    variants : list of dict
        Best designs with their ``command`` (``hypergap run`` of the variant's files).
    """
    counts = summary["status_counts"]
    rep = HtmlReport(
        "hypergap study",
        f"{summary['samples']} samples ({summary['method']}, seed {summary['seed']}, "
        f"{'surrogate' if summary['surrogate'] else 'full'} model): "
        + ", ".join(f"{v} {k}" for k, v in counts.items()) + f"; {summary['feasible']} "
        "feasible (ok with a positive NCSM at the ascent start).")
    sec = rep.section("Parameters")
    sec.table(Table("varied vehicle keys", ("key", "low", "high"),
                    tuple((p["key"], p["low"], p["high"]) for p in summary["parameters"])))
    constant = _constant_metrics(rows, metrics)
    shown = [m for m in metrics if np.isfinite(_values(rows, m)).any() and m not in constant]
    sec = rep.section("Scatter matrix")
    if shown:
        sec.figure(Figure("every sample: parameter (columns) against metric (rows); red x: "
                          "failed samples", _scatter_matrix(rows, params, shown)))
    else:
        sec.paragraph("no metric has a finite value that varies", css="warn")
    if constant:
        sec.paragraph("The same in every sample (not plotted): " + ", ".join(
            f"{m} = {eng(v)}" for m, v in constant.items()) + ".")
    sec = rep.section("Sensitivity")
    png = _sensitivity_bars(summary["sensitivity"], params, summary["method"])
    if png is not None:
        label = _INDEX_LABEL.get(summary["method"], "standardized regression coefficients "
                                 "SRC and Spearman rank correlations")
        sec.figure(Figure(f"{label} of each metric", png))
    else:
        sec.paragraph("no sensitivity indices: they need a metric that is finite in every "
                      "sample and varies (and, for lhs and grid, at least parameters + 2 "
                      "samples)")
    sec = rep.section("Feasible region")
    metric = "ncsm_ascent_start"
    png = _feasible(rows, params, metric)
    if png is not None:
        sec.figure(Figure(f"{metric} over the first two parameters (colour); crosses: samples "
                          "that failed or have no value", png))
    else:
        sec.paragraph("one parameter: see the scatter matrix")
    sec = rep.section("Best designs")
    sec.table(Table("largest NCSM at the ascent start",
                    ("sample", *params, "NCSM", "command"),
                    tuple((v["index"], *(v["values"][p] for p in params),
                           next(float(r[metric]) for r in rows if r["index"] == v["index"]),
                           v["command"]) for v in variants),
                    text_columns=(len(params) + 2,)))
    failures = summary["failures"]
    if failures:
        sec = rep.section("Failed samples")
        sec.table(Table("status and reason", ("sample", "status", "message"),
                        tuple((f["index"], f["status"], f["message"]) for f in failures[:50]),
                        note=f"{len(failures)} in all (the first 50 shown; all in study.csv)"))
    return rep.render()
