"""Outputs of ``hypergap run``: results.json, CSV tables, PNG figures, mesh, model file, report.

Everything is written into a staging folder; :func:`~hypergap.pipeline.manifest.finalize` then
moves each file into the output folder with :func:`os.replace` and writes ``manifest.json``
last.  The schema of
``results.json`` is documented in ``docs/results.md``.
"""

from __future__ import annotations

import csv
import io
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap.aero import panel_loads
from hypergap.config import RunConfig
from hypergap.dynamics import TrimTable
from hypergap.fileio import atomic_write_text
from hypergap.flightcontrol import AscentSimulation
from hypergap.geometry import Vehicle
from hypergap.guidance import AscentPlan, HeatingHistory
from hypergap.lpv import LPVGrid
from hypergap.model import FullModel
from hypergap.pipeline.ascent_results import (
    BoundaryValidationResult,
    FidelityResult,
    ScheduleResult,
)
from hypergap.pipeline.figure_cache import FigureCache, outputs_digest
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.report_figures import Surface, make_figures, map_slug
from hypergap.pipeline.report_page import RunTimings, render
from hypergap.pipeline.results import build_results, requirement_checks
from hypergap.pipeline.runner import peak_memory_mib
from hypergap.pipeline.stages import DesignPoint, RobustnessStudy, TrimRow, TrimRows
from hypergap.pipeline.store import to_json
from hypergap.pipeline.surrogate_stage import SurrogateStage, write_table1
from hypergap.surrogate.modelfile import ModelFile, dumps_model_file
from hypergap.units import DEG

__all__ = ["Outputs", "finalize", "requirement_checks", "write_outputs"]

RAD2DEG = 1.0 / DEG  #: degree per radian (from hypergap.units.DEG)


@dataclass(frozen=True)
class Outputs:
    """The typed results of one run, which every output file is made from.

    ``vehicle``, ``full``, ``surrogate`` and ``full_trim`` are None in a model-file run
    (``[run] model``), which has no geometry; ``plan``, ``simulation`` and the designs are
    missing when their stage could not complete (see ``failures``); ``fidelity``,
    ``schedule`` and ``boundaries`` are the stages of issue #16
    (:mod:`hypergap.pipeline.ascent_robustness`; ``fidelity`` is None in a model-file run).
    """

    cfg: RunConfig
    vehicle: Vehicle | None
    full: FullModel | None
    surrogate: SurrogateStage | None
    model_file: ModelFile
    trim_rows: tuple[TrimRow, ...]
    full_trim: TrimRows | None
    envelope: TrimTable
    lpv: LPVGrid
    plan: AscentPlan | None
    designs: tuple[DesignPoint, ...]
    simulation: AscentSimulation | None
    robustness: tuple[RobustnessStudy, ...]
    failures: tuple[dict, ...]
    heating: HeatingHistory | None = None
    fidelity: FidelityResult | None = None
    schedule: ScheduleResult | None = None
    boundaries: BoundaryValidationResult | None = None

    @property
    def maps(self) -> tuple:
        """The robustness maps, one per design point."""
        return tuple(s.map for s in self.robustness)


def _csv(path: Path, header, rows) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    atomic_write_text(path, buf.getvalue())


def write_outputs(o: Outputs, staging: Path, runner,
                  figure_cache: FigureCache | None = None) -> dict:
    """Write every output file into ``staging``; return the results dictionary.

    With a ``figure_cache`` the figures are taken from it when their inputs are unchanged
    (:func:`~hypergap.pipeline.figure_cache.outputs_digest`), else rendered and stored; the
    step is recorded in ``runner.records`` as ``figures`` (cached or not).
    """
    t0 = time.perf_counter()
    figs = staging / "figures"
    tables = staging / "tables"
    for d in (figs, tables):
        d.mkdir(parents=True, exist_ok=True)
    # the model every later stage used: the given file, else the nu-refined surrogate (#16)
    # when the fidelity stage refined it, else the fitted one
    atomic_write_text(staging / "model.toml", o.cfg.model_text if o.cfg.model_path
                      else dumps_model_file(o.model_file))
    surface = None if o.vehicle is None else _write_mesh(o, staging / "mesh")
    _write_tables(o, tables)
    figures = _figures(o, figs, surface, runner, figure_cache)
    results = build_results(o, {r.name: round(r.seconds, 4) for r in runner.records})
    html = render(o, figures, RunTimings.from_runner(
        runner, peak_memory_mib(), report_s=time.perf_counter() - t0))
    atomic_write_text(staging / "report.html", html)
    atomic_write_text(staging / "results.json", to_json(results))
    return results


def _figures(o: Outputs, figs: Path, surface, runner, cache: FigureCache | None) -> dict:
    """The report's figures, rendered or from the cache; the step's time recorded."""
    t0 = time.perf_counter()
    key, hit = "", False
    with runner.multi_progress() as progress:  # shows nothing when the figures are cached
        def render() -> dict:
            return make_figures(o, figs, surface, progress=lambda i, n: progress(
                "figures rendered", i, n))

        if cache is None:
            figures = render()
        else:
            key = f"figures-{outputs_digest(o)}"
            figures, hit = cache.figures(key, figs, render)
    runner.record("figures", key, time.perf_counter() - t0, hit)
    return figures


def _write_mesh(o: Outputs, mesh_dir: Path) -> Surface:
    """The mesh with Cp at the ascent start (or the first Table 2 point)."""
    mesh_dir.mkdir(parents=True, exist_ok=True)
    tp = o.designs[0].trim if o.designs else o.trim_rows[0].point
    alpha = float(tp.alpha) if np.isfinite(tp.alpha) else 0.03
    delta_e = float(tp.delta_e) if np.isfinite(tp.delta_e) else 0.0
    mesh = o.vehicle.mesh(delta_e)
    loads = panel_loads(mesh, np.array([tp.mach]), np.array([alpha]),
                        reference=o.vehicle.reference, mask=o.vehicle.integration_mask,
                        return_cp=True)
    cp = np.asarray(loads.cp)[0]
    mesh.to_file(mesh_dir / "vehicle.stl")
    mesh.to_file(mesh_dir / "vehicle.vtu", cell_data={"cp": cp})
    return Surface(mesh, cp, (float(tp.mach), alpha, delta_e))


def _write_tables(o: Outputs, tables: Path) -> None:
    if o.surrogate is not None:
        write_table1(o.surrogate, tables / "table1_surrogate.csv")
    _csv(tables / "table2_trim.csv",
         ("mach", "altitude_m", "alpha_deg", "delta_e_deg", "phi", "status",
          "paper_alpha_deg", "paper_delta_e_deg", "paper_phi"),
         [(r.mach, r.altitude, r.point.alpha * RAD2DEG, r.point.delta_e * RAD2DEG,
           r.point.phi, r.point.status.name, *(r.paper or ("",) * 3)) for r in o.trim_rows])
    _csv(tables / "trim_envelope.csv",
         ("mach", "altitude_m", "velocity_mps", "dynamic_pressure_pa", "alpha_rad",
          "delta_e_rad", "phi", "theta_rad", "res_vdot", "res_alphadot", "res_qdot", "status",
          "message"), o.envelope.rows())
    if o.plan is not None:
        _csv(tables / "table3_ascent.csv",
             ("phase", "altitude_start_geopotential_m", "altitude_end_geopotential_m",
              "mach_start", "mach_end", "t_start_s", "t_end_s"),
             [(s.name, s.altitude_start_geopotential, s.altitude_end_geopotential,
               s.mach_start, s.mach_end, s.t_start, s.t_end) for s in o.plan.summary])
    if o.simulation is not None:
        a = o.simulation
        cols = np.column_stack([a.t, a.x, a.u, a.reference, a.velocity_error,
                                a.altitude_error])
        _csv(tables / "ascent_simulation.csv",
             ("t_s", "h_m", "V_mps", "alpha_rad", "theta_rad", "q_radps", "delta_e_rad", "phi",
              "V_ref_mps", "h_ref_m", "V_error_mps", "h_error_m"), cols.tolist())
    for m in o.maps:
        vv, hh = np.meshgrid(m.velocities, m.altitudes)
        slug = map_slug(m.name)
        _csv(tables / f"robustness_{slug}.csv",
             ("velocity_mps", "altitude_m", "ncsm", "nu_gap", "gap_margin", "stable"),
             np.column_stack([vv.ravel(), hh.ravel(), m.ncsm.ravel(), m.nu_gap.ravel(),
                              m.gap_margin.ravel(), m.stable.ravel().astype(int)]).tolist())
