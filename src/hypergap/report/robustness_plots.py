"""Robustness maps: NCSM and nu-gap (paper Figures 7-8) and the gap margin (Figure 9).

Map points where the vehicle did not trim (any :class:`PointStatus` but ``OK``) carry no
plant; they are marked with a grey cross and counted in the legend ("no trim (N points)")
instead of being left as white notches in the filled contours.
"""

from __future__ import annotations

import numpy as np

from hypergap.analysis.robustness import PointStatus, RobustnessMap
from hypergap.report.figures import (
    ImageFormat,
    figure_bytes,
    legend_below,
    level_ticks,
    nice_levels,
    plt,
    png_bytes,
    styled,
)

__all__ = ["gap_margin_figure", "gap_margin_plot", "ncsm_nu_figure", "ncsm_nu_plot",
           "path_margin_figure", "path_margin_plot"]

NO_TRIM_LABEL = "no trim ({n} points)"
"""Legend entry of the untrimmed map points (issue 14)."""


def _mark_no_trim(ax, rmap: RobustnessMap, vv, hh) -> int:
    """Cross every untrimmed point; return how many there are."""
    bad = np.asarray(rmap.status) != PointStatus.OK.value
    n = int(bad.sum())
    if n:
        ax.plot(vv[bad], hh[bad], "X", mfc="k", mec="w", mew=0.8, ms=8, ls="none",
                clip_on=False, zorder=5, label=NO_TRIM_LABEL.format(n=n))
    return n


def _overlay(ax, rmap: RobustnessMap, path=None, terminal=None, start=None) -> None:
    """Ascent start (circle), terminal point (square) and the ascent path, as the paper's
    Figure 9; the map's own design point is the start unless ``start`` is given."""
    v0, h0 = (rmap.design_velocity, rmap.design_altitude) if start is None else start
    ax.plot(v0, h0 / 1e3, "o", mfc="none", mec="k", mew=1.5, ms=10, label="ascent start")
    if terminal is not None:
        ax.plot(terminal[0], terminal[1] / 1e3, "s", mfc="none", mec="k", mew=1.5, ms=10,
                label="terminal point")
    if path is not None:
        for label, (v, h), color in path:
            ax.plot(v, np.asarray(h) / 1e3, color=color, lw=2, label=label)
    ax.set_xlabel("velocity V [m/s]")
    ax.set_ylabel("altitude h [km]")


def _grid(rmap: RobustnessMap):
    return np.meshgrid(rmap.velocities, rmap.altitudes / 1e3)


def ncsm_nu_figure(rmap: RobustnessMap, *, path=None, terminal=None, start=None) -> bytes:
    """PNG of :func:`ncsm_nu_plot` (filled contours are lighter as a raster)."""
    return png_bytes(ncsm_nu_plot(rmap, path=path, terminal=terminal, start=start))


@styled
def ncsm_nu_plot(rmap: RobustnessMap, *, path=None, terminal=None, start=None):
    """NCSM b(P_j, K_i) and nu(P_i, P_j) in dB over the grid (the paper's Figures 7-8).

    Parameters
    ----------
    rmap : RobustnessMap
        The map of one controller.
    path : sequence of (label, (V [m/s], h [m]), colour), optional
        Ascent path segments drawn over the maps.
    terminal, start : (V [m/s], h [m]), optional
        Terminal point (square) and ascent start (circle; default: the design point).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.6), layout="constrained")
    vv, hh = _grid(rmap)
    for ax, data, title in (
        (axes[0], rmap.ncsm_db, r"NCSM $20\log_{10} b(P_j, K_i)$ [dB]"),
        (axes[1], rmap.nu_gap_db, r"$\nu$-gap $20\log_{10} \delta_\nu(P_i, P_j)$ [dB]"),
    ):
        finite = np.isfinite(data)
        if finite.any():
            lo, hi = np.percentile(data[finite], [1, 99])
            levels = nice_levels(lo, hi, 12)
            cs = ax.contourf(vv, hh, np.where(finite, data, np.nan), levels=levels,
                             cmap="viridis", extend="both")
            fig.colorbar(cs, ax=ax, label="[dB]", ticks=level_ticks(levels))
        ax.set_title(title)
        _mark_no_trim(ax, rmap, vv, hh)
        _overlay(ax, rmap, path, terminal, start)
    legend_below(fig, axes, ncol=5)
    fig.suptitle(f"Controller designed at {rmap.name}")
    return fig


def gap_margin_figure(maps: list[RobustnessMap], *, path=None, terminal=None,
                      start=None) -> bytes:
    """PNG of :func:`gap_margin_plot`."""
    return png_bytes(gap_margin_plot(maps, path=path, terminal=terminal, start=start))


@styled
def gap_margin_plot(maps: list[RobustnessMap], *, path=None, terminal=None, start=None):
    """Gap margin nu_m = mu - nu over the grid with its zero contour (the paper's Figure 9).

    Parameters
    ----------
    maps : list of RobustnessMap
        One panel per controller; all panels share the symmetric colour levels.
    path, terminal, start
        As :func:`ncsm_nu_figure`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(maps)
    fig, axes = plt.subplots(1, n, figsize=(min(5.0 * n, 10.5), 4.6), layout="constrained",
                             squeeze=False)
    margins = [m.gap_margin for m in maps]
    finite = [g[np.isfinite(g)] for g in margins]
    bound = max((float(np.max(np.abs(f))) for f in finite if f.size), default=1.0) or 1.0
    levels = nice_levels(-bound, bound, 16, symmetric=True)
    cs = None
    for ax, rmap, gm in zip(axes[0], maps, margins):
        vv, hh = _grid(rmap)
        if np.isfinite(gm).any():
            cs = ax.contourf(vv, hh, gm, levels=levels, cmap="RdBu", extend="both")
            if np.nanmin(gm) < 0 < np.nanmax(gm):
                ax.contour(vv, hh, gm, levels=[0.0], colors="k", linewidths=1.5)
        unstable = (np.asarray(rmap.status) == PointStatus.OK.value) & ~np.asarray(rmap.stable)
        if unstable.any():
            ax.plot(vv[unstable], hh[unstable], ".", color="m", ms=4, ls="none",
                    label=f"unstable loop ({int(unstable.sum())} points)")
        ax.set_title(f"Gap margin, controller at {rmap.name}")
        _mark_no_trim(ax, rmap, vv, hh)
        _overlay(ax, rmap, path, terminal, start)
    if cs is not None:
        fig.colorbar(cs, ax=axes[0].tolist(), label=r"gap margin $\mu - \nu$ [-]",
                     ticks=level_ticks(levels))
    handles, labels = [], []
    for ax in axes[0]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    handles.append(plt.Line2D([], [], color="k", lw=1.5))
    labels.append("zero gap margin")
    legend_below(fig, handles=handles, labels=labels, ncol=min(len(handles), 4))
    return fig


def path_margin_figure(paths) -> bytes:
    """SVG of :func:`path_margin_plot` (75 against 118 KiB as PNG, measured by
    ``python -m benchmarks bench_figures``)."""
    return figure_bytes(path_margin_plot(paths), ImageFormat.SVG)


@styled
def path_margin_plot(paths):
    """NCSM, nu-gap and gap margin of each design point's controller along the ascent.

    Parameters
    ----------
    paths : sequence of (name, t [s], ncsm, nu_gap)
        One entry per design point.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.2), layout="constrained")
    for k, (name, t, ncsm, nu) in enumerate(paths):
        color = f"C{k}"
        axes[0].plot(t, ncsm, color=color, label=f"NCSM b, K at {name}")
        axes[0].plot(t, nu, color=color, ls="--", label=rf"$\nu$-gap to {name}")
        axes[1].plot(t, np.asarray(ncsm) - np.asarray(nu), color=color,
                     label=f"gap margin, K at {name}")
    axes[0].set_ylabel(r"$b(P_j, K_i)$, $\delta_\nu(P_i, P_j)$ [-]")
    axes[1].axhline(0.0, color="k", lw=0.8)
    axes[1].set_ylabel(r"gap margin $\mu - \nu$ [-]")
    for ax in axes:
        ax.set_xlabel("ascent time [s]")
        ax.grid(True, alpha=0.3)
    legend_below(fig, ncol=3)
    return fig
