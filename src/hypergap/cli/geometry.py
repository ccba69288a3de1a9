"""``hypergap geometry [VEHICLE] --out DIR``: build a vehicle and write its mesh and pictures.

The vehicle is built by the pipeline's geometry stage
(:func:`hypergap.pipeline.chain.geometry_stage`, the one ``hypergap run`` runs).  Writes
``vehicle.stl``, ``vehicle.vtu`` (face tags as cell data ``tag`` with the tag names as
field data; opens in ParaView), ``three_view.png``, ``isometric.png``, ``summary.json`` and
``manifest.json``.  The files are written into ``DIR/.staging`` and moved into ``DIR`` one by
one with :func:`os.replace` once all of them exist (:func:`hypergap.pipeline.manifest.finalize`),
so an interrupted or failed command never leaves a half-written set.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from hypergap import __version__
from hypergap.cli.common import add_out, add_verbosity, verbosity
from hypergap.fileio import atomic_write_text
from hypergap.geometry import load_vehicle_config
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore, to_json
from hypergap.validation import InputError, check_range

__all__ = ["check_summary_finite", "handler", "register"]


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``geometry`` subcommand to ``subparsers``."""
    p = subparsers.add_parser(
        "geometry",
        help="build the parametric vehicle and write mesh files, pictures and a summary",
        description="Build the vehicle described by VEHICLE (default: the packaged default "
        "vehicle) with the pipeline's geometry stage and write vehicle.stl, vehicle.vtu (with "
        "face tags), three_view.png, isometric.png, summary.json and manifest.json into DIR.",
    )
    p.add_argument("config", nargs="?", default=None, metavar="VEHICLE",
                   help="vehicle TOML file (docs/geometry.md; default: the packaged default "
                        "vehicle)")
    add_out(p, "geometry")
    p.add_argument("--delta-e", type=float, default=0.0, metavar="DEG",
                   help="elevon deflection of the written mesh [deg], positive TE down")
    add_verbosity(p)
    p.set_defaults(handler=handler)
    return p


def check_summary_finite(summary: Mapping, source: str = "vehicle", prefix: str = "") -> None:
    """Refuse a vehicle whose summary has a non-finite number (a degenerate shape).

    Raises
    ------
    InputError
        Naming the first non-finite summary key (e.g. ``quadrature.wetted_area``).
    """
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            check_summary_finite(value, source, f"{name}.")
        elif isinstance(value, int | float | np.number | list | tuple | np.ndarray):
            arr = np.asarray(value)
            if arr.dtype.kind in "fc" and not np.all(np.isfinite(arr)):
                raise InputError(name, f"{source}: the shape is degenerate: its {name} is "
                                       f"{value!r}; check the geometry parameters")


def handler(args: argparse.Namespace) -> int:
    """Run the subcommand; returns the exit status."""
    # the stages' and the figures' code (matplotlib) load only when the command runs
    from hypergap.geometry.quadrature import vehicle_quadrature
    from hypergap.pipeline.chain import geometry_stage
    from hypergap.report.vehicle_views import plot_isometric, plot_three_view

    delta = check_range("--delta-e", args.delta_e, -30.0, 30.0, unit="deg")
    config = load_vehicle_config(args.config)
    level = verbosity(args)
    out = Path(args.out)
    # the geometry stage is timed, not stored: the store (created on first write) stays empty
    vehicle = geometry_stage(Runner(StageStore(out / ".cache" / "stages"), verbosity=level),
                             config)
    summary = vehicle.summary().to_dict()
    q = vehicle_quadrature(vehicle)
    summary["quadrature"] = {
        "volume": q.volume,
        "wetted_area": q.wetted_area,
        "planform_area": q.planform_area,
    }
    check_summary_finite(summary, str(args.config or "default vehicle"))
    summary["delta_e_deg"] = delta
    mesh = vehicle.mesh(math.radians(delta))
    staging = out / ".staging"
    if staging.exists():  # left by an interrupted command (the folder lock excludes a live one)
        shutil.rmtree(staging)
    staging.mkdir(parents=True)
    mesh.to_file(staging / "vehicle.stl")
    mesh.to_file(staging / "vehicle.vtu")
    title = f"{config.name} (delta_e = {delta:g} deg)"
    plot_three_view(mesh, staging / "three_view.png", title)
    plot_isometric(mesh, staging / "isometric.png", title)
    atomic_write_text(staging / "summary.json", to_json(summary) + "\n")
    finalize(staging, out, None, {
        "command": "geometry", "hypergap_version": __version__,
        "python": sys.version.split()[0], "config_source": str(args.config or "default vehicle"),
        "delta_e_deg": delta})
    if level == Verbosity.QUIET:
        return 0
    print(f"hypergap geometry: {mesh.n_faces} faces, volume {vehicle.volume:.4g} m^3, "
          f"planform {vehicle.planform_area:.4g} m^2, capture {vehicle.flowpath.capture_area:.4g}"
          f" m^2 -> {out}/")
    return 0
