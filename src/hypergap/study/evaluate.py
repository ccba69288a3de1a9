"""One sample of a study: a vehicle variant through the pipeline's stage functions.

geometry -> full model -> (the run's model chain, :mod:`hypergap.pipeline.model_chain`) ->
ascent-start trim -> linearization -> LQI -> NCSM, gap-margin boundaries, trim coverage, L/D
and phi, the unstable short-period pole, mass and volume.  Every stage is a
:mod:`hypergap.pipeline` function (or the geometry/model constructors); nothing here
re-implements one.

Failure policy (``docs/study.md``): a stage that refuses its input or cannot complete (an
:class:`~hypergap.validation.InputError` or :class:`~hypergap.validation.StageFailure`, e.g. no
trim, an infeasible ascent, a vehicle that cannot be built) ends the sample with status
``failed`` and ``"stage: reason"``; any other exception is recorded with its type and status
``error`` (a bug to report, but one bad variant must not stop a study of thousands).  Either
way the sample is a row of the table.
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
import time
from enum import Enum
from pathlib import Path

import numpy as np

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, StateSet, linearize, modal_analysis, trim_sequence
from hypergap.dynamics.trim import tangent_starts
from hypergap.geometry import build_vehicle
from hypergap.guidance.dynamic_pressure import altitude_for_dynamic_pressure
from hypergap.model import FullModel
from hypergap.pipeline import stages
from hypergap.pipeline.model_chain import surrogate_chain
from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore
from hypergap.study.config import METRIC_COLUMNS, NEEDS_DESIGN, Metric, StudyConfig
from hypergap.study.design import variant_config
from hypergap.validation import InputError, StageFailure

__all__ = ["Status", "evaluate_sample", "metric_columns"]


class Status(Enum):
    """Outcome of one sample."""

    OK = "ok"          #: every requested metric computed
    FAILED = "failed"  #: a stage refused the variant (InputError): the reason is recorded
    ERROR = "error"    #: an unexpected exception (a bug): its type and text are recorded


def metric_columns(study: StudyConfig) -> tuple[str, ...]:
    """Metric columns of the table: the required ones always, then those of the metrics."""
    cols = ["ncsm_ascent_start", "altitude_boundary_m", "velocity_boundary_mps"]
    for m in study.metrics:
        cols += [c for c in METRIC_COLUMNS[m] if c not in cols]
    return tuple(cols)


def _ascent_start(cfg) -> tuple[float, float]:
    """(V [m/s], h [m]) where the constant-q climb starts: Mach ``ascent.mach_start`` at
    ``ascent.dynamic_pressure`` (paper Table 3; the point the ascent plan starts from)."""
    h = float(altitude_for_dynamic_pressure(cfg.ascent.dynamic_pressure, cfg.ascent.mach_start))
    return cfg.ascent.mach_start * float(standard_atmosphere(h).speed_of_sound), h


def evaluate_sample(study: StudyConfig, index: int, values: dict[str, float]) -> dict:
    """Evaluate one variant; never raises for a bad variant (see the module docstring).

    Parameters
    ----------
    study : StudyConfig
    index : int
        Sample number.
    values : dict
        Parameter key -> value in the key's edge units.

    Returns
    -------
    dict
        ``index``, the parameter values, ``status``, ``message``, the metric columns (NaN
        where not computed), ``seconds`` (wall) and ``cpu_seconds`` (this process's CPU
        time, the figure that does not depend on the machine's load) [s], ``timings`` and
        ``cpu_timings`` (stage -> wall and CPU seconds).
    """
    t0, c0 = time.perf_counter(), time.process_time()
    row: dict = {"index": int(index), **{k: float(v) for k, v in values.items()}}
    row.update({c: math.nan for c in metric_columns(study)})
    timings: dict[str, float] = {}
    cpu: dict[str, float] = {}
    stage = "setup"

    def timed(name, fn):
        nonlocal stage
        stage = name
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        timings[name] = round(time.perf_counter() - t, 4)
        cpu[name] = round(time.process_time() - c, 4)
        return out

    try:
        _compute(study, values, row, timed)
        status, message = Status.OK, ""
    except (InputError, StageFailure) as exc:
        status, message = Status.FAILED, f"{stage}: {exc}"
    except Exception as exc:  # noqa: BLE001 -- recorded per row as 'error' (docs/study.md)
        status, message = Status.ERROR, f"{stage}: {type(exc).__name__}: {exc}"
    row["status"] = status.value
    row["message"] = message
    row["seconds"] = round(time.perf_counter() - t0, 4)
    row["cpu_seconds"] = round(time.process_time() - c0, 4)
    row["timings"] = timings
    row["cpu_timings"] = cpu
    return row


def _compute(study: StudyConfig, values: dict[str, float], row: dict, timed) -> None:
    cfg = study.run
    metrics = set(study.metrics)
    text, vcfg = timed("vehicle file", lambda: variant_config(study.vehicle_text, values))
    vehicle = timed("geometry", lambda: build_vehicle(vcfg))
    if Metric.MASS in metrics:
        s = vehicle.summary()
        row["mass_kg"], row["volume_m3"] = float(s.mass), float(s.volume)
    if not metrics - {Metric.MASS}:
        return
    full = timed("full model", lambda: FullModel(vehicle))
    if study.surrogate:
        # the run's own chain on the variant (its text keys the database cache), in a
        # throw-away stage cache: a worker keeps nothing between samples
        vcfg_run = dataclasses.replace(cfg, vehicle_text=text)

        def chain():
            with tempfile.TemporaryDirectory(prefix="hypergap-study-") as tmp:
                runner = Runner(StageStore(Path(tmp) / "stages"), verbosity=Verbosity.QUIET)
                return surrogate_chain(runner, vcfg_run, full, Path(tmp)).model

        model = timed("surrogate", chain)
        plan = timed("ascent plan", lambda: stages.make_plan(model, cfg))
        v0, h0 = float(plan.velocity[0]), float(plan.altitude[0])
        guess = (plan.alpha[0], plan.delta_e[0], plan.phi[0])
    else:
        model = FlightModel.from_full_model(full, earth=cfg.run.earth)
        v0, h0 = _ascent_start(cfg)
        guess = None
    design = flight = None
    if metrics & {Metric.DESIGN, *NEEDS_DESIGN}:
        design = timed("controller", lambda: stages.design_controller(
            model, cfg, "ascent start", v0, h0, guess=guess))
        tp = design.trim
        if Metric.DESIGN in metrics:
            c = model.evaluate(tp.alpha, tp.delta_e, tp.velocity / float(
                standard_atmosphere(tp.altitude).speed_of_sound), tp.phi, tp.altitude)
            row.update(design_velocity_mps=tp.velocity, design_altitude_m=tp.altitude,
                       trim_alpha_deg=math.degrees(tp.alpha),
                       trim_delta_e_deg=math.degrees(tp.delta_e), trim_phi=tp.phi,
                       lift_to_drag=float(np.asarray(c.CL) / np.asarray(c.CD)))
        if Metric.MODES in metrics:
            flight = timed("modes", lambda: linearize(model, tp, states=StateSet.FLIGHT))
            modes = modal_analysis(flight)
            sp = modes.short_period
            lam = np.asarray(sp.eigenvalues) if sp is not None else np.array([])
            unstable = lam[lam.real > 0]
            row["short_period_pole_1ps"] = float(unstable.real.max()) if unstable.size else 0.0
        if Metric.NCSM in metrics:
            row["ncsm_ascent_start"] = timed("ncsm", lambda: stages.design_ncsm(
                model, cfg, design))
        if Metric.BOUNDARIES in metrics:
            alt_b, vel_b = timed("boundaries", lambda: stages.margin_boundaries(
                model, cfg, design))
            row["altitude_boundary_m"] = float(alt_b.nearest)
            row["velocity_boundary_mps"] = float(vel_b.nearest)
    if Metric.COVERAGE in metrics:
        row["trim_coverage"] = timed("coverage", lambda: _coverage(study, model, design,
                                                                   flight))


def _coverage(study: StudyConfig, model, design, flight=None) -> float:
    """Share of the ``coverage_grid`` over ``[envelope]`` that trims.

    With the ascent-start trim, every point starts from its first-order prediction from that
    trim (:func:`~hypergap.dynamics.trim.tangent_starts`, from the flight-state linearization
    ``flight`` of the modes, or a new one) in one vectorized Levenberg-Marquardt solve, and
    only the points it leaves untrimmed get the lattice search with restarts
    (:func:`~hypergap.dynamics.trim_sequence`): the same coverage as the lattice search at
    every point (:func:`~hypergap.pipeline.stages.envelope_table`) for a fraction of the CPU.
    """
    cfg = study.run
    if design is None:
        small = dataclasses.replace(cfg, envelope=dataclasses.replace(
            cfg.envelope, grid=tuple(study.coverage_grid)))
        return float(np.mean(stages.envelope_table(model, small).ok))
    env = cfg.envelope
    mm, hh = np.meshgrid(np.linspace(*env.mach, study.coverage_grid[0]),
                         np.linspace(*env.altitude, study.coverage_grid[1]), indexing="ij")
    _, a = model.atmosphere(hh.ravel())
    tp = design.trim
    if flight is None:
        flight = linearize(model, tp, states=StateSet.FLIGHT)
    vel, alt = mm.ravel() * np.asarray(a), hh.ravel()
    guess = tangent_starts(tp, flight.A, flight.B, vel, alt)
    sol = trim_sequence(model, vel, alt, bounds=stages.trim_bounds(cfg), guess=guess)
    return float(np.mean(sol.ok))
