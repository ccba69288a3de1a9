"""Report sections of the vehicle, the surrogate (Table 1), trim and modes (Table 2, Figure 5),
the LPV grid and the ascent (Table 3, Figure 6), read from the run's typed results.

Tables follow the conventions of issue 14 (docs/report-figures.md, "Tables"): units in every
header, engineering numbers (:mod:`hypergap.report.numbers`), column groups where a header
would repeat, at most about ten columns so that a table fits a 1024 px window.
"""

from __future__ import annotations

from hypergap import paper
from hypergap.pipeline.stages import trim_trends
from hypergap.report.html import Table
from hypergap.report.numbers import eigenvalues_text, eng
from hypergap.units import DEG

__all__ = ["NO_GEOMETRY", "ascent_section", "lpv_section", "surrogate_section", "trim_section",
           "vehicle_section"]

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)
NO_GEOMETRY = ("Not available for a model-file run ([run] model / --model): the model file has "
               "no geometry, full model or surrogate database.")

_VEHICLE_LABELS = (
    ("length", "length [m]"), ("span", "span [m]"), ("volume", "volume [m\u00b3]"),
    ("wetted_area", "wetted area [m\u00b2]"), ("planform_area", "planform area [m\u00b2]"),
    ("mass", "mass [kg]"), ("pitch_inertia", "pitch inertia I_y [kg m\u00b2]"),
    ("reference_area", "reference area S [m\u00b2]"),
    ("reference_length", "reference length c [m]"),
    ("capture_area", "capture area S_cap [m\u00b2]"), ("thrust_offset", "thrust offset z_T [m]"),
    ("n_faces", "mesh triangles"))


def vehicle_section(rep, o, figures: dict) -> None:
    """Geometry, mass properties, views and Cp (the model's constants in a model-file run)."""
    sec = rep.section("Vehicle")
    if o.vehicle is not None:
        values, title = o.vehicle.summary().to_dict(), "Geometry and mass properties"
    else:
        vc = o.model_file.vehicle
        values = {k: getattr(vc, k) for k, _ in _VEHICLE_LABELS if hasattr(vc, k)}
        title = f"Constants of the model file {o.cfg.model_path}"
    sec.table(Table(title, ("quantity", "value"),
                    tuple((label, values[k]) for k, label in _VEHICLE_LABELS if k in values)))
    if o.vehicle is None:
        sec.paragraph("Geometry, vehicle views and the Cp field: " + NO_GEOMETRY, css="warn")
        return
    for name in ("vehicle_three_view", "vehicle_isometric", "cp_field"):
        sec.figure(figures[name])


def surrogate_section(rep, o, figures: dict) -> None:
    """Table 1 analogue and fit figures (not for a model-file run)."""
    sec = rep.section("Surrogate model (Table 1)")
    if o.surrogate is None:
        sec.paragraph(NO_GEOMETRY, css="warn")
        return
    paper_structure = {r.coefficient: r for r in o.surrogate.table if r.structure != "selected"}
    rows = []
    for k, r in o.surrogate.selected().items():
        p = paper_structure.get(k)
        rows.append((k, r.n_terms, r.vaf, r.rmse, r.msr, r.r2, r.bias,
                     float("nan") if p is None else p.vaf,
                     *paper.TABLE1.get(k, (float("nan"), float("nan")))))  # CL_q, Cm_q: none
    sec.table(Table("Held-out fit metrics", (
        "coefficient", "terms", "VAF [%]", "RMSE [-]", "MSR [-]", "R\u00b2 [-]", "bias [-]",
        "VAF [%]", "VAF [%]", "RMSE [-]"), tuple(rows),
        groups=(("", 1), ("this run (selected structure)", 6), ("paper's Eq. 20 terms", 1),
                ("paper, Table 1", 2)),
        note="VAF = (1 - |y - yhat|^2 / |y|^2) x 100 % (the paper's definition); metrics on "
             "held-out Latin-hypercube points; the coefficients are dimensionless."))
    for k in o.surrogate.selected():
        if f"fit_{k}" in figures:  # the rate derivatives have no held-out scatter figure
            sec.figure(figures[f"fit_{k}"])
    sec.figure(figures["model_curves_mach4"])


def _trim_cells(point) -> tuple:
    """(alpha [deg], delta_e [deg], phi [-]) of a trim, n/a where it did not trim."""
    if point is None or not point.ok:
        return ("n/a",) * 3
    return (point.alpha * RAD2DEG, point.delta_e * RAD2DEG, point.phi)


def _trim_table(o) -> Table:
    full = o.full_trim.rows if o.full_trim is not None else (None,) * len(o.trim_rows)
    rows = []
    for r, f in zip(o.trim_rows, full):
        ours, fm = _trim_cells(r.point), _trim_cells(None if f is None else f.point)
        pp = r.paper or ("n/a",) * 3
        rows.append((f"{r.mach:g}", f"{r.altitude / 1e3:g}",
                     *(c for k in range(3) for c in (ours[k], fm[k], pp[k])),
                     r.point.status.name))
    sub = ("surrogate", "full model", "paper")
    return Table("Level-flight trim: surrogate, full model and the paper (Table 2)",
                 ("Mach [-]", "h [km]", *sub, *sub, *sub, "status"), tuple(rows),
                 groups=(("", 2), ("\u03b1 [deg]", 3), ("\u03b4e [deg]", 3), ("\u03c6 [-]", 3),
                         ("", 1)),
                 note="'full model' is the trim of the panel + scramjet model itself, the "
                      "check of the surrogate's trim; status is the surrogate trim's.")


def _mode_cells(mode) -> tuple:
    """(eigenvalues [1/s], omega_n [rad/s], zeta [-]) of a mode, n/a without one."""
    if mode is None:
        return ("n/a",) * 3
    return (eigenvalues_text(mode.eigenvalues), eng(mode.natural_frequency, 3),
            eng(mode.damping, 3))


def _modes_table(o) -> Table:
    rows = []
    for r in o.trim_rows:
        if r.modes is None:
            continue
        md = r.modes
        rows.append((f"Ma {r.mach:g}, {r.altitude / 1e3:g} km",
                     *_mode_cells(md.short_period), *_mode_cells(md.phugoid),
                     eigenvalues_text(md.height.eigenvalues) if md.height else "n/a",
                     eigenvalues_text(md.rhp_poles), eigenvalues_text(md.rhp_zeros)))
    return Table(
        "Modes at the Table 2 points (Figure 5)",
        ("point", "roots [1/s]", "\u03c9n [rad/s]", "\u03b6 [-]", "roots [1/s]",
         "\u03c9n [rad/s]", "\u03b6 [-]", "root [1/s]", "poles [1/s]", "zeros (V, h) [1/s]"),
        tuple(rows),
        groups=(("", 1), ("short period", 3), ("phugoid", 3), ("height", 1),
                ("right half plane", 2)),
        note="A conjugate pair prints once as re \u00b1 im j. \u03c9n = sqrt(|l1 l2|) and "
             "\u03b6 = -(l1 + l2) / (2 \u03c9n) of the pair (\u03b6 < 0 or > 1 for a real "
             "pair). The "
             "paper (section 5.1): an unstable short period with a +/- pair of real roots, a "
             "nearly neutral long-period mode and a height mode.")


def trim_section(rep, o, figures: dict) -> None:
    """Table 2 analogue, modes and trim trends."""
    sec = rep.section("Trim (Table 2) and dynamics (Figure 5)")
    sec.table(_trim_table(o))
    sec.table(_modes_table(o))
    tr = trim_trends(o.envelope)
    text = "; ".join(f"{k}: rises with altitude in {100 * v['rises_with_altitude']:.0f} % and "
                     f"falls with Mach in {100 * v['falls_with_mach']:.0f} % of the grid cells"
                     for k, v in tr.items())
    n_m, n_h = o.envelope.shape
    sec.paragraph("The paper reports that trim alpha, delta_e and phi rise with altitude and "
                  f"fall with speed. Ours over the {n_m} x {n_h} envelope grid: {text}.")
    if "pole_zero" in figures:
        sec.figure(figures["pole_zero"])


def lpv_section(rep, o, figures: dict) -> None:
    """The LPV grid chosen by the gap metric."""
    lp, cfg = o.lpv, o.cfg.lpv
    sec = rep.section("LPV grid by the gap metric")
    sec.paragraph(f"{len(lp.nodes_v)} x {len(lp.nodes_h)} nodes in (delta_V, delta_h); "
                  f"largest neighbour {cfg.metric}-gap {eng(lp.max_neighbour_gap)} against "
                  f"eps_max = {cfg.eps_max:g} (converged: {'yes' if lp.converged else 'no'}).")
    sec.figure(figures["lpv_gaps"])


def _phase_table(o) -> Table:
    rows = tuple((s.name, s.altitude_start_geopotential, s.altitude_end_geopotential,
                  s.mach_start, s.mach_end, *paper.TABLE3.get(i, ("n/a",) * 4))
                 for i, s in enumerate(o.plan.summary))
    return Table("Phases (geopotential altitudes, as the paper's Table 3)",
                 ("phase", "H0 [m]", "H1 [m]", "Ma0 [-]", "Ma1 [-]", "H0 [m]", "H1 [m]",
                  "Ma0 [-]", "Ma1 [-]"), rows,
                 groups=(("", 1), ("this run", 4), ("paper, Table 3", 4)))


def _phase_sentence(o) -> str:
    a = o.cfg.ascent
    diffs = [abs(x - p) for i, s in enumerate(o.plan.summary) if i in paper.TABLE3
             for x, p in zip((s.altitude_start_geopotential, s.altitude_end_geopotential),
                             paper.TABLE3[i][:2])]
    agree = f" (largest difference {max(diffs):.0f} m)" if diffs else ""
    return (f"Our phase altitudes equal the paper's{agree} because the phase conditions are "
            f"inputs, not results: constant dynamic pressure {a.dynamic_pressure / 1e3:g} kPa "
            f"from Mach {a.mach_start:g} to {a.mach_end:g}, then constant Mach down to "
            f"{a.final_dynamic_pressure / 1e3:g} kPa and a {a.cruise_duration_s:g} s cruise "
            "([ascent] section); the altitudes follow from them through the US Standard "
            "Atmosphere 1976, as in the paper, so they check the atmosphere, not the vehicle.")


def _tracking_table(o) -> Table:
    m, req, env = o.simulation.metrics, o.cfg.requirements, o.cfg.envelope
    a_lo, a_hi = (x * RAD2DEG for x in env.alpha_limit)
    d_lo, d_hi = (x * RAD2DEG for x in env.delta_e_limit)
    return Table("Closed-loop tracking", ("quantity", "value", "requirement"), (
        ("max |h error| [m]", m.max_altitude_error, f"<= {req.max_altitude_error_m:g}"),
        ("max |V error| [m/s]", m.max_velocity_error, f"<= {req.max_velocity_error_mps:g}"),
        ("alpha range [deg]", f"{eng(m.min_alpha * RAD2DEG, 3)} .. "
         f"{eng(m.max_alpha * RAD2DEG, 3)}", f"trim bounds {a_lo:g} .. {a_hi:g}"),
        ("max |delta_e| [deg]", m.max_abs_delta_e * RAD2DEG,
         f"trim bounds {d_lo:g} .. {d_hi:g}"),
        ("phi range [-]", f"{eng(m.min_phi, 3)} .. {eng(m.max_phi, 3)}",
         f"{env.phi_limit[0]:g} .. {env.phi_limit[1]:g}"),
        ("completed", "yes" if m.completed else "no", "yes")))


def ascent_section(rep, o, figures: dict) -> None:
    """Table 3 analogue, the closed-loop tracking and the heating peak."""
    sec = rep.section("Ascent (Table 3, Figure 6)")
    if o.plan is None:
        sec.paragraph("No ascent plan: see the stages that could not complete.", css="warn")
        return
    sec.table(_phase_table(o))
    sec.paragraph(_phase_sentence(o))
    if o.simulation is not None:
        sec.table(_tracking_table(o))
    for name in ("ascent_plan", "ascent_tracking"):
        if name in figures:
            sec.figure(figures[name])
