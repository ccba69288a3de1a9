"""Report figures: file size as PNG (150 dpi) and as SVG, and the cost of choosing the lighter.

Inputs: the default vehicle mesh (three-view), a synthetic 41 x 41 robustness map shaped like
the report's (NCSM and nu-gap maps, gap margin of two controllers), a 400-point held-out set
with 4 x 17-point curves (fit figure) and two 60-point ascent paths (path margins).  For each
figure: PNG and SVG sizes [KiB], the format :func:`hypergap.report.figures.figure_bytes` keeps
(1 = SVG), and the process CPU time of rendering PNG only against both (auto) [s].
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time
from hypergap.analysis.robustness import PointStatus, RobustnessMap, TheoremCheck
from hypergap.geometry.config import load_vehicle_config
from hypergap.geometry.vehicle import build_vehicle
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


def run() -> list[Measurement]:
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
