"""The figures of the ``hypergap run`` report, drawn from the run's typed results.

:func:`make_figures` renders every figure into ``DIR/figures`` (PNG or SVG, see
docs/report-figures.md) and returns them by name for the page (:mod:`report_page`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from hypergap.fileio import atomic_write_bytes
from hypergap.mesh import PanelMesh
from hypergap.pipeline.surrogate_stage import fit_figure
from hypergap.report.ascent_plots import ascent_figure, ascent_plan_figure
from hypergap.report.cp_field import cp_field_png
from hypergap.report.figures import ImageFormat, figure_bytes, image_format
from hypergap.report.flight_plots import plot_neighbour_gap_field, plot_pole_zero_map
from hypergap.report.html import Figure
from hypergap.report.model_curves import plot_model_curves
from hypergap.report.robustness_plots import gap_margin_figure, ncsm_nu_figure, path_margin_figure
from hypergap.report.vehicle_views import isometric_png, three_view_plot
from hypergap.units import DEG
from hypergap.vocabulary import COEFFICIENT_NAMES
from hypergap.workers import map_forked

__all__ = ["FigureJob", "Surface", "figure_jobs", "make_figures", "map_slug",
           "render_figures"]

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)


def map_slug(name: str) -> str:
    """File-name form of a design point's name (``"ascent start"`` -> ``"ascent_start"``)."""
    return name.replace(" ", "_")


@dataclass(frozen=True)
class Surface:
    """The vehicle mesh with Cp at one condition (``condition``: Mach, alpha [rad],
    delta_e [rad])."""

    mesh: PanelMesh
    cp: np.ndarray
    condition: tuple[float, float, float]


@dataclass(frozen=True)
class FigureJob:
    """One report figure to render: ``render()`` returns PNG/SVG bytes or a matplotlib figure
    (saved as ``fmt``, by default the lighter of PNG and SVG).

    ``cost`` is its rendering time relative to the others (CPU seconds of the default run,
    measured by ``python -m benchmarks figures``): the costliest are started first, so that
    the two workers finish together.
    """

    name: str
    caption: str
    render: Callable[[], object]
    fmt: ImageFormat | None = None
    cost: float = 0.5

    def image(self) -> bytes:
        """The figure's file (PNG or SVG bytes)."""
        obj = self.render()
        return obj if isinstance(obj, bytes) else figure_bytes(obj, self.fmt)


def _ascent_path(o):
    if o.plan is None:
        return None
    out = []
    for k, (label, color) in enumerate((("constant q", "tab:blue"),
                                        ("constant Mach", "tab:orange"))):
        sel = o.plan.phase_index == k
        if sel.any():
            out.append((label, (o.plan.velocity[sel], o.plan.altitude[sel]), color))
    return out


def make_figures(o, figs: Path, surface: Surface | None, progress=None, *,
                 workers: int | None = None) -> dict:
    """Render every figure to ``figs/*.png`` or ``*.svg``; return {name: Figure} for the page.

    The figures are independent: they are rendered in forked worker processes
    (:func:`hypergap.workers.map_forked`, ``workers`` of them, default every available CPU),
    costliest first; each returns its file's bytes, which this process writes in the page's
    order.  The files do not depend on the number of workers.  ``progress(done, total)``
    counts the figures rendered (it does not change them).
    """
    return render_figures(figure_jobs(o, surface), figs, progress, workers=workers)


def render_figures(jobs: list[FigureJob], figs: Path, progress=None, *,
                   workers: int | None = None) -> dict:
    """Render ``jobs`` (costliest first, in forked workers) and write each to
    ``figs/<name>.png`` or ``.svg``; return ``{name: Figure}`` in the order of ``jobs``."""
    order = sorted(range(len(jobs)), key=lambda i: -jobs[i].cost)  # stable: ties in page order
    images = map_forked(FigureJob.image, [jobs[i] for i in order], workers=workers,
                        progress=progress)
    data = dict(zip(order, images))
    out: dict[str, Figure] = {}
    for i, job in enumerate(jobs):
        atomic_write_bytes(figs / f"{job.name}{image_format(data[i]).suffix}", data[i])
        out[job.name] = Figure(job.caption, data[i])
    return out


def figure_jobs(o, surface: Surface | None) -> list[FigureJob]:
    """The report's figures, in the page's order."""
    jobs = [] if surface is None else _vehicle_figures(o, surface)
    if o.surrogate is not None:
        jobs += [FigureJob(f"fit_{name}", f"{name}: surrogate against the full model (paper "
                           "Figures 2-3 analogue)", partial(fit_figure, o.surrogate, name),
                           cost=0.35)
                 for name in COEFFICIENT_NAMES]
    if o.full is not None:
        jobs.append(FigureJob(
            "model_curves_mach4", "Full model at Mach 4, 25.9 km, the paper's Figures 2-3 "
            "condition (below this run's database, so no fit is drawn)",
            partial(_model_curves, o), ImageFormat.SVG, cost=1.0))
    return jobs + _flight_figures(o)


def _model_curves(o):
    alphas, deltas = o.surrogate.curve_alphas, o.surrogate.curve_deltas
    paper_curves = o.full.curves(4.0, 25.9e3, alphas, deltas,
                                 phi=o.surrogate.curve_condition[2])
    return plot_model_curves(paper_curves, title="Full model at the paper's Figures 2-3 "
                                                 "condition: Mach 4, 25.9 km")


def _vehicle_figures(o, surface: Surface) -> list[FigureJob]:
    mesh = surface.mesh
    title = getattr(o.vehicle.config, "name", "")
    mach, alpha, delta_e = surface.condition
    cp_title = (f"Cp at Mach {mach:.2f}, alpha {alpha * RAD2DEG:.2f} deg, "
                f"delta_e {delta_e * RAD2DEG:.2f} deg")
    return [
        FigureJob("vehicle_three_view", "Vehicle three-view (tags coloured)",
                  partial(three_view_plot, mesh, title), ImageFormat.PNG, cost=0.8),
        FigureJob("vehicle_isometric", "Vehicle, isometric views",
                  partial(isometric_png, mesh), cost=0.3),
        FigureJob("cp_field", "Surface pressure coefficient (oblique shock windward, "
                  "Prandtl-Meyer leeward)", partial(cp_field_png, mesh, surface.cp,
                                                     title=cp_title), cost=0.7),
    ]


def _flight_figures(o) -> list[FigureJob]:
    jobs = []
    analyses = [r.modes for r in o.trim_rows if r.modes is not None]
    if analyses:
        labels = [f"Ma {r.mach:g}, {r.altitude / 1e3:g} km" for r in o.trim_rows
                  if r.modes is not None]
        jobs.append(FigureJob("pole_zero", "Poles and transmission zeros (paper Figure 5)",
                              lambda: plot_pole_zero_map(
                                  analyses, labels, title="Poles and zeros at the Table 2 points"),
                              ImageFormat.SVG, cost=0.2))
    jobs.append(FigureJob("lpv_gaps", f"LPV grid chosen by the {o.cfg.lpv.metric}-gap "
                          f"(eps_max = {o.cfg.lpv.eps_max:g}): neighbour gaps",
                          partial(plot_neighbour_gap_field, o.lpv), ImageFormat.PNG,
                          cost=0.45))
    if o.plan is not None:
        jobs.append(FigureJob("ascent_plan", "Velocity-driven ascent plan",
                              partial(ascent_plan_figure, o.plan), cost=0.75))
    if o.simulation is not None:
        jobs.append(FigureJob("ascent_tracking",
                              "Closed-loop ascent tracking (paper Figure 6 analogue)",
                              partial(ascent_figure, o.simulation, o.plan), cost=0.85))
    path = _ascent_path(o)
    terminal = start = None
    if o.designs:
        start = (o.designs[0].trim.velocity, o.designs[0].trim.altitude)
    if len(o.designs) > 1:
        terminal = (o.designs[1].trim.velocity, o.designs[1].trim.altitude)
    maps = o.maps
    for m in maps:
        jobs.append(FigureJob(
            f"ncsm_nu_{map_slug(m.name)}",
            f"NCSM and nu-gap, controller designed at the {m.name} (paper Figures 7-8)",
            partial(ncsm_nu_figure, m, path=path, terminal=terminal, start=start), cost=0.7))
    paths = [(s.name, s.path.t, s.path.margins.ncsm, s.path.margins.nu_gap)
             for s in o.robustness if s.path is not None]
    if paths:
        jobs.append(FigureJob("path_margins",
                              "NCSM, nu-gap and gap margin along the planned ascent",
                              partial(path_margin_figure, paths), cost=0.3))
    if maps:
        jobs.append(FigureJob(
            "gap_margin", "Gap margin mu - nu; black line: where it vanishes (paper Figure 9)",
            partial(gap_margin_figure, list(maps), path=path, terminal=terminal, start=start),
            cost=0.5))
    return jobs
