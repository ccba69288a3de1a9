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
from hypergap.pipeline.surrogate_stage import fit_figures
from hypergap.report.ascent_plots import ascent_figure, ascent_plan_figure
from hypergap.report.cp_field import cp_field_png
from hypergap.report.figures import figure_bytes, image_format
from hypergap.report.flight_plots import plot_neighbour_gap_field, plot_pole_zero_map
from hypergap.report.html import Figure
from hypergap.report.model_curves import plot_model_curves
from hypergap.report.robustness_plots import gap_margin_figure, ncsm_nu_figure, path_margin_figure
from hypergap.report.vehicle_views import plot_isometric, plot_three_view
from hypergap.units import DEG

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


def make_figures(o, figs: Path, surface: Surface | None) -> dict:
    """Render every figure to ``figs/*.png`` or ``*.svg``; return {name: Figure} for the page."""
    out: dict[str, Figure] = {}
    if surface is not None:
        _vehicle_figures(o, figs, surface, out)
    if o.surrogate is not None:
        for name, png in fit_figures(o.surrogate).items():
            _save(figs, name, png, f"{name[4:]}: surrogate against the full model "
                  "(paper Figures 2-3 analogue)", out)
    if o.full is not None:
        alphas, deltas = o.surrogate.curve_alphas, o.surrogate.curve_deltas
        paper_curves = o.full.curves(4.0, 25.9e3, alphas, deltas,
                                     phi=o.surrogate.curve_condition[2])
        fig = plot_model_curves(paper_curves, title="Full model at the paper's Figures 2-3 "
                                                    "condition: Mach 4, 25.9 km")
        _save(figs, "model_curves_mach4", _figure_bytes(fig), "Full model at Mach 4, 25.9 km, "
              "the paper's Figures 2-3 condition (below this run's database, so no fit is "
              "drawn)", out)
    _flight_figures(o, figs, out)
    return out


def _vehicle_figures(o, figs: Path, surface: Surface, out: dict) -> None:
    mesh = surface.mesh
    three = plot_three_view(mesh, figs / "vehicle_three_view.png", title=o.vehicle.config.name
                            if hasattr(o.vehicle.config, "name") else "")
    out["vehicle_three_view"] = Figure("Vehicle three-view (tags coloured)", three.read_bytes())
    iso = plot_isometric(mesh, figs / "vehicle_isometric.png")
    out["vehicle_isometric"] = Figure("Vehicle, isometric views", iso.read_bytes())
    mach, alpha, delta_e = surface.condition
    _save(figs, "cp_field", cp_field_png(
        mesh, surface.cp, title=f"Cp at Mach {mach:.2f}, alpha {alpha * RAD2DEG:.2f} deg, "
                                f"delta_e {delta_e * RAD2DEG:.2f} deg"),
          "Surface pressure coefficient (oblique shock windward, Prandtl-Meyer leeward)", out)


def _flight_figures(o, figs: Path, out: dict) -> None:
    analyses = [r.modes for r in o.trim_rows if r.modes is not None]
    if analyses:
        labels = [f"Ma {r.mach:g}, {r.altitude / 1e3:g} km" for r in o.trim_rows
                  if r.modes is not None]
        fig = plot_pole_zero_map(analyses, labels, title="Poles and zeros at the Table 2 points")
        _save(figs, "pole_zero", _figure_bytes(fig), "Poles and transmission zeros "
              "(paper Figure 5)", out)
    fig = plot_neighbour_gap_field(o.lpv)
    _save(figs, "lpv_gaps", _figure_bytes(fig), f"LPV grid chosen by the {o.cfg.lpv.metric}-gap "
          f"(eps_max = {o.cfg.lpv.eps_max:g}): neighbour gaps", out)
    if o.plan is not None:
        _save(figs, "ascent_plan", ascent_plan_figure(o.plan), "Velocity-driven ascent plan", out)
    if o.simulation is not None:
        _save(figs, "ascent_tracking", ascent_figure(o.simulation, o.plan),
              "Closed-loop ascent tracking (paper Figure 6 analogue)", out)
    path = _ascent_path(o)
    terminal = start = None
    if o.designs:
        start = (o.designs[0].trim.velocity, o.designs[0].trim.altitude)
    if len(o.designs) > 1:
        terminal = (o.designs[1].trim.velocity, o.designs[1].trim.altitude)
    maps = o.maps
    for m in maps:
        slug = map_slug(m.name)
        _save(figs, f"ncsm_nu_{slug}", ncsm_nu_figure(m, path=path, terminal=terminal, start=start),
              f"NCSM and nu-gap, controller designed at the {m.name} (paper Figures 7-8)", out)
    paths = [(s.name, s.path.t, s.path.margins.ncsm, s.path.margins.nu_gap)
             for s in o.robustness if s.path is not None]
    if paths:
        _save(figs, "path_margins", path_margin_figure(paths),
              "NCSM, nu-gap and gap margin along the planned ascent", out)
    if maps:
        _save(figs, "gap_margin", gap_margin_figure(list(maps), path=path, terminal=terminal,
                                                 start=start),
              "Gap margin mu - nu; black line: where it vanishes (paper Figure 9)", out)
