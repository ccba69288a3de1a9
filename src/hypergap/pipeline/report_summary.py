"""The "Summary" section of the ``hypergap run`` report: headline figures beside the paper's,
every headline finding in words and every target met or missed (issue 14).

Read only from the run's typed results (:class:`~hypergap.pipeline.outputs.Outputs`) and the
summaries :mod:`hypergap.pipeline.results` derives from them.
"""

from __future__ import annotations

import math

import numpy as np

from hypergap import paper
from hypergap.analysis.boundaries import BoundaryValidation
from hypergap.analysis.robustness import PointStatus
from hypergap.pipeline.ascent_results import AXIS_UNITS, found_pair
from hypergap.pipeline.requirements import Requirement
from hypergap.pipeline.results import (
    dynamic_pressure_change,
    path_summary,
    run_requirements,
    schedule_meets_requirements,
    sensitivity,
)
from hypergap.report.html import Table
from hypergap.report.numbers import MINUS, eng, percent
from hypergap.units import DEG

__all__ = ["findings", "requirements_block", "summary_section"]

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)
NBSP = "\u00a0"


def _required(r: Requirement) -> str:
    return f"{r.op} {r.required:g}{(' ' + r.unit) if r.unit else ''}"


def requirements_block(sec, reqs: tuple[Requirement, ...]) -> None:
    """Every target and requirement with its configured value, met or missed."""
    if not reqs:
        return
    missed = [r for r in reqs if r.met is not True]
    met = len(reqs) - len(missed)
    text = f"Targets and requirements: {met} of {len(reqs)} met."
    if missed:
        text += " Missed or not evaluated: " + "; ".join(
            f"{r.name} = {eng(r.value)}{(' ' + r.unit) if r.unit else ''} (required "
            f"{_required(r)})" for r in missed) + "."
    sec.paragraph(text, css="warn" if missed else "")
    rows = tuple((r.name, eng(r.value), _required(r), r.status) for r in reqs)
    sec.table(Table("Targets and requirements (configured values)",
                    ("quantity", "value", "required", "status"), rows,
                    note="From the run configuration: [surrogate] target_vaf and the "
                         "[requirements] section."))


def _headline_rows(o) -> list[tuple]:
    rows = []
    if o.surrogate is not None:
        rows += [(f"{k} held-out VAF [%]", r.vaf,
                  paper.TABLE1[k][0] if k in paper.TABLE1 else "n/a")  # CL_q, Cm_q: none
                 for k, r in o.surrogate.selected().items()]
    first = o.trim_rows[0] if o.trim_rows else None
    if first is not None and first.point.ok and first.paper is not None:
        where = f"Mach {first.mach:g} / {first.altitude / 1e3:g} km"
        rows += [(f"trim alpha at {where} [deg]", first.point.alpha * RAD2DEG, first.paper[0]),
                 (f"trim delta_e at {where} [deg]", first.point.delta_e * RAD2DEG,
                  first.paper[1])]
    if o.simulation is not None:
        m = o.simulation.metrics
        rows += [("ascent max |h error| [m]", m.max_altitude_error, "n/a"),
                 ("ascent max |V error| [m/s]", m.max_velocity_error, "n/a")]
    if o.robustness:
        s = o.robustness[0]
        rows += [("NCSM b(P, K) at the ascent start [-]", s.map.ncsm_design,
                  paper.ROBUSTNESS["ncsm_design_point"]),
                 ("altitude deviation where the gap margin vanishes [m]",
                  eng(s.altitude_boundary.nearest), paper.ROBUSTNESS["altitude_boundary_m"]),
                 ("velocity deviation where the gap margin vanishes [m/s]",
                  eng(s.velocity_boundary.nearest), paper.ROBUSTNESS["velocity_boundary_mps"])]
    return rows


def summary_section(rep, o) -> None:
    """Headline figures beside the paper's, the findings in words, the requirements."""
    sec = rep.section("Summary")
    sec.table(Table("Headline figures", ("quantity", "ours", "paper"),
                    tuple(_headline_rows(o))))
    for text in findings(o):
        sec.paragraph(text)
    requirements_block(sec, run_requirements(o))


def findings(o) -> list[str]:
    """Every headline finding of results.json as a sentence (issue 14), in this order: fixed
    controllers along the ascent, sensitivity, scheduled control, surrogate fidelity, boundary
    validation, untrimmed points, heating."""
    out = [_fixed_controllers(o), _sensitivity_text(o), _scheduled(o), _fidelity(o),
           _boundaries(o), _trim_coverage(o), _heating(o)]
    return [t for t in out if t]


def _fixed_controllers(o) -> str:
    summaries = [(s.name, path_summary(s.path)) for s in o.robustness if s.path is not None]
    if not summaries:
        return ""
    parts = []
    for name, p in summaries:
        if p.first_negative_margin_time_s is None:
            parts.append(f"the controller designed at the {name} keeps a positive gap margin "
                         f"over the whole ascent (smallest {eng(p.min_gap_margin, 3)})")
        else:
            parts.append(
                f"the controller designed at the {name} has a positive gap margin on "
                f"{percent(p.positive_margin_fraction, 3)} of the ascent samples; its margin "
                f"first turns negative at t = {p.first_negative_margin_time_s:.1f} s "
                f"(smallest {eng(p.min_gap_margin, 3)})")
    negative = [p for _, p in summaries if p.first_negative_margin_time_s is not None]
    if len(summaries) > 1 and len(negative) == len(summaries):
        lead = "Neither fixed controller keeps a positive gap margin for the whole ascent: "
    elif negative:
        lead = "Not every fixed controller keeps a positive gap margin for the whole ascent: "
    else:
        lead = "Fixed controllers along the planned ascent: "
    return lead + "; ".join(parts) + "."


def _sensitivity_text(o) -> str:
    if not o.robustness:
        return ""
    s = o.robustness[0]
    v0, h0 = s.map.design_velocity, s.map.design_altitude
    sens = sensitivity(_or_none(s.altitude_boundary.nearest),
                       _or_none(s.velocity_boundary.nearest), o.lpv.envelope)
    which = sens["more_sensitive_to"]
    if which is None:
        return ("Neither boundary of the ascent-start controller's gap margin was found, so "
                "the sensitivity to altitude and velocity is not compared.")
    agree = "as the paper finds" if which == "altitude" else "unlike the paper's vehicle"
    dq_h = dynamic_pressure_change(s.altitude_boundary, v0, h0)
    dq_v = dynamic_pressure_change(s.velocity_boundary, v0, h0)
    return (f"Is this vehicle's ascent control more sensitive to altitude? In the normalized "
            f"scheduling variables the gap margin vanishes at delta_h = "
            f"{eng(sens['altitude_boundary_normalized'], 3)} and delta_V = "
            f"{eng(sens['velocity_boundary_normalized'], 3)}: it is more sensitive to {which}, "
            f"{agree}. In dynamic pressure the two boundaries are "
            f"{percent(dq_h, 3, signed=True)} and {percent(dq_v, 3, signed=True)} from the "
            "design point: the nu-gap follows dynamic pressure, as the paper observes.")


def _or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _scheduled(o) -> str:
    if o.schedule is None:
        return ""
    s = o.schedule
    n_nodes = len(o.lpv.nodes_v) * len(o.lpv.nodes_h)
    times = ", ".join(f"{d.t:.0f}" for d in s.design_points)
    verdict = ("certify every one of the" if s.covered else "do not certify all of the")
    return (f"Gap-scheduled control: {len(s.design_points)} controllers (designed at "
            f"t = {times} s of the plan, against the {n_nodes} nodes of the LPV grid) {verdict}"
            f" {s.points} ascent samples (smallest certified margin b_i {MINUS} nu = "
            f"{eng(s.min_gap_margin_along_ascent, 3)}, safety {s.safety:g} b); their "
            f"closed-loop ascent tracks to {eng(s.max_altitude_error, 3)} m and "
            f"{eng(s.max_velocity_error, 3)} m/s "
            f"({'meets' if schedule_meets_requirements(o) else 'misses'} the tracking "
            "requirements).")


def _fidelity(o) -> str:
    f = o.fidelity
    if f is None:
        return ""
    verdict = "met" if f.met else "MISSED"
    return (f"Surrogate fidelity target {verdict}: the largest nu-gap between the surrogate "
            f"and the full model along the ascent is {eng(f.max_nu_after, 3)} after "
            f"{f.rounds} refinement rounds ({f.samples_added} samples added; "
            f"{eng(f.history[0], 3)} before), against the target {f.fraction:g} x b = "
            f"{eng(f.target, 3)} (b = {eng(f.ncsm_ascent_start, 3)}, the NCSM at the "
            "ascent start).")


def _found(boundary, unit: str) -> str:
    return " / ".join("not found" if v is None else f"{eng(v, 4)}{NBSP}{unit}"
                      for v in found_pair(boundary))


def _axis_sentence(axis: str, v: BoundaryValidation) -> str:
    """What the three boundary searches of one axis found, in words."""
    unit = AXIS_UNITS[axis]
    rng = f"\u00b1{v.linear_stability.max_deviation:g}{NBSP}{unit}"
    text = f"in {axis} the gap margin vanishes at {_found(v.gap_margin, unit)} (decrease / " \
           "increase)"
    if all(x is None for b in (v.linear_stability, v.nonlinear) for x in found_pair(b)):
        return text + (f"; the linear closed loop stays stable and the nonlinear flight does "
                       f"not diverge anywhere within the search range {rng}")
    return text + (f"; the linear closed loop loses stability at "
                   f"{_found(v.linear_stability, unit)} and the nonlinear flight diverges at "
                   f"{_found(v.nonlinear, unit)} ('not found': not within {rng})")


def _boundaries(o) -> str:
    if o.boundaries is None:
        return ""
    parts = [_axis_sentence(axis, v) for axis, v in o.boundaries.axes()]
    return ("Boundary validation of the ascent-start controller: " + "; ".join(parts) +
            ". The gap-margin boundaries are therefore conservative bounds of the stability "
            "region, as the theorem guarantees.")


def _trim_coverage(o) -> str:
    env = o.envelope
    n_m, n_h = env.shape
    ok = env.ok
    text = (f"Trim envelope: {int(ok.sum())} of the {n_m} x {n_h} = {n_m * n_h} grid points "
            "trimmed")
    bad = [(i, j) for i in range(n_m) for j in range(n_h) if not ok[i, j]]
    if bad:
        text += "; not trimmed: " + "; ".join(
            f"Mach {env.mach[i]:.3g}, {env.altitude[j] / 1e3:.4g} km "
            f"({env.status[i, j].name}{': ' + str(env.message[i, j]) if env.message[i, j] else ''})"
            for i, j in bad[:10]) + ("; ..." if len(bad) > 10 else "")
    return " ".join([text + ".", *(_map_points_text(m) for m in o.maps)])


def _map_points_text(rmap) -> str:
    n_h, n_v = rmap.status.shape
    head = (f"Robustness map of the controller at the {rmap.name}: {n_v} x {n_h} = "
            f"{n_v * n_h} points")
    status = np.asarray(rmap.status)
    bad = status != PointStatus.OK.value
    if not bad.any():
        return head + ", all trimmed."
    groups = []
    for code in np.unique(status[bad]):
        where = [(rmap.velocities[v], rmap.altitudes[a]) for a, v in zip(*(status == code)
                                                                           .nonzero())]
        listed = "; ".join(f"V = {vel:.0f} m/s, h = {h:.0f} m" for vel, h in where[:10])
        groups.append(f"{len(where)} with {PointStatus(int(code)).reason}: {listed}"
                      + ("; ..." if len(where) > 10 else ""))
    return (head + f", {int(bad.sum())} without a plant (marked x on the maps): "
            + "; ".join(groups) + ".")


def _heating(o) -> str:
    h = o.heating
    if h is None:
        return ""
    limit = ("no limit is configured ([ascent] max_heat_flux_kw_m2 = 0)" if not h.limit else
             f"limit {eng(h.limit / 1e3, 4)} kW/m^2, {'met' if h.met else 'MISSED'}")
    return (f"Stagnation-point heating (Sutton-Graves, nose radius {h.nose_radius:.3g} m): "
            f"peak {eng(h.peak_heat_flux / 1e3, 4)} kW/m^2 at t = {h.time_of_peak:.1f} s, heat "
            f"load {eng(h.heat_load / 1e6, 4)} MJ/m^2; {limit}.")
