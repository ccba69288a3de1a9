"""The content of ``results.json``, built from the typed stage results of a run.

Every value comes from the frozen results in :class:`~hypergap.pipeline.outputs.Outputs`;
the schema is documented in ``docs/results.md``.  The dictionary is written, never read back
to render anything.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from hypergap import paper
from hypergap.analysis import MarginBoundary
from hypergap.analysis.boundaries import BoundaryValidation
from hypergap.atmosphere import standard_atmosphere
from hypergap.flightcontrol import tracking_met
from hypergap.pipeline.ascent_results import FidelityResult, ScheduleResult, found_pair
from hypergap.pipeline.requirements import Requirement
from hypergap.pipeline.stages import (
    PathMargins,
    RobustnessStudy,
    TrimRow,
    TrimRows,
    trim_trends,
)
from hypergap.pipeline.surrogate_stage import SurrogateStage
from hypergap.units import DEG

__all__ = ["PathSummary", "Requirement", "build_results", "dynamic_pressure_change",
           "path_summary", "requirement_checks", "run_requirements", "sensitivity"]

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)
SCHEMA = "hypergap-results/1"


def _num(x):
    """JSON-friendly float: None for non-finite values."""
    x = float(x)
    return x if np.isfinite(x) else None


def _surrogate_results(sur: SurrogateStage | None) -> dict | None:
    if sur is None:  # a model-file run has no surrogate stage
        return None
    out = {}
    for row in sur.table:
        k = row.coefficient
        entry = out.setdefault(k, {})
        rec = {"vaf": row.vaf, "rmse": row.rmse, "msr": row.msr, "r2": row.r2,
               "bias": row.bias, "terms": row.n_terms, "target_met": row.target_met}
        if row.structure == "selected":
            entry.update(rec)
        else:
            entry["paper_structure"] = rec
        if k in paper.TABLE1:   # the rate derivatives CL_q, Cm_q have no paper value
            entry["paper_table1"] = {"vaf": paper.TABLE1[k][0], "rmse": paper.TABLE1[k][1]}
    return out


def _full_model_trim(row: TrimRow | None) -> dict | None:
    if row is None:
        return None
    tp = row.point
    return {"alpha_deg": _num(tp.alpha * RAD2DEG), "delta_e_deg": _num(tp.delta_e * RAD2DEG),
            "phi": _num(tp.phi), "status": tp.status.name}


def _trim_results(rows: tuple[TrimRow, ...], full_trim: TrimRows | None) -> list[dict]:
    out = []
    full_rows = full_trim.rows if full_trim is not None else (None,) * len(rows)
    for r, f in zip(rows, full_rows):
        tp = r.point
        ok = tp.ok
        out.append({
            "mach": r.mach, "altitude_m": r.altitude,
            "alpha_deg": _num(tp.alpha * RAD2DEG) if ok else None,
            "delta_e_deg": _num(tp.delta_e * RAD2DEG) if ok else None,
            "phi": _num(tp.phi) if ok else None,
            "status": tp.status.name, "message": tp.message,
            "paper": (None if r.paper is None else
                      {"alpha_deg": r.paper[0], "delta_e_deg": r.paper[1], "phi": r.paper[2]}),
            "full_model": _full_model_trim(f),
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


def _boundary(b: MarginBoundary) -> dict:
    return {"value": _num(b.nearest), "increase": _num(b.increase), "decrease": _num(b.decrease),
            "precision": b.precision, "max_deviation": b.max_deviation,
            "limited_by_trim": list(b.limited_by_trim)}


def dynamic_pressure_change(b: MarginBoundary, velocity: float, altitude: float
                             ) -> float | None:
    """Relative change of q = rho V^2 / 2 at the nearer side of boundary ``b`` from the design
    point (``velocity`` [m/s], ``altitude`` [m]) [-]."""
    d = -b.decrease if b.decrease <= b.increase else b.increase
    if not np.isfinite(d):
        return None
    v0, h0 = velocity, altitude
    v1, h1 = (v0, h0 + d) if b.axis.value == "altitude" else (v0 + d, h0)
    q0 = float(standard_atmosphere(h0).density) * v0**2
    return float(standard_atmosphere(h1).density) * v1**2 / q0 - 1.0


def sensitivity(alt: float | None, vel: float | None, envelope) -> dict:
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


@dataclass(frozen=True)
class PathSummary:
    """One controller's gap margin along the planned ascent, summarized.

    Attributes
    ----------
    points : int
        Ascent samples with a plant (trim found).
    stable : int
        Samples whose closed loop is stable.
    min_gap_margin : float or None
        Smallest b(P_i, K_i) - nu(P_i, P_j) along the ascent [-].
    positive_margin_fraction : float or None
        Share of the samples with a positive gap margin [-].
    first_negative_margin_time_s : float or None
        Plan time of the first sample whose margin is <= 0 [s]; None when it stays positive.
    """

    points: int
    stable: int
    min_gap_margin: float | None
    positive_margin_fraction: float | None
    first_negative_margin_time_s: float | None


def path_summary(p: PathMargins | None) -> PathSummary | None:
    """The :class:`PathSummary` of a design point's margins along the ascent (None without)."""
    if p is None:
        return None
    gm = p.margins.gap_margin
    ok = np.isfinite(gm)
    return PathSummary(
        points=int(ok.sum()), stable=int(p.margins.stable.sum()),
        min_gap_margin=_num(np.min(gm[ok])) if ok.any() else None,
        positive_margin_fraction=float(np.mean(gm[ok] > 0)) if ok.any() else None,
        first_negative_margin_time_s=(_num(p.t[ok][np.argmax(gm[ok] <= 0)])
                                      if ok.any() and np.any(gm[ok] <= 0) else None))


def _design_point(s: RobustnessStudy) -> dict:
    m = s.map
    return {"name": m.name, "velocity_mps": m.design_velocity, "altitude_m": m.design_altitude,
            "ncsm": m.ncsm_design, "altitude_boundary": _boundary(s.altitude_boundary),
            "velocity_boundary": _boundary(s.velocity_boundary),
            "theorem_check": {k: int(getattr(m.theorem, k)) for k in _THEOREM_KEYS},
            "along_ascent": (None if s.path is None else asdict(path_summary(s.path)))}


_THEOREM_KEYS = ("points", "stable", "unstable_with_positive_margin", "guaranteed",
                 "conservative")


def _robustness_results(studies: tuple[RobustnessStudy, ...], envelope) -> dict:
    if not studies:
        return {"design_points": [], "ncsm_design_point": None, "altitude_boundary_m": None,
                "velocity_boundary_mps": None, "theorem_check": None,
                "paper": paper.ROBUSTNESS}
    start = studies[0]
    v0, h0 = start.map.design_velocity, start.map.design_altitude
    alt, vel = _boundary(start.altitude_boundary), _boundary(start.velocity_boundary)
    theorem = {k: sum(int(getattr(s.map.theorem, k)) for s in studies) for k in _THEOREM_KEYS}
    theorem["conservatism"] = (theorem["conservative"] / theorem["stable"]
                               if theorem["stable"] else 0.0)
    return {
        "design_points": [_design_point(s) for s in studies],
        "ncsm_design_point": start.map.ncsm_design,
        "altitude_boundary_m": alt["value"],
        "altitude_boundary_precision_m": alt["precision"],
        "velocity_boundary_mps": vel["value"],
        "velocity_boundary_precision_mps": vel["precision"],
        **sensitivity(alt["value"], vel["value"], envelope),
        "altitude_boundary_dynamic_pressure_change": dynamic_pressure_change(
            start.altitude_boundary, v0, h0),
        "velocity_boundary_dynamic_pressure_change": dynamic_pressure_change(
            start.velocity_boundary, v0, h0),
        "theorem_check": theorem,
        "paper": paper.ROBUSTNESS,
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


def requirement_checks(cfg, *, vaf: dict, altitude_error: float | None,
                       velocity_error: float | None, trim_coverage: float | None,
                       gap_margin_coverage: dict) -> tuple[Requirement, ...]:
    """Every target and requirement of the run, met or missed, from the configured values.

    Surrogate held-out VAF of each coefficient (``vaf``: coefficient -> VAF [%], checked
    against ``surrogate.target_vaf``; empty in a model-file run), closed-loop tracking
    (``altitude_error`` [m], ``velocity_error`` [m/s] against
    ``requirements.max_altitude_error_m``, ``max_velocity_error_mps``), trim coverage of the
    envelope grid (``trim_coverage`` [-] against ``requirements.trim_coverage``) and, at each
    design point, the fraction of the ascent with a positive gap margin
    (``gap_margin_coverage``: design point -> fraction [-], against
    ``requirements.gap_margin_coverage``).  A value None is a stage that did not complete.
    """
    req = cfg.requirements
    out = [Requirement(f"surrogate {k} held-out VAF", v, ">=", cfg.surrogate.target_vaf, "%")
           for k, v in vaf.items()]
    out += [Requirement("ascent max |h error|", altitude_error, "<=",
                        req.max_altitude_error_m, "m"),
            Requirement("ascent max |V error|", velocity_error, "<=",
                        req.max_velocity_error_mps, "m/s"),
            Requirement("trim coverage of the envelope grid", trim_coverage, ">=",
                        req.trim_coverage)]
    out += [Requirement(f"positive gap margin along the ascent ({name})", f, ">=",
                        req.gap_margin_coverage) for name, f in gap_margin_coverage.items()]
    return tuple(out)


def run_requirements(o) -> tuple[Requirement, ...]:
    """:func:`requirement_checks` of a run's typed results (:class:`Outputs`)."""
    vaf = {} if o.surrogate is None else {k: r.vaf for k, r in o.surrogate.selected().items()}
    m = None if o.simulation is None else o.simulation.metrics
    points = int(np.size(o.envelope.status))
    coverage = {}
    for s in o.robustness:
        summary = path_summary(s.path)
        coverage[s.name] = None if summary is None else summary.positive_margin_fraction
    return requirement_checks(
        o.cfg, vaf=vaf, altitude_error=None if m is None else m.max_altitude_error,
        velocity_error=None if m is None else m.max_velocity_error,
        trim_coverage=int(np.sum(o.envelope.ok)) / points if points else None,
        gap_margin_coverage=coverage)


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




def _vehicle_results(o) -> dict:
    if o.vehicle is not None:
        return o.vehicle.summary().to_dict()
    # a model-file run: the model's constants stand for the vehicle
    vc = o.model_file.vehicle
    return {"model_file": str(o.cfg.model_path), "name": o.model_file.name,
            **{k: getattr(vc, k) for k in ("mass", "pitch_inertia", "reference_area",
                                           "reference_length", "capture_area",
                                           "thrust_offset")}}


def _fidelity_results(f: FidelityResult) -> dict:
    return {
        "max_nu_gap_along_ascent": f.max_nu_after,
        "max_nu_gap_along_ascent_before": _num(f.history[0]),
        "target": f.target, "target_fraction": f.fraction,
        "ncsm_ascent_start": f.ncsm_ascent_start, "met": f.met,
        "refinement_rounds": f.rounds, "samples_added": f.samples_added,
        "best_round": f.best_round,
        "budget": {"max_rounds": f.max_rounds, "samples_per_round": f.samples_per_round},
        "history": [_num(x) for x in f.history],
        "along_ascent": {"t_s": f.path_t.tolist(),
                         "nu_before": [_num(x) for x in f.path_nu_before],
                         "nu_after": [_num(x) for x in f.path_nu_after]},
        "envelope_grid": {"mach": f.grid_mach.tolist(),
                          "altitude_m": f.grid_altitude.tolist(),
                          "nu_before": [_num(x) for x in f.grid_nu_before],
                          "nu_after": [_num(x) for x in f.grid_nu_after]},
    }


def _schedule_results(o) -> dict:
    s: ScheduleResult = o.schedule
    return {
        "design_points": [{"t": d.t, "velocity": d.velocity, "altitude": d.altitude}
                          for d in s.design_points],
        "covered": s.covered, "min_gap_margin_along_ascent": _num(s.min_gap_margin_along_ascent),
        "max_altitude_error_m": _num(s.max_altitude_error),
        "max_velocity_error_mps": _num(s.max_velocity_error), "safety": s.safety,
        "points": s.points, "ncsm_design": [_num(b) for b in s.ncsm_design],
        "completed": s.completed, "message": s.message,
        "meets_requirements": schedule_meets_requirements(o),
        "controllers": len(s.design_points),
        "lpv_nodes": int(len(o.lpv.nodes_v) * len(o.lpv.nodes_h)),
    }


def _axis_validation(v: BoundaryValidation) -> dict:
    """One axis of ``boundary_validation`` (docs/results.md)."""
    crit = {"gap_margin": v.gap_margin, "linear_stability": v.linear_stability,
            "nonlinear": v.nonlinear}
    return {
        **{k: list(found_pair(b)) for k, b in crit.items()},
        "search_range": v.linear_stability.max_deviation,
        "precision": {k: b.precision for k, b in crit.items()},
        "limited_by_trim": {k: list(b.limited_by_trim) for k, b in crit.items()},
        "conservatism": v.conservatism(),
        "gap_inside_linear_stability": v.gap_inside_stability(),
        "nonlinear_agrees_with_linear": v.nonlinear_agrees(),
        "simulations": v.nonlinear.evaluations,
    }


def _issue16_results(o) -> dict:
    """``surrogate_fidelity``, ``scheduled_control``, ``boundary_validation`` (docs/results.md)."""
    bv = o.boundaries
    return {
        "surrogate_fidelity": None if o.fidelity is None else _fidelity_results(o.fidelity),
        "scheduled_control": None if o.schedule is None else _schedule_results(o),
        "boundary_validation": None if bv is None else {
            "hold_time_s": bv.hold_time, **{a: _axis_validation(v) for a, v in bv.axes()}},
    }


def schedule_meets_requirements(o) -> bool:
    """Whether the gap-scheduled closed-loop ascent meets the configured tracking
    requirements (``[requirements]``; evaluated here, not in the cached stage)."""
    s = o.schedule
    return tracking_met(s.completed, s.max_altitude_error, s.max_velocity_error,
                        o.cfg.requirements.max_altitude_error_m,
                        o.cfg.requirements.max_velocity_error_mps)


def build_results(o, timings: dict) -> dict:
    """The ``results.json`` dictionary of a run's :class:`~hypergap.pipeline.outputs.Outputs`
    (``timings``: stage name -> seconds)."""
    results = {
        "schema": SCHEMA,
        "vehicle": _vehicle_results(o),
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
        "robustness": _robustness_results(o.robustness, o.lpv.envelope),
        **_issue16_results(o),
        "failures": list(o.failures),
        "timings": dict(timings),
        "requirements": [r.to_dict() for r in run_requirements(o)],
    }
    return results
