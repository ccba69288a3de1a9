"""Vehicle configuration: TOML parsing into frozen, validated dataclasses.

Every key is declared (type, range, edge unit) with :class:`hypergap.options.Option`; unknown
keys, wrong types and out-of-range values raise :class:`~hypergap.validation.InputError` naming
the dotted key, the value, the allowed range and the line.  Keys ending in ``_deg`` are given in
degrees in the file and stored in radians (the field drops the suffix).  The file is parsed with
:mod:`tomllib`, never evaluated.  Combinations that cannot be built (a wing outside the body,
an engine longer than the underside, a nozzle exit smaller than its throat ...) are refused when
the vehicle is built (:func:`hypergap.geometry.build_vehicle`), naming the key to change.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from hypergap.geometry.cst import CSTCurve
from hypergap.options import Kind, Option, parse_section, parse_toml, read_toml_text
from hypergap.units import DEG
from hypergap.validation import InputError

__all__ = [
    "ElevonConfig",
    "EngineConfig",
    "FuselageConfig",
    "MassConfig",
    "MeshConfig",
    "ReferenceConfig",
    "VehicleConfig",
    "ViscousConfig",
    "WingConfig",
    "load_vehicle_config",
    "parse_vehicle_config",
]



def _cst_options(coef_lo: float | None, coef_hi: float | None) -> tuple[Option, ...]:
    return (
        Option("n1", Kind.FLOAT, 0.5, 0.0, 5.0, "class exponent N1 [-]"),
        Option("n2", Kind.FLOAT, 0.5, 0.0, 5.0, "class exponent N2 [-]"),
        Option("coefficients", Kind.FLOAT_LIST, [1.0], coef_lo, coef_hi,
               "Bernstein coefficients of the shape function"),
    )


#: CST sub-tables of [fuselage]: (coefficient range, psi where the class function is normalized)
_FUSELAGE_CURVES: dict[str, tuple[float | None, float | None, float | None]] = {
    "half_width": (0.0, 100.0, None),
    "chine_height": (-100.0, 100.0, None),
    "upper_profile": (-100.0, 100.0, None),
    "upper_section": (0.05, 5.0, 0.5),
    "lower_section": (0.05, 5.0, 0.5),
}

SECTIONS: dict[str, tuple[Option, ...]] = {
    "fuselage": (
        Option("length", Kind.FLOAT, 30.0, 1.0, 300.0, "body length L [m]"),
        Option("nose_radius", Kind.FLOAT, 0.08, 1e-4, 10.0,
               "stagnation-point nose radius R_n for the heating estimate [m]; the default is "
               "the plan-view nose radius A0^2 / (2 L) = 2.2^2 / 60 of the default vehicle"),
    ),
    "engine": (
        Option("width", Kind.FLOAT, 2.4, 0.05, 50.0, "engine (flowpath) width W [m]"),
        Option("design_mach", Kind.FLOAT, 8.0, 1.5, 25.0, "shock-on-lip design Mach [-]"),
        Option("design_alpha_deg", Kind.FLOAT, 2.0, -10.0, 15.0,
               "shock-on-lip angle of attack [deg]", scale=DEG),
        Option("ramp_angles_deg", Kind.FLOAT_LIST, [5.5, 11.0], 0.1, 40.0,
               "absolute forebody ramp inclinations, increasing [deg]", scale=DEG),
        Option("cowl_lip_x", Kind.FLOAT, 9.0, 0.1, 300.0, "x of the cowl lip [m]"),
        Option("intake_length", Kind.FLOAT, 2.0, 0.01, 100.0, "lip to isolator entry [m]"),
        Option("isolator_length", Kind.FLOAT, 1.5, 0.01, 100.0, "constant-area isolator [m]"),
        Option("combustor_length", Kind.FLOAT, 4.0, 0.01, 100.0, "combustor [m]"),
        Option("nozzle_length", Kind.FLOAT, 3.0, 0.01, 100.0, "internal nozzle [m]"),
        Option("isolator_height", Kind.FLOAT, 0.30, 0.005, 20.0, "isolator height h2 [m]"),
        Option("combustor_exit_height", Kind.FLOAT, 0.45, 0.005, 20.0,
               "combustor exit height h4 [m]"),
        Option("nozzle_exit_height", Kind.FLOAT, 1.0, 0.005, 20.0,
               "internal-nozzle exit height h5 [m]"),
        Option("aftbody_initial_angle_deg", Kind.FLOAT, 12.0, 0.0, 45.0,
               "aft-body expansion angle at the nozzle exit [deg]", scale=DEG),
        Option("aftbody_final_angle_deg", Kind.FLOAT, 4.0, 0.0, 45.0,
               "aft-body angle at the base [deg]", scale=DEG),
        Option("gamma", Kind.FLOAT, 1.4, 1.05, 1.67, "ratio of specific heats of the design [-]"),
    ),
    "wing": (
        Option("root_chord", Kind.FLOAT, 9.0, 0.1, 200.0, "root chord [m]"),
        Option("tip_chord", Kind.FLOAT, 2.5, 0.05, 200.0, "tip chord [m]"),
        Option("semispan", Kind.FLOAT, 3.5, 0.1, 200.0, "exposed semi-span [m]"),
        Option("leading_edge_sweep_deg", Kind.FLOAT, 60.0, 0.0, 80.0, "LE sweep [deg]",
               scale=DEG),
        Option("root_thickness", Kind.FLOAT, 0.30, 0.001, 20.0, "root max thickness [m]"),
        Option("tip_thickness", Kind.FLOAT, 0.08, 0.001, 20.0, "tip max thickness [m]"),
        Option("leading_edge_position", Kind.FLOAT, 0.667, 0.0, 1.0,
               "root LE x as a fraction of the body length [-]"),
        Option("height_above_bottom", Kind.FLOAT, 2.5, -100.0, 100.0,
               "root chord plane above the vehicle's lowest point [m]"),
        Option("incidence_deg", Kind.FLOAT, 0.0, -10.0, 10.0,
               "mounting angle, positive trailing edge down [deg]", scale=DEG),
        Option("section_n1", Kind.FLOAT, 1.0, 0.1, 2.0, "thickness class exponent at LE [-]"),
        Option("section_n2", Kind.FLOAT, 1.0, 0.1, 2.0, "thickness class exponent at TE [-]"),
    ),
    "elevon": (
        Option("chord_fraction", Kind.FLOAT, 0.25, 0.05, 0.6, "elevon chord / local chord [-]"),
        Option("span_start", Kind.FLOAT, 0.05, 0.0, 0.95, "inboard edge, fraction of semispan"),
        Option("span_fraction", Kind.FLOAT, 0.85, 0.05, 1.0, "elevon span / semispan [-]"),
        Option("side_gap", Kind.FLOAT, 0.03, 0.005, 0.2,
               "width of the stretching side strips, fraction of semispan [-]"),
    ),
    "mass": (
        Option("mode", Kind.STR, "given", doc="'given' or 'computed' (shell + volume density)",
               choices=("given", "computed")),
        Option("mass", Kind.FLOAT, 15000.0, 1.0, 1e8, "vehicle mass [kg]"),
        Option("cg_x", Kind.FLOAT, 17.5, -1e3, 1e3, "x of the centre of gravity [m]"),
        Option("cg_z", Kind.FLOAT, 0.0, -1e3, 1e3, "z of the centre of gravity [m]"),
        Option("pitch_inertia", Kind.FLOAT, 1.0e6, 1.0, 1e12, "I_y about the CG [kg m^2]"),
        Option("shell_density", Kind.FLOAT, 30.0, 0.0, 1e4, "skin areal density [kg/m^2]"),
        Option("volume_density", Kind.FLOAT, 60.0, 0.0, 1e5, "internal density [kg/m^3]"),
    ),
    "reference": (
        Option("area", Kind.FLOAT, 0.0, 0.0, 1e6, "S [m^2]; 0 = total planform area"),
        Option("length", Kind.FLOAT, 0.0, 0.0, 1e4, "reference length [m]; 0 = body length"),
    ),
    "viscous": (
        Option("enabled", Kind.BOOL, True, doc="add panel skin friction to the aerodynamics"),
        Option("transition_reynolds", Kind.FLOAT, 1.0e6, 1.0e4, 1.0e12,
               "transition Reynolds number Re_x,tr (laminar below) [-]"),
        Option("wall_mode", Kind.STR, "radiative_equilibrium",
               doc="'radiative_equilibrium' or 'fixed' wall temperature",
               choices=("radiative_equilibrium", "fixed")),
        Option("wall_temperature", Kind.FLOAT, 1000.0, 1.0, 5000.0,
               "wall temperature of the fixed mode [K]"),
        Option("emissivity", Kind.FLOAT, 0.8, 0.01, 1.0,
               "surface emissivity of the radiative-equilibrium mode [-]"),
    ),
    "mesh": (
        Option("body_stations", Kind.INT, 90, 16, 2000, "x stations along the body"),
        Option("upper_points", Kind.INT, 36, 8, 1000, "points on the upper section"),
        Option("lower_points", Kind.INT, 9, 3, 500, "points per side, engine side to chine"),
        Option("engine_points", Kind.INT, 8, 3, 500, "points per side across the cowl"),
        Option("wall_points", Kind.INT, 4, 2, 200, "points up each engine side wall"),
        Option("wing_chord_points", Kind.INT, 24, 6, 1000, "chordwise intervals per surface"),
        Option("wing_span_points", Kind.INT, 12, 5, 1000, "spanwise intervals"),
    ),
}


@dataclass(frozen=True)
class FuselageConfig:
    """Body: length and the profile curves (CST curves of psi = x / L) and section families.

    ``half_width`` (top view), ``chine_height`` (z of the chine line, side view) and
    ``upper_profile`` (z of the upper centre line, side view) are in metres; the
    keel line (lower centre line) is the scramjet forebody/aft-body line of :class:`EngineConfig`.
    ``upper_section`` / ``lower_section`` are the front-view CST section families,
    normalized to 1 on the centre line (N1 = N2 = 0.5: ellipse, N -> 0: rectangle).
    ``nose_radius`` [m] is the stagnation-point radius used by the heating estimate
    (:mod:`hypergap.guidance.heating`); it does not change the mesh.
    """

    length: float
    half_width: CSTCurve
    chine_height: CSTCurve
    upper_profile: CSTCurve
    upper_section: CSTCurve
    lower_section: CSTCurve
    nose_radius: float = 0.08


@dataclass(frozen=True)
class EngineConfig:
    """Integrated scramjet (angles in radians, lengths in metres); see the TOML comments."""

    width: float
    design_mach: float
    design_alpha: float
    ramp_angles: tuple[float, ...]
    cowl_lip_x: float
    intake_length: float
    isolator_length: float
    combustor_length: float
    nozzle_length: float
    isolator_height: float
    combustor_exit_height: float
    nozzle_exit_height: float
    aftbody_initial_angle: float
    aftbody_final_angle: float
    gamma: float


@dataclass(frozen=True)
class WingConfig:
    """Trapezoidal wing of variable thickness (one side; mirrored) [m, rad]."""

    root_chord: float
    tip_chord: float
    semispan: float
    leading_edge_sweep: float
    root_thickness: float
    tip_thickness: float
    leading_edge_position: float
    height_above_bottom: float
    incidence: float
    section_n1: float
    section_n2: float


@dataclass(frozen=True)
class ElevonConfig:
    """Trailing-edge elevon of each wing (fractions of local chord and of the semispan)."""

    chord_fraction: float
    span_start: float
    span_fraction: float
    side_gap: float


@dataclass(frozen=True)
class MassConfig:
    """Mass properties: ``mode = "given"`` uses mass, cg and pitch_inertia; ``"computed"``
    integrates a skin of ``shell_density`` [kg/m^2] plus a fill of ``volume_density`` [kg/m^3]
    over the mesh (mass, CG and I_y all computed)."""

    mode: str
    mass: float
    cg_x: float
    cg_z: float
    pitch_inertia: float
    shell_density: float
    volume_density: float


@dataclass(frozen=True)
class ReferenceConfig:
    """Reference area and length; 0 selects the geometric default (documented)."""

    area: float
    length: float


@dataclass(frozen=True)
class MeshConfig:
    """Mesh resolution (a few intuitive counts)."""

    body_stations: int
    upper_points: int
    lower_points: int
    engine_points: int
    wall_points: int
    wing_chord_points: int
    wing_span_points: int


@dataclass(frozen=True)
class ViscousConfig:
    """Skin-friction options (``[viscous]``; see :class:`hypergap.aero.ViscousSettings`)."""

    enabled: bool = True
    transition_reynolds: float = 1.0e6
    wall_mode: str = "radiative_equilibrium"
    wall_temperature: float = 1000.0
    emissivity: float = 0.8


@dataclass(frozen=True)
class VehicleConfig:
    """A complete, validated vehicle description (the parsed vehicle TOML)."""

    name: str
    fuselage: FuselageConfig
    engine: EngineConfig
    wing: WingConfig
    elevon: ElevonConfig
    mass: MassConfig
    reference: ReferenceConfig
    mesh: MeshConfig
    viscous: ViscousConfig = ViscousConfig()


_CLASSES = {
    "engine": EngineConfig,
    "wing": WingConfig,
    "elevon": ElevonConfig,
    "mass": MassConfig,
    "reference": ReferenceConfig,
    "mesh": MeshConfig,
    "viscous": ViscousConfig,
}


def _parse_fuselage(table, path: str, text: str | None) -> FuselageConfig:
    if not isinstance(table, Mapping):
        raise InputError("fuselage", "[fuselage] must be a table")
    scalars = {k: v for k, v in table.items() if k not in _FUSELAGE_CURVES}
    values = parse_section(scalars, SECTIONS["fuselage"], section="fuselage", path=path,
                           text=text)
    curves = {}
    for key, (lo, hi, norm) in _FUSELAGE_CURVES.items():
        dotted = f"fuselage.{key}"
        if key not in table:
            raise InputError(dotted, f"missing table [{dotted}] (keys n1, n2, coefficients)")
        v = parse_section(table[key], _cst_options(lo, hi), section=dotted, path=path,
                          text=text)
        curves[key] = CSTCurve(v["n1"], v["n2"], tuple(v["coefficients"]), name=dotted,
                               normalize_at=norm)
    return FuselageConfig(length=values["length"], nose_radius=values["nose_radius"], **curves)


def parse_vehicle_config(data: Mapping, *, path: str = "", text: str | None = None
                         ) -> VehicleConfig:
    """Validate a parsed vehicle TOML document.

    Parameters
    ----------
    data : mapping
        The TOML document as parsed by :func:`tomllib.loads`.
    path, text : str
        Source path and text, to quote the line of a bad key.

    Raises
    ------
    InputError
        Unknown key or section, wrong type or out-of-range value.
    """
    allowed = {"name", "fuselage", *SECTIONS}
    for key in data:
        if key not in allowed:
            raise InputError(key, f"unknown key or section {key!r} in the vehicle file; "
                                  f"allowed: {', '.join(sorted(allowed))}")
    name = data.get("name", "vehicle")
    if not isinstance(name, str):
        raise InputError("name", f"name = {name!r} must be a string")
    fus = _parse_fuselage(data.get("fuselage", {}), path, text)
    parts = {
        key: cls(**parse_section(data.get(key), SECTIONS[key], section=key, path=path,
                                 text=text))
        for key, cls in _CLASSES.items()
    }
    eng = parts["engine"]
    object.__setattr__(eng, "ramp_angles", tuple(eng.ramp_angles))
    if len(eng.ramp_angles) == 0:
        raise InputError("engine.ramp_angles_deg", "engine.ramp_angles_deg needs >= 1 angle")
    return VehicleConfig(name=name, fuselage=fus, **parts)


def load_vehicle_config(path: str | Path | None = None) -> VehicleConfig:
    """Read and validate a vehicle TOML file.

    Parameters
    ----------
    path : str or Path or None
        The file; ``None`` reads the packaged default vehicle
        (``hypergap/data/default_vehicle.toml``).

    Returns
    -------
    VehicleConfig
        Frozen, validated configuration (SI units, radians).

    Raises
    ------
    InputError
        A file that cannot be read (missing, a folder, a name too long, not UTF-8), bad TOML
        syntax or nesting, an unknown key, a wrong type, a non-finite or out-of-range value.
    """
    if path is None:
        text = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
        source = "default_vehicle.toml"
    else:
        source = str(path)
        text = read_toml_text(path, field="vehicle", what="vehicle file")
    data = parse_toml(text, field="vehicle", source=source)
    return parse_vehicle_config(data, path=source, text=text)
