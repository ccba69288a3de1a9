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
declarations (their ranges are the keys' ranges).  ``--help`` shows :data:`DESCRIPTION`.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from hypergap import __version__
from hypergap.cli import common
from hypergap.config import load_run_config
from hypergap.fileio import atomic_write_text
from hypergap.options import add_flag, flag_value
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.runner import Verbosity

if TYPE_CHECKING:
    from hypergap.pipeline.surrogate_stage import SurrogateStage

__all__ = ["DESCRIPTION", "handler", "register", "summary_table"]

#: Numeric flags -> the configuration key each overrides (one declaration: the key's Option).
_FLAGS = {"--samples": "database.samples", "--validation": "database.validation_samples",
          "--seed": "run.seed", "--target-vaf": "surrogate.target_vaf"}
#: Choice flags -> their configuration key.
_CHOICES = {"--method": "surrogate.method", "--selection": "surrogate.selection"}

#: ``--help`` text (plain: no reStructuredText markup).
DESCRIPTION = """\
CONFIG is a run configuration (TOML; default: the built-in default run):
its [database] ranges and sample counts, [surrogate] target, screening,
solver and term selection, and [run] vehicle and seed.  The vehicle's full
model goes through the same surrogate stage as 'hypergap run' (same bounds,
same cache key; cached in DIR/.cache or --cache).  Writes into DIR:

  model.toml         the model file (docs/model-file.md)
  table1.csv/.json   held-out VAF, RMSE, MSR, R^2 and bias per coefficient,
                     selected structure and the paper's Eq. 20 structure
                     (Table 1 analogue); the JSON adds the screening effects
  fit_CL.png ...     fit versus full model, one per coefficient (as in the
                     run's report)

The flags override the configuration keys of the same meaning, within the
keys' ranges."""


def register(subparsers) -> None:
    """Add the ``surrogate`` subcommand."""
    p = subparsers.add_parser(
        "surrogate",
        help="build the polynomial surrogate of a run configuration's vehicle (model file, "
             "Table 1 analogue, figures)",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("config", nargs="?", default=None,
                   help="run configuration TOML (default: the built-in default run); its "
                        "[run] vehicle names the vehicle")
    common.add_out(p, "surrogate")
    for flag, dotted in _FLAGS.items():
        add_flag(p, flag, common.config_option(dotted), dotted=dotted)
    for flag, dotted in _CHOICES.items():
        add_flag(p, flag, common.config_option(dotted), dotted=dotted)
    common.add_cache_flags(p)
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    common.add_verbosity(p)
    p.set_defaults(handler=handler)


def _overrides(args) -> dict[str, object]:
    """Each flag's value checked against its configuration key (None: not given)."""
    out = {dotted: flag_value(getattr(args, flag[2:].replace("-", "_")),
                              common.config_option(dotted), flag=flag, dotted=dotted)
           for flag, dotted in _FLAGS.items()}
    out.update({dotted: getattr(args, flag[2:]) for flag, dotted in _CHOICES.items()})
    return out


def handler(args) -> int:
    """Run the subcommand; returns the exit status."""
    cfg = load_run_config(args.config, overrides=_overrides(args))
    out = Path(args.out)
    t0 = time.perf_counter()
    with common.stage_runner(args, out) as (runner, cache):
        result = common.surrogate_of(runner, cfg, cache)
        _write(result, cfg, out, plots=not args.no_plots)
    if common.verbosity(args) > Verbosity.QUIET:
        _print_summary(result, out, time.perf_counter() - t0)
    return 0


def _write(result: SurrogateStage, cfg, out: Path, *, plots: bool) -> None:
    from hypergap.pipeline.surrogate_stage import write_fit_figures, write_table1
    from hypergap.surrogate.modelfile import dumps_model_file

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


def summary_table(result: SurrogateStage):
    """The Table 1 analogue as a rich table that fits 80 columns (no vertical rules)."""
    from rich import box
    from rich.table import Table

    table = Table(title="Surrogate fit on held-out points (Table 1 analogue)",
                  box=box.SIMPLE_HEAD, pad_edge=False, collapse_padding=True)
    for col in ("coef.", "structure", "terms", "VAF [%]", "RMSE", "MSR", "R²", "bias"):
        table.add_column(col, justify="left" if col in ("coef.", "structure") else "right",
                         no_wrap=True)
    for r in result.table:
        table.add_row(r.coefficient, r.structure, str(r.n_terms), f"{r.vaf:.3f}",
                      f"{r.rmse:.3g}", f"{r.msr:.3g}", f"{r.r2:.5f}", f"{r.bias:.2g}")
    return table


def _print_summary(result: SurrogateStage, out: Path, seconds: float, console=None) -> None:
    from rich.console import Console

    console = console or Console()  # a terminal's width, else COLUMNS or 80
    console.print(summary_table(result))
    console.print(f"model file: {out / 'model.toml'} ({result.n_failed_training} training, "
                  f"{result.n_failed_validation} held-out points failed; {seconds:.1f} s)")
