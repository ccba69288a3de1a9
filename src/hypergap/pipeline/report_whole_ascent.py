"""The report section "Robustness over the whole ascent" of ``hypergap run`` (issue #16):
surrogate fidelity in the nu-gap, the gap-scheduled controllers and the boundaries checked
three ways, read from the typed stage results ``o.fidelity``, ``o.schedule`` and
``o.boundaries`` (:mod:`hypergap.pipeline.ascent_results`: ``FidelityResult``,
``ScheduleResult``, ``BoundaryValidationResult``; documented in docs/results.md and
docs/robustness.md).
"""

from __future__ import annotations

from hypergap.pipeline.ascent_results import (
    AXIS_UNITS,
    BoundaryValidationResult,
    FidelityResult,
    finite_max,
    found_pair,
)
from hypergap.report.html import Table
from hypergap.report.numbers import NA, eng

__all__ = ["whole_ascent_section"]


NOT_FOUND = "not\u00a0found"  #: a boundary not inside the search range (one unbroken cell)


def _fidelity_tables(sec, f: FidelityResult) -> None:
    sec.table(Table("Surrogate fidelity: nu(P_surrogate, P_full) along the ascent",
                    ("quantity", "value"), (
        ("b(P, K) at the ascent start [-]", f.ncsm_ascent_start),
        ("target = fraction x b [-]", f"{f.fraction:g} x b = {eng(f.target)}"),
        ("max nu before refinement [-]", eng(f.history[0])),
        ("max nu after refinement [-]", eng(f.max_nu_after)),
        ("target met", "yes" if f.met else "MISSED"),
        ("refinement rounds / samples added",
         f"{f.rounds} / {f.samples_added} (budget {f.max_rounds} x "
         f"{f.samples_per_round})"),
        ("max nu on the envelope grid before / after [-]",
         f"{eng(finite_max(f.grid_nu_before))} / {eng(finite_max(f.grid_nu_after))}"))))
    rows = tuple((f"{t:.0f}", eng(b), eng(c)) for t, b, c in zip(
        f.path_t, f.path_nu_before, f.path_nu_after))
    sec.table(Table("nu along the ascent, before and after refinement",
                    ("t [s]", "nu before [-]", "nu after [-]"), rows))


def _schedule_table(o) -> Table:
    s, req = o.schedule, o.cfg.requirements
    n_nodes = len(o.lpv.nodes_v) * len(o.lpv.nodes_h)
    rows = [("controllers / LPV grid nodes", f"{len(s.design_points)} / {n_nodes}", "")]
    rows += [(f"design point {k + 1}: t [s], V [m/s], h [m]",
              f"{d.t:.0f}, {d.velocity:.0f}, {d.altitude:.0f}", "")
             for k, d in enumerate(s.design_points)]
    rows += [
        ("every ascent sample certified", "yes" if s.covered else "no", "yes"),
        ("min certified margin b_i - nu along the ascent [-]",
         eng(s.min_gap_margin_along_ascent), f"> 0 (safety {s.safety:g} b)"),
        ("max |h error| [m]", eng(s.max_altitude_error),
         f"<= {req.max_altitude_error_m:g}"),
        ("max |V error| [m/s]", eng(s.max_velocity_error),
         f"<= {req.max_velocity_error_mps:g}")]
    return Table("Gap-scheduled controllers (switched, bumpless transfer)",
                 ("quantity", "value", "requirement"), tuple(rows))


def _boundary_table(bv: BoundaryValidationResult) -> Table:
    """Decrease and increase of each boundary in a column pair under its method's group."""
    with_ratio = any(c is not None for _, v in bv.axes() for c in v.conservatism())
    rows, ranges = [], []
    for axis, v in bv.axes():
        unit = AXIS_UNITS[axis]
        ranges.append(f"\u00b1{v.linear_stability.max_deviation:g} {unit} in {axis}")
        cells = [[NOT_FOUND if x is None else eng(x) for x in found_pair(b)]
                 for b in (v.gap_margin, v.linear_stability, v.nonlinear)]
        if with_ratio:
            cells.append([NA if c is None else eng(c, 3) for c in v.conservatism()])
        rows.append((f"{axis} [{unit}]", *(c for pair in cells for c in pair),
                     "yes" if v.gap_inside_stability() else "no",
                     " / ".join("yes" if x else "no" for x in v.nonlinear_agrees())))
    groups = [("", 1), ("(a) gap margin", 2), ("(b) linear stability", 2),
              ("(c) nonlinear flight", 2)] + ([("(a) / (b) [-]", 2)] if with_ratio else [])
    return Table(
        "Boundaries of the ascent-start controller: deviations from the design point",
        ("axis", *("decrease", "increase") * (len(groups) - 1), "(a) inside (b)",
         "(c) agrees with (b)"), tuple(rows),
        groups=(*groups, ("", 2)),
        note=f"Searched within {' and '.join(ranges)} (twice the map margin): 'not found' "
             f"means no boundary inside that range (the ratio (a) / (b) then does not exist"
             f"{'' if with_ratio else ' and is not shown'}). (c): the nonlinear loop held at "
             f"the off-design trim for {bv.hold_time:g} s from a small offset, diverged "
             "when the offset grows (docs/robustness.md); the last column: decrease / increase.")


def whole_ascent_section(rep, o, figures: dict) -> None:
    """Surrogate fidelity, gap-scheduled control and the boundaries checked three ways (#16)."""
    if o.fidelity is None and o.schedule is None and o.boundaries is None:
        return
    sec = rep.section("Robustness over the whole ascent")
    if o.fidelity is not None:
        _fidelity_tables(sec, o.fidelity)
    if o.schedule is not None:
        sec.table(_schedule_table(o))
    if o.boundaries is not None:
        sec.table(_boundary_table(o.boundaries))
