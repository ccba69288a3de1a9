"""``hypergap export jsbsim --model FILE --out DIR``: the model as a JSBSim aircraft.

Writes ``DIR/aircraft/hypergap/hypergap.xml``, ``DIR/aircraft/hypergap/trim.xml`` and
``DIR/trim.json`` (see :mod:`hypergap.export.jsbsim` and docs/jsbsim.md).
"""

from __future__ import annotations

import argparse
import math

from hypergap.export.jsbsim import export_jsbsim
from hypergap.surrogate.modelfile import read_model_file
from hypergap.validation import InputError

__all__ = ["register"]


def register(sub) -> None:
    """Add the ``export`` subcommand (target: ``jsbsim``)."""
    p = sub.add_parser(
        "export",
        help="export a model file to another tool (jsbsim: an aircraft folder for JSBSim)",
        description="Write a JSBSim aircraft folder (load it with --root DIR): "
        "DIR/aircraft/hypergap/hypergap.xml, DIR/aircraft/hypergap/trim.xml (level-flight trim) "
        "and DIR/trim.json.",
    )
    p.add_argument("target", choices=["jsbsim"], help="what to export to")
    p.add_argument("config", nargs="?", default=None,
                   help="run configuration (not yet supported: export the model.toml that "
                   "'hypergap run' writes with --model)")
    p.add_argument("--model", default=None, metavar="FILE",
                   help="model file (hypergap-model/1 TOML, e.g. OUT/model.toml of a run)")
    p.add_argument("--out", default="jsbsim-out", metavar="DIR", help="output folder")
    p.add_argument("--mach", type=float, default=6.0, help="trim Mach number (default 6)")
    p.add_argument("--altitude-km", type=float, default=25.0,
                   help="trim geometric altitude [km] (default 25)")
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    if args.config is not None:
        raise InputError("config", f"config = {args.config!r}: exporting from a run "
                         "configuration is not supported yet; run 'hypergap run CONFIG --out "
                         "RUN' and pass --model RUN/model.toml")
    if args.model is None:
        raise InputError("--model", "--model FILE is required (a hypergap-model/1 TOML file)")
    for name, value in (("--mach", args.mach), ("--altitude-km", args.altitude_km)):
        if not math.isfinite(value):
            raise InputError(name, f"{name} = {value} must be finite")
    model_file = read_model_file(args.model)
    ex = export_jsbsim(model_file, args.out, mach=args.mach, altitude=args.altitude_km * 1e3)
    t = ex.trim
    print(f"hypergap export jsbsim: trim at Mach {t.mach:g}, {t.altitude_m:g} m: alpha "
          f"{math.degrees(t.alpha_rad):.4g} deg, delta_e {math.degrees(t.delta_e_rad):.4g} deg, "
          f"phi {t.phi:.4g} -> {ex.root}/")
    print(f"fly it: jsbsim --root={ex.root} --aircraft=hypergap --initfile=trim --end=10 "
          f"--property=fcs/elevator-pos-rad={t.delta_e_rad!r} "
          f"--logdirectivefile={ex.output}")
    return 0
