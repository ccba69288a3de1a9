"""The figures of the ``hypergap run`` report, drawn from the run's typed results.

:func:`make_figures` renders every figure into ``DIR/figures`` (PNG or SVG, see
docs/report-figures.md) and returns them by name for the page (:mod:`report_page`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap.fileio import atomic_write_bytes
from hypergap.mesh import PanelMesh
from hypergap.pipeline.surrogate_stage import fit_figure
from hypergap.report.ascent_plots import ascent_figure, ascent_plan_figure
from hypergap.report.cp_field import cp_field_png
from hypergap.report.figures import figure_bytes, image_format
from hypergap.report.flight_plots import plot_neighbour_gap_field, plot_pole_zero_map
from hypergap.report.html import Figure
from hypergap.report.model_curves import plot_model_curves
from hypergap.report.robustness_plots import gap_margin_figure, ncsm_nu_figure, path_margin_figure
from hypergap.report.vehicle_views import plot_isometric, plot_three_view
from hypergap.units import DEG
from hypergap.vocabulary import COEFFICIENT_NAMES

__all__ = ["Surface", "make_figures", "map_slug"]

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


def _save(figs: Path, name: str, data: bytes, caption: str, out: dict) -> None:
    """Write ``figs/name.png`` or ``.svg`` (whichever format the figure came in)."""
    atomic_write_bytes(figs / f"{name}{image_format(data).suffix}", data)
    out[name] = Figure(caption, data)


def _figure_bytes(obj) -> bytes:
    return obj if isinstance(obj, bytes) else figure_bytes(obj)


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


def make_figures(o, figs: Path, surface: Surface | None, progress=None) -> dict:
    """Render every figure to ``figs/*.png`` or ``*.svg``; return {name: Figure} for the page.

    ``progress(done, total)`` counts the figures rendered (it does not change them).
    """
    out: dict[str, Figure] = {}
    jobs = _figure_jobs(o, figs, surface, out)
    for done, job in enumerate(jobs):
        if progress is not None:
            progress(done, len(jobs))
        job()
    if progress is not None:
        progress(len(jobs), len(jobs))
    return out


def _figure_jobs(o, figs: Path, surface: Surface | None, out: dict) -> list:
    """One callable per figure, in the page's order, each rendering its figure into ``out``."""
    jobs = [] if surface is None else _vehicle_figures(o, figs, surface, out)
    if o.surrogate is not None:
        for name in COEFFICIENT_NAMES:
            jobs.append(_job(figs, f"fit_{name}", lambda name=name: fit_figure(
                o.surrogate, name), f"{name}: surrogate against the full model (paper "
                "Figures 2-3 analogue)", out))
    if o.full is not None:
        jobs.append(_job(figs, "model_curves_mach4", lambda: _model_curves(o),
                         "Full model at Mach 4, 25.9 km, the paper's Figures 2-3 condition "
                         "(below this run's database, so no fit is drawn)", out))
    return jobs + _flight_figures(o, figs, out)


def _model_curves(o):
    alphas, deltas = o.surrogate.curve_alphas, o.surrogate.curve_deltas
    paper_curves = o.full.curves(4.0, 25.9e3, alphas, deltas,
                                 phi=o.surrogate.curve_condition[2])
    return plot_model_curves(paper_curves, title="Full model at the paper's Figures 2-3 "
                                                 "condition: Mach 4, 25.9 km")


def _vehicle_figures(o, figs: Path, surface: Surface, out: dict) -> list:
    mesh = surface.mesh

    def three_view():
        three = plot_three_view(mesh, figs / "vehicle_three_view.png",
                                title=o.vehicle.config.name
                                if hasattr(o.vehicle.config, "name") else "")
        out["vehicle_three_view"] = Figure("Vehicle three-view (tags coloured)",
                                           three.read_bytes())

    def isometric():
        iso = plot_isometric(mesh, figs / "vehicle_isometric.png")
        out["vehicle_isometric"] = Figure("Vehicle, isometric views", iso.read_bytes())

    def cp_field():
        mach, alpha, delta_e = surface.condition
        return cp_field_png(mesh, surface.cp,
                            title=f"Cp at Mach {mach:.2f}, alpha {alpha * RAD2DEG:.2f} deg, "
                                  f"delta_e {delta_e * RAD2DEG:.2f} deg")

    return [three_view, isometric, _job(
        figs, "cp_field", cp_field, "Surface pressure coefficient (oblique shock windward, "
        "Prandtl-Meyer leeward)", out)]


def _job(figs: Path, name: str, render, caption: str, out: dict):
    """A figure job: ``render()`` (PNG/SVG bytes or a matplotlib figure) saved as ``name``."""
    return lambda: _save(figs, name, _figure_bytes(render()), caption, out)


def _flight_figures(o, figs: Path, out: dict) -> list:
    jobs = []
    analyses = [r.modes for r in o.trim_rows if r.modes is not None]
    if analyses:
        labels = [f"Ma {r.mach:g}, {r.altitude / 1e3:g} km" for r in o.trim_rows
                  if r.modes is not None]
        jobs.append(_job(figs, "pole_zero", lambda: plot_pole_zero_map(
            analyses, labels, title="Poles and zeros at the Table 2 points"),
            "Poles and transmission zeros (paper Figure 5)", out))
    jobs.append(_job(figs, "lpv_gaps", lambda: plot_neighbour_gap_field(o.lpv),
                     f"LPV grid chosen by the {o.cfg.lpv.metric}-gap "
                     f"(eps_max = {o.cfg.lpv.eps_max:g}): neighbour gaps", out))
    if o.plan is not None:
        jobs.append(_job(figs, "ascent_plan", lambda: ascent_plan_figure(o.plan),
                         "Velocity-driven ascent plan", out))
    if o.simulation is not None:
        jobs.append(_job(figs, "ascent_tracking", lambda: ascent_figure(o.simulation, o.plan),
                         "Closed-loop ascent tracking (paper Figure 6 analogue)", out))
    path = _ascent_path(o)
    terminal = start = None
    if o.designs:
        start = (o.designs[0].trim.velocity, o.designs[0].trim.altitude)
    if len(o.designs) > 1:
        terminal = (o.designs[1].trim.velocity, o.designs[1].trim.altitude)
    maps = o.maps
    for m in maps:
        jobs.append(_job(figs, f"ncsm_nu_{map_slug(m.name)}", lambda m=m: ncsm_nu_figure(
            m, path=path, terminal=terminal, start=start),
            f"NCSM and nu-gap, controller designed at the {m.name} (paper Figures 7-8)", out))
    paths = [(s.name, s.path.t, s.path.margins.ncsm, s.path.margins.nu_gap)
             for s in o.robustness if s.path is not None]
    if paths:
        jobs.append(_job(figs, "path_margins", lambda: path_margin_figure(paths),
                         "NCSM, nu-gap and gap margin along the planned ascent", out))
    if maps:
        jobs.append(_job(figs, "gap_margin", lambda: gap_margin_figure(
            list(maps), path=path, terminal=terminal, start=start),
            "Gap margin mu - nu; black line: where it vanishes (paper Figure 9)", out))
    return jobs
