"""Report figures: the figures + report stage of the default run, and each figure's format.

1. The figures and report stage of a cold default ``hypergap run`` (issue 14, "Speed"; goal
   <= 4 s wall on an idle 2-core machine): the run's stages come from a stage cache, the
   figures and the page are made from scratch (no figure cache, no report).  Measured: the
   figures step's and the report stage's wall time as the run records them, the CPU time of
   this process plus its forked figure workers during each, the CPU time of rendering the
   figures serially in one process (``workers=1``), and the 1-minute load average.  The stage
   cache is copied from ``HYPERGAP_BENCH_RUN`` (an output folder of a default run, e.g. the
   README's ``hypergap-out/run``) when set, else made by a cold run first (~2.5 min).
2. File sizes as PNG (150 dpi) and as SVG, and the cost of choosing the lighter, on synthetic
   inputs: the default vehicle mesh (three-view), a 41 x 41 robustness map shaped like the
   report's (NCSM and nu-gap maps, gap margin of two controllers), a 400-point held-out set
   with 4 x 17-point curves (fit figure) and two 60-point ascent paths (path margins): PNG and
   SVG sizes [KiB], the format :func:`hypergap.report.figures.figure_bytes` keeps (1 = SVG),
   and the process CPU time of rendering PNG only against both (auto) [s].
"""

from __future__ import annotations

import inspect
import os
import resource
import shutil
import tempfile
import time
from pathlib import Path
from unittest import mock

import numpy as np

import hypergap.pipeline.chain as chain
import hypergap.pipeline.outputs as outputs
from benchmarks._harness import Measurement, best_cpu_time
from hypergap.analysis.robustness import PointStatus, RobustnessMap, TheoremCheck
from hypergap.config import load_run_config
from hypergap.geometry.config import load_vehicle_config
from hypergap.geometry.vehicle import build_vehicle
from hypergap.pipeline.report_figures import make_figures
from hypergap.pipeline.run import run_pipeline
from hypergap.pipeline.runner import Verbosity
from hypergap.report.figures import ImageFormat, figure_bytes, image_format
from hypergap.report.robustness_plots import gap_margin_plot, ncsm_nu_plot, path_margin_plot
from hypergap.report.surrogate_plots import fit_plot
from hypergap.report.vehicle_views import three_view_plot


def _map(name: str, n: int = 41) -> RobustnessMap:
    v, h = np.linspace(1633.0, 2633.0, n), np.linspace(22e3, 28.1e3, n)
    vv, hh = np.meshgrid(v, h)
    d = np.hypot((vv - 1933.0) / 400.0, (hh - 23.49e3) / 3000.0)
    ncsm = 0.09 - 0.03 * d**2 / (1.0 + d**2)
    nu = np.clip(0.3 * np.abs((vv - 1933.0) / 800.0 - (hh - 23.49e3) / 6000.0), 1e-4, 1.0)
    status = np.full(vv.shape, PointStatus.OK.value)
    status[-1, :2] = PointStatus.NO_TRIM.value
    bad = status != PointStatus.OK.value
    ncsm[bad] = nu[bad] = np.nan
    return RobustnessMap(name, 1933.0, 23.49e3, v, h, ncsm, nu, 0.09, ~bad, status,
                         TheoremCheck(n * n - 2, n * n - 2, 0, 0, 0))


def _fit():
    rng = np.random.default_rng(0)
    y = rng.uniform(-0.0088, 0.0075, 400)
    a = np.linspace(-1.0, 7.0, 17)
    mc = np.array([0.004 + 5e-4 * a - 0.003 * k for k in range(4)])
    return fit_plot("Cm", y, y + rng.normal(0.0, 1.2e-4, y.size), alphas_deg=a,
                    delta_es_deg=[-10, 0, 10, 20], model_curves=mc, fit_curves=mc + 1e-4,
                    condition="Mach 7, 25.9 km, phi 0.5", metrics_text="VAF 99.9 %")


def _path_margins():
    t = np.linspace(0.0, 316.0, 60)
    return path_margin_plot([("ascent start", t, 0.09 - 1e-4 * t, 4e-4 * t),
                             ("terminal point", t, 0.077 + 2e-5 * t, 0.136 - 4e-4 * t)])


def _cpu() -> float:
    """CPU seconds of this process and of its finished children (the forked workers) [s]."""
    own, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _timed(func, seen: dict, key: str):
    """``func`` wrapped to record its (CPU [s], wall [s]) and first argument in ``seen``."""
    def wrapper(*args, **kwargs):
        c0, w0 = _cpu(), time.perf_counter()
        out = func(*args, **kwargs)
        seen[key] = (_cpu() - c0, time.perf_counter() - w0)
        seen[f"{key} args"] = args
        return out
    return wrapper


def _default_run() -> list[Measurement]:
    """Section 1 of the module docstring."""
    cfg = load_run_config()
    seen: dict = {}
    out = [Measurement("load average (1 min) before", os.getloadavg()[0], "")]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"
        source = os.environ.get("HYPERGAP_BENCH_RUN")
        if source:
            shutil.copytree(source, folder)
        else:
            run_pipeline(cfg, folder, verbosity=Verbosity.QUIET)
        shutil.rmtree(folder / ".cache" / "figures", ignore_errors=True)
        (folder / "report.html").unlink(missing_ok=True)  # so that the run is not up to date
        with mock.patch.object(outputs, "make_figures", _timed(make_figures, seen, "figures")), \
                mock.patch.object(chain, "write_outputs",
                                  _timed(outputs.write_outputs, seen, "report")):
            summary = run_pipeline(cfg, folder, verbosity=Verbosity.QUIET)
        timings = summary.results["timings"]
        out += [
            Measurement("default run: figures, wall (as recorded)", timings["figures"], "s",
                        "<= 4 s idle", timings["figures"] <= 4.0),
            Measurement("default run: figures, CPU incl. workers", seen["figures"][0], "s"),
            Measurement("default run: report stage, wall (as recorded)", timings["report"],
                        "s"),
            Measurement("default run: report stage, CPU incl. workers", seen["report"][0], "s"),
        ]
        o, _, surface = seen["figures args"][:3]
        serial = Path(tmp) / "serial"
        serial.mkdir()
        # code before the forked figure workers took no ``workers`` (it rendered serially)
        one = {"workers": 1} if "workers" in inspect.signature(make_figures).parameters else {}
        c0 = _cpu()
        make_figures(o, serial, surface, **one)
        out.append(Measurement("default run: figures rendered serially, CPU", _cpu() - c0, "s"))
        if one:
            out += _per_figure(o, surface)
    out.append(Measurement("load average (1 min) after", os.getloadavg()[0], ""))
    return out


def _per_figure(o, surface) -> list[Measurement]:
    """Each figure's CPU time (the ``cost`` of its FigureJob) and the wall time two idle
    workers would take for them: the pool hands the next figure, costliest first, to whichever
    worker is free (list scheduling), so the makespan follows from the measured times."""
    from hypergap.pipeline.report_figures import figure_jobs

    jobs = figure_jobs(o, surface)
    times = {}
    for job in jobs:
        c0 = time.process_time()
        job.image()
        times[job.name] = time.process_time() - c0
    out = [Measurement(f"  figure {name} (declared cost {job.cost:g}), CPU", times[name], "s")
           for job, name in ((j, j.name) for j in jobs)]
    free = [0.0, 0.0]
    for job in sorted(jobs, key=lambda j: -j.cost):
        k = free.index(min(free))
        free[k] += times[job.name]
    out.append(Measurement("  figures on 2 idle workers (makespan of the measured times)",
                           max(free), "s", "<= 4 s", max(free) <= 4.0))
    return out


def run() -> list[Measurement]:
    return _default_run() + _formats()


def _formats() -> list[Measurement]:
    """Section 2 of the module docstring."""
    mesh = build_vehicle(load_vehicle_config()).mesh(0.0)
    maps = [_map("ascent start"), _map("terminal point")]
    cases = {
        "three-view (16,966 panels)": lambda: three_view_plot(mesh, "v"),
        "NCSM / nu maps 41 x 41": lambda: ncsm_nu_plot(maps[0]),
        "gap margin 2 x 41 x 41": lambda: gap_margin_plot(maps),
        "fit figure (400 points)": _fit,
        "path margins (2 x 60 points)": _path_margins,
    }
    out = []
    for name, make in cases.items():
        png = len(figure_bytes(make(), ImageFormat.PNG))
        svg = len(figure_bytes(make(), ImageFormat.SVG))
        out.append(Measurement(f"{name}: PNG 150 dpi", png / 1024, "KiB"))
        out.append(Measurement(f"{name}: SVG", svg / 1024, "KiB"))
        kept = figure_bytes(make())
        out.append(Measurement(f"{name}: kept format (1 = SVG)",
                               float(image_format(kept) is ImageFormat.SVG), "-"))
        t_png = best_cpu_time(lambda make=make: figure_bytes(make(), ImageFormat.PNG), repeat=2)
        t_auto = best_cpu_time(lambda make=make: figure_bytes(make()), repeat=2)
        out.append(Measurement(f"{name}: CPU PNG only", t_png, "s"))
        out.append(Measurement(f"{name}: CPU lighter of both", t_auto, "s"))
    return out
