"""The computations of ``hypergap run``, one function per stage, on validated inputs.

Each function takes the run configuration and the objects of the stages it reads and returns a
frozen result.  :mod:`hypergap.pipeline.run` wires them together, caches the expensive ones and
writes the outputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from hypergap.analysis import (
    Axis,
    MarginBoundary,
    PlantMargins,
    RobustnessMap,
    margin_boundary,
    plant_margins,
    robustness_map,
)
from hypergap.atmosphere import standard_atmosphere
from hypergap.config import RunConfig
from hypergap.dynamics import (
    FlightModel,
    ModalAnalysis,
    StateSet,
    TrimBounds,
    TrimPoint,
    TrimStatus,
    linearize,
    modal_analysis,
    trim,
    trim_envelope,
)
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.dynamics.trim import solve_trim
from hypergap.flightcontrol import ActuatorLimits, LQIController, design_lqi, simulate_ascent
from hypergap.guidance import (
    ConstantDynamicPressurePhase,
    ConstantMachPhase,
    CruisePhase,
    plan_ascent,
)
from hypergap.robust import ncf_margin, scale_controller, scale_plant
from hypergap.surrogate.build import SurrogateSettings, build_surrogate
from hypergap.validation import TrimInfeasible

__all__ = [
    "PAPER_TABLE2",
    "DesignPoint",
    "TrimRow",
    "bryson_weights",
    "design_controller",
    "design_ncsm",
    "make_plan",
    "margin_boundaries",
    "robustness_study",
    "run_surrogate",
    "table2",
    "trim_bounds",
]

#: The paper's Table 2 (Liu et al. 2023): Mach, altitude [km], alpha [deg], delta_e [deg], phi.
PAPER_TABLE2 = (
    (6.0, 25.0, 2.1645, 14.4488, 0.391),
    (7.0, 26.0, 1.9073, 13.6513, 0.4044),
    (8.0, 27.0, 1.7253, 13.1218, 0.4393),
    (9.0, 28.0, 1.6016, 12.7670, 0.4811),
    (10.0, 29.0, 1.5224, 12.5351, 0.5309),
)

#: The paper's Table 1: coefficient -> (VAF [%], RMSE).
PAPER_TABLE1 = {"CL": (99.08, 0.0007), "CD": (98.04, 0.00008), "Cm": (98.36, 0.0022),
                "CT": (90.82, 0.0094)}

#: The paper's robustness figures (section 5.3): NCSM at the start point and the deviations
#: where the gap margin vanishes.
PAPER_ROBUSTNESS = {"ncsm_design_point": 0.1, "altitude_boundary_m": 800.0,
                    "velocity_boundary_mps": 210.0}


def trim_bounds(cfg: RunConfig) -> TrimBounds:
    """Trim limits of the run (config ``[envelope]``)."""
    env = cfg.envelope
    return TrimBounds(alpha=env.alpha_limit, delta_e=env.delta_e_limit, phi=env.phi_limit)


def run_surrogate(cfg: RunConfig, full_model, *, progress=None, cache_dir=None,
                  cache_key="") -> object:
    """Database, IFFD screening and polynomial fits of the full model (paper section 2.3)."""
    db = cfg.database
    settings = SurrogateSettings(
        n_samples=db.samples, n_validation=db.validation_samples, seed=cfg.run.seed,
        target_vaf=cfg.surrogate.target_vaf,
        screening_iterations=cfg.surrogate.screening_iterations,
        max_terms=cfg.surrogate.max_terms,
    )
    bounds = {"alpha": db.alpha, "delta_e": db.delta_e, "mach": db.mach, "phi": db.phi,
              "altitude": db.altitude}

    def func(x):
        # the whole result: the database reads its per-point validity (aero_valid) flags
        return full_model.evaluate(x[:, 0], x[:, 1], x[:, 2], x[:, 3], x[:, 4])

    return build_surrogate(func, bounds, settings, progress=progress, cache_dir=cache_dir,
                           cache_key=cache_key)


@dataclass(frozen=True)
class TrimRow:
    """One row of the Table 2 analogue, beside the paper's values."""

    mach: float
    altitude: float
    point: TrimPoint
    modes: ModalAnalysis | None
    paper: tuple[float, float, float] | None


def table2(model: FlightModel, cfg: RunConfig, *, modes: bool = True) -> tuple[TrimRow, ...]:
    """Trim (and modal analysis) at the paper's five Table 2 points (warm-started in order)."""
    bounds = trim_bounds(cfg)
    rows, guess = [], None
    for mach, alt_km, a, d, f in PAPER_TABLE2:
        h = alt_km * 1e3
        v = mach * float(standard_atmosphere(h).speed_of_sound)
        tp = trim(model, v, h, bounds=bounds, guess=guess)
        analysis = None
        if tp.ok:
            guess = (tp.alpha, tp.delta_e, tp.phi)
            if modes:
                analysis = modal_analysis(linearize(model, tp, states=StateSet.FLIGHT))
        rows.append(TrimRow(mach, h, tp, analysis, (a, d, f)))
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
class RobustnessStudy:
    """Maps and boundaries of one design point (paper Figures 7-9 and section 5.3)."""

    map: RobustnessMap
    altitude_boundary: MarginBoundary
    velocity_boundary: MarginBoundary


def plant_family(model: FlightModel, cfg: RunConfig, design: DesignPoint):
    """(V, h) -> scaled loop plant of ``design``'s controller, or None without a level trim."""
    bounds = trim_bounds(cfg)
    du = np.asarray(cfg.robustness.input_scale)
    dy = np.asarray(cfg.robustness.output_scale)
    cache: dict[tuple[float, float], object] = {}
    last = [(design.trim.alpha, design.trim.delta_e, design.trim.phi)]

    def plant_at(velocity: float, altitude: float):
        key = (round(velocity, 9), round(altitude, 6))
        if key in cache:
            return cache[key]
        tp = trim(model, velocity, altitude, bounds=bounds, guess=last[0])
        if not tp.ok:
            tp = trim(model, velocity, altitude, bounds=bounds)
        plant = None
        if tp.ok:
            last[0] = (tp.alpha, tp.delta_e, tp.phi)
            lin = linearize(model, tp, states=StateSet.CONTROL, outputs=("V", "h"))
            plant = scale_plant(design.controller.loop_plant(lin), du, dy)
        cache[key] = plant
        return plant

    return plant_at


def scaled_controller(design: DesignPoint, cfg: RunConfig):
    """K(s) in the scaled units of :func:`plant_family`."""
    return scale_controller(design.controller.as_system(), np.asarray(cfg.robustness.input_scale),
                            np.asarray(cfg.robustness.output_scale))


def scaled_plants(model: FlightModel, cfg: RunConfig, velocity, altitude, gamma=0.0, *,
                  guess=None) -> list:
    """Scaled loop plants at many conditions: one vectorized trim (warm-started from
    ``guess``), one vectorized linearization; None where no trim exists strictly inside the
    bounds."""
    sol = solve_trim(model, velocity, altitude, gamma, bounds=trim_bounds(cfg), guess=guess)
    ok = np.array([st is TrimStatus.OK for st in sol.status])
    alpha, delta_e, phi = sol.z.T
    x = np.stack([sol.altitude, sol.velocity, alpha, alpha + sol.gamma,
                  np.zeros_like(alpha)], axis=-1)
    u = np.stack([delta_e, phi], axis=-1)
    a, b, _, _ = linearize_arrays(model, x, u, states=StateSet.CONTROL, outputs=("V", "h"))
    du = np.asarray(cfg.robustness.input_scale)
    dy = np.asarray(cfg.robustness.output_scale)
    # the loop plant of LQIController.loop_plant: inputs [delta_e, phi], all five states out
    return [scale_plant(control.ss(a[k], b[k], np.eye(5), np.zeros((5, 2))), du, dy)
            if ok[k] else None for k in range(ok.size)]


def grid_plants(model: FlightModel, cfg: RunConfig, velocities, altitudes, *,
                guess=None) -> list[list]:
    """:func:`scaled_plants` of level flight on a (velocity, altitude) grid, ``[alt][vel]``."""
    vv, hh = np.meshgrid(velocities, altitudes)
    flat = scaled_plants(model, cfg, vv.ravel(), hh.ravel(), guess=guess)
    n_v = len(velocities)
    return [flat[i * n_v:(i + 1) * n_v] for i in range(len(altitudes))]


@dataclass(frozen=True)
class PathMargins:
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
    plants = scaled_plants(model, cfg, vel, alt, gam, guess=guess)
    design_plant = plant_family(model, cfg, design)(design.trim.velocity, design.trim.altitude)
    k = scaled_controller(design, cfg)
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
    plant_at = plant_family(model, cfg, design)
    k = scaled_controller(design, cfg)
    velocities, altitudes = map_grid(cfg, design, plan)
    # no warm start: the grid reaches far from the design point, and the multi-start trim
    # (docs/dynamics.md) finds every trim there is inside the bounds
    plants = grid_plants(model, cfg, velocities, altitudes)
    rmap = robustness_map(plant_at, k, v0, h0, velocities, altitudes, plants=plants,
                          name=design.name)
    alt_b, vel_b = margin_boundaries(model, cfg, design, plant_at=plant_at)
    return RobustnessStudy(rmap, alt_b, vel_b)


def design_ncsm(model: FlightModel, cfg: RunConfig, design: DesignPoint) -> float:
    """b(P_i, K_i) of ``design``'s controller on its own scaled plant [-] (the map's
    ``ncsm_design``, without the map).

    The plant is linearized at the design's own trim (the map re-trims there from that trim
    and converges to the same point, so the two agree to the trim tolerance).
    """
    lin = linearize(model, design.trim, states=StateSet.CONTROL, outputs=("V", "h"))
    plant = scale_plant(design.controller.loop_plant(lin), np.asarray(cfg.robustness.input_scale),
                        np.asarray(cfg.robustness.output_scale))
    return float(ncf_margin(plant, scaled_controller(design, cfg)).value)


def margin_boundaries(model: FlightModel, cfg: RunConfig, design: DesignPoint, *,
                      plant_at=None) -> tuple[MarginBoundary, MarginBoundary]:
    """Altitude and velocity deviations where ``design``'s gap margin vanishes (section 5.3)."""
    rb = cfg.robustness
    v0, h0 = design.trim.velocity, design.trim.altitude
    plant_at = plant_family(model, cfg, design) if plant_at is None else plant_at
    k = scaled_controller(design, cfg)
    alt_b = margin_boundary(plant_at, k, v0, h0, Axis.ALTITUDE,
                            max_deviation=2 * rb.altitude_span_m,
                            step=rb.altitude_span_m / 20, precision=rb.altitude_precision_m)
    vel_b = margin_boundary(plant_at, k, v0, h0, Axis.VELOCITY,
                            max_deviation=2 * rb.velocity_span_mps,
                            step=rb.velocity_span_mps / 20, precision=rb.velocity_precision_mps)
    return alt_b, vel_b
