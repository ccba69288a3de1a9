"""Fit-versus-model figures of the surrogate stage (the paper's Figures 2-3 analogue).

Each figure has two panels: a parity plot of the surrogate against the original model on the
held-out points, and the coefficient versus angle of attack for a few elevon deflections at one
flight condition, original model (lines) against the surrogate (dashed).  Pure plotting: the
caller passes arrays.
"""

from __future__ import annotations

import numpy as np

from hypergap.report.figures import (
    DPI,
    ImageFormat,
    figure_bytes,
    legend_below,
    nice_ticks,
    plt,
    styled,
)

__all__ = ["fit_figure_png", "fit_plot"]


def fit_figure_png(coefficient: str, y_model, y_fit, *, dpi: int | None = None, **kwargs) -> bytes:
    """PNG of the fit-versus-model figure of one coefficient (:func:`fit_plot`).

    PNG and SVG weigh the same here (~120 KiB each at 400 held-out points, measured by
    ``python -m benchmarks bench_figures``; the SVG grows with the number of points), so the
    raster is kept without rendering both.  ``dpi`` [1/in] overrides the resolution.
    """
    fig = fit_plot(coefficient, y_model, y_fit, **kwargs)
    return figure_bytes(fig, ImageFormat.PNG, dpi=DPI if dpi is None else dpi)


@styled
def fit_plot(
    coefficient: str,
    y_model,
    y_fit,
    *,
    alphas_deg,
    delta_es_deg,
    model_curves,
    fit_curves,
    condition: str,
    metrics_text: str = "",
):
    """The fit-versus-model figure of one coefficient.

    Parameters
    ----------
    coefficient : str
        CL, CD, Cm or CT.
    y_model, y_fit : array_like, shape (n,)
        Original model and surrogate on the held-out points.
    alphas_deg : array_like, shape (n_alpha,)
        Angles of attack of the curves [deg].
    delta_es_deg : array_like, shape (n_delta,)
        Elevon deflections of the curves [deg].
    model_curves, fit_curves : array_like, shape (n_delta, n_alpha)
        Original model and surrogate along the curves.
    condition : str
        Text describing the curves' flight condition (e.g. ``"Mach 8, 25.9 km, phi 0.6"``).
    metrics_text : str
        Text placed in the parity panel (e.g. the held-out VAF and RMSE).

    Returns
    -------
    matplotlib.figure.Figure
        Parity panel with equal axes and at most 5 round ticks (values in units of the offset
        factor printed at the axis end, so that labels never overlap); legend below.
    """
    y_model = np.asarray(y_model, dtype=float)
    y_fit = np.asarray(y_fit, dtype=float)
    a = np.asarray(alphas_deg, dtype=float)
    mc = np.atleast_2d(np.asarray(model_curves, dtype=float))
    fc = np.atleast_2d(np.asarray(fit_curves, dtype=float))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10.0, 4.6), layout="constrained")
    lo = float(min(y_model.min(), y_fit.min()))
    hi = float(max(y_model.max(), y_fit.max()))
    pad = 0.03 * (hi - lo if hi > lo else 1.0)
    ax1.plot([lo - pad, hi + pad], [lo - pad, hi + pad], color="0.6", lw=1.0)
    ax1.scatter(y_model, y_fit, s=6, alpha=0.6, label="held-out point")
    ax1.set_xlabel(f"{coefficient}, original model")
    ax1.set_ylabel(f"{coefficient}, surrogate")
    ax1.set_title(f"{coefficient}: held-out points")
    ax1.set_xlim(lo - pad, hi + pad)
    ax1.set_ylim(lo - pad, hi + pad)
    ax1.set_aspect("equal", adjustable="box")
    for axis in (ax1.xaxis, ax1.yaxis):
        axis.set_major_locator(nice_ticks(4))
    if metrics_text:
        ax1.text(0.04, 0.96, metrics_text, transform=ax1.transAxes, va="top",
                 bbox=dict(boxstyle="round", fc="white", ec="0.8"))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, d in enumerate(np.asarray(delta_es_deg, dtype=float)):
        c = colors[i % len(colors)]
        ax2.plot(a, mc[i], color=c, lw=1.6, label=f"δe = {d:+g}°" if d else "δe = 0°")
        ax2.plot(a, fc[i], color=c, lw=1.2, ls="--")
    ax2.set_xlabel("angle of attack α [deg]")
    ax2.set_ylabel(coefficient)
    ax2.set_title(condition)
    ax2.grid(alpha=0.3)
    handles, labels = ax2.get_legend_handles_labels()
    handles += [plt.Line2D([], [], color="0.3", lw=1.6),
                plt.Line2D([], [], color="0.3", lw=1.2, ls="--")]
    labels += ["original model (solid)", "surrogate (dashed)"]
    legend_below(fig, handles=handles, labels=labels, ncol=min(len(handles), 6))
    return fig
