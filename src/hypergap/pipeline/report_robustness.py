"""The report section "Robustness (Figures 7-9)": design points, their gap-margin boundaries
beside the paper's, the robust stability theorem check and the maps, read from the run's
typed :class:`~hypergap.pipeline.stages.RobustnessStudy` results."""

from __future__ import annotations

import numpy as np

from hypergap import paper
from hypergap.pipeline.report_figures import map_slug
from hypergap.pipeline.results import dynamic_pressure_change, sensitivity
from hypergap.report.html import Table
from hypergap.report.numbers import eng, percent
from hypergap.units import DEG

__all__ = ["robustness_section"]

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def _design_table(o) -> Table:
    rows = []
    for s in o.robustness:
        m, th = s.map, s.map.theorem
        rows.append((s.name, m.design_velocity, m.design_altitude, m.ncsm_design,
                     eng(s.altitude_boundary.nearest), eng(s.velocity_boundary.nearest),
                     th.points, th.stable, th.unstable_with_positive_margin))
    return Table("Design points", (
        "design point", "V [m/s]", "h [m]", "NCSM b(P,K) [-]", "altitude [m]",
        "velocity [m/s]", "with a plant", "stable", "unstable, nu_m > 0"), tuple(rows),
        groups=(("", 4), ("nearest boundary", 2), ("map points", 3)),
        note="Nearest boundary: the smaller deviation (decrease or increase) from the design "
             "point where the gap margin b(P_i, K_i) - nu(P_i, P_j) vanishes.")


def _paper_table(o) -> Table:
    s = o.robustness[0]
    v0, h0 = s.map.design_velocity, s.map.design_altitude
    sens = sensitivity(_finite(s.altitude_boundary.nearest), _finite(s.velocity_boundary.nearest),
                       o.lpv.envelope)
    dq = [dynamic_pressure_change(b, v0, h0) for b in (s.altitude_boundary, s.velocity_boundary)]
    return Table("Against the paper", ("quantity", "ours", "paper"), (
        ("NCSM at the ascent start [-]", s.map.ncsm_design,
         paper.ROBUSTNESS["ncsm_design_point"]),
        ("altitude deviation where the gap margin vanishes [m]",
         eng(s.altitude_boundary.nearest), paper.ROBUSTNESS["altitude_boundary_m"]),
        ("velocity deviation where the gap margin vanishes [m/s]",
         eng(s.velocity_boundary.nearest), paper.ROBUSTNESS["velocity_boundary_mps"]),
        ("boundaries in the scheduling variables (delta_h, delta_V) [-]",
         f"{eng(sens['altitude_boundary_normalized'], 3)}, "
         f"{eng(sens['velocity_boundary_normalized'], 3)}", "n/a"),
        ("dynamic-pressure change at the (altitude, velocity) boundary",
         f"{percent(dq[0], 3, signed=True)}, {percent(dq[1], 3, signed=True)}", "n/a"),
        ("more sensitive to (nearer in delta_h, delta_V)", str(sens["more_sensitive_to"]),
         "altitude")))


def _theorem_text(o) -> str:
    th = [s.map.theorem for s in o.robustness]
    points, stable = sum(t.points for t in th), sum(t.stable for t in th)
    guaranteed, conservative = sum(t.guaranteed for t in th), sum(t.conservative for t in th)
    bad = sum(t.unstable_with_positive_margin for t in th)
    share = conservative / stable if stable else 0.0
    return (f"Robust stability theorem check over {points} map points: {stable} closed loops "
            f"stable, {bad} unstable where b(P_i, K_i) > nu(P_i, P_j) (the theorem says none); "
            f"the margin certifies {guaranteed} points and leaves {conservative} stable points "
            f"uncertified (conservatism {100 * share:.0f} %).")


def _scaling_text(o) -> str:
    dy = np.asarray(o.cfg.robustness.output_scale)
    du = np.asarray(o.cfg.robustness.input_scale)
    s = o.robustness[0]
    return (f"Scaling (nu depends on units; one scaling for every plant): outputs divided by "
            f"V {dy[0]:g} m/s, gamma {dy[1] * RAD2DEG:g} deg, h {dy[2]:g} m, alpha "
            f"{dy[3] * RAD2DEG:g} deg, q {dy[4] * RAD2DEG:g} deg/s; inputs by delta_e "
            f"{du[0] * RAD2DEG:g} deg, phi {du[1]:g}. Boundaries by root bracketing to "
            f"{s.altitude_boundary.precision:g} m and {s.velocity_boundary.precision:g} m/s.")


def robustness_section(rep, o, figures: dict) -> None:
    """Design points, maps, boundaries and the theorem check."""
    sec = rep.section("Robustness (Figures 7-9)")
    if not o.robustness:
        sec.paragraph("No controller could be designed; see the failures above.", css="warn")
        return
    sec.table(_design_table(o))
    sec.table(_paper_table(o))
    sec.paragraph(_theorem_text(o))
    sec.paragraph(_scaling_text(o))
    for m in o.maps:
        sec.figure(figures[f"ncsm_nu_{map_slug(m.name)}"])
    sec.figure(figures["gap_margin"])
    if "path_margins" in figures:
        sec.figure(figures["path_margins"])
