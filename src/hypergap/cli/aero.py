"""``hypergap aero MESH --out DIR``: the panel-method aerodynamic deck of any closed surface.

Writes ``DIR/deck.csv`` (columns :data:`hypergap.aero.deck.DECK_COLUMNS`), ``DIR/cp.vtu`` (the
surface in the body frame [m] with one Cp cell array per grid point, named
``cp_M<mach>_a<alpha_deg>``), ``DIR/deck.html`` and ``DIR/deck.json`` (reference and repairs).
See docs/aero-cli.md.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from hypergap.aero.deck import compute_deck
from hypergap.aero.importers import (
    Frame,
    LengthUnit,
    body_frame_factors,
    default_reference,
    read_surface,
)
from hypergap.aero.pressure import PanelMethod
from hypergap.fileio import atomic_write_bytes, atomic_write_text
from hypergap.report.aero_deck import deck_page_html
from hypergap.validation import InputError, as_enum, check_range

__all__ = ["register", "parse_list"]


def parse_list(name: str, text: str, count: int | None = None) -> list[float]:
    """Comma-separated finite numbers, e.g. ``"4,6,8"``; an InputError names ``name``."""
    parts = [t.strip() for t in str(text).split(",")]
    try:
        values = [float(t) for t in parts if t]
    except ValueError:
        raise InputError(name, f"{name} = {text!r} must be comma-separated numbers") from None
    if not values or (count is not None and len(values) != count):
        want = f"{count} numbers" if count else "at least one number"
        raise InputError(name, f"{name} = {text!r} must be {want}, comma-separated")
    bad = [v for v in values if not np.isfinite(v)]
    if bad:
        raise InputError(name, f"{name} = {text!r}: {bad[0]} is not finite")
    return values


def _positive(name: str, value: float) -> float:
    if not (np.isfinite(value) and value > 0.0):
        raise InputError(name, f"{name} = {value} must be a finite number > 0")
    return float(value)


def register(sub) -> None:
    """Add the ``aero`` subcommand."""
    p = sub.add_parser(
        "aero",
        help="panel-method aerodynamic deck of a closed surface mesh (STL, OBJ, VTK, VTU, .tri)",
        description="Read a closed triangulated surface, bring it into the body frame (x aft, "
        "y starboard, z up) in metres, and write DIR/deck.csv, DIR/cp.vtu, DIR/deck.html and "
        "DIR/deck.json.  Bad meshes are refused with where the defect is, unless --repair.",
    )
    p.add_argument("mesh", help="surface file: .stl, .obj, .vtk, .vtu (meshio) or .tri (Cart3D)")
    p.add_argument("--out", default="aero-out", metavar="DIR", help="output folder")
    p.add_argument("--frame", default=Frame.HYPERGAP.value, choices=[f.value for f in Frame],
                   help="axes of the file (hypergap = OpenVSP: x aft, y starboard, z up)")
    p.add_argument("--units", default=LengthUnit.M.value, choices=[u.value for u in LengthUnit],
                   help="length unit of the file (also of --area, --length, --moment-point)")
    p.add_argument("--area", type=float, default=None,
                   help="reference area [units^2] (default: planform area of the mesh)")
    p.add_argument("--length", type=float, default=None,
                   help="reference length [units] (default: nose-to-tail length of the mesh)")
    p.add_argument("--moment-point", default=None, metavar="X,Y,Z",
                   help="moment reference point in the file's frame [units] (default: the "
                   "centroid of the enclosed volume)")
    p.add_argument("--mach", default="4,6,8", help="Mach numbers, comma-separated (> 1)")
    p.add_argument("--alpha-deg", default="-2,0,2,4,6,8",
                   help="angles of attack [deg], comma-separated, in (-90, 90)")
    p.add_argument("--gamma", type=float, default=1.4, help="ratio of specific heats")
    p.add_argument("--method", default=PanelMethod.TANGENT_WEDGE_PM.value,
                   choices=[m.value for m in PanelMethod], help="surface-pressure method")
    p.add_argument("--repair", action="store_true",
                   help="merge duplicate vertices, drop degenerate faces and re-wind faces "
                   "outward (each repair is reported); without it a defect is an error")
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    frame = as_enum("--frame", args.frame, Frame)
    units = as_enum("--units", args.units, LengthUnit)
    method = as_enum("--method", args.method, PanelMethod)
    mach = parse_list("--mach", args.mach)
    alpha = np.radians(parse_list("--alpha-deg", args.alpha_deg))
    check_range("--gamma", args.gamma, 1.0, 3.0, lo_open=True)
    factors = body_frame_factors(frame, units)
    scale = float(abs(factors[0]))
    area = None if args.area is None else _positive("--area", args.area) * scale**2
    length = None if args.length is None else _positive("--length", args.length) * scale
    point = None
    if args.moment_point is not None:
        point = np.asarray(parse_list("--moment-point", args.moment_point, 3)) \
            * factors
    imported = read_surface(args.mesh, frame=frame, units=units, repair=args.repair)
    mesh = imported.mesh
    ref = default_reference(mesh, area=area, length=length, moment_point=point)
    deck = compute_deck(mesh, ref, mach, alpha, gamma=args.gamma, method=method)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "deck.csv", deck.csv_text())
    cells = {
        f"cp_M{m:g}_a{np.degrees(a):g}": deck.cp[i, j]
        for i, m in enumerate(deck.mach) for j, a in enumerate(deck.alpha)
    }
    with tempfile.TemporaryDirectory(dir=out) as tmp:  # meshio writes by name: then move
        tmp_vtu = Path(tmp) / "cp.vtu"
        mesh.to_file(tmp_vtu, cell_data=cells)
        atomic_write_bytes(out / "cp.vtu", tmp_vtu.read_bytes())
    defaults = [name for name, v in (("area", args.area), ("length", args.length),
                                     ("moment_point", args.moment_point)) if v is None]
    notes = tuple(f"Repair: {r}." for r in imported.repairs)
    if defaults:
        notes += (f"Defaults used for {', '.join(defaults)} (planform area, nose-to-tail "
                  "length, volume centroid).",)
    atomic_write_text(out / "deck.html", deck_page_html(deck, mesh, source=Path(args.mesh).name,
                                                         notes=notes))
    info = {
        "mesh": str(args.mesh), "frame": frame.value, "units": units.value,
        "n_faces": mesh.n_faces, "volume_m3": mesh.volume, "wetted_area_m2": mesh.surface_area,
        "reference": {"area_m2": ref.area, "length_m": ref.length,
                      "moment_point_m": list(ref.moment_point), "defaults": defaults},
        "method": deck.method.value, "gamma": args.gamma, "repairs": list(imported.repairs),
        "all_valid": bool(np.all(deck.valid)),
    }
    atomic_write_text(out / "deck.json", json.dumps(info, indent=2) + "\n")
    print(f"hypergap aero: {mesh.n_faces} faces, {deck.CL.size} conditions -> {out}/"
          + (f" (repaired: {'; '.join(imported.repairs)})" if imported.repairs else ""))
    return 0 if info["all_valid"] else 1
