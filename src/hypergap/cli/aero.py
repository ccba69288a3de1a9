"""``hypergap aero MESH --out DIR``: the panel-method aerodynamic deck of any closed surface.

Inviscid unless ``--altitude-km`` gives the freestream state (US Standard Atmosphere 1976): then
skin friction is added (:mod:`hypergap.aero.viscous`) with the options of the vehicle file's
``[viscous]`` table (:data:`hypergap.geometry.config.SECTIONS`, the one declaration shared with
the configuration: ``--transition-reynolds``, ``--wall-mode``, ``--wall-temperature``,
``--emissivity``), and the deck gains a ``CD_friction`` column.

Writes ``DIR/deck.csv`` (columns :data:`hypergap.aero.deck.DECK_COLUMNS`, plus ``CD_friction``
with friction), ``DIR/cp.vtu`` (the surface in the body frame [m] with one Cp cell array per
grid point, named ``cp_M<mach>_a<alpha_deg>``), ``DIR/deck.html`` and ``DIR/deck.json``
(reference, repairs and the friction state).
See docs/aero-cli.md.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from hypergap.aero.importers import (
    Frame,
    LengthUnit,
    body_frame_factors,
    default_reference,
    read_surface,
)
from hypergap.aero.pressure import PanelMethod
from hypergap.aero.viscous import Freestream, ViscousSettings
from hypergap.atmosphere import MAX_ALTITUDE
from hypergap.cli.common import add_out
from hypergap.fileio import atomic_write_bytes, atomic_write_text
from hypergap.geometry.config import SECTIONS
from hypergap.options import Kind, Option, add_flag, flag_value, parse_section, parse_value
from hypergap.validation import InputError, as_enum, check_range

__all__ = ["ALTITUDE_OPTION", "VISCOUS_OPTIONS", "register", "parse_list", "viscous_settings"]

#: ``--altitude-km``: the freestream state of the skin friction (US 1976, geometric altitude).
ALTITUDE_OPTION = Option("altitude_km", Kind.FLOAT, None, 0.0, MAX_ALTITUDE / 1e3,
                         "geometric altitude of the freestream p, T (US Standard Atmosphere "
                         "1976) [km]; given, skin friction is added", scale=1e3)
#: The friction options: the ``[viscous]`` declarations of the vehicle file (one declaration
#: per option), except ``enabled`` (``--altitude-km`` given is what enables friction here).
VISCOUS_OPTIONS: tuple[Option, ...] = tuple(o for o in SECTIONS["viscous"] if o.key != "enabled")


def _flag(opt: Option) -> str:
    return "--" + opt.key.replace("_", "-")


def _add_options(p: argparse.ArgumentParser) -> None:
    """``--altitude-km`` and the ``[viscous]`` flags, each from its one declaration."""
    alt = ALTITUDE_OPTION
    p.add_argument(_flag(alt), dest=alt.key, default=None, metavar="KM",
                   help=f"{alt.doc}, allowed [{alt.lo:g}, {alt.hi:g}] (default: none, inviscid)")
    for opt in VISCOUS_OPTIONS:
        dotted = f"viscous.{opt.key}"
        if opt.kind is Kind.STR:
            p.add_argument(_flag(opt), dest=opt.key, default=None, choices=list(opt.choices),
                           help=f"{opt.doc}; as {dotted} (default {opt.default}; with "
                                "--altitude-km)")
        else:
            add_flag(p, _flag(opt), opt, dotted=dotted,
                     help=f"{opt.doc}; with --altitude-km")


def _altitude(text: str) -> float:
    """``--altitude-km`` text to metres, checked against :data:`ALTITUDE_OPTION`."""
    flag = _flag(ALTITUDE_OPTION)
    try:
        value = float(str(text).strip())
    except ValueError:
        raise InputError(flag, f"{flag} {text!r} must be a number in [{ALTITUDE_OPTION.lo:g}, "
                               f"{ALTITUDE_OPTION.hi:g}] km") from None
    return float(parse_value(ALTITUDE_OPTION, value, name=flag))


def viscous_settings(args: argparse.Namespace) -> tuple[float | None, ViscousSettings | None]:
    """Altitude [m] and friction options of the command line (None, None: inviscid).

    Raises
    ------
    InputError
        A value outside its declared range (NaN and inf included), or a friction option
        given without ``--altitude-km``.
    """
    given = [o for o in VISCOUS_OPTIONS if getattr(args, o.key) is not None]
    if getattr(args, ALTITUDE_OPTION.key) is None:
        if given:
            flag = _flag(given[0])
            raise InputError(flag, f"{flag} needs {_flag(ALTITUDE_OPTION)} (skin friction is "
                                   "computed only with a freestream state)")
        return None, None
    altitude = _altitude(getattr(args, ALTITUDE_OPTION.key))
    values = parse_section(None, VISCOUS_OPTIONS, section="viscous")  # declared defaults
    for opt in given:
        raw = getattr(args, opt.key)
        values[opt.field] = raw if opt.kind is Kind.STR else flag_value(
            raw, opt, flag=_flag(opt), dotted=f"viscous.{opt.key}")
    return altitude, ViscousSettings(enabled=True, **values)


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
    add_out(p, "aero")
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
    p.add_argument("--method", default=PanelMethod.TANGENT_WEDGE_PM.value, metavar="METHOD",
                   choices=[m.value for m in PanelMethod],
                   help="surface-pressure method: " + ", ".join(m.value for m in PanelMethod)
                   + f" (default {PanelMethod.TANGENT_WEDGE_PM.value})")
    _add_options(p)
    p.add_argument("--repair", action="store_true",
                   help="merge duplicate vertices, drop degenerate faces and re-wind faces "
                   "outward (each repair is reported); without it a defect is an error")
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    from hypergap.aero.deck import compute_deck  # the deck and its page (matplotlib): when run
    from hypergap.report.aero_deck import deck_page_html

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
    altitude, viscous = viscous_settings(args)
    freestream = None if altitude is None else Freestream.at_altitude(altitude)
    imported = read_surface(args.mesh, frame=frame, units=units, repair=args.repair)
    mesh = imported.mesh
    ref = default_reference(mesh, area=area, length=length, moment_point=point)
    deck = compute_deck(mesh, ref, mach, alpha, gamma=args.gamma, method=method,
                        freestream=freestream, viscous=viscous)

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
        "friction": None if freestream is None else {
            "altitude_m": altitude, "pressure_pa": float(freestream.pressure),
            "temperature_k": float(freestream.temperature),
            "atmosphere": "US Standard Atmosphere 1976",
            "transition_reynolds": viscous.transition_reynolds,
            "wall_mode": viscous.wall_mode.value,
            "wall_temperature_k": viscous.wall_temperature, "emissivity": viscous.emissivity,
        },
    }
    atomic_write_text(out / "deck.json", json.dumps(info, indent=2) + "\n")
    kind = "inviscid" if freestream is None else f"with friction at {altitude / 1e3:g} km"
    print(f"hypergap aero: {mesh.n_faces} faces, {deck.CL.size} conditions, {kind} -> {out}/"
          + (f" (repaired: {'; '.join(imported.repairs)})" if imported.repairs else ""))
    return 0 if info["all_valid"] else 1
