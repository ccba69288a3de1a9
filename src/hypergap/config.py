"""The run configuration of ``hypergap run``: a TOML file of declared, validated sections.

Every key, its type, range, edge unit and default is declared below (and listed in
``docs/configuration.md``); a missing key takes its default, an unknown key, a wrong type or an
out-of-range value is refused with a message naming the dotted key, the value, the allowed range
and the line.  Edge units (degrees, km, kPa) are converted to SI and radians here.  The file is
parsed with :mod:`tomllib`, never evaluated.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path

from hypergap.geometry.config import parse_vehicle_config
from hypergap.hashing import content_hash
from hypergap.options import Kind, Option, parse_section, parse_toml, read_toml_text
from hypergap.surrogate.fit_options import TARGET_VAF, FitMethod, Selection
from hypergap.units import DEG, KPA
from hypergap.validation import InputError
from hypergap.vocabulary import EarthModel

__all__ = ["RunConfig", "SECTIONS", "load_run_config"]

KM = 1000.0
KW_M2 = 1000.0

#: Declared sections of the run configuration, in file order.
SECTIONS: dict[str, tuple[Option, ...]] = {
    "run": (
        Option("vehicle", Kind.STR, "", doc="vehicle TOML, relative to this file; '' = default"),
        Option("model", Kind.STR, "",
               doc="coefficient model file (docs/model-file.md), relative to this file: the "
                   "geometry and surrogate stages are skipped and every later stage runs on "
                   "it; '' = build the surrogate of the vehicle"),
        Option("seed", Kind.INT, 20230421, 0, 2**31 - 1, "master random seed"),
        Option("earth", Kind.STR, EarthModel.FLAT.value,
               choices=tuple(e.value for e in EarthModel),
               doc="Earth model of trim, linearization and simulation: flat (the paper, "
                   "constant g) or spherical (non-rotating, g = mu/r^2, V^2/r; docs/dynamics.md)"),
    ),
    "database": (
        Option("samples", Kind.INT, 1600, 50, 200_000, "LHS samples of the full model"),
        Option("validation_samples", Kind.INT, 400, 20, 50_000, "held-out LHS samples"),
        Option("alpha_deg", Kind.FLOAT_PAIR, [-1.0, 7.0], -20.0, 30.0, "alpha range [deg]",
               scale=DEG),
        Option("delta_e_deg", Kind.FLOAT_PAIR, [-10.0, 25.0], -30.0, 30.0,
               "elevon range [deg]", scale=DEG),
        Option("mach", Kind.FLOAT_PAIR, [5.0, 10.5], 1.5, 25.0, "Mach range [-]"),
        Option("phi", Kind.FLOAT_PAIR, [0.0, 1.2], 0.0, 2.0, "equivalence-ratio range [-]"),
        Option("altitude_km", Kind.FLOAT_PAIR, [20.0, 31.0], 0.0, 86.0,
               "geometric altitude range [km]", scale=KM),
    ),
    "surrogate": (
        TARGET_VAF,
        Option("screening_iterations", Kind.INT, 64, 8, 4096, "IFFD iterations"),
        Option("max_terms", Kind.INT, 24, 2, 200, "largest number of terms per coefficient"),
        Option("method", Kind.STR, "lstsq", choices=tuple(m.value for m in FitMethod),
               doc="least-squares solver (trust-region: scipy 'trf', as the paper)"),
        Option("selection", Kind.STR, "ranked", choices=tuple(m.value for m in Selection),
               doc="term selection (ranked: IFFD order, the paper's way)"),
        Option("max_nu_gap_fraction", Kind.FLOAT, 0.25, 0.01, 1.0,
               "largest nu-gap surrogate vs full model along the ascent, as a fraction of "
               "b(P, K) at the ascent start [-]"),
        Option("refinement_rounds", Kind.INT, 3, 0, 20,
               "budget: largest number of nu-gap refinement rounds"),
        Option("refinement_samples", Kind.INT, 64, 4, 10000,
               "budget: database samples added per refinement round"),
        Option("refinement_box_fraction", Kind.FLOAT, 0.25, 0.01, 1.0,
               "side of the refinement sub-box relative to the database domain [-]"),
        Option("refinement_gradient_weight", Kind.FLOAT, 0.3, 0.0, 100.0,
               "weight of the full model's values and derivatives along the ascent in the "
               "refits, relative to the database samples (0: values only) [-]"),
    ),
    "envelope": (
        Option("mach", Kind.FLOAT_PAIR, [6.0, 10.0], 1.5, 25.0, "envelope Mach range [-]"),
        Option("altitude_km", Kind.FLOAT_PAIR, [25.0, 29.0], 0.0, 86.0,
               "envelope geometric altitude range [km]", scale=KM),
        Option("grid", Kind.INT_PAIR, [41, 41], 2, 401, "trim grid (Mach, altitude) points"),
        Option("alpha_limit_deg", Kind.FLOAT_PAIR, [-2.0, 8.0], -20.0, 30.0,
               "trim alpha bounds [deg]", scale=DEG),
        Option("delta_e_limit_deg", Kind.FLOAT_PAIR, [-20.0, 20.0], -30.0, 30.0,
               "trim elevon bounds [deg]", scale=DEG),
        Option("phi_limit", Kind.FLOAT_PAIR, [0.0, 1.0], 0.0, 2.0, "trim phi bounds [-]"),
    ),
    "lpv": (
        Option("eps_max", Kind.FLOAT, 0.1, 1e-3, 0.9, "largest neighbour gap [-]"),
        Option("metric", Kind.STR, "nu", choices=("nu", "gap"), doc="nu-gap or gap metric"),
    ),
    "ascent": (
        Option("dynamic_pressure_kpa", Kind.FLOAT, 95.0, 10.0, 200.0,
               "constant-q climb dynamic pressure [kPa]", scale=KPA),
        Option("mach_start", Kind.FLOAT, 6.5, 1.5, 25.0, "ascent start Mach [-]"),
        Option("mach_end", Kind.FLOAT, 7.8, 1.5, 25.0, "end of the constant-q climb [-]"),
        Option("final_dynamic_pressure_kpa", Kind.FLOAT, 85.0, 10.0, 200.0,
               "end of the constant-Mach climb [kPa]", scale=KPA),
        Option("cruise_duration_s", Kind.FLOAT, 40.0, 0.0, 3600.0, "cruise time [s]"),
        Option("max_heat_flux_kw_m2", Kind.FLOAT, 0.0, 0.0, 1e6,
               "limit of the Sutton-Graves stagnation-point heat flux along the plan, checked "
               "and reported [kW/m^2]; 0 = no limit", scale=KW_M2),
    ),
    "control": (
        Option("max_velocity_error_mps", Kind.FLOAT, 30.0, 1e-6, 1e6,
               "Bryson weight: acceptable V error, Q = 1/x^2 [m/s]"),
        Option("max_altitude_error_m", Kind.FLOAT, 300.0, 1e-6, 1e7,
               "Bryson weight: acceptable h error [m]"),
        Option("max_velocity_integral", Kind.FLOAT, 300.0, 1e-6, 1e9,
               "Bryson weight: acceptable integral of the V error [m]"),
        Option("max_altitude_integral", Kind.FLOAT, 3000.0, 1e-6, 1e9,
               "Bryson weight: acceptable integral of the h error [m s]"),
        Option("max_elevon_deg", Kind.FLOAT, 5.0, 1e-6, 90.0,
               "Bryson weight: acceptable elevon excursion [deg]", scale=DEG),
        Option("max_phi", Kind.FLOAT, 0.2, 1e-6, 10.0,
               "Bryson weight: acceptable equivalence-ratio excursion [-]"),
        Option("schedule_safety", Kind.FLOAT, 0.1, 0.0, 0.9,
               "scheduled controllers: certified gap margin kept, fraction of b(P_i, K_i) [-]"),
        Option("schedule_points", Kind.INT, 60, 5, 2000,
               "scheduled controllers: ascent samples where the margin is certified"),
    ),
    "robustness": (
        Option("grid", Kind.INT_PAIR, [41, 41], 2, 401, "map (velocity, altitude) points"),
        Option("velocity_span_mps", Kind.FLOAT, 300.0, 1.0, 5000.0,
               "map margin in velocity around the ascent; boundary search to twice it [m/s]"),
        Option("altitude_span_m", Kind.FLOAT, 1500.0, 1.0, 20000.0,
               "map margin in altitude around the ascent; boundary search to twice it [m]"),
        Option("altitude_precision_m", Kind.FLOAT, 1.0, 1e-3, 1000.0,
               "altitude boundary precision [m]"),
        Option("velocity_precision_mps", Kind.FLOAT, 0.5, 1e-3, 1000.0,
               "velocity boundary precision [m/s]"),
        Option("output_scale", Kind.FLOAT_LIST, [5.0, 1.0, 50.0, 1.0, 1.0], 1e-9, 1e9,
               "output scaling D_y of [V m/s, gamma deg, h m, alpha deg, q deg/s]"),
        Option("input_scale", Kind.FLOAT_LIST, [5.0, 0.2], 1e-9, 1e9,
               "input scaling D_u of [delta_e deg, phi]"),
        Option("nonlinear_hold_s", Kind.FLOAT, 120.0, 1.0, 3600.0,
               "flight time of each held nonlinear boundary trial [s]"),
    ),
    # requirements checked on the results (met or missed in the report, results.json and the
    # CLI summary); no stage depends on them, so changing one recomputes nothing
    "requirements": (
        Option("max_altitude_error_m", Kind.FLOAT, 50.0, 1e-6, 1e7,
               "closed-loop ascent: largest acceptable |h - h_ref| [m]"),
        Option("max_velocity_error_mps", Kind.FLOAT, 5.0, 1e-6, 1e6,
               "closed-loop ascent: largest acceptable |V - V_ref| [m/s]"),
        Option("trim_coverage", Kind.FLOAT, 0.9, 0.0, 1.0,
               "smallest acceptable fraction of trim-envelope grid points trimmed [-]"),
        Option("gap_margin_coverage", Kind.FLOAT, 1.0, 0.0, 1.0,
               "smallest acceptable fraction of ascent points with a positive gap margin "
               "b(P, K) - delta_nu, at each design point [-]"),
    ),
    # the level-flight trim of `hypergap export jsbsim CONFIG` (no stage of `hypergap run`
    # reads it); the flags --mach and --altitude-km override it
    "export": (
        Option("mach", Kind.FLOAT, 6.0, 1.5, 25.0, "JSBSim export: trim Mach number [-]"),
        Option("altitude_km", Kind.FLOAT, 25.0, 0.0, 80.0,
               "JSBSim export: trim geometric altitude [km]", scale=KM),
    ),
}


def _section_class(name: str, options: tuple[Option, ...]):
    annotations = {o.field: object for o in options}
    return dataclass(frozen=True)(type(name, (), {"__annotations__": annotations}))


RunSection = _section_class("RunSection", SECTIONS["run"])
DatabaseSection = _section_class("DatabaseSection", SECTIONS["database"])
SurrogateSection = _section_class("SurrogateSection", SECTIONS["surrogate"])
EnvelopeSection = _section_class("EnvelopeSection", SECTIONS["envelope"])
LPVSection = _section_class("LPVSection", SECTIONS["lpv"])
AscentSection = _section_class("AscentSection", SECTIONS["ascent"])
ControlSection = _section_class("ControlSection", SECTIONS["control"])
RobustnessSection = _section_class("RobustnessSection", SECTIONS["robustness"])
RequirementsSection = _section_class("RequirementsSection", SECTIONS["requirements"])
ExportSection = _section_class("ExportSection", SECTIONS["export"])


@dataclass(frozen=True)
class RunConfig:
    """A validated run configuration (SI units and radians).

    Attributes
    ----------
    run, database, surrogate, envelope, lpv, ascent, control, robustness, requirements, export
        One frozen section each; field names are the TOML keys (values converted to SI).
    vehicle_path : pathlib.Path or None
        Resolved vehicle TOML (None: the packaged default vehicle).
    source : str
        Path of the run configuration file ("" for the built-in default).
    text : str
        Its text (hashed into the manifest).
    vehicle_text : str
        Text of the vehicle TOML in use (the packaged default when none is given), read once
        when the configuration is loaded, so that the hash describes what was loaded.
    model_path : pathlib.Path or None
        Resolved ``[run] model`` file (None: the surrogate of the vehicle is built).
    model_text : str
        Its text, read once at load ("" without a model file).
    """

    run: RunSection
    database: DatabaseSection
    surrogate: SurrogateSection
    envelope: EnvelopeSection
    lpv: LPVSection
    ascent: AscentSection
    control: ControlSection
    robustness: RobustnessSection
    requirements: RequirementsSection
    export: ExportSection
    vehicle_path: Path | None
    source: str
    text: str
    vehicle_text: str
    model_path: Path | None = None
    model_text: str = ""

    def section_settings(self, name: str) -> dict:
        """The SI values of one section as a plain mapping (for hashing and manifests)."""
        sec = getattr(self, name)
        return {f.name: getattr(sec, f.name) for f in fields(sec)}

    @property
    def hash(self) -> str:
        """Content hash of the resolved settings and the vehicle file's text."""
        if self.model_path is None:
            return content_hash({n: self.section_settings(n) for n in SECTIONS},
                                self.vehicle_text)
        return content_hash({n: self.section_settings(n) for n in SECTIONS}, self.vehicle_text,
                            self.model_text)


_CLASSES = {
    "run": RunSection,
    "database": DatabaseSection,
    "surrogate": SurrogateSection,
    "envelope": EnvelopeSection,
    "lpv": LPVSection,
    "ascent": AscentSection,
    "control": ControlSection,
    "robustness": RobustnessSection,
    "requirements": RequirementsSection,
    "export": ExportSection,
}


def load_run_config(path: str | Path | None = None, *,
                    overrides: Mapping[str, object] | None = None) -> RunConfig:
    """Read and validate a run configuration; ``None`` gives the built-in default run.

    Parameters
    ----------
    path : path or None
        Run configuration TOML (None: the built-in default run).
    overrides : mapping, optional
        ``{"section.key": value}`` in edge units, as written in the file (e.g. the CLI's
        ``--model FILE`` is ``{"run.model": FILE}``, ``--samples N`` is
        ``{"database.samples": N}``); validated by the same declarations as the file.  A
        relative ``run.model`` or ``run.vehicle`` given here is relative to the working
        directory, one written in the file relative to the file.

    Raises
    ------
    InputError
        Unknown section or key, wrong type, out-of-range value, unreadable or invalid TOML,
        a model file given as the configuration, both ``run.model`` and ``run.vehicle``.
    """
    if path is None:
        text = resources.files("hypergap.data").joinpath("default_run.toml").read_text()
        source, base = "", None
    else:
        p = Path(path)
        text = read_toml_text(p, field="config", what="config file")
        source, base = str(p), p.parent
    data = parse_toml(text, field="config", source=source or "default run")
    if str(data.get("format", "")).startswith("hypergap-model"):
        raise InputError("config", f"{source} is a model file, not a run configuration: run "
                                   f"it with 'hypergap run --model {source}'")
    overrides = dict(overrides or {})
    for dotted, value in overrides.items():
        section, _, key = dotted.partition(".")
        if section not in SECTIONS or not key:
            raise InputError(dotted, f"unknown override {dotted!r}")
        table = data.setdefault(section, {})
        if value is not None and isinstance(table, dict):  # a non-table is refused below
            table[key] = value
    for key in data:
        if key not in SECTIONS:
            raise InputError(
                key, f"unknown section [{key}] in {source or 'config'}; allowed: "
                + ", ".join(SECTIONS)
            )
    parsed = {
        name: parse_section(data.get(name), opts, section=name, path=source, text=text)
        for name, opts in SECTIONS.items()
    }
    _scalings_to_si(parsed["robustness"])
    values = {name: _CLASSES[name](**vals) for name, vals in parsed.items()}
    vehicle_path = _resolve(values["run"].vehicle, None if "run.vehicle" in overrides else base)
    model_path = _resolve(values["run"].model, None if "run.model" in overrides else base)
    if vehicle_path is not None and model_path is not None:
        raise InputError("run.model", f"run.model = {values['run'].model!r} and run.vehicle = "
                                      f"{values['run'].vehicle!r}: give one of them (a model "
                                      "file run has no vehicle)")
    if model_path is None:  # a model file's own domain applies, not the database's
        _check_domains(values)
    _check_ascent(values["ascent"])
    if vehicle_path is None:
        vehicle_text = resources.files("hypergap.data").joinpath("default_vehicle.toml").read_text()
    else:
        vehicle_text = read_toml_text(vehicle_path, field="run.vehicle", what="vehicle file")
    # the vehicle is checked now (every key, type and range), before any stage runs
    parse_vehicle_config(parse_toml(vehicle_text, field="run.vehicle",
                                    source=str(vehicle_path or "default vehicle")),
                         path=str(vehicle_path or ""), text=vehicle_text)
    model_text = ("" if model_path is None else
                  read_toml_text(model_path, field="run.model", what="model file"))
    return RunConfig(**values, vehicle_path=vehicle_path, source=source, text=text,
                     vehicle_text=vehicle_text, model_path=model_path, model_text=model_text)


def _check_ascent(ascent) -> None:
    """The ascent's phases must follow one another (Mach up, then dynamic pressure down)."""
    if ascent.mach_end <= ascent.mach_start:
        raise InputError(
            "ascent.mach_end",
            f"ascent.mach_end = {ascent.mach_end:g} must exceed ascent.mach_start = "
            f"{ascent.mach_start:g}",
        )
    if ascent.final_dynamic_pressure >= ascent.dynamic_pressure:
        raise InputError(
            "ascent.final_dynamic_pressure_kpa",
            f"ascent.final_dynamic_pressure_kpa = {ascent.final_dynamic_pressure / KPA:g} must "
            f"be below ascent.dynamic_pressure_kpa = {ascent.dynamic_pressure / KPA:g}: the "
            "constant-Mach climb loses dynamic pressure",
        )


def _scalings_to_si(rob: dict) -> None:
    """The ``[robustness]`` scalings are written in edge units (degrees for angles)."""
    to_si = {"output_scale": (1.0, DEG, 1.0, DEG, DEG), "input_scale": (DEG, 1.0)}
    for key, factors in to_si.items():
        if len(rob[key]) != len(factors):
            raise InputError(f"robustness.{key}", f"robustness.{key} has {len(rob[key])} "
                                                  f"entries; it needs {len(factors)}")
        rob[key] = tuple(g * f for g, f in zip(rob[key], factors))


def _resolve(value: str, base: Path | None) -> Path | None:
    """The path of a file option (relative to ``base`` when given), or None for ''; the file
    is read (and refused when it cannot be) by :func:`hypergap.options.read_toml_text`."""
    if not value:
        return None
    p = Path(value)
    return base / p if not p.is_absolute() and base is not None else p


#: Envelope keys that must lie inside a database range: the surrogate is fitted on the
#: database's hypercube and is not valid outside it.
_INSIDE_DATABASE = (("envelope.mach", "mach", 1.0, ""), ("envelope.altitude_km", "altitude", KM,
                                                           " km"))


def _check_domains(values: dict) -> None:
    """Refuse ranges that the other sections cannot serve (InputError naming the key).

    The trim envelope must lie inside the database's Mach and altitude ranges (the surrogate's
    domain), and so must the ascent's Mach range.  The trim limits of
    alpha, delta_e and phi may extend past the database ranges (the fit is then extrapolated
    near the edge, as the paper does), so they are not checked here.
    """
    db, env, asc = values["database"], values["envelope"], values["ascent"]
    for key, field, unit, label in _INSIDE_DATABASE:
        lo, hi = getattr(env, field)
        dlo, dhi = getattr(db, field)
        if lo < dlo or hi > dhi:
            raise InputError(key, f"{key} = [{lo / unit:g}, {hi / unit:g}]{label} is outside "
                                  f"the surrogate's domain database.{key.split('.', 1)[1]} = "
                                  f"[{dlo / unit:g}, {dhi / unit:g}]{label}; widen the database "
                                  "range or narrow the envelope")
    for key in ("mach_start", "mach_end"):
        m = getattr(asc, key)
        if not db.mach[0] <= m <= db.mach[1]:
            raise InputError(f"ascent.{key}", f"ascent.{key} = {m:g} is outside the "
                                              f"surrogate's domain database.mach = "
                                              f"[{db.mach[0]:g}, {db.mach[1]:g}]")


def reference_markdown() -> str:
    """The configuration reference (``docs/configuration.md``) generated from the declarations."""
    lines = [
        "# Run configuration reference",
        "",
        "`hypergap run [CONFIG]` reads a TOML file with the sections below; every key is",
        "optional and takes the default shown. Edge units: keys ending in `_deg` are degrees,",
        "`_km` kilometres, `_kpa` kilopascals, `_kw_m2` kW/m^2 (converted to radians, metres,",
        "pascals and W/m^2 on reading); `_m`, `_mps`, `_s` are SI. Unknown sections or keys,",
        "wrong types and out-of-range values end the run with exit status 2 and a one-line",
        "message naming the key, the value, the allowed range and the line.",
        "",
        "What is refused, before any stage runs:",
        "",
        "- a number that is not finite (`nan`, `inf`, `-inf`), wherever a number is expected;",
        "  booleans, text, dates, arrays or tables where a number is expected;",
        "- a file that cannot be read: missing, a folder, a path longer than the file system",
        "  allows, not UTF-8 (a binary file), invalid TOML, arrays or tables nested deeper than",
        "  16 levels; the same reader serves run configurations, vehicle files and model files;",
        "- the vehicle file named by `run.vehicle`, checked in full (every key, type and range);",
        "  a given CG (`mass.cg_x`, `mass.cg_z`) outside the vehicle's bounding box is refused",
        "  when the vehicle is built;",
        "- ranges the other sections cannot serve: `envelope.mach` and `envelope.altitude_km`",
        "  must lie inside `database.mach` and `database.altitude_km` (the surrogate is fitted",
        "  on the database's hypercube), and so must `ascent.mach_start` and `ascent.mach_end`.",
        "  The trim limits (`envelope.alpha_limit_deg`, `delta_e_limit_deg`, `phi_limit`) may",
        "  extend past the database ranges (the fit is extrapolated near the edge): they are",
        "  not checked against them;",
        "- an `--out` folder that is an existing file, lies under a file or has a name longer",
        "  than the file system allows.",
        "",
        "The flags of `hypergap surrogate` that override a key (`--samples` for",
        "`database.samples`, `--validation` for `database.validation_samples`, `--seed` for",
        "`run.seed`, `--target-vaf` for `surrogate.target_vaf`) are checked with that key's",
        "declaration: the same type and allowed range (a value starting with `-` is written",
        "`--target-vaf=-5`).",
        "",
        "A model file's `[domain]` must lie within physical limits: |alpha|, |delta_e| <= pi/2",
        "rad, Mach > 0, phi >= 0, altitude in [0, 86000] m (`docs/model-file.md`).",
        "",
        "This page is generated by `hypergap.config.reference_markdown()`; a test keeps it",
        "in step with the code.",
        "",
    ]
    for name, options in SECTIONS.items():
        lines += [f"## [{name}]", "", "| key | type | default | allowed | meaning |",
                  "| --- | --- | --- | --- | --- |"]
        for o in options:
            if o.choices:
                allowed = ", ".join(f"`{c}`" for c in o.choices)
            elif o.lo is None and o.hi is None:
                allowed = "any"
            else:
                lo = "-inf" if o.lo is None else f"{o.lo:g}"
                hi = "inf" if o.hi is None else f"{o.hi:g}"
                allowed = f"[{lo}, {hi}]"
            default = f'"{o.default}"' if isinstance(o.default, str) else str(o.default)
            lines.append(f"| `{o.key}` | {o.kind.value} | `{default}` | {allowed} | {o.doc} |")
        lines.append("")
    return "\n".join(lines)
