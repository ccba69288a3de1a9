"""Coefficients of the full model versus angle of attack for several elevon deflections
(the analogue of Liu et al. 2023, Figures 2-3, at Mach 4 and 25.9 km).

Drawn on a :class:`matplotlib.figure.Figure` with the Agg canvas under the report style
(:mod:`hypergap.report.figures`); ``path`` writes a PNG at :data:`~hypergap.report.figures.DPI`.
Optionally overlays a fitted model (e.g. the polynomial surrogate) evaluated on the same grid.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hypergap.fileio import atomic_write_bytes
from hypergap.model import ModelCurves
from hypergap.report.figures import ImageFormat, figure_bytes, legend_below, styled
from hypergap.units import rad2deg
from hypergap.vocabulary import COEFFICIENT_NAMES

__all__ = ["plot_model_curves"]



@styled
def plot_model_curves(curves: ModelCurves, *, fitted: ModelCurves | None = None, path=None,
                      title: str | None = None) -> Figure:
    """Four panels, CL, CD, Cm and CT versus alpha [deg], one line per delta_e.

    Parameters
    ----------
    curves : ModelCurves
        From :meth:`hypergap.model.FullModel.curves` (markers: the original model).
    fitted : ModelCurves, optional
        Same grid from a fitted model, drawn as lines (as the paper's comparison figures).
    path : str or Path, optional
        PNG file to write.
    title : str, optional
        Figure title (default names Mach, altitude and phi).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(9.0, 7.0), layout="constrained")
    a = rad2deg(curves.alphas)
    for k, name in enumerate(COEFFICIENT_NAMES):
        ax = fig.add_subplot(2, 2, k + 1)
        for j, de in enumerate(curves.delta_es):
            col = f"C{j % 10}"
            y = np.asarray(getattr(curves, name))[j]
            style = "o" if fitted is not None else "o-"
            deg = rad2deg(de)
            ax.plot(a, y, style, color=col, ms=3.5,
                    label=f"δe = {deg:+.0f}°" if round(deg) else "δe = 0°")
            if fitted is not None:
                ax.plot(rad2deg(fitted.alphas), np.asarray(getattr(fitted, name))[j], "-",
                        color=col, lw=1.2)
        ax.set_xlabel("α [deg]")
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    legend_below(fig, fig.axes[:1], ncol=len(curves.delta_es))
    fig.suptitle(title or (f"Full model at Ma {curves.mach:g}, h = {curves.altitude / 1e3:g} km,"
                           f" φ = {curves.phi:g}"))
    FigureCanvasAgg(fig)
    if path is not None:
        atomic_write_bytes(Path(path), figure_bytes(fig, ImageFormat.PNG, close=False))
    return fig
