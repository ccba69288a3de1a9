"""Stages of issue #16 in ``hypergap run``: surrogate fidelity in the nu-gap, gap-scheduled
controllers over the whole ascent, and the boundaries checked three ways.

Each ``*_stage`` function runs (or loads from the stage store) one cached stage and returns
``(key, result)``; each ``*_job`` describes one (a :class:`~hypergap.pipeline.runner.StageJob`)
for :meth:`~hypergap.pipeline.runner.Runner.run_jobs`, which runs independent stages side by
side.  The result is a typed record of :mod:`hypergap.pipeline.ascent_results`
(``FidelityResult``, ``ScheduleResult``, ``BoundaryValidationResult``); the numerics are
library functions of :mod:`hypergap.analysis` (see docs/robustness.md).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from hypergap.analysis import Axis
from hypergap.analysis.ascent_path import path_samples
from hypergap.analysis.boundaries import validate_boundaries
from hypergap.analysis.fidelity import corridor_trims, refine_surrogate
from hypergap.analysis.plant_family import scaled_controller, scaled_plants
from hypergap.analysis.scheduling import schedule_ascent
from hypergap.dynamics import FlightModel
from hypergap.flightcontrol import simulate_ascent
from hypergap.pipeline import stages
from hypergap.pipeline.ascent_results import (
    BoundaryValidationResult,
    FidelityResult,
    ScheduledDesign,
    ScheduleResult,
)
from hypergap.pipeline.runner import StageJob
from hypergap.pipeline.surrogate_stage import database_function, fit_full_model, vehicle_hash
from hypergap.robust import ncf_margin
from hypergap.surrogate.refinement import CorrectionSettings
from hypergap.vocabulary import OperatingPoint
from hypergap.workers import map_forked

__all__ = ["boundary_job", "boundary_stage", "fidelity_stage", "schedule_job", "schedule_stage"]

#: Relative CPU costs of the scheduled-control and boundary-validation stages (the default
#: run's CPU seconds, 2026-12-18; they only order the side-by-side jobs, costliest first).
SCHEDULE_COST = 1.8
BOUNDARY_COST = 2.3
#: Ascent samples where the surrogate's nu-gap to the full model is evaluated (each needs a
#: trim of the full model, central-difference partials).
FIDELITY_PATH_POINTS = 12
#: Corridor conditions per interval between consecutive judged samples, at 1/6, 1/2 and 5/6 of
#: it: a uniform grid offset by half a step from the judged samples, so each judged sample lies
#: midway between two corridor conditions.  There the full model's own trims, coefficients and
#: partial derivatives join the refits (gradient-enhanced least squares) and fit the local
#: corridor correction (docs/surrogate-fidelity.md).
FIDELITY_CORRIDOR_PER_GAP = 3
#: Corridor conditions closer than this (relative to the ascent's range of V and of h) to a
#: judged sample are left out (the cruise repeats one condition): no data at a judged point.
FIDELITY_CORRIDOR_SEPARATION = 1e-3
#: Shape of the local corridor correction (plateau margin and ramps 2 % and 20 % of the
#: database domain; cubic in Mach along the corridor, linear across it in alpha, delta_e, phi
#: and altitude; docs/surrogate-fidelity.md).
FIDELITY_CORRECTION = CorrectionSettings(margin=0.02, ramp=0.2, degree=3, transverse_degree=1,
                                         along=("mach",))
#: Held-out VAF at which the refits' term selection stops: above any reachable VAF, so terms
#: enter while each lowers the held-out error by ``min_improvement`` (up to ``max_terms``);
#: the VAF target itself is unchanged.
SELECTION_VAF = 100.0
#: (Mach, altitude) points of the envelope grid where the nu-gap is reported (not refined on).
FIDELITY_GRID = (3, 3)


def corridor_conditions(plan, judged, per_gap: int = FIDELITY_CORRIDOR_PER_GAP,
                        separation: float = FIDELITY_CORRIDOR_SEPARATION):
    """The plan's flight conditions between consecutive ``judged`` samples
    (:class:`~hypergap.analysis.ascent_path.PathSamples`), ``per_gap`` per interval at the
    fractions (k + 1/2) / per_gap of it, without those within ``separation`` (relative to the
    ascent's range of V and h) of a judged sample.

    Returns
    -------
    (velocity [m/s], altitude [m], gamma [rad], guess (m, 3))
        The guess is the plan's schedule there (alpha [rad], delta_e [rad], phi [-]).
    """
    j = np.asarray(judged.index, dtype=float)
    frac = (np.arange(per_gap) + 0.5) / per_gap
    idx = np.unique(np.round(j[:-1, None] + frac[None, :] * np.diff(j)[:, None]).astype(int))
    v_all, h_all = (np.asarray(a, dtype=float) for a in (plan.velocity, plan.altitude))
    span = np.array([np.ptp(v_all), np.ptp(h_all)])
    span = np.where(span > 0.0, span, 1.0)
    here = np.stack([v_all[idx], h_all[idx]], -1) / span
    there = np.stack([judged.velocity, judged.altitude], -1) / span
    far = np.min(np.max(np.abs(here[:, None, :] - there[None, :, :]), axis=-1), axis=1)
    idx = idx[far > separation]
    v, h, g = (np.asarray(a, dtype=float)[idx]
               for a in (plan.velocity, plan.altitude, plan.flight_path_angle))
    guess = np.stack([np.asarray(getattr(plan, k), dtype=float)[idx]
                      for k in ("alpha", "delta_e", "phi")], axis=-1)
    return v, h, g, guess


def _scaled_controller(design, cfg):
    """K(s) of ``design`` in the scaled units of the run's plant family."""
    return scaled_controller(design.controller, stages.plant_scaling(cfg))


def fidelity_stage(runner, cfg, full, model, plan, design, cache, upstream: str):
    """nu(P_surrogate, P_full) along the ascent and on a coarse envelope grid; refinement of
    the database until ``surrogate.max_nu_gap_fraction`` x b(P, K) at the ascent start is met
    or the budget (``refinement_rounds`` x ``refinement_samples``) is spent."""
    sg = cfg.surrogate
    settings = {"surrogate": cfg.section_settings("surrogate"),
                "robustness": cfg.section_settings("robustness"),
                "envelope": cfg.section_settings("envelope"),
                "points": FIDELITY_PATH_POINTS, "grid": FIDELITY_GRID,
                "corridor": [FIDELITY_CORRIDOR_PER_GAP, FIDELITY_CORRIDOR_SEPARATION],
                "fit": "gradient-enhanced/1",
                "correction": dataclasses.asdict(FIDELITY_CORRECTION),
                "corridor_at": "full-model trims between the judged samples/1"}

    def compute(progress):
        # the run's surrogate again (its databases come from the cache), then the refinement
        res = fit_full_model(cfg, full, cache_dir=cache / "database",
                             progress=lambda step, i, n: progress(
                                 f"surrogate fidelity: {step}", i, n))
        plant_at = stages.design_plant_family(model, cfg, design)
        b0 = float(ncf_margin(plant_at(design.trim.velocity, design.trim.altitude),
                              _scaled_controller(design, cfg)).value)
        path = path_samples(plan, FIDELITY_PATH_POINTS)
        env = cfg.envelope
        hh = np.linspace(*env.altitude, FIDELITY_GRID[1])
        mm = np.linspace(*env.mach, FIDELITY_GRID[0])
        m2, h2 = np.meshgrid(mm, hh)
        v2 = OperatingPoint.from_mach(m2, h2).velocity
        db = cfg.database

        rb = cfg.robustness
        reference = FlightModel.from_full_model(full, earth=cfg.run.earth)
        cv, ch, cg, cguess = corridor_conditions(plan, path)
        corridor = corridor_trims(reference, cv, ch, cg, bounds=stages.trim_bounds(cfg),
                                  guess=cguess)
        out = refine_surrogate(
            res, database_function(full), full.vehicle_constants, reference,
            *path.conditions,
            target=sg.max_nu_gap_fraction * b0, bounds=stages.trim_bounds(cfg),
            input_scale=rb.input_scale, output_scale=rb.output_scale,
            max_rounds=sg.refinement_rounds, samples_per_round=sg.refinement_samples,
            box_fraction=sg.refinement_box_fraction, seed=cfg.run.seed + 16, guess=path.guess,
            grid=(v2.ravel(), h2.ravel(), np.zeros(h2.size)), earth=cfg.run.earth,
            cache_dir=cache / "database", cache_key=vehicle_hash(cfg),
            corridor=corridor, gradient_weight=sg.refinement_gradient_weight,
            selection_vaf=SELECTION_VAF, correction=FIDELITY_CORRECTION,
            progress=lambda i, n: progress(
                "surrogate fidelity: steps (reference plants, nu-gap, refits)", i, n))
        refined = None
        if out.best_round:
            refined = out.surrogate.model_file(
                full.vehicle_constants, name="hypergap default-vehicle surrogate (nu-refined)",
                config_hash=cfg.hash)
        return FidelityResult(
            target=out.target, fraction=sg.max_nu_gap_fraction, ncsm_ascent_start=b0,
            met=out.met, rounds=out.rounds, samples_added=out.samples_added,
            history=tuple(out.history), best_round=out.best_round,
            max_rounds=sg.refinement_rounds, samples_per_round=sg.refinement_samples,
            database_samples=int(db.samples), refined_model=refined,
            table=tuple(out.surrogate.table), path_t=path.t,
            path_nu_before=out.before.nu_upper, path_nu_after=out.after.nu_upper,
            grid_mach=m2.ravel(), grid_altitude=h2.ravel(),
            grid_nu_before=out.grid_before.nu_upper, grid_nu_after=out.grid_after.nu_upper,
            added_points=out.added_points)

    return runner.progress_stage("surrogate fidelity", settings, (upstream,), compute,
                                 FidelityResult)


def schedule_stage(runner, cfg, model, plan, upstream: str):
    """:func:`schedule_job` run by ``runner``: ``(key, ScheduleResult)``."""
    return runner.run_job(schedule_job(cfg, model, plan, upstream))


def schedule_job(cfg, model, plan, upstream: str) -> StageJob:
    """Gap-scheduled controllers along the ascent (greedy, safety ``control.schedule_safety``),
    flown nonlinearly with bumpless switching."""
    c = cfg.control
    settings = {"control": cfg.section_settings("control"),
                "robustness": cfg.section_settings("robustness"),
                "envelope": cfg.section_settings("envelope"),
                "ascent": cfg.section_settings("ascent")}

    def compute(progress):
        path = path_samples(plan, c.schedule_points)
        (vel, alt, gam), guess, idx = path.conditions, path.guess, path.index
        plants = scaled_plants(model, stages.trim_bounds(cfg), stages.plant_scaling(cfg),
                               vel, alt, gam, guess=guess)
        covered = "scheduled control: ascent samples covered"

        def design_at(j):
            # the greedy cover designs at the first sample not yet covered: j samples are
            progress(covered, j, idx.size)
            d = stages.design_controller(model, cfg, f"scheduled {j}", float(vel[j]),
                                         float(alt[j]), float(gam[j]), guess=tuple(guess[j]))
            return d.controller, _scaled_controller(d, cfg)

        sch = schedule_ascent(path.t, plants, design_at,
                              safety=c.schedule_safety)
        progress(covered, idx.size, idx.size)
        sim = simulate_ascent(model, plan, sch.switched, actuator=stages.actuator_limits(cfg),
                              progress=lambda i, n: progress(
                                  "scheduled control: flight time [s]", i, n))
        m = sim.metrics
        cov = sch.coverage
        return ScheduleResult(
            design_points=tuple(ScheduledDesign(float(plan.t[idx[j]]), float(vel[j]),
                                                float(alt[j])) for j in cov.design_indices),
            covered=bool(cov.covered), min_gap_margin_along_ascent=cov.min_margin,
            safety=cov.safety, points=int(idx.size),
            ncsm_design=tuple(float(b) for b in cov.ncsm_design),
            max_altitude_error=m.max_altitude_error, max_velocity_error=m.max_velocity_error,
            completed=bool(m.completed), message=sim.message, path_t=path.t,
            margin=cov.certified_margin, active=cov.active, sim_t=sim.t,
            altitude_error=sim.altitude_error, velocity_error=sim.velocity_error)

    return StageJob("scheduled control", settings, (upstream,), compute, ScheduleResult,
                    cost=SCHEDULE_COST)


def boundary_stage(runner, cfg, model, design, upstream: str):
    """:func:`boundary_job` run by ``runner``: ``(key, BoundaryValidationResult)``."""
    return runner.run_job(boundary_job(cfg, model, design, upstream))


def boundary_job(cfg, model, design, upstream: str) -> StageJob:
    """(a) gap margin, (b) linear stability, (c) held nonlinear flight, both axes, both
    directions, for the ascent-start controller."""
    rb = cfg.robustness
    settings = {"robustness": cfg.section_settings("robustness"),
                "control": cfg.section_settings("control"),
                "envelope": cfg.section_settings("envelope"),
                "design": [design.trim.velocity, design.trim.altitude, design.trim.gamma]}

    def validate(axis_setting):
        axis, span, prec = axis_setting
        return validate_boundaries(
            stages.design_plant_family(model, cfg, design), _scaled_controller(design, cfg),
            model, design.controller, design.trim.velocity, design.trim.altitude, axis,
            bounds=stages.trim_bounds(cfg), actuator=stages.actuator_limits(cfg),
            max_deviation=2 * span, step=span / 20, precision=prec,
            hold_time=rb.nonlinear_hold_s,
            guess=(design.trim.alpha, design.trim.delta_e, design.trim.phi))

    def compute(progress):
        axes = ((Axis.ALTITUDE, rb.altitude_span_m, rb.altitude_precision_m),
                (Axis.VELOCITY, rb.velocity_span_mps, rb.velocity_precision_mps))
        # the two axes are independent searches (mostly held nonlinear flights): one per core
        done = map_forked(validate, axes, progress=lambda i, n: progress(
            "boundary validation: axes (gap margin, linear, nonlinear)", i, n))
        return BoundaryValidationResult(rb.nonlinear_hold_s, *done)

    return StageJob("boundary validation", settings, (upstream,), compute,
                    BoundaryValidationResult, cost=BOUNDARY_COST)
