"""``hypergap surrogate [CONFIG] --out DIR``: polynomial surrogate of the full model.

Reads the run configuration (``[database]`` ranges and sample counts, ``[surrogate]`` target and
screening settings, ``[run]`` vehicle and seed; the built-in default run without CONFIG), builds
the full model of the vehicle, evaluates it on two optimized Latin hypercubes (training and
held-out) and an IFFD screening design with a progress bar, caches the databases by a hash of the
vehicle file and the settings, screens, fits CL, CD, Cm and CT, and writes into DIR:

- ``model.toml``: the model file (``docs/model-file.md``);
- ``table1.csv`` and ``table1.json``: held-out VAF, RMSE, MSR, R^2, bias per coefficient, for the
  selected structure and the paper's Eq. 20 structure (the paper's Table 1 analogue); the JSON
  also holds the screening effects and rankings;
- ``fit_CL.png`` ... ``fit_CT.png``: fit versus model figures.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap.config import SECTIONS, load_run_config
from hypergap.fileio import atomic_write_bytes
from hypergap.model.constants import COEFFICIENT_NAMES, VARIABLES, VehicleConstants
from hypergap.options import add_flag, flag_value
from hypergap.surrogate.build import (
    SurrogateResult,
    SurrogateSettings,
    build_surrogate,
    write_table_csv,
    write_table_json,
)
from hypergap.surrogate.database import evaluate_function
from hypergap.surrogate.fitting import FitMethod, Selection
from hypergap.surrogate.modelfile import write_model_file
from hypergap.units import DEG

__all__ = ["SurrogateOutputs", "handler", "register", "run_surrogate_stage"]



@dataclass(frozen=True)
class SurrogateOutputs:
    """Files written by :func:`run_surrogate_stage` and the result they came from."""

    model_file: Path
    table_csv: Path
    table_json: Path
    figures: tuple[Path, ...]
    result: SurrogateResult


def register(subparsers) -> None:
    """Add the ``surrogate`` subcommand."""
    p = subparsers.add_parser(
        "surrogate",
        help="build the polynomial surrogate (model file, Table 1 analogue, figures)",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("config", nargs="?", default=None,
                   help="run configuration TOML (default: the built-in default run)")
    p.add_argument("--out", required=True, help="output folder")
    for flag, dotted in _FLAGS.items():
        add_flag(p, flag, _option(dotted), dotted=dotted)
    p.add_argument("--method", choices=[m.value for m in FitMethod], default="lstsq",
                   help="least-squares solver (trust-region: scipy 'trf', as the paper)")
    p.add_argument("--selection", choices=[s.value for s in Selection], default="ranked",
                   help="term selection (ranked: IFFD order, the paper's way)")
    p.add_argument("--cache", default=None, help="database cache folder (default: OUT/cache)")
    p.add_argument("--no-cache", action="store_true", help="do not read or write the cache")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    p.set_defaults(handler=handler)


#: Flags that override a configuration key: one declaration (config.SECTIONS) serves both.
_FLAGS = {"--samples": "database.samples", "--validation": "database.validation_samples",
          "--seed": "run.seed", "--target-vaf": "surrogate.target_vaf"}


def _option(dotted: str):
    section, key = dotted.split(".")
    return next(o for o in SECTIONS[section] if o.key == key)


def _flag_values(args) -> dict[str, object]:
    """Each flag's SI value checked against its configuration key (None: not given)."""
    return {dotted: flag_value(getattr(args, flag[2:].replace("-", "_")), _option(dotted),
                               flag=flag, dotted=dotted)
            for flag, dotted in _FLAGS.items()}


def _settings(config, args) -> SurrogateSettings:
    db, sg = config.database, config.surrogate
    given = _flag_values(args)

    def pick(dotted: str, configured):
        return given[dotted] if given[dotted] is not None else configured

    return SurrogateSettings(
        n_samples=int(pick("database.samples", db.samples)),
        n_validation=int(pick("database.validation_samples", db.validation_samples)),
        seed=int(pick("run.seed", config.run.seed)),
        target_vaf=float(pick("surrogate.target_vaf", sg.target_vaf)),
        screening_iterations=int(sg.screening_iterations),
        max_terms=int(sg.max_terms),
        method=FitMethod(args.method),
        selection=Selection(args.selection),
    )


def _bounds(config) -> dict:
    db = config.database
    return {v: tuple(float(x) for x in getattr(db, v)) for v in VARIABLES}


def surrogate_cache_key(config) -> dict:
    """Database cache key: the full model and the content hash of the vehicle text.

    Keyed as ``hypergap run`` keys its databases
    (:func:`hypergap.pipeline.run.vehicle_text_hash`), so an edited vehicle, the packaged
    default included, is recomputed.
    """
    from hypergap.pipeline.run import vehicle_text_hash

    return {"model": "FullModel", "vehicle": vehicle_text_hash(config)}


def handler(args) -> int:
    """Run the subcommand; returns the exit status."""
    from hypergap.model.full import FullModel

    out = Path(args.out)  # checked and locked by hypergap.cli.main before this handler
    config = load_run_config(args.config)
    settings = _settings(config, args)
    bounds = _bounds(config)
    model = FullModel.from_config(config.vehicle_path)
    cache_key = surrogate_cache_key(config)
    cache_dir = None if args.no_cache else Path(args.cache) if args.cache else out / "cache"

    def func(X):
        return model.evaluate(*np.asarray(X).T)

    t0 = time.perf_counter()
    if args.quiet:
        outputs = run_surrogate_stage(func, model.vehicle_constants, bounds, settings, out,
                                      cache_dir=cache_dir, cache_key=cache_key,
                                      config_hash=config.hash, plots=not args.no_plots)
    else:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

        with Progress("[progress.description]{task.description}", BarColumn(),
                      MofNCompleteColumn(), TimeElapsedColumn()) as bar:
            tasks: dict[str, int] = {}

            def progress(stage: str, done: int, total: int) -> None:
                if stage not in tasks:
                    tasks[stage] = bar.add_task(stage, total=total)
                bar.update(tasks[stage], completed=done, total=total)

            outputs = run_surrogate_stage(func, model.vehicle_constants, bounds, settings, out,
                                          cache_dir=cache_dir, cache_key=cache_key,
                                          config_hash=config.hash, progress=progress,
                                          plots=not args.no_plots)
        _print_summary(outputs, time.perf_counter() - t0)
    return 0


def _print_summary(outputs: SurrogateOutputs, seconds: float) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="Surrogate fit on held-out points (Table 1 analogue)")
    for col in ("coefficient", "structure", "terms", "VAF [%]", "RMSE", "MSR", "R²", "bias"):
        table.add_column(col)
    for r in outputs.result.table:
        table.add_row(r.coefficient, r.structure, str(r.n_terms), f"{r.vaf:.3f}",
                      f"{r.rmse:.3g}", f"{r.msr:.3g}", f"{r.r2:.5f}", f"{r.bias:.2g}")
    console = Console(width=None if Console().is_terminal else 110)
    console.print(table)
    res = outputs.result
    console.print(f"model file: {outputs.model_file}  ({res.training.n_failed} training and "
                  f"{res.validation.n_failed} held-out points failed; {seconds:.1f} s)")


def run_surrogate_stage(
    func: Callable,
    vehicle: VehicleConstants,
    bounds: Mapping[str, tuple[float, float]],
    settings: SurrogateSettings,
    out_dir: str | Path,
    *,
    cache_dir: str | Path | None = None,
    cache_key: object = "",
    config_hash: str = "",
    progress: Callable[[str, int, int], None] | None = None,
    plots: bool = True,
    name: str = "hypergap surrogate of the full model",
) -> SurrogateOutputs:
    """Build the surrogate of ``func`` and write the model file, tables and figures.

    Parameters
    ----------
    func : callable
        (n, 5) points -> coefficients (AeroCoefficients-like), e.g. the full model.
    vehicle : VehicleConstants
        Written to the model file's ``[vehicle]``.
    bounds : mapping
        Range of each variable [SI, rad].
    settings : SurrogateSettings
    out_dir : path
        Output folder (created).
    cache_dir, cache_key
        Database cache (see :func:`hypergap.surrogate.build.build_surrogate`).
    config_hash : str
        Recorded in the provenance.
    progress : callable, optional
        ``progress(stage, done, total)``.
    plots : bool
        Whether to write the figures.
    name : str
        Model name.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    result = build_surrogate(func, bounds, settings, progress=progress, cache_dir=cache_dir,
                             cache_key=cache_key)
    mf = result.model_file(vehicle, name=name, config_hash=config_hash)
    model_path = write_model_file(mf, out / "model.toml")
    csv_path = write_table_csv(result.table, out / "table1.csv")
    screening = {
        k: {"ranking": [VARIABLES[i] for i in s.ranking],
            "main_effects": dict(zip(VARIABLES, s.main_effects.tolist())),
            "quadratic_effects": dict(zip(VARIABLES, s.quadratic_effects.tolist())),
            "importance": dict(zip(VARIABLES, s.importance.tolist()))}
        for k, s in result.screening.items()}
    extra = {"config_hash": config_hash, "cache_key": result.cache_key,
             "n_samples": settings.n_samples, "n_validation": settings.n_validation,
             "n_failed_training": result.training.n_failed,
             "n_failed_validation": result.validation.n_failed,
             "n_failed_screening": result.n_screening_failed,
             "selected_terms": {k: list(f.terms) for k, f in result.fits.items()},
             "screening": screening}
    json_path = write_table_json(result.table, out / "table1.json", extra=extra)
    figures: list[Path] = []
    if plots:
        figures = _write_figures(func, mf, result, out, progress)
    return SurrogateOutputs(model_file=model_path, table_csv=csv_path, table_json=json_path,
                            figures=tuple(figures), result=result)


def _write_figures(func, mf, result: SurrogateResult, out: Path, progress) -> list[Path]:
    from hypergap.report.surrogate_plots import fit_figure_png

    b = result.bounds
    mach = float(np.clip(8.0, *b["mach"]))
    alt = float(np.clip(25900.0, *b["altitude"]))
    phi = float(np.clip(0.6, *b["phi"]))
    alphas = np.linspace(*b["alpha"], 25)
    deltas = np.unique(np.clip([b["delta_e"][0], 0.0, b["delta_e"][1]], *b["delta_e"]))
    A, D = np.meshgrid(alphas, deltas)
    grid = np.column_stack([A.ravel(), D.ravel(), np.full(A.size, mach), np.full(A.size, phi),
                            np.full(A.size, alt)])
    truth, ok = evaluate_function(func, grid)
    fit = mf.evaluate(*grid.T).as_array().T
    val = result.validation
    paths = []
    for j, k in enumerate(COEFFICIENT_NAMES):
        m = result.fits[k].metrics
        yv = val.coefficient(k)[val.valid]
        yh = mf.coefficients[k].evaluate(*val.points[val.valid].T)
        png = fit_figure_png(
            k, yv, yh, alphas_deg=alphas / DEG, delta_es_deg=deltas / DEG,
            model_curves=np.where(ok, truth[:, j], np.nan).reshape(A.shape),
            fit_curves=fit[:, j].reshape(A.shape),
            condition=f"Mach {mach:g}, {alt / 1000:g} km, φ = {phi:g}",
            metrics_text=(f"VAF {m.vaf:.2f} %\nRMSE {m.rmse:.3g}\nMSR {m.msr:.3g}\n"
                          f"{result.fits[k].polynomial.n_terms} terms"))
        paths.append(atomic_write_bytes(out / f"fit_{k}.png", png))
        if progress:
            progress("figures", j + 1, len(COEFFICIENT_NAMES))
    return paths
