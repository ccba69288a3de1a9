"""Outputs of ``hypergap run``: results.json, CSV tables, PNG figures, mesh, model file, report.

Everything is written into a staging folder; :func:`~hypergap.pipeline.manifest.finalize` then
moves each file into the output folder with :func:`os.replace` and writes ``manifest.json``
last.  The schema of
``results.json`` is documented in ``docs/results.md``.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap.aero import panel_loads
from hypergap.analysis import RobustnessMap, TheoremCheck
from hypergap.atmosphere import standard_atmosphere
from hypergap.fileio import atomic_write_text
from hypergap.pipeline import report_page
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.stages import PAPER_ROBUSTNESS, PAPER_TABLE1, trim_trends
from hypergap.pipeline.store import to_json
from hypergap.units import DEG

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)

__all__ = ["Outputs", "finalize", "rebuild_map", "requirement_checks", "write_outputs"]



@dataclass(frozen=True)
class Outputs:
    """Everything the outputs are made from (objects of this run and cached stage data)."""

    cfg: object
    vehicle: object
    full: object
    surrogate: object
    model_file: object
    trim_rows: tuple
    full_trim: object
    envelope: object
    lpv: object
    plan: object
    designs: tuple
    simulation: object
    robustness: tuple
    failures: tuple
    curve_condition: tuple
    curve_alphas_deg: np.ndarray
    curve_deltas_deg: np.ndarray
    heating: object = None
    fidelity: object = None
    schedule: object = None
    boundaries: object = None


def rebuild_map(stage) -> RobustnessMap:
    """A :class:`RobustnessMap` from a cached robustness stage."""
    m, a = stage.meta, stage.arrays
    return RobustnessMap(
        name=m["name"], design_velocity=m["velocity"], design_altitude=m["altitude"],
        velocities=a["velocities"], altitudes=a["altitudes"], ncsm=a["ncsm"],
        nu_gap=a["nu_gap"], ncsm_design=m["ncsm_design"], stable=a["stable"].astype(bool),
        status=a["status"], theorem=TheoremCheck(**m["theorem"]),
    )


def _csv(path: Path, header, rows) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    atomic_write_text(path, buf.getvalue())


def _num(x):
    """JSON-friendly float: None for non-finite values."""
    x = float(x)
    return x if np.isfinite(x) else None


def _surrogate_results(sur) -> dict:
    out = {}
    for row in sur.meta["table"]:
        k = row["coefficient"]
        entry = out.setdefault(k, {})
        rec = {"vaf": row["vaf"], "rmse": row["rmse"], "msr": row["msr"], "r2": row["r2"],
               "bias": row["bias"], "terms": row["n_terms"], "target_met": row["target_met"]}
        if row["structure"] == "selected":
            entry.update(rec)
        else:
            entry["paper_structure"] = rec
        entry["paper_table1"] = {"vaf": PAPER_TABLE1[k][0], "rmse": PAPER_TABLE1[k][1]}
    return out


def _trim_results(rows, full_trim) -> list[dict]:
    out = []
    for r, f in zip(rows, full_trim.meta["rows"]):
        tp = r.point
        ok = tp.ok
        out.append({
            "mach": r.mach, "altitude_m": r.altitude,
            "alpha_deg": _num(tp.alpha * RAD2DEG) if ok else None,
            "delta_e_deg": _num(tp.delta_e * RAD2DEG) if ok else None,
            "phi": _num(tp.phi) if ok else None,
            "status": tp.status.name, "message": tp.message,
            "paper": {"alpha_deg": r.paper[0], "delta_e_deg": r.paper[1], "phi": r.paper[2]},
            "full_model": {"alpha_deg": _num(f["alpha"] * RAD2DEG),
                           "delta_e_deg": _num(f["delta_e"] * RAD2DEG), "phi": _num(f["phi"]),
                           "status": f["status"]},
            "modes": _modes(r.modes),
            "short_period": (None if r.modes is None or r.modes.short_period is None else
                             [complex(e).real for e in r.modes.short_period.eigenvalues]),
            "rhp_poles": [] if r.modes is None else [str(complex(p)) for p in r.modes.rhp_poles],
            "rhp_zeros": [] if r.modes is None else [str(complex(z)) for z in r.modes.rhp_zeros],
        })
    return out


def _modes(analysis) -> dict | None:
    if analysis is None:
        return None
    out = {}
    for name in ("short_period", "phugoid", "height"):
        m = getattr(analysis, name)
        out[name] = None if m is None else {
            "eigenvalues": [str(complex(e)) for e in m.eigenvalues],
            "natural_frequency": _num(m.natural_frequency), "damping": _num(m.damping),
            "unstable": bool(m.unstable)}
    return out


def _sides(meta: dict, axis: str) -> tuple[float, float]:
    """(increase, decrease) of a cached boundary; JSON stores 'not found' (inf) as null."""
    b = meta["boundaries"][axis]
    return tuple(np.inf if b[k] is None else float(b[k]) for k in ("increase", "decrease"))


def _boundary(meta: dict, axis: str) -> dict:
    b = meta["boundaries"][axis]
    up, down = _sides(meta, axis)
    near = min(up, down)
    return {"value": _num(near), "increase": _num(up), "decrease": _num(down),
            "precision": b["precision"],
            "max_deviation": b["max_deviation"], "limited_by_trim": b["limited_by_trim"]}


def _dynamic_pressure_change(meta: dict, axis: str) -> float | None:
    """Relative change of q = rho V^2 / 2 at the nearer boundary along ``axis`` [-]."""
    up, down = _sides(meta, axis)
    d = -down if down <= up else up
    if not np.isfinite(d):
        return None
    v0, h0 = meta["velocity"], meta["altitude"]
    v1, h1 = (v0, h0 + d) if axis == "altitude" else (v0 + d, h0)
    q0 = float(standard_atmosphere(h0).density) * v0**2
    return float(standard_atmosphere(h1).density) * v1**2 / q0 - 1.0


def _sensitivity(alt: float | None, vel: float | None, envelope) -> dict:
    """Compare the two boundaries in the normalized scheduling variables (paper section 3).

    A deviation d in altitude is d / ((h_max - h_min) / 2) in delta_h, likewise in velocity:
    the axis whose boundary is nearer in these units is the more sensitive one.
    """
    half_h = 0.5 * (envelope.altitude[1] - envelope.altitude[0])
    half_v = 0.5 * (envelope.velocity[1] - envelope.velocity[0])
    dh = None if alt is None else alt / half_h
    dv = None if vel is None else vel / half_v
    if dh is None and dv is None:
        which = None
    elif dv is None or (dh is not None and dh < dv):
        which = "altitude"
    else:
        which = "velocity"
    return {"altitude_boundary_normalized": dh, "velocity_boundary_normalized": dv,
            "more_sensitive_to": which}


def _path_summary(a) -> dict:
    gm = a["path_ncsm"] - a["path_nu_gap"]
    ok = np.isfinite(gm)
    return {"points": int(ok.sum()), "stable": int(a["path_stable"].sum()),
            "min_gap_margin": _num(np.min(gm[ok])) if ok.any() else None,
            "positive_margin_fraction": float(np.mean(gm[ok] > 0)) if ok.any() else None,
            "first_negative_margin_time_s": (_num(a["path_t"][ok][np.argmax(gm[ok] <= 0)])
                                             if ok.any() and np.any(gm[ok] <= 0) else None)}


def _robustness_results(stages_, maps, envelope) -> dict:
    if not stages_:
        return {"design_points": [], "ncsm_design_point": None, "altitude_boundary_m": None,
                "velocity_boundary_mps": None, "theorem_check": None,
                "paper": PAPER_ROBUSTNESS}
    start = stages_[0].meta
    alt, vel = _boundary(start, "altitude"), _boundary(start, "velocity")
    theorem = {"points": 0, "stable": 0, "unstable_with_positive_margin": 0, "guaranteed": 0,
               "conservative": 0}
    for m in maps:
        for k in theorem:
            theorem[k] += int(getattr(m.theorem, k))
    theorem["conservatism"] = (theorem["conservative"] / theorem["stable"]
                               if theorem["stable"] else 0.0)
    return {
        "design_points": [
            {"name": s.meta["name"], "velocity_mps": s.meta["velocity"],
             "altitude_m": s.meta["altitude"], "ncsm": s.meta["ncsm_design"],
             "altitude_boundary": _boundary(s.meta, "altitude"),
             "velocity_boundary": _boundary(s.meta, "velocity"),
             "theorem_check": s.meta["theorem"],
             "along_ascent": _path_summary(s.arrays)}
            for s in stages_
        ],
        "ncsm_design_point": start["ncsm_design"],
        "altitude_boundary_m": alt["value"],
        "altitude_boundary_precision_m": alt["precision"],
        "velocity_boundary_mps": vel["value"],
        "velocity_boundary_precision_mps": vel["precision"],
        **_sensitivity(alt["value"], vel["value"], envelope),
        "altitude_boundary_dynamic_pressure_change": _dynamic_pressure_change(start, "altitude"),
        "velocity_boundary_dynamic_pressure_change": _dynamic_pressure_change(start, "velocity"),
        "theorem_check": theorem,
        "paper": PAPER_ROBUSTNESS,
    }


def _heating_results(heating) -> dict | None:
    """Stagnation-point heating along the plan (hypergap.guidance.heating), or None."""
    if heating is None:
        return None
    return {"method": "Sutton-Graves (NASA TR R-376, 1971)",
            "nose_radius_m": heating.nose_radius,
            "peak_heat_flux_w_m2": heating.peak_heat_flux,
            "time_of_peak_s": heating.time_of_peak, "heat_load_j_m2": heating.heat_load,
            "limit_w_m2": heating.limit, "met": heating.met}


def _ascent_results(plan, sim) -> dict:
    if plan is None:
        return {"phases": [], "max_altitude_error_m": None, "max_velocity_error_mps": None}
    phases = [{
        "name": s.name, "t_start_s": s.t_start, "t_end_s": s.t_end,
        "altitude_start_m": s.altitude_start, "altitude_end_m": s.altitude_end,
        "altitude_start_geopotential_m": s.altitude_start_geopotential,
        "altitude_end_geopotential_m": s.altitude_end_geopotential,
        "mach_start": s.mach_start, "mach_end": s.mach_end,
        "velocity_start_mps": s.velocity_start, "velocity_end_mps": s.velocity_end,
        "dynamic_pressure_start_pa": s.q_start, "dynamic_pressure_end_pa": s.q_end,
    } for s in plan.summary]
    out = {"phases": phases, "duration_s": float(plan.t[-1] - plan.t[0])}
    if sim is not None:
        m = sim.metrics
        out.update({
            "completed": bool(m.completed), "message": sim.message,
            "max_altitude_error_m": m.max_altitude_error,
            "max_velocity_error_mps": m.max_velocity_error,
            "rms_altitude_error_m": m.rms_altitude_error,
            "rms_velocity_error_mps": m.rms_velocity_error,
            "max_alpha_deg": m.max_alpha * RAD2DEG, "min_alpha_deg": m.min_alpha * RAD2DEG,
            "max_abs_delta_e_deg": m.max_abs_delta_e * RAD2DEG,
            "max_abs_delta_e_rate_deg_s": m.max_abs_delta_e_rate * RAD2DEG,
            "max_phi": m.max_phi, "min_phi": m.min_phi,
            "saturated_fraction": m.saturated_fraction,
        })
    return out


def _check(name: str, value, op: str, required: float, unit: str = "") -> dict:
    """One requirement: ``value op required``; ``met`` is None when there is no value."""
    ok = None
    if value is not None and np.isfinite(value):
        ok = bool(value <= required) if op == "<=" else bool(value >= required)
    return {"name": name, "value": None if value is None else _num(value), "op": op,
            "required": float(required), "unit": unit, "met": ok}


def requirement_checks(cfg, results: dict) -> list[dict]:
    """Every target and requirement of the run, met or missed, from the configured values.

    Surrogate held-out VAF of each coefficient (``surrogate.target_vaf``), closed-loop
    tracking (``requirements.max_altitude_error_m``, ``max_velocity_error_mps``), trim
    coverage of the envelope grid (``requirements.trim_coverage``) and, at each design point,
    the fraction of the ascent with a positive gap margin (``requirements.gap_margin_coverage``).
    A requirement whose stage did not complete has ``value`` None and ``met`` None (not met).
    """
    req = cfg.requirements
    out = [_check(f"surrogate {k} held-out VAF", results["surrogate"][k].get("vaf"), ">=",
                  cfg.surrogate.target_vaf, "%") for k in results["surrogate"]]
    asc = results["ascent"]
    out.append(_check("ascent max |h error|", asc.get("max_altitude_error_m"), "<=",
                      req.max_altitude_error_m, "m"))
    out.append(_check("ascent max |V error|", asc.get("max_velocity_error_mps"), "<=",
                      req.max_velocity_error_mps, "m/s"))
    env = results["trim_envelope"]
    cover = env["trimmed"] / env["points"] if env["points"] else None
    out.append(_check("trim coverage of the envelope grid", cover, ">=", req.trim_coverage))
    for d in results["robustness"]["design_points"]:
        out.append(_check(f"positive gap margin along the ascent ({d['name']})",
                          d["along_ascent"]["positive_margin_fraction"], ">=",
                          req.gap_margin_coverage))
    return out


def _issue16_results(o: Outputs) -> dict:
    """``surrogate_fidelity``, ``scheduled_control``, ``boundary_validation`` (docs/results.md)."""
    out = {"surrogate_fidelity": None, "scheduled_control": None, "boundary_validation": None}
    if o.fidelity is not None:
        m, a = o.fidelity.meta, o.fidelity.arrays
        after = a["path_nu_after"]
        out["surrogate_fidelity"] = {
            "max_nu_gap_along_ascent": _num(np.nanmax(after)) if np.isfinite(after).any()
            else None,
            "max_nu_gap_along_ascent_before": _num(m["history"][0]),
            "target": m["target"], "target_fraction": m["fraction"],
            "ncsm_ascent_start": m["ncsm_ascent_start"], "met": m["met"],
            "refinement_rounds": m["rounds"], "samples_added": m["samples_added"],
            "best_round": m.get("best_round", m["rounds"]),
            "budget": {"max_rounds": m["max_rounds"],
                       "samples_per_round": m["samples_per_round"]},
            "history": [_num(x) for x in m["history"]],
            "along_ascent": {"t_s": a["path_t"].tolist(),
                             "nu_before": [_num(x) for x in a["path_nu_before"]],
                             "nu_after": [_num(x) for x in after]},
            "envelope_grid": {"mach": a["grid_mach"].tolist(),
                              "altitude_m": a["grid_altitude"].tolist(),
                              "nu_before": [_num(x) for x in a["grid_nu_before"]],
                              "nu_after": [_num(x) for x in a["grid_nu_after"]]},
        }
    if o.schedule is not None:
        m = o.schedule.meta
        out["scheduled_control"] = {
            **{k: m[k] for k in ("design_points", "covered", "min_gap_margin_along_ascent",
                                 "max_altitude_error_m", "max_velocity_error_mps", "safety",
                                 "points", "ncsm_design", "completed", "message",
                                 "meets_requirements")},
            "controllers": len(m["design_points"]),
            "lpv_nodes": int(len(o.lpv.nodes_v) * len(o.lpv.nodes_h)),
        }
    if o.boundaries is not None:
        out["boundary_validation"] = dict(o.boundaries.meta)
    return out


def write_outputs(o: Outputs, staging: Path, runner) -> dict:
    """Write every output file into ``staging``; return the results dictionary."""
    figs = staging / "figures"
    tables = staging / "tables"
    mesh_dir = staging / "mesh"
    for d in (figs, tables, mesh_dir):
        d.mkdir(parents=True, exist_ok=True)
    refined = o.fidelity.meta["model_toml"] if o.fidelity is not None else None
    atomic_write_text(staging / "model.toml", refined or o.surrogate.meta["model_toml"])

    # mesh with Cp at the ascent start (or the first Table 2 point)
    if o.designs:
        tp = o.designs[0].trim
    else:
        tp = o.trim_rows[0].point
    alpha = float(tp.alpha) if np.isfinite(tp.alpha) else 0.03
    delta_e = float(tp.delta_e) if np.isfinite(tp.delta_e) else 0.0
    mesh = o.vehicle.mesh(delta_e)
    loads = panel_loads(mesh, np.array([tp.mach]), np.array([alpha]),
                        reference=o.vehicle.reference, mask=o.vehicle.integration_mask,
                        return_cp=True)
    cp = np.asarray(loads.cp)[0]
    mesh.to_file(mesh_dir / "vehicle.stl")
    mesh.to_file(mesh_dir / "vehicle.vtu", cell_data={"cp": cp})
    cp_condition = (float(tp.mach), alpha, delta_e)

    maps = [rebuild_map(s) for s in o.robustness]
    _write_tables(o, tables, maps)
    figures = report_page.make_figures(o, figs, mesh, cp, cp_condition, maps)

    results = {
        "schema": "hypergap-results/1",
        "vehicle": o.vehicle.summary().to_dict(),
        "surrogate": _surrogate_results(o.surrogate),
        "trim_table": _trim_results(o.trim_rows, o.full_trim),
        "trim_trends": trim_trends(o.envelope),
        "trim_envelope": {"points": int(np.size(o.envelope.status)),
                          "trimmed": int(np.sum(o.envelope.ok))},
        "lpv": {"eps_max": o.cfg.lpv.eps_max, "metric": o.cfg.lpv.metric,
                "nodes_velocity": int(len(o.lpv.nodes_v)),
                "nodes_altitude": int(len(o.lpv.nodes_h)),
                "max_neighbour_gap": _num(o.lpv.max_neighbour_gap),
                "converged": bool(o.lpv.converged)},
        "ascent": _ascent_results(o.plan, o.simulation),
        "heating": _heating_results(o.heating),
        "robustness": _robustness_results(o.robustness, maps, o.lpv.envelope),
        **_issue16_results(o),
        "failures": list(o.failures),
        "timings": {r.name: round(r.seconds, 4) for r in runner.records},
    }
    results["requirements"] = requirement_checks(o.cfg, results)
    html = report_page.render(o, results, figures, maps, cp_condition)
    atomic_write_text(staging / "report.html", html)
    atomic_write_text(staging / "results.json", to_json(results))
    return results


def _write_tables(o: Outputs, tables: Path, maps) -> None:
    rows = [(r["coefficient"], r["structure"], r["n_terms"], r["vaf"], r["rmse"], r["msr"],
             r["r2"], r["bias"]) for r in o.surrogate.meta["table"]]
    _csv(tables / "table1_surrogate.csv",
         ("coefficient", "structure", "terms", "vaf_pct", "rmse", "msr", "r2", "bias"), rows)
    _csv(tables / "table2_trim.csv",
         ("mach", "altitude_m", "alpha_deg", "delta_e_deg", "phi", "status",
          "paper_alpha_deg", "paper_delta_e_deg", "paper_phi"),
         [(r.mach, r.altitude, r.point.alpha * RAD2DEG, r.point.delta_e * RAD2DEG,
           r.point.phi, r.point.status.name, *r.paper) for r in o.trim_rows])
    _csv(tables / "trim_envelope.csv",
         ("mach", "altitude_m", "velocity_mps", "dynamic_pressure_pa", "alpha_rad",
          "delta_e_rad", "phi", "theta_rad", "res_vdot", "res_alphadot", "res_qdot", "status",
          "message"), o.envelope.rows())
    if o.plan is not None:
        _csv(tables / "table3_ascent.csv",
             ("phase", "altitude_start_geopotential_m", "altitude_end_geopotential_m",
              "mach_start", "mach_end", "t_start_s", "t_end_s"),
             [(s.name, s.altitude_start_geopotential, s.altitude_end_geopotential,
               s.mach_start, s.mach_end, s.t_start, s.t_end) for s in o.plan.summary])
    if o.simulation is not None:
        a = o.simulation
        cols = np.column_stack([a.t, a.x, a.u, a.reference, a.velocity_error,
                                a.altitude_error])
        _csv(tables / "ascent_simulation.csv",
             ("t_s", "h_m", "V_mps", "alpha_rad", "theta_rad", "q_radps", "delta_e_rad", "phi",
              "V_ref_mps", "h_ref_m", "V_error_mps", "h_error_m"), cols.tolist())
    for m in maps:
        vv, hh = np.meshgrid(m.velocities, m.altitudes)
        slug = m.name.replace(" ", "_")
        _csv(tables / f"robustness_{slug}.csv",
             ("velocity_mps", "altitude_m", "ncsm", "nu_gap", "gap_margin", "stable"),
             np.column_stack([vv.ravel(), hh.ravel(), m.ncsm.ravel(), m.nu_gap.ravel(),
                              m.gap_margin.ravel(), m.stable.ravel().astype(int)]).tolist())
