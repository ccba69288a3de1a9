"""Figures and the HTML page of ``hypergap run`` (every table beside the paper's values)."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap import __version__, paper
from hypergap.fileio import atomic_write_bytes
from hypergap.mesh import PanelMesh
from hypergap.pipeline.report_whole_ascent import whole_ascent_section
from hypergap.pipeline.surrogate_stage import fit_figures
from hypergap.report.ascent_plots import ascent_figure, ascent_plan_figure
from hypergap.report.cp_field import cp_field_png
from hypergap.report.figures import figure_bytes, image_format
from hypergap.report.flight_plots import plot_neighbour_gap_field, plot_pole_zero_map
from hypergap.report.html import Figure, HtmlReport, Table
from hypergap.report.model_curves import plot_model_curves
from hypergap.report.robustness_plots import gap_margin_figure, ncsm_nu_figure, path_margin_figure
from hypergap.report.vehicle_views import plot_isometric, plot_three_view
from hypergap.units import DEG

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)

__all__ = ["Surface", "make_figures", "render"]

COEFFS = ("CL", "CD", "Cm", "CT")
NO_GEOMETRY = ("Not available for a model-file run ([run] model / --model): the model file has "
               "no geometry, full model or surrogate database.")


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
        slug = m.name.replace(" ", "_")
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


def _f(x, fmt="{:.4g}"):
    return "n/a" if x is None or (isinstance(x, float) and not np.isfinite(x)) else fmt.format(x)


def requirement_text(r: dict) -> str:
    """``"met"``, ``"MISSED"`` or ``"not evaluated"`` for one entry of results' requirements."""
    return "not evaluated" if r["met"] is None else ("met" if r["met"] else "MISSED")


def _requirements(sec, reqs) -> None:
    """Every target and requirement with its configured value, met or missed."""
    if not reqs:
        return
    missed = [r for r in reqs if r["met"] is not True]
    if missed:
        sec.paragraph("Missed or not evaluated: " + "; ".join(
            f"{r['name']} = {_f(r['value'])} (required {r['op']} {r['required']:g}"
            f"{(' ' + r['unit']) if r['unit'] else ''})" for r in missed), css="warn")
    rows = tuple((r["name"], _f(r["value"]), f"{r['op']} {r['required']:g} {r['unit']}".strip(),
                  requirement_text(r)) for r in reqs)
    sec.table(Table("Targets and requirements (configured values)",
                    ("quantity", "value", "required", "status"), rows,
                    note="From the run configuration: [surrogate] target_vaf and the "
                         "[requirements] section."))


def _summary(sec, results: dict) -> None:
    """Headline figures beside the paper's."""
    rb, asc = results["robustness"], results["ascent"]
    rows = [(f"{k} held-out VAF [%]", results["surrogate"][k]["vaf"], paper.TABLE1[k][0])
            for k in COEFFS] if results["surrogate"] else []
    t2 = results["trim_table"]
    if t2 and t2[0]["alpha_deg"] is not None and t2[0]["paper"] is not None:
        rows.append(("trim alpha at Mach 6 / 25 km [deg]", t2[0]["alpha_deg"],
                     t2[0]["paper"]["alpha_deg"]))
        rows.append(("trim delta_e at Mach 6 / 25 km [deg]", t2[0]["delta_e_deg"],
                     t2[0]["paper"]["delta_e_deg"]))
    if asc.get("max_altitude_error_m") is not None:
        rows.append(("ascent max |h error| [m]", asc["max_altitude_error_m"], "n/a"))
        rows.append(("ascent max |V error| [m/s]", asc["max_velocity_error_mps"], "n/a"))
    if rb["design_points"]:
        rows += [("NCSM at the ascent start", rb["ncsm_design_point"],
                  paper.ROBUSTNESS["ncsm_design_point"]),
                 ("altitude deviation where the gap margin vanishes [m]",
                  _f(rb["altitude_boundary_m"]), paper.ROBUSTNESS["altitude_boundary_m"]),
                 ("velocity deviation where the gap margin vanishes [m/s]",
                  _f(rb["velocity_boundary_mps"]), paper.ROBUSTNESS["velocity_boundary_mps"])]
    sec.table(Table("Headline figures", ("quantity", "ours", "paper"), tuple(rows)))
    _requirements(sec, results.get("requirements", ()))

    if rb["design_points"] and rb["more_sensitive_to"]:
        which = rb["more_sensitive_to"]
        agree = "as the paper finds" if which == "altitude" else "unlike the paper's vehicle"
        sec.paragraph(
            f"Is this vehicle's ascent control more sensitive to altitude? In the normalized "
            f"scheduling variables the gap margin vanishes at delta_h = "
            f"{_f(rb['altitude_boundary_normalized'], '{:.2f}')} and delta_V = "
            f"{_f(rb['velocity_boundary_normalized'], '{:.2f}')}: it is more sensitive to "
            f"{which}, {agree}. In dynamic pressure the two boundaries are close "
            f"({_f(rb['altitude_boundary_dynamic_pressure_change'], '{:+.0%}')} and "
            f"{_f(rb['velocity_boundary_dynamic_pressure_change'], '{:+.0%}')}): the nu-gap "
            "follows dynamic pressure, as the paper observes.")


def render(o, results: dict, figures: dict, surface: Surface | None) -> str:
    """The HTML page of a run: one section per stage (see the ``_*_section`` functions)."""
    rep = HtmlReport(
        "hypergap run report",
        "From the parametric vehicle to the gap-margin robustness map of its ascent control, "
        "following Liu et al., Appl. Sci. 2023, 13, 5189. Every table shows the paper's value "
        "beside ours where one exists; the paper's vehicle differs from ours, so agreement in "
        "trend and order of magnitude is what to look for.",
    )
    if o.failures:
        sec = rep.section("Stages that could not complete")
        for f in o.failures:
            sec.paragraph(f"{f['stage']}: {f['reason']} ({f['kind']})", css="warn")
    _summary(rep.section("Summary"), results)
    for section in (_vehicle_section, _surrogate_section, _trim_section, _lpv_section,
                    _ascent_section, _robustness_section, whole_ascent_section,
                    _run_section):
        section(rep, o, results, figures)
    return rep.render()


def _vehicle_section(rep, o, results: dict, figures: dict) -> None:
    """Geometry, mass properties, views and Cp (not for a model-file run)."""
    v = results["vehicle"]
    sec = rep.section("Vehicle")
    labels = (("length", "length [m]"), ("span", "span [m]"), ("volume", "volume [m^3]"),
              ("wetted_area", "wetted area [m^2]"), ("planform_area", "planform area [m^2]"),
              ("mass", "mass [kg]"), ("pitch_inertia", "pitch inertia I_y [kg m^2]"),
              ("reference_area", "reference area S [m^2]"),
              ("reference_length", "reference length c [m]"),
              ("capture_area", "capture area S_cap [m^2]"), ("n_faces", "mesh triangles"))
    title = ("Geometry and mass properties" if o.vehicle is not None else
             f"Constants of the model file {o.cfg.model_path}")
    sec.table(Table(title, ("quantity", "value"),
                    tuple((label, v[k]) for k, label in labels if k in v)))
    if o.vehicle is None:
        sec.paragraph("Geometry, vehicle views and the Cp field: " + NO_GEOMETRY, css="warn")
        return
    for name in ("vehicle_three_view", "vehicle_isometric", "cp_field"):
        sec.figure(figures[name])


def _surrogate_section(rep, o, results: dict, figures: dict) -> None:
    """Table 1 analogue and fit figures (not for a model-file run)."""
    sec = rep.section("Surrogate model (Table 1)")
    if o.surrogate is None:
        sec.paragraph(NO_GEOMETRY, css="warn")
        return
    rows = []
    for k in COEFFS:
        r = results["surrogate"][k]
        p = r.get("paper_structure", {})
        rows.append((k, r["terms"], r["vaf"], r["rmse"], r["msr"], r["r2"], r["bias"],
                     p.get("vaf", float("nan")), paper.TABLE1[k][0], paper.TABLE1[k][1]))
    sec.table(Table("Held-out fit metrics", ("coefficient", "terms", "VAF [%]", "RMSE", "MSR",
                                             "R2", "bias", "VAF, paper's Eq. 20 terms [%]",
                                             "paper VAF [%]", "paper RMSE"), tuple(rows),
                    note="VAF = (1 - |y - yhat|^2 / |y|^2) x 100 % (the paper's definition); "
                         "metrics on held-out Latin-hypercube points."))
    for k in COEFFS:
        sec.figure(figures[f"fit_{k}"])
    sec.figure(figures["model_curves_mach4"])


def _trim_section(rep, o, results: dict, figures: dict) -> None:
    """Table 2 analogue, modes and trim trends."""
    sec = rep.section("Trim (Table 2) and dynamics (Figure 5)")
    rows, mode_rows = [], []
    for r in results["trim_table"]:
        p = r["paper"] or {"alpha_deg": "n/a", "delta_e_deg": "n/a", "phi": "n/a"}
        fm = r["full_model"] or {"alpha_deg": None, "delta_e_deg": None, "phi": None}
        rows.append((f"{r['mach']:g}", r["altitude_m"] / 1e3, _f(r["alpha_deg"]),
                     _f(fm["alpha_deg"]), p["alpha_deg"], _f(r["delta_e_deg"]),
                     _f(fm["delta_e_deg"]), p["delta_e_deg"], _f(r["phi"]), _f(fm["phi"]),
                     p["phi"], r["status"]))
        md = r["modes"] or {}
        mode_rows.append((f"Ma {r['mach']:g}, {r['altitude_m'] / 1e3:g} km",
                          *(", ".join(md[k]["eigenvalues"]) if md.get(k) else "n/a"
                            for k in ("short_period", "phugoid", "height")),
                          ", ".join(r["rhp_poles"]) or "none", ", ".join(r["rhp_zeros"])
                          or "none"))
    sec.table(Table("Level-flight trim: surrogate, full model and the paper",
                    ("Mach", "altitude [km]", "alpha [deg]", "full model", "paper",
                     "delta_e [deg]", "full model", "paper", "phi", "full model", "paper",
                     "status"), tuple(rows),
                    note="'full model' is the trim of the panel + scramjet model itself, the "
                         "check of the surrogate's trim."))
    sec.table(Table("Modes at the Table 2 points (eigenvalues [1/s])",
                    ("point", "short period", "phugoid", "height", "RHP poles",
                     "RHP zeros (V, h outputs)"), tuple(mode_rows),
                    note="The paper (section 5.1): an unstable short period with a +/- pair of "
                         "real roots, a nearly neutral long-period mode and a height mode."))
    tr = results["trim_trends"]
    text = "; ".join(f"{k}: rises with altitude in {100 * v['rises_with_altitude']:.0f} % and "
                     f"falls with Mach in {100 * v['falls_with_mach']:.0f} % of the grid cells"
                     for k, v in tr.items())
    sec.paragraph("The paper reports that trim alpha, delta_e and phi rise with altitude and "
                  f"fall with speed. Ours over the {o.cfg.envelope.grid[0]} x "
                  f"{o.cfg.envelope.grid[1]} envelope grid: {text}.")
    if "pole_zero" in figures:
        sec.figure(figures["pole_zero"])


def _lpv_section(rep, o, results: dict, figures: dict) -> None:
    """The LPV grid chosen by the gap metric."""
    lp = results["lpv"]
    sec = rep.section("LPV grid by the gap metric")
    sec.paragraph(f"{lp['nodes_velocity']} x {lp['nodes_altitude']} nodes in (delta_V, "
                  f"delta_h); largest neighbour {lp['metric']}-gap {_f(lp['max_neighbour_gap'])}"
                  f" against eps_max = {lp['eps_max']:g} (converged: {lp['converged']}).")
    sec.figure(figures["lpv_gaps"])


def _ascent_section(rep, o, results: dict, figures: dict) -> None:
    """Table 3 analogue and the closed-loop tracking."""
    sec = rep.section("Ascent (Table 3, Figure 6)")
    asc = results["ascent"]
    rows = tuple((ph["name"], ph["altitude_start_geopotential_m"],
                  ph["altitude_end_geopotential_m"], ph["mach_start"], ph["mach_end"],
                  *paper.TABLE3.get(i, ("",) * 4)) for i, ph in enumerate(asc["phases"]))
    sec.table(Table("Phases (geopotential altitudes, as the paper's Table 3)",
                    ("phase", "h0 [m]", "h1 [m]", "Ma0", "Ma1", "paper h0", "paper h1",
                     "paper Ma0", "paper Ma1"), rows))
    if "max_altitude_error_m" in asc and asc["max_altitude_error_m"] is not None:
        req, env = o.cfg.requirements, o.cfg.envelope
        a_lo, a_hi = (x * RAD2DEG for x in env.alpha_limit)
        d_lo, d_hi = (x * RAD2DEG for x in env.delta_e_limit)
        sec.table(Table("Closed-loop tracking", ("quantity", "value", "requirement"), (
            ("max |h error| [m]", asc["max_altitude_error_m"],
             f"<= {req.max_altitude_error_m:g}"),
            ("max |V error| [m/s]", asc["max_velocity_error_mps"],
             f"<= {req.max_velocity_error_mps:g}"),
            ("alpha range [deg]", f"{asc['min_alpha_deg']:.3g} .. {asc['max_alpha_deg']:.3g}",
             f"trim bounds {a_lo:g} .. {a_hi:g}"),
            ("max |delta_e| [deg]", asc["max_abs_delta_e_deg"],
             f"trim bounds {d_lo:g} .. {d_hi:g}"),
            ("phi range", f"{asc['min_phi']:.3g} .. {asc['max_phi']:.3g}",
             f"{env.phi_limit[0]:g} .. {env.phi_limit[1]:g}"),
            ("completed", str(asc["completed"]), "True"))))
    heat = results.get("heating")
    if heat is not None:
        lim = "none" if heat["limit_w_m2"] is None else f"{heat['limit_w_m2'] / 1e3:.4g}"
        peak_kw = heat["peak_heat_flux_w_m2"] / 1e3
        sec.paragraph(f"Stagnation-point heating ({heat['method']}, nose radius "
                      f"{heat['nose_radius_m']:.3g} m): peak {peak_kw:.4g} kW/m^2 at t = "
                      f"{heat['time_of_peak_s']:.1f} s, heat load "
                      f"{heat['heat_load_j_m2'] / 1e6:.4g} MJ/m^2; limit {lim} kW/m^2 "
                      f"(met: {heat['met']}).")
    for name in ("ascent_plan", "ascent_tracking"):
        if name in figures:
            sec.figure(figures[name])


def _robustness_section(rep, o, results: dict, figures: dict) -> None:
    """Design points, maps, boundaries and the theorem check."""
    rb = results["robustness"]
    sec = rep.section("Robustness (Figures 7-9)")
    if rb["design_points"]:
        rows = tuple((d["name"], d["velocity_mps"], d["altitude_m"], d["ncsm"],
                      _f(d["altitude_boundary"]["value"]), _f(d["velocity_boundary"]["value"]),
                      d["theorem_check"]["points"], d["theorem_check"]["stable"],
                      d["theorem_check"]["unstable_with_positive_margin"])
                     for d in rb["design_points"])
        sec.table(Table("Design points", ("design point", "V [m/s]", "h [m]", "NCSM b(P,K)",
                                          "altitude boundary [m]", "velocity boundary [m/s]",
                                          "map points", "stable", "unstable with nu_m > 0"),
                        rows))
        sec.table(Table("Against the paper", ("quantity", "ours", "paper"), (
            ("NCSM at the ascent start", rb["ncsm_design_point"],
             paper.ROBUSTNESS["ncsm_design_point"]),
            ("altitude deviation where the gap margin vanishes [m]",
             _f(rb["altitude_boundary_m"]), paper.ROBUSTNESS["altitude_boundary_m"]),
            ("velocity deviation where the gap margin vanishes [m/s]",
             _f(rb["velocity_boundary_mps"]), paper.ROBUSTNESS["velocity_boundary_mps"]),
            ("boundaries in the scheduling variables (delta_h, delta_V)",
             f"{_f(rb['altitude_boundary_normalized'], '{:.3f}')}, "
             f"{_f(rb['velocity_boundary_normalized'], '{:.3f}')}", "n/a"),
            ("dynamic-pressure change at the (altitude, velocity) boundary",
             f"{_f(rb['altitude_boundary_dynamic_pressure_change'], '{:+.1%}')}, "
             f"{_f(rb['velocity_boundary_dynamic_pressure_change'], '{:+.1%}')}", "n/a"),
            ("more sensitive to (nearer in delta_h, delta_V)", str(rb["more_sensitive_to"]),
             "altitude"))),
        )
        th = rb["theorem_check"]
        sec.paragraph(
            f"Robust stability theorem check over {th['points']} map points: {th['stable']} "
            f"closed loops stable, {th['unstable_with_positive_margin']} unstable where "
            f"b(P_i, K_i) > nu(P_i, P_j) (the theorem says none); the margin certifies "
            f"{th['guaranteed']} points and leaves {th['conservative']} stable points "
            f"uncertified (conservatism {100 * th['conservatism']:.0f} %).")
        dy = np.asarray(o.cfg.robustness.output_scale)
        du = np.asarray(o.cfg.robustness.input_scale)
        sec.paragraph(
            f"Scaling (nu depends on units; one scaling for every plant): outputs divided by "
            f"V {dy[0]:g} m/s, gamma {dy[1] * RAD2DEG:g} deg, h {dy[2]:g} m, alpha "
            f"{dy[3] * RAD2DEG:g} deg, q {dy[4] * RAD2DEG:g} deg/s; inputs by delta_e "
            f"{du[0] * RAD2DEG:g} deg, phi {du[1]:g}. Boundaries by root bracketing to "
            f"{rb['altitude_boundary_precision_m']:g} m and "
            f"{rb['velocity_boundary_precision_mps']:g} m/s.")
        for m in o.maps:
            sec.figure(figures[f"ncsm_nu_{m.name.replace(' ', '_')}"])
        sec.figure(figures["gap_margin"])
        sec.figure(figures["path_margins"])
    else:
        sec.paragraph("No controller could be designed; see the failures above.", css="warn")


def _run_section(rep, o, results: dict, figures: dict) -> None:
    """Provenance and timings."""
    sec = rep.section("Run")
    sec.table(Table("Provenance", ("item", "value"), (
        ("hypergap", __version__), ("python", sys.version.split()[0]),
        ("numpy", np.__version__), ("config", o.cfg.source or "built-in default run"),
        ("vehicle", str(o.cfg.vehicle_path) if o.cfg.vehicle_path else "built-in default"),
        ("config hash", o.cfg.hash), ("seed", o.cfg.run.seed))))
    sec.table(Table("Stage timings (this run; cached stages show their load time)",
                    ("stage", "seconds"),
                    tuple((k, v) for k, v in results.get("timings", {}).items()),
                    note="Total time, the report stage and the peak memory are in "
                         "manifest.json and results.json."))
