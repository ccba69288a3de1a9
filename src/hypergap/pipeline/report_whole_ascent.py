"""The report section "Robustness over the whole ascent" of ``hypergap run`` (issue #16):
surrogate fidelity in the nu-gap, the gap-scheduled controllers and the boundaries checked
three ways, read from the ``surrogate_fidelity``, ``scheduled_control`` and
``boundary_validation`` entries of results.json (docs/results.md, docs/robustness.md).
"""

from __future__ import annotations

import numpy as np

from hypergap.report.html import Table

__all__ = ["whole_ascent_section"]


def _f(x, fmt="{:.4g}"):
    return "n/a" if x is None or (isinstance(x, float) and not np.isfinite(x)) else fmt.format(x)


def _pair(p) -> str:
    return " / ".join("not found" if v is None else f"{v:.4g}" for v in p)


def whole_ascent_section(rep, o, results: dict, figures: dict) -> None:
    """Surrogate fidelity, gap-scheduled control and the boundaries checked three ways (#16)."""
    fid, sch, bv = (results.get(k) for k in ("surrogate_fidelity", "scheduled_control",
                                             "boundary_validation"))
    if fid is None and sch is None and bv is None:
        return
    sec = rep.section("Robustness over the whole ascent")
    if fid is not None:
        sec.table(Table("Surrogate fidelity: nu(P_surrogate, P_full) along the ascent",
                        ("quantity", "value"), (
            ("b(P, K) at the ascent start", fid["ncsm_ascent_start"]),
            ("target = fraction x b", f"{fid['target_fraction']:g} x b = {fid['target']:.4g}"),
            ("max nu before refinement", _f(fid["max_nu_gap_along_ascent_before"])),
            ("max nu after refinement", _f(fid["max_nu_gap_along_ascent"])),
            ("target met", str(fid["met"])),
            ("refinement rounds / samples added",
             f"{fid['refinement_rounds']} / {fid['samples_added']} (budget "
             f"{fid['budget']['max_rounds']} x {fid['budget']['samples_per_round']})"),
            ("max nu on the envelope grid before / after",
             f"{_f(_max(fid['envelope_grid']['nu_before']))} / "
             f"{_f(_max(fid['envelope_grid']['nu_after']))}"))))
        rows = tuple((f"{t:.0f}", _f(b), _f(a)) for t, b, a in zip(
            fid["along_ascent"]["t_s"], fid["along_ascent"]["nu_before"],
            fid["along_ascent"]["nu_after"]))
        sec.table(Table("nu along the ascent, before and after refinement",
                        ("t [s]", "nu before", "nu after"), rows))
    if sch is not None:
        dps = ", ".join(f"t = {d['t']:.0f} s ({d['velocity']:.0f} m/s, {d['altitude']:.0f} m)"
                        for d in sch["design_points"])
        sec.table(Table("Gap-scheduled controllers (switched, bumpless transfer)",
                        ("quantity", "value", "requirement"), (
            ("controllers / LPV grid nodes", f"{sch['controllers']} / {sch['lpv_nodes']}", ""),
            ("design points", dps, ""),
            ("every ascent sample certified", str(sch["covered"]), "True"),
            ("min certified margin b_i - nu along the ascent",
             _f(sch["min_gap_margin_along_ascent"]), "> 0"),
            ("max |h error| [m]", _f(sch["max_altitude_error_m"]), "< 50"),
            ("max |V error| [m/s]", _f(sch["max_velocity_error_mps"]), "< 5"))))
    if bv is not None:
        rows = []
        for axis, unit in (("altitude", "m"), ("velocity", "m/s")):
            b = bv[axis]
            rows.append((f"{axis} [{unit}]", _pair(b["gap_margin"]),
                         _pair(b["linear_stability"]), _pair(b["nonlinear"]),
                         " / ".join("n/a" if c is None else f"{c:.2f}"
                                    for c in b["conservatism"]),
                         str(b["gap_inside_linear_stability"]),
                         " / ".join(str(x) for x in b["nonlinear_agrees_with_linear"])))
        sec.table(Table("Boundaries of the ascent-start controller, decrease / increase",
                        ("axis", "(a) gap margin", "(b) linear stability",
                         "(c) nonlinear flight", "ratio (a)/(b)", "(a) inside (b)",
                         "(c) agrees with (b)"), tuple(rows),
                        note=f"Search range twice the map margin; (c): the nonlinear loop held "
                             f"at the off-design trim for {bv['hold_time_s']:g} s from a small "
                             f"offset, diverged when the offset grows (docs/robustness.md)."))


def _max(values):
    v = [x for x in values if x is not None]
    return max(v) if v else None
