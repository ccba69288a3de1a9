"""The computations of ``hypergap run``, one function per stage, on validated inputs.

Each function takes the run configuration and the objects of the stages it reads and returns a
frozen result.  :mod:`hypergap.pipeline.chain` wires them together, caches the expensive ones and
writes the outputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap import paper
from hypergap.analysis import (
    Axis,
    MarginBoundary,
    RobustnessMap,
    margin_boundaries_along,
    robustness_map,
)
from hypergap.analysis.ascent_path import PathMargins, map_grid, path_margins
from hypergap.analysis.plant_family import (
    PlantScaling,
    grid_plants,
    loop_plant_at,
    plant_family,
    scaled_controller,
)
from hypergap.config import RunConfig
from hypergap.dynamics import (
    FlightModel,
    ModalAnalysis,
    StateSet,
    TrimBounds,
    TrimPoint,
    linearize,
    modal_analysis,
    trim_envelope,
    trim_points,
)
from hypergap.flightcontrol import (
    ActuatorLimits,
    LQIController,
    bryson_weights,
    design_lqi_at_trim,
    simulate_ascent,
)
from hypergap.guidance import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.records import Record
from hypergap.robust import ncf_margin
from hypergap.vocabulary import OperatingPoint

__all__ = [
    "DesignPoint",
    "RobustnessStudy",
    "TrimRow",
    "TrimRows",
    "actuator_limits",
    "control_weights",
    "design_controller",
    "design_ncsm",
    "make_plan",
    "margin_boundaries",
    "robustness_study",
    "table2",
    "trim_bounds",
]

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
    (Mach 6 / 25 km ... Mach 10 / 29 km), whose published trim (:data:`hypergap.paper.TABLE2`)
    is attached; on another envelope (e.g. a model file's) they lie inside its domain and have
    no paper values.
    """
    env = cfg.envelope
    out = []
    for mach, h in zip(np.linspace(*env.mach, TABLE_POINTS),
                       np.linspace(*env.altitude, TABLE_POINTS)):
        published = next(((a, d, f) for m, alt_km, a, d, f in paper.TABLE2
                          if abs(m - mach) < 1e-9 and abs(alt_km * 1e3 - h) < 1e-6), None)
        out.append((float(mach), float(h), published))
    return out


def table2(model: FlightModel, cfg: RunConfig, *, modes: bool = True,
           progress=None) -> tuple[TrimRow, ...]:
    """Level trim (and modal analysis) at the :func:`table_points`, one
    :func:`hypergap.dynamics.trim_points` sequence (vectorized, with continuation);
    ``progress(done, total)``: points trimmed so far (:func:`hypergap.dynamics.solve_trim`)."""
    points = table_points(cfg)
    machs, alts, published = zip(*points)
    velocity = OperatingPoint.from_mach(np.array(machs), np.array(alts)).velocity
    trims = trim_points(model, velocity, np.array(alts), bounds=trim_bounds(cfg),
                        progress=progress)
    return tuple(
        TrimRow(mach, h, tp, modal_analysis(linearize(model, tp, states=StateSet.FLIGHT))
                if modes and tp.ok else None, paper_row)
        for mach, h, paper_row, tp in zip(machs, alts, published, trims))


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


def control_weights(cfg: RunConfig) -> tuple[np.ndarray, np.ndarray]:
    """LQI weights (Q, R) of the run: Bryson's rule
    (:func:`hypergap.flightcontrol.bryson_weights`) on config ``[control]``."""
    c = cfg.control
    return bryson_weights((c.max_velocity_error_mps, c.max_altitude_error_m,
                           c.max_velocity_integral, c.max_altitude_integral),
                          (c.max_elevon, c.max_phi))


@dataclass(frozen=True)
class DesignPoint:
    """A controller design point: its trim, plant and LQI controller."""

    name: str
    trim: TrimPoint
    controller: LQIController


def design_controller(model: FlightModel, cfg: RunConfig, name: str, velocity: float,
                      altitude: float, gamma: float = 0.0, guess=None) -> DesignPoint:
    """The LQI at one design point (:func:`hypergap.flightcontrol.design_lqi_at_trim` with the
    run's trim bounds and weights).

    ``guess`` (alpha, delta_e, phi) warm-starts the trim, e.g. from the ascent plan's schedule.
    """
    q, r = control_weights(cfg)
    tp, ctrl = design_lqi_at_trim(model, velocity, altitude, gamma, q, r,
                                  bounds=trim_bounds(cfg), guess=guess, where=name)
    return DesignPoint(name, tp, ctrl)


def actuator_limits(cfg: RunConfig) -> ActuatorLimits:
    """Elevon and equivalence-ratio limits of the simulated actuators (config ``[envelope]``)."""
    env = cfg.envelope
    return ActuatorLimits(delta_e=env.delta_e_limit, phi=env.phi_limit)


def simulate(model: FlightModel, plan, design: DesignPoint, cfg: RunConfig, *,
             progress=None):
    """Nonlinear closed-loop ascent with the design-point gains (paper section 5.2);
    ``progress(done, total)``: flight time reached [s] (:func:`simulate_ascent`)."""
    return simulate_ascent(model, plan, design.controller, actuator=actuator_limits(cfg),
                           progress=progress)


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


def robustness_study(model: FlightModel, cfg: RunConfig, design: DesignPoint,
                     plan=None, progress=None) -> RobustnessStudy:
    """Gap-margin map over the ascent region and the two boundaries where it vanishes (and
    the margins along ``plan``); ``progress(done, total)`` counts those parts."""
    parts = 3 if plan is None else 4
    tick = (lambda k: None) if progress is None else (lambda k: progress(k, parts))
    tick(0)
    v0, h0 = design.trim.velocity, design.trim.altitude
    plant_at = design_plant_family(model, cfg, design)
    k = scaled_controller(design.controller, plant_scaling(cfg))
    rb = cfg.robustness
    velocities, altitudes = map_grid(v0, h0, plan, velocity_span=rb.velocity_span_mps,
                                     altitude_span=rb.altitude_span_m, grid=rb.grid)
    # no warm start: the grid reaches far from the design point, and the multi-start trim
    # (docs/dynamics.md) finds every trim there is inside the bounds
    plants, status = grid_plants(model, trim_bounds(cfg), plant_scaling(cfg), velocities,
                                 altitudes)
    tick(1)
    rmap = robustness_map(plant_at, k, v0, h0, velocities, altitudes, plants=plants,
                          trim_status=status, name=design.name)
    tick(2)
    alt_b, vel_b = margin_boundaries(model, cfg, design, plant_at=plant_at)
    tick(3)
    path = None if plan is None else path_margins(
        model, trim_bounds(cfg), plant_scaling(cfg), design.trim, design.controller, plan)
    tick(parts)
    return RobustnessStudy(rmap, alt_b, vel_b, path)


def design_ncsm(model: FlightModel, cfg: RunConfig, design: DesignPoint) -> float:
    """b(P_i, K_i) of ``design``'s controller on its own scaled plant [-] (the map's
    ``ncsm_design``, without the map).

    The plant is linearized at the design's own trim (the map re-trims there from that trim
    and converges to the same point, so the two agree to the trim tolerance).
    """
    scaling = plant_scaling(cfg)
    plant = loop_plant_at(model, design.trim, design.controller, scaling)
    return float(ncf_margin(plant, scaled_controller(design.controller, scaling)).value)


def margin_boundaries(model: FlightModel, cfg: RunConfig, design: DesignPoint, *,
                      plant_at=None) -> tuple[MarginBoundary, MarginBoundary]:
    """Altitude and velocity deviations where ``design``'s gap margin vanishes (section 5.3)."""
    rb = cfg.robustness
    v0, h0 = design.trim.velocity, design.trim.altitude
    plant_at = design_plant_family(model, cfg, design) if plant_at is None else plant_at
    k = scaled_controller(design.controller, plant_scaling(cfg))
    # both axes in one batched search (their plants trimmed and linearized together)
    return margin_boundaries_along(plant_at, k, v0, h0, {
        Axis.ALTITUDE: (2 * rb.altitude_span_m, rb.altitude_span_m / 20,
                        rb.altitude_precision_m),
        Axis.VELOCITY: (2 * rb.velocity_span_mps, rb.velocity_span_mps / 20,
                        rb.velocity_precision_mps)})
