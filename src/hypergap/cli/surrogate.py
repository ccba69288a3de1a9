"""``hypergap surrogate [CONFIG] --out DIR``: the pipeline's surrogate stage on its own.

Reads the run configuration (``[database]`` ranges and sample counts, ``[surrogate]`` target,
screening, solver and term selection, ``[run]`` vehicle and seed; the built-in default run
without CONFIG), builds the full model of the vehicle and runs the same surrogate stage as
``hypergap run`` (:mod:`hypergap.pipeline.surrogate_stage`: the same bounds, the same cache
key, the content hash of the vehicle text, cached in ``DIR/.cache``, and the same writers).
Writes into DIR:

- ``model.toml``: the model file (``docs/model-file.md``);
- ``table1.csv`` and ``table1.json``: held-out VAF, RMSE, MSR, R^2, bias per coefficient, for the
  selected structure and the paper's Eq. 20 structure (the paper's Table 1 analogue); the JSON
  also holds the screening effects and rankings;
- ``fit_CL.png`` ... ``fit_CT.png``: fit versus model figures (as in the run's report).

The flags override the configuration keys of the same meaning and are validated by the same
declarations (their ranges are the keys' ranges).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

from hypergap import __version__
from hypergap.config import SECTIONS, load_run_config
from hypergap.fileio import atomic_write_text, output_folder
from hypergap.options import add_flag, flag_value
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.run import vehicle_and_full_model
from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore
from hypergap.pipeline.surrogate_stage import (
    SurrogateStage,
    run_surrogate_stage,
    write_fit_figures,
    write_table1,
)
from hypergap.surrogate.modelfile import dumps_model_file

__all__ = ["handler", "register"]

#: Numeric flags -> the configuration key each overrides (one declaration: the key's Option).
_FLAGS = {"--samples": "database.samples", "--validation": "database.validation_samples",
          "--seed": "run.seed", "--target-vaf": "surrogate.target_vaf"}
#: Choice flags -> their configuration key.
_CHOICES = {"--method": "surrogate.method", "--selection": "surrogate.selection"}


def _option(dotted: str):
    section, key = dotted.split(".")
    return next(o for o in SECTIONS[section] if o.key == key)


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
    for flag, dotted in _CHOICES.items():
        opt = _option(dotted)
        p.add_argument(flag, default=None, choices=list(opt.choices),
                       help=f"{opt.doc}; overrides {dotted} (default {opt.default})")
    p.add_argument("--cache", default=None, metavar="DIR",
                   help="stage and database cache folder (default: OUT/.cache, as hypergap run)")
    p.add_argument("--no-cache", action="store_true",
                   help="neither read nor keep a cache (a temporary one is used and removed)")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    p.set_defaults(handler=handler)


def _overrides(args) -> dict[str, object]:
    """Each flag's value checked against its configuration key (None: not given)."""
    out = {dotted: flag_value(getattr(args, flag[2:].replace("-", "_")), _option(dotted),
                              flag=flag, dotted=dotted)
           for flag, dotted in _FLAGS.items()}
    out.update({dotted: getattr(args, flag[2:]) for flag, dotted in _CHOICES.items()})
    return out


def handler(args) -> int:
    """Run the subcommand; returns the exit status."""
    cfg = load_run_config(args.config, overrides=_overrides(args))
    out = Path(args.out)
    level = Verbosity.QUIET if args.quiet else Verbosity.NORMAL
    t0 = time.perf_counter()
    with output_folder(out), tempfile.TemporaryDirectory() as tmp:
        cache = Path(tmp) if args.no_cache else Path(args.cache) if args.cache else out / ".cache"
        runner = Runner(StageStore(cache / "stages"), verbosity=level)
        _, full = vehicle_and_full_model(runner, cfg)
        _, result = run_surrogate_stage(runner, cfg, full, cache)
        _write(result, cfg, out, plots=not args.no_plots)
    if not args.quiet:
        _print_summary(result, out, time.perf_counter() - t0)
    return 0


def _write(result: SurrogateStage, cfg, out: Path, *, plots: bool) -> None:
    staging = out / ".staging"
    if staging.exists():  # left by an interrupted command (the folder lock excludes a live one)
        shutil.rmtree(staging)
    staging.mkdir(parents=True)
    atomic_write_text(staging / "model.toml", dumps_model_file(result.model_file))
    write_table1(result, staging / "table1.csv", staging / "table1.json",
                 config_hash=cfg.hash)
    if plots:
        write_fit_figures(result, staging)
    finalize(staging, out, None, {
        "command": "surrogate", "hypergap_version": __version__,
        "python": sys.version.split()[0], "config_source": cfg.source or "built-in default",
        "config_hash": cfg.hash})


def _print_summary(result: SurrogateStage, out: Path, seconds: float) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="Surrogate fit on held-out points (Table 1 analogue)")
    for col in ("coefficient", "structure", "terms", "VAF [%]", "RMSE", "MSR", "R²", "bias"):
        table.add_column(col)
    for r in result.table:
        table.add_row(r.coefficient, r.structure, str(r.n_terms), f"{r.vaf:.3f}",
                      f"{r.rmse:.3g}", f"{r.msr:.3g}", f"{r.r2:.5f}", f"{r.bias:.2g}")
    console = Console(width=None if Console().is_terminal else 110)
    console.print(table)
    console.print(f"model file: {out / 'model.toml'}  ({result.n_failed_training} training and "
                  f"{result.n_failed_validation} held-out points failed; {seconds:.1f} s)")
