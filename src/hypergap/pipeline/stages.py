"""The computations of ``hypergap run``, one function per stage, on validated inputs.

Each function takes the run configuration and the objects of the stages it reads and returns a
frozen result.  :mod:`hypergap.pipeline.run` wires them together, caches the expensive ones and
writes the outputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap import paper
from hypergap.analysis import (
    Axis,
    MarginBoundary,
    PlantMargins,
    RobustnessMap,
    margin_boundary,
    plant_margins,
    robustness_map,
)
from hypergap.analysis.plant_family import (
    PlantScaling,
    grid_plants,
    plant_family,
    scaled_controller,
    scaled_plants,
)
from hypergap.atmosphere import standard_atmosphere
from hypergap.config import RunConfig
from hypergap.dynamics import (
    FlightModel,
    ModalAnalysis,
    StateSet,
    TrimBounds,
    TrimPoint,
    linearize,
    modal_analysis,
    trim,
    trim_envelope,
)
from hypergap.flightcontrol import ActuatorLimits, LQIController, design_lqi, simulate_ascent
from hypergap.guidance import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.records import Record
from hypergap.robust import ncf_margin, scale_plant
from hypergap.validation import TrimInfeasible

__all__ = [
    "PAPER_TABLE2",
    "DesignPoint",
    "RobustnessStudy",
    "TrimRow",
    "TrimRows",
    "bryson_weights",
    "design_controller",
    "design_ncsm",
    "make_plan",
    "margin_boundaries",
    "robustness_study",
    "table2",
    "trim_bounds",
]

#: The paper's published values (:mod:`hypergap.paper`), under the names the outputs use.
PAPER_TABLE2 = paper.TABLE2
PAPER_TABLE1 = paper.TABLE1
PAPER_ROBUSTNESS = paper.ROBUSTNESS


def trim_bounds(cfg: RunConfig) -> TrimBounds:
    """Trim limits of the run (config ``[envelope]``)."""
    env = cfg.envelope
    return TrimBounds(alpha=env.alpha_limit, delta_e=env.delta_e_limit, phi=env.phi_limit)


@dataclass(frozen=True)
class TrimRow(Record):
    """One row of the Table 2 analogue, beside the paper's values.

    Attributes
    ----------
    mach, altitude : float
        Flight condition [-], [m] (geometric).
    point : TrimPoint
        Level-flight trim there.
    modes : ModalAnalysis or None
        Its modes (None when not trimmed or not asked for; rows with modes are not stored).
    paper : tuple of float or None
        The paper's (alpha [deg], delta_e [deg], phi) at this point, None when the point is
        not one of the paper's Table 2 points.
    """

    mach: float
    altitude: float
    point: TrimPoint
    modes: ModalAnalysis | None
    paper: tuple[float, float, float] | None


@dataclass(frozen=True)
class TrimRows(Record):
    """The Table 2 analogue as one record (the cached full-model trim)."""

    rows: tuple[TrimRow, ...]


#: Points of the Table 2 analogue: evenly spaced along the envelope's diagonal.
TABLE_POINTS = 5


def table_points(cfg: RunConfig) -> list[tuple[float, float, tuple[float, float, float] | None]]:
    """(Mach, altitude [m], paper's values or None) of the trim table.

    Five points evenly spaced from the envelope's (Mach, altitude) low corner to its high one:
    on the default envelope (Mach 6-10, 25-29 km) these are the paper's Table 2 points
    (Mach 6 / 25 km ... Mach 10 / 29 km), whose published trim is attached; on another
    envelope (e.g. a model file's) they lie inside its domain and have no paper values.
    """
    env = cfg.envelope
    out = []
    for mach, h in zip(np.linspace(*env.mach, TABLE_POINTS),
                       np.linspace(*env.altitude, TABLE_POINTS)):
        paper = next(((a, d, f) for m, alt_km, a, d, f in PAPER_TABLE2
                      if abs(m - mach) < 1e-9 and abs(alt_km * 1e3 - h) < 1e-6), None)
        out.append((float(mach), float(h), paper))
    return out


def table2(model: FlightModel, cfg: RunConfig, *, modes: bool = True) -> tuple[TrimRow, ...]:
    """Trim (and modal analysis) at the :func:`table_points` (warm-started in order)."""
    bounds = trim_bounds(cfg)
    rows, guess = [], None
    for mach, h, published in table_points(cfg):
        v = mach * float(standard_atmosphere(h).speed_of_sound)
        tp = trim(model, v, h, bounds=bounds, guess=guess)
        analysis = None
        if tp.ok:
            guess = (tp.alpha, tp.delta_e, tp.phi)
            if modes:
                analysis = modal_analysis(linearize(model, tp, states=StateSet.FLIGHT))
        rows.append(TrimRow(mach, h, tp, analysis, published))
    return tuple(rows)


def envelope_table(model: FlightModel, cfg: RunConfig):
    """Trim over the (Mach, altitude) envelope grid (continuation along the grid)."""
    env = cfg.envelope
    machs = np.linspace(*env.mach, env.grid[0])
    alts = np.linspace(*env.altitude, env.grid[1])
    return trim_envelope(model, machs, alts, bounds=trim_bounds(cfg))


def trim_trends(table) -> dict[str, dict[str, float]]:
    """Share of grid cells where alpha, delta_e, phi rise with altitude and fall with Mach.

    The paper (section 5.1) reports that all three rise with altitude and fall with speed.
    """
    ok = table.ok
    out = {}

    def share(diff, sign):
        valid = np.isfinite(diff)  # cells next to an untrimmed point do not count
        return float(np.mean(sign * diff[valid] > 0)) if valid.any() else float("nan")

    for name in ("alpha", "delta_e", "phi"):
        z = np.where(ok, getattr(table, name), np.nan)  # (n_mach, n_alt)
        out[name] = {"rises_with_altitude": share(np.diff(z, axis=1), 1.0),
                     "falls_with_mach": share(np.diff(z, axis=0), -1.0)}
    return out


def make_plan(model: FlightModel, cfg: RunConfig):
    """The velocity-driven ascent of the run (paper section 4.1 and Table 3)."""
    a = cfg.ascent
    phases = (
        ConstantDynamicPressurePhase(q=a.dynamic_pressure, mach_start=a.mach_start,
                                     mach_end=a.mach_end),
        ConstantMachPhase(mach=a.mach_end, q_end=a.final_dynamic_pressure),
        CruisePhase(duration=a.cruise_duration_s),
    )
    return plan_ascent(model, phases, phi_max=cfg.envelope.phi_limit[1])


def bryson_weights(cfg: RunConfig) -> tuple[np.ndarray, np.ndarray]:
    """LQI weights by Bryson's rule, Q = diag(1/e_max^2), R = diag(1/u_max^2).

    Bryson & Ho, *Applied Optimal Control* (1975), section 5.4.
    """
    c = cfg.control
    q = np.diag([1 / c.max_velocity_error_mps**2, 1 / c.max_altitude_error_m**2,
                 1 / c.max_velocity_integral**2, 1 / c.max_altitude_integral**2])
    r = np.diag([1 / c.max_elevon**2, 1 / c.max_phi**2])
    return q, r


@dataclass(frozen=True)
class DesignPoint:
    """A controller design point: its trim, plant and LQI controller."""

    name: str
    trim: TrimPoint
    controller: LQIController


def design_controller(model: FlightModel, cfg: RunConfig, name: str, velocity: float,
                      altitude: float, gamma: float = 0.0, guess=None) -> DesignPoint:
    """Trim, linearize (the paper's [dV, dgamma, dh, dalpha, dq] states) and design the LQI.

    ``guess`` (alpha, delta_e, phi) warm-starts the trim, e.g. from the ascent plan's schedule.
    """
    tp = trim(model, velocity, altitude, gamma, bounds=trim_bounds(cfg), guess=guess)
    if not tp.ok:
        raise TrimInfeasible(f"no trim at the {name} (V = {velocity:.1f} m/s, "
                                         f"h = {altitude:.0f} m): {tp.message}",
                             field="design_point")
    plant = linearize(model, tp, states=StateSet.CONTROL, outputs=("V", "h"))
    q, r = bryson_weights(cfg)
    ctrl = design_lqi(plant, q, r, design_velocity=velocity, design_altitude=altitude)
    return DesignPoint(name, tp, ctrl)


def simulate(model: FlightModel, plan, design: DesignPoint, cfg: RunConfig):
    """Nonlinear closed-loop ascent with the design-point gains (paper section 5.2)."""
    env = cfg.envelope
    actuator = ActuatorLimits(delta_e=env.delta_e_limit, phi=env.phi_limit)
    return simulate_ascent(model, plan, design.controller, actuator=actuator)


@dataclass(frozen=True)
class RobustnessStudy(Record):
    """Maps, boundaries and margins along the ascent of one design point (paper Figures 7-9
    and section 5.3)."""

    map: RobustnessMap
    altitude_boundary: MarginBoundary
    velocity_boundary: MarginBoundary
    path: PathMargins | None = None

    @property
    def name(self) -> str:
        """The design point's label."""
        return self.map.name


def plant_scaling(cfg: RunConfig) -> PlantScaling:
    """The one scaling of every plant of the robustness study (config ``[robustness]``)."""
    return PlantScaling(np.asarray(cfg.robustness.input_scale),
                        np.asarray(cfg.robustness.output_scale))


def design_plant_family(model: FlightModel, cfg: RunConfig, design: DesignPoint):
    """(V, h) -> scaled loop plant of ``design``'s controller (None without a level trim)."""
    return plant_family(model, trim_bounds(cfg), plant_scaling(cfg), design.trim,
                        design.controller)


@dataclass(frozen=True)
class PathMargins(Record):
    """NCSM, nu-gap and gap margin of one controller along the planned ascent.

    Attributes
    ----------
    t, velocity, altitude, gamma : numpy.ndarray
        Plan samples [s, m/s, m, rad]; the plants are trimmed at the plan's flight-path angle.
    margins : PlantMargins
        b(P_j, K_i), nu(P_i, P_j) and loop stability at each sample (NaN where no trim).
    """

    t: np.ndarray
    velocity: np.ndarray
    altitude: np.ndarray
    gamma: np.ndarray
    margins: PlantMargins


def path_margins(model: FlightModel, cfg: RunConfig, design: DesignPoint, plan,
                 n_points: int = 60) -> PathMargins:
    """Evaluate the design point's controller along the ascent (paper section 4.2, end)."""
    idx = np.unique(np.linspace(0, plan.t.size - 1, n_points).round().astype(int))
    t, vel, alt, gam = (np.asarray(a)[idx] for a in (plan.t, plan.velocity, plan.altitude,
                                                     plan.flight_path_angle))
    guess = np.stack([np.asarray(a)[idx] for a in (plan.alpha, plan.delta_e, plan.phi)], -1)
    plants = scaled_plants(model, trim_bounds(cfg), plant_scaling(cfg), vel, alt, gam,
                           guess=guess)
    design_plant = design_plant_family(model, cfg, design)(design.trim.velocity,
                                                           design.trim.altitude)
    k = scaled_controller(design.controller, plant_scaling(cfg))
    return PathMargins(t, vel, alt, gam, plant_margins(design_plant, k, plants))


def map_grid(cfg: RunConfig, design: DesignPoint, plan=None) -> tuple[np.ndarray, np.ndarray]:
    """(velocities, altitudes) of a robustness map.

    With a plan, the grid covers the whole planned ascent (its (V, h) bounding box) widened by
    ``[robustness] velocity_span_mps`` and ``altitude_span_m``, so that every design point's map
    shows the ascent path, both design points and the region around them (as the paper's
    Figures 7-9); without one it is centred on the design point.
    """
    rb = cfg.robustness
    v0, h0 = design.trim.velocity, design.trim.altitude
    if plan is None:
        v_lo = v_hi = v0
        h_lo = h_hi = h0
    else:
        v_lo, v_hi = float(np.min(plan.velocity)), float(np.max(plan.velocity))
        h_lo, h_hi = float(np.min(plan.altitude)), float(np.max(plan.altitude))
    velocities = np.linspace(v_lo - rb.velocity_span_mps, v_hi + rb.velocity_span_mps,
                             rb.grid[0])
    altitudes = np.linspace(h_lo - rb.altitude_span_m, h_hi + rb.altitude_span_m, rb.grid[1])
    return velocities, altitudes


def robustness_study(model: FlightModel, cfg: RunConfig, design: DesignPoint,
                     plan=None) -> RobustnessStudy:
    """Gap-margin map over the ascent region and the two boundaries where it vanishes."""
    v0, h0 = design.trim.velocity, design.trim.altitude
    plant_at = design_plant_family(model, cfg, design)
    k = scaled_controller(design.controller, plant_scaling(cfg))
    velocities, altitudes = map_grid(cfg, design, plan)
    # no warm start: the grid reaches far from the design point, and the multi-start trim
    # (docs/dynamics.md) finds every trim there is inside the bounds
    plants = grid_plants(model, trim_bounds(cfg), plant_scaling(cfg), velocities, altitudes)
    rmap = robustness_map(plant_at, k, v0, h0, velocities, altitudes, plants=plants,
                          name=design.name)
    alt_b, vel_b = margin_boundaries(model, cfg, design, plant_at=plant_at)
    path = None if plan is None else path_margins(model, cfg, design, plan)
    return RobustnessStudy(rmap, alt_b, vel_b, path)


def design_ncsm(model: FlightModel, cfg: RunConfig, design: DesignPoint) -> float:
    """b(P_i, K_i) of ``design``'s controller on its own scaled plant [-] (the map's
    ``ncsm_design``, without the map).

    The plant is linearized at the design's own trim (the map re-trims there from that trim
    and converges to the same point, so the two agree to the trim tolerance).
    """
    lin = linearize(model, design.trim, states=StateSet.CONTROL, outputs=("V", "h"))
    scaling = plant_scaling(cfg)
    plant = scale_plant(design.controller.loop_plant(lin), scaling.inputs, scaling.outputs)
    return float(ncf_margin(plant, scaled_controller(design.controller, scaling)).value)


def margin_boundaries(model: FlightModel, cfg: RunConfig, design: DesignPoint, *,
                      plant_at=None) -> tuple[MarginBoundary, MarginBoundary]:
    """Altitude and velocity deviations where ``design``'s gap margin vanishes (section 5.3)."""
    rb = cfg.robustness
    v0, h0 = design.trim.velocity, design.trim.altitude
    plant_at = design_plant_family(model, cfg, design) if plant_at is None else plant_at
    k = scaled_controller(design.controller, plant_scaling(cfg))
    alt_b = margin_boundary(plant_at, k, v0, h0, Axis.ALTITUDE,
                            max_deviation=2 * rb.altitude_span_m,
                            step=rb.altitude_span_m / 20, precision=rb.altitude_precision_m)
    vel_b = margin_boundary(plant_at, k, v0, h0, Axis.VELOCITY,
                            max_deviation=2 * rb.velocity_span_mps,
                            step=rb.velocity_span_mps / 20, precision=rb.velocity_precision_mps)
    return alt_b, vel_b
