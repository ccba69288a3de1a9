"""Flight-dynamics figures: the pole-zero map (as Liu et al. 2023, Figure 5) and the LPV
neighbour-gap field.

Figures are drawn on :class:`matplotlib.figure.Figure` with the Agg canvas (no pyplot state, no
display needed) under the report style (:mod:`hypergap.report.figures`) and returned; ``path``
writes a PNG at :data:`~hypergap.report.figures.DPI` as well.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from hypergap.fileio import atomic_write_bytes
from hypergap.report.figures import ImageFormat, figure_bytes, nice_ticks, styled

__all__ = ["plot_neighbour_gap_field", "plot_pole_zero_map"]


def _finish(fig: Figure, path) -> Figure:
    FigureCanvasAgg(fig)
    if path is not None:
        atomic_write_bytes(Path(path), figure_bytes(fig, ImageFormat.PNG, close=False))
    return fig


@styled
def plot_pole_zero_map(analyses: Sequence, labels: Sequence[str] | None = None, *,
                       path=None, title: str = "Poles and zeros") -> Figure:
    """Poles (x) and transmission zeros (o) of several linear models, right half plane shaded.

    Parameters
    ----------
    analyses : sequence of ModalAnalysis
        One per flight condition (e.g. the paper's five Table 2 points).
    labels : sequence of str, optional
        Legend labels (e.g. ``"Ma 6, 25 km"``).
    path : str or Path, optional
        PNG file to write.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    analyses = list(analyses)
    labels = list(labels) if labels is not None else [f"point {k + 1}" for k in
                                                      range(len(analyses))]
    fig = Figure(figsize=(9.0, 4.6), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    colors = [f"C{k % 10}" for k in range(len(analyses))]
    pts = []
    for ma, lab, col in zip(analyses, labels, colors):
        p = np.asarray(ma.poles)
        z = np.asarray(ma.zeros)
        ax.plot(p.real, p.imag, "x", color=col, ms=8, mew=1.6, ls="none", label=lab)
        if z.size:
            ax.plot(z.real, z.imag, "o", mfc="none", color=col, ms=7, ls="none")
        pts.append(np.concatenate([p, z]))
    allp = np.concatenate(pts) if pts else np.zeros(1)
    r = float(np.max(np.abs(allp.real))) if allp.size else 1.0
    r = 1.15 * max(r, 1e-3)
    ax.axvspan(0.0, r, color="0.92", zorder=0, label="right half plane")
    ax.axvline(0.0, color="0.4", lw=0.8)
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xlim(-r, r)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.set_title(title)
    ims = allp.imag if allp.size else np.zeros(1)
    top = 1.25 * max(float(np.max(np.abs(ims))), 1e-3)
    ax.set_ylim(-top, top)
    handles, names = ax.get_legend_handles_labels()
    handles += [Line2D([], [], marker="x", color="0.2", ls="none", ms=8, mew=1.6),
                Line2D([], [], marker="o", mfc="none", color="0.2", ls="none", ms=7)]
    names += ["pole", "transmission zero"]
    fig.legend(handles, names, loc="outside right upper")
    return _finish(fig, path)


@styled
def plot_neighbour_gap_field(grid, *, path=None, title: str | None = None) -> Figure:
    """Neighbour gaps of an LPV grid drawn as coloured edges in the (dV, dh) plane.

    Parameters
    ----------
    grid : LPVGrid
        From :func:`hypergap.lpv.build_lpv_grid`.
    path : str or Path, optional
        PNG file to write.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    nv, nh = np.asarray(grid.nodes_v), np.asarray(grid.nodes_h)
    segs, vals = [], []
    for i in range(nv.size - 1):
        for j in range(nh.size):
            segs.append([(nv[i], nh[j]), (nv[i + 1], nh[j])])
            vals.append(grid.gaps_v[i, j])
    for i in range(nv.size):
        for j in range(nh.size - 1):
            segs.append([(nv[i], nh[j]), (nv[i], nh[j + 1])])
            vals.append(grid.gaps_h[i, j])
    vals = np.asarray(vals, dtype=float)
    fig = Figure(figsize=(9.0, 5.0), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    finite = np.isfinite(vals)
    norm = Normalize(vmin=0.0, vmax=max(float(grid.eps_max), float(np.max(vals[finite]))
                                        if finite.any() else 1.0))
    lc = LineCollection([s for s, f in zip(segs, finite) if f], array=vals[finite],
                        cmap="viridis", norm=norm, linewidths=3.0)
    ax.add_collection(lc)
    if (~finite).any():
        ax.add_collection(LineCollection([s for s, f in zip(segs, finite) if not f],
                                         colors="red", linestyles="dotted", linewidths=1.5))
    vv, hh = np.meshgrid(nv, nh, indexing="ij")
    bad = np.vectorize(lambda s: s.value not in ("ok", "bound active"), otypes=[bool])(
        np.asarray(grid.trim_status))
    ax.plot(vv[~bad], hh[~bad], "k.", ms=4)
    if bad.any():
        ax.plot(vv[bad], hh[bad], "rx", ms=7, ls="none", clip_on=False,
                label=f"no trim ({int(bad.sum())} points)")
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center")
    cb = fig.colorbar(lc, ax=ax, ticks=nice_ticks())
    metric = "nu-gap" if grid.metric.value == "nu" else "gap metric"
    cb.set_label(f"{metric} between neighbours (ε_max = {grid.eps_max:g}) [-]")
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_xlabel("scheduling variable dV [-]")
    ax.set_ylabel("scheduling variable dh [-]")
    v, h = grid.envelope.velocity, grid.envelope.altitude
    ax.set_title(title or f"LPV grid {nv.size} x {nh.size}: V {v[0]:.0f}-{v[1]:.0f} m/s, "
                          f"h {h[0] / 1e3:.1f}-{h[1] / 1e3:.1f} km")
    return _finish(fig, path)
