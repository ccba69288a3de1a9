"""``hypergap export jsbsim [CONFIG | --model FILE] --out DIR``: a model as a JSBSim aircraft.

With a run configuration (or none: the built-in default run), the model is the one the
pipeline's surrogate stage fits to the configured vehicle
(:func:`hypergap.cli.common.surrogate_of`: the stages and cache keys of ``hypergap run``, so
``--cache RUN/.cache`` reuses a run's); with
``--model FILE`` (or the configuration's ``[run] model`` key) it is that model file.  The trim
condition is the configuration's ``[export]`` table, overridden by ``--mach`` and
``--altitude-km`` (one declaration each: the keys' options).

Writes ``DIR/aircraft/hypergap/hypergap.xml``, ``DIR/aircraft/hypergap/trim.xml``,
``DIR/trim.json`` and ``DIR/output.xml`` (see :mod:`hypergap.export.jsbsim` and
docs/jsbsim.md).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from hypergap.cli import common
from hypergap.config import load_run_config
from hypergap.options import add_flag, flag_value
from hypergap.pipeline.runner import Verbosity

__all__ = ["register"]

#: Flags -> the ``[export]`` key each overrides.
_FLAGS = {"--mach": "export.mach", "--altitude-km": "export.altitude_km"}


def register(sub) -> None:
    """Add the ``export`` subcommand (target: ``jsbsim``)."""
    p = sub.add_parser(
        "export",
        help="export a run configuration's surrogate or a model file to JSBSim (an aircraft "
             "folder)",
        description="Write a JSBSim aircraft folder (load it with --root DIR): "
        "DIR/aircraft/hypergap/hypergap.xml, DIR/aircraft/hypergap/trim.xml (level-flight "
        "trim at the [export] condition of CONFIG or --mach, --altitude-km), DIR/trim.json and "
        "DIR/output.xml.  The model is --model FILE, or else the surrogate that the pipeline's "
        "surrogate stage fits to CONFIG's vehicle (the cache of 'hypergap run': pass --cache "
        "RUN/.cache to reuse a run's).  See docs/jsbsim.md.",
    )
    p.add_argument("target", choices=["jsbsim"], help="what to export to")
    p.add_argument("config", nargs="?", default=None,
                   help="run configuration TOML (default: the built-in default run)")
    p.add_argument("--model", default=None, metavar="FILE",
                   help="model file (docs/model-file.md, e.g. OUT/model.toml of a run) instead "
                        "of the configuration's surrogate; overrides run.model")
    common.add_out(p, "export")
    for flag, dotted in _FLAGS.items():
        add_flag(p, flag, common.config_option(dotted), dotted=dotted)
    common.add_cache_flags(p)
    common.add_verbosity(p)
    p.set_defaults(handler=_handle)


def _overrides(args: argparse.Namespace) -> dict[str, object]:
    """The flags as configuration overrides (edge units), each checked by its key's option."""
    out: dict[str, object] = {"run.model": args.model}
    for flag, dotted in _FLAGS.items():
        text = getattr(args, flag[2:].replace("-", "_"))
        opt = common.config_option(dotted)
        value = flag_value(text, opt, flag=flag, dotted=dotted)
        out[dotted] = None if value is None else value / opt.scale
    return out


def _handle(args: argparse.Namespace) -> int:
    from hypergap.export.jsbsim import export_jsbsim  # loaded only when the command runs
    from hypergap.surrogate.modelfile import loads_model_file

    cfg = load_run_config(args.config, overrides=_overrides(args))
    out = Path(args.out)
    if cfg.model_path is not None:
        model_file = loads_model_file(cfg.model_text, source=str(cfg.model_path))
    else:
        with common.stage_runner(args, out) as (runner, cache):
            model_file = common.surrogate_of(runner, cfg, cache).model_file
    ex = export_jsbsim(model_file, out, mach=cfg.export.mach, altitude=cfg.export.altitude)
    if common.verbosity(args) == Verbosity.QUIET:
        return 0
    t = ex.trim
    print(f"hypergap export jsbsim: trim at Mach {t.mach:g}, {t.altitude_m:g} m: alpha "
          f"{math.degrees(t.alpha_rad):.4g} deg, delta_e {math.degrees(t.delta_e_rad):.4g} deg, "
          f"phi {t.phi:.4g} -> {ex.root}/")
    # JSBSim reads the directive file relative to --root (and writes hypergap.csv there)
    print(f"fly it: jsbsim --root={ex.root} --aircraft=hypergap --initfile=trim --end=2 "
          f"--property=fcs/elevator-pos-rad={t.delta_e_rad!r} "
          f"--logdirectivefile={ex.output.relative_to(ex.root)}")
    return 0
