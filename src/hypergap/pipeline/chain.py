"""The stages of ``hypergap run`` wired together (:func:`execute`), with their caching.

geometry -> full model -> database -> surrogate -> trim envelope -> LPV grid -> ascent plan ->
controller -> closed-loop ascent -> robustness maps -> report.  Expensive stages are cached in
``OUT/.cache`` by a content hash of their inputs (see :mod:`hypergap.pipeline.store`); outputs
are first written to ``OUT/.staging`` and moved into place only when the run has finished, so
the output folder never holds a half-written set of files.  The entry point, with the output
folder's lock and the up-to-date check, is :func:`hypergap.pipeline.run.run_pipeline`; this
module loads every stage's code and is imported only when there is something to compute.

Error handling: a stage that cannot complete on valid input raises a
:class:`~hypergap.validation.StageFailure`.  For the stages after the LPV grid (ascent plan,
controllers, closed-loop ascent, robustness maps) it is recorded in ``failures`` (results.json,
manifest.json and the report) and the stages that do not depend on it still run.  A
StageFailure in an earlier stage, which every later one needs, propagates with its ``stage``
attribute set (no outputs are written).  Bad input (:class:`~hypergap.validation.InputError`)
and any other exception always propagate: they are never recorded as a stage failure.
"""

from __future__ import annotations

import platform
import shutil
import sys
import time
import tomllib
from pathlib import Path

import numpy as np

from hypergap import __version__
from hypergap.config import RunConfig
from hypergap.dynamics import FlightModel
from hypergap.flightcontrol import AscentSimulation
from hypergap.geometry import Vehicle, VehicleConfig, build_vehicle, parse_vehicle_config
from hypergap.guidance import stagnation_heating
from hypergap.hashing import content_hash
from hypergap.lpv import Envelope, build_lpv_grid
from hypergap.model import FullModel
from hypergap.pipeline import ascent_robustness, stages
from hypergap.pipeline.figure_cache import FigureCache
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.model_chain import surrogate_chain
from hypergap.pipeline.outputs import Outputs, write_outputs
from hypergap.pipeline.run import RunSummary, failure_record
from hypergap.pipeline.runner import Runner, StageJob, peak_memory_mib
from hypergap.pipeline.stages import RobustnessStudy, TrimRows
from hypergap.pipeline.store import StageStore
from hypergap.pipeline.surrogate_stage import vehicle_hash
from hypergap.surrogate.modelfile import loads_model_file
from hypergap.validation import InputError, StageFailure

__all__ = ["execute", "geometry_stage", "vehicle_and_full_model"]

#: Relative CPU costs of the closed-loop ascent, one robustness study and the full-model
#: trim (the default run's CPU seconds, 2026-12-18; they only order the side-by-side jobs,
#: costliest first).
SIMULATION_COST = 1.7
ROBUSTNESS_COST = 3.0
FULL_TRIM_COST = 1.3


def _attempt(failures: list, stage: str, compute):
    """``compute()``, or None with the StageFailure recorded (nothing else is caught)."""
    try:
        return compute()
    except StageFailure as exc:
        failures.append(failure_record(stage, exc))
        return None


def _required(stage: str, compute):
    """``compute()``; a StageFailure propagates tagged with the stage it came from."""
    try:
        return compute()
    except StageFailure as exc:
        exc.stage = stage
        raise


def _full_trim_job(cfg: RunConfig, full: FullModel) -> StageJob:
    """Table 2 trimmed on the full (panel + scramjet) model itself: the surrogate's check.

    It reads only the full model, so it runs beside the stages after the controllers."""
    settings = {"envelope": cfg.section_settings("envelope"), "earth": cfg.run.earth}
    step = "full-model trim: Table 2 points trimmed"

    def compute(progress) -> TrimRows:
        return TrimRows(stages.table2(FlightModel.from_full_model(full, earth=cfg.run.earth),
                                      cfg, modes=False, progress=lambda i, n: progress(
                                          step, i, n)))

    return StageJob("full-model trim", settings, (vehicle_hash(cfg),), compute, TrimRows,
                    cost=FULL_TRIM_COST, required=True)


def _simulation_job(cfg: RunConfig, model, plan, design, upstream: str) -> StageJob:
    """The closed-loop ascent of the ascent-start controller."""
    settings = {"ascent": cfg.section_settings("ascent"),
                "control": cfg.section_settings("control"),
                "envelope": cfg.section_settings("envelope")}
    return StageJob(
        "closed-loop ascent", settings, (upstream,),
        lambda progress: stages.simulate(model, plan, design, cfg, progress=lambda i, n: progress(
            "closed-loop ascent: flight time [s]", i, n)), AscentSimulation,
        cost=SIMULATION_COST)


def _robustness_settings(cfg: RunConfig, design) -> dict:
    return {"robustness": cfg.section_settings("robustness"),
            "control": cfg.section_settings("control"),
            "envelope": cfg.section_settings("envelope"),
            "design": [design.trim.velocity, design.trim.altitude, design.trim.gamma]}


def _robustness_job(cfg: RunConfig, model, design, plan, upstream: str) -> StageJob:
    """The robustness study (maps, boundaries, path margins) of one design point."""
    name = f"robustness ({design.name})"
    return StageJob(name, _robustness_settings(cfg, design), (upstream,),
                    lambda progress: stages.robustness_study(
                        model, cfg, design, plan, progress=lambda i, n: progress(
                            f"{name}: map, boundaries, path", i, n)),
                    RobustnessStudy, cost=ROBUSTNESS_COST)


def execute(cfg: RunConfig, out: Path, verbosity: int, key: str) -> RunSummary:
    """Run every stage (cached ones loaded) and write the outputs into ``out``, whose lock
    the caller holds; ``key`` (:func:`hypergap.pipeline.uptodate.run_key`) goes into the
    manifest."""
    t_start = time.perf_counter()
    cache = out / ".cache"
    runner = Runner(StageStore(cache / "stages"), verbosity=verbosity)
    failures: list[dict] = []

    vehicle = full = sur = fidelity = None
    if cfg.model_path is not None:
        # a model-file run: no geometry, full model or surrogate; the model is the given file
        model_file = loads_model_file(cfg.model_text, source=str(cfg.model_path))
        key_s = content_hash("model", cfg.model_text, __version__)
        model = FlightModel.from_model_file(model_file, earth=cfg.run.earth)
    else:
        vehicle, full = vehicle_and_full_model(runner, cfg)
        # the surrogate, judged by the nu-gap along the ascent (issue #16); a refined surrogate
        # replaces the fitted one for every later stage (pipeline.model_chain)
        chain = _required("surrogate", lambda: surrogate_chain(runner, cfg, full, cache))
        if chain.fidelity_error is not None:
            failures.append(failure_record("surrogate fidelity", chain.fidelity_error))
        sur, fidelity, model_file, model, key_s = (chain.surrogate, chain.fidelity,
                                                   chain.model_file, chain.model, chain.key)

    trim_rows = _required("trim table", lambda: runner.timed(
        "trim table", lambda: stages.table2(model, cfg)))
    envelope = _required("trim envelope", lambda: runner.timed(
        "trim envelope", lambda: stages.envelope_table(model, cfg)))
    lpv_env = Envelope.from_mach(cfg.envelope.mach, cfg.envelope.altitude)
    lpv = _required("lpv grid", lambda: runner.timed("lpv grid", lambda: build_lpv_grid(
        model, lpv_env, cfg.lpv.eps_max, metric=cfg.lpv.metric,
        bounds=stages.trim_bounds(cfg))))

    design_start = design_end = None
    plan = _attempt(failures, "ascent plan",
                    lambda: runner.timed("ascent plan", lambda: stages.make_plan(model, cfg)))
    heating = None
    if plan is not None and vehicle is not None:  # the nose radius is the vehicle's
        heating = stagnation_heating(plan, vehicle.config.fuselage.nose_radius,
                                     limit=cfg.ascent.max_heat_flux or None)
    if plan is not None:
        def design_at(name: str, i: int):
            return stages.design_controller(
                model, cfg, name, float(plan.velocity[i]), float(plan.altitude[i]),
                guess=(plan.alpha[i], plan.delta_e[i], plan.phi[i]))

        design_start = _attempt(failures, "controller (ascent start)", lambda: runner.timed(
            "controller", lambda: design_at("ascent start", 0)))
        design_end = _attempt(failures, "controller (terminal point)",
                              lambda: design_at("terminal point", -1))
    upstream = content_hash(key_s, cfg.section_settings("ascent"), cfg.run.earth)
    # the stages after the controllers only read what is computed above: side by side
    jobs = [] if full is None else [_full_trim_job(cfg, full)]
    if design_start is not None:
        jobs += [_simulation_job(cfg, model, plan, design_start, upstream),
                 ascent_robustness.schedule_job(cfg, model, plan, upstream),
                 ascent_robustness.boundary_job(cfg, model, design_start, upstream)]
    robustness_jobs = [_robustness_job(cfg, model, d, plan, upstream)
                       for d in (design_start, design_end) if d is not None]
    jobs += robustness_jobs
    done = {}
    for job, value in zip(jobs, runner.run_jobs(jobs)):
        if isinstance(value, StageFailure) and job.required:
            value.stage = job.name  # e.g. the full-model trim: every Table 2 row reads it
            raise value
        if isinstance(value, StageFailure):
            failures.append(failure_record(job.name, value))
        else:
            done[job.name] = value
    full_trim = done.get("full-model trim")
    sim, schedule = done.get("closed-loop ascent"), done.get("scheduled control")
    boundaries = done.get("boundary validation")
    robust = [done[j.name] for j in robustness_jobs if j.name in done]

    outputs = Outputs(
        cfg=cfg, vehicle=vehicle, full=full, surrogate=sur, model_file=model_file,
        trim_rows=trim_rows, full_trim=full_trim, envelope=envelope, lpv=lpv, plan=plan,
        designs=tuple(d for d in (design_start, design_end) if d is not None),
        simulation=sim, robustness=tuple(robust), failures=tuple(failures),
        fidelity=fidelity, schedule=schedule, boundaries=boundaries, heating=heating,
    )
    return _finish(outputs, out, runner, t_start, key)


def _finish(outputs: Outputs, out: Path, runner: Runner, t_start: float,
            key: str) -> RunSummary:
    """Write the outputs into the staging folder, then the manifest, and move them in place."""
    cfg, failures = outputs.cfg, list(outputs.failures)
    staging = out / ".staging"
    if staging.exists():  # left by an interrupted run (the folder lock excludes a live one)
        shutil.rmtree(staging)
    figure_cache = FigureCache(out / ".cache" / "figures")
    results = runner.timed("report", lambda: write_outputs(outputs, staging, runner,
                                                           figure_cache))
    seconds = time.perf_counter() - t_start
    results["timings"] = {r.name: round(r.seconds, 4) for r in runner.records}
    results["timings"]["peak_memory_mib"] = round(peak_memory_mib(), 1)
    results["timings"]["total"] = round(seconds, 3)
    manifest = {
        "hypergap_version": __version__, "python": sys.version.split()[0],
        "platform": platform.platform(), "numpy": np.__version__,
        "config_source": cfg.source or "built-in default", "config_hash": cfg.hash,
        "config_text": cfg.text, "seed": cfg.run.seed, "run_key": key,
        "stages": [r.__dict__ for r in runner.records], "peak_memory_mib": peak_memory_mib(),
        "total_seconds": seconds, "failures": failures,
    }
    finalize(staging, out, results, manifest)
    runner.log(f"[green]wrote[/green] {out / 'report.html'} ({seconds:.1f} s)")
    for f in failures:
        runner.log(f"[yellow]could not complete[/yellow] {f['stage']}: {f['reason']}")
    return RunSummary(out=out, results=results, ok=not failures, seconds=seconds,
                      failures=tuple(failures))


def vehicle_and_full_model(runner: Runner, cfg: RunConfig):
    """The vehicle, parsed from the text the configuration hashed (read once at load), and
    its full aero-propulsive model."""
    source = str(cfg.vehicle_path) if cfg.vehicle_path else "default_vehicle.toml"
    try:
        vehicle_data = tomllib.loads(cfg.vehicle_text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("run.vehicle", f"{source}: invalid TOML: {exc}") from exc
    vehicle = geometry_stage(runner, parse_vehicle_config(vehicle_data, path=source,
                                                          text=cfg.vehicle_text))
    full = _required("full model", lambda: runner.timed("full model", lambda: FullModel(vehicle)))
    return vehicle, full


def geometry_stage(runner: Runner, vehicle_cfg: VehicleConfig) -> Vehicle:
    """The geometry stage: the vehicle of a validated vehicle configuration (timed; a
    StageFailure is tagged ``geometry``); ``hypergap run`` and ``hypergap geometry`` both
    run it."""
    return _required("geometry", lambda: runner.timed(
        "geometry", lambda: build_vehicle(vehicle_cfg)))
