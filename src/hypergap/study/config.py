"""The study file of ``hypergap study``: declared, validated TOML (see ``docs/study.md``).

Sections: ``[study]`` (method, sample count, seed, metrics, base run configuration and vehicle,
engine settings) and one ``[[parameter]]`` table per varied vehicle key.  Keys are declared with
:class:`hypergap.options.Option` and checked by :func:`hypergap.options.parse_section`, like the
run configuration; a parameter's ``key`` must be a numeric key declared by the vehicle file
(:data:`hypergap.geometry.config.SECTIONS`) and its range must lie inside that key's allowed
range, so a bad study is refused before any sample runs.  Values are kept in the vehicle file's
edge units (degrees for ``_deg`` keys): they are written into the variant's vehicle text and
converted by the vehicle parser.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

from hypergap.config import RunConfig, load_run_config
from hypergap.geometry.config import SECTIONS as VEHICLE_SECTIONS
from hypergap.options import Kind, Option, parse_section
from hypergap.validation import InputError

__all__ = ["METRIC_COLUMNS", "Method", "Metric", "Parameter", "STUDY_OPTIONS", "StudyConfig",
           "load_study_config", "parse_study_config", "vehicle_option"]


class Method(Enum):
    """Sampling method of a study."""

    LHS = "lhs"        #: the project's optimized Latin hypercube (Audze-Eglajs, paper Eq. 14)
    GRID = "grid"      #: full factorial of each parameter's ``values``
    SOBOL = "sobol"    #: Saltelli/Sobol sequence and Sobol indices (SALib)
    MORRIS = "morris"  #: Morris elementary effects (SALib)


class Metric(Enum):
    """Groups of per-sample results (each adds the columns of :data:`METRIC_COLUMNS`)."""

    MASS = "mass"              #: mass and volume of the variant
    DESIGN = "design"          #: trim, L/D and phi at the ascent start
    MODES = "modes"            #: unstable short-period pole at the ascent start
    NCSM = "ncsm"              #: LQI design and b(P, K) at the ascent start
    BOUNDARIES = "boundaries"  #: deviations where the gap margin vanishes
    COVERAGE = "coverage"      #: share of the trim envelope grid that trims


#: Columns each metric adds to the study table (units in the names).
METRIC_COLUMNS: dict[Metric, tuple[str, ...]] = {
    Metric.MASS: ("mass_kg", "volume_m3"),
    Metric.DESIGN: ("design_velocity_mps", "design_altitude_m", "trim_alpha_deg",
                    "trim_delta_e_deg", "trim_phi", "lift_to_drag"),
    Metric.MODES: ("short_period_pole_1ps",),
    Metric.NCSM: ("ncsm_ascent_start",),
    Metric.BOUNDARIES: ("altitude_boundary_m", "velocity_boundary_mps"),
    Metric.COVERAGE: ("trim_coverage",),
}

#: Metrics that need the ascent-start trim.
NEEDS_DESIGN = (Metric.MODES, Metric.NCSM, Metric.BOUNDARIES)

#: Declared keys of ``[study]``.
STUDY_OPTIONS: tuple[Option, ...] = (
    Option("method", Kind.STR, "lhs", choices=tuple(m.value for m in Method),
           doc="sampling method"),
    Option("samples", Kind.INT, 8, 1, 1_000_000,
           "lhs: sample count; sobol/morris: SALib base count N (trajectories for morris)"),
    Option("seed", Kind.INT, 1, 0, 2**31 - 1, "seed of the sampling"),
    Option("surrogate", Kind.BOOL, False,
           doc="run the run's own chain (database, surrogate, plan, trim, LQI) per sample"),
    Option("run", Kind.STR, "", doc="base run configuration TOML, relative to this file"),
    Option("vehicle", Kind.STR, "", doc="base vehicle TOML ('' = the run configuration's)"),
    Option("coverage_grid", Kind.INT_PAIR, [5, 5], 2, 401,
           "(Mach, altitude) points of the trim-coverage grid over [envelope]"),
    Option("retries", Kind.INT, 2, 0, 100, "Dask retries of a task whose worker died"),
    Option("batch", Kind.INT, 0, 0, 1_000_000, "tasks in flight (0 = 4 per worker thread)"),
    Option("best", Kind.INT, 5, 1, 1000, "best designs listed in study.json and study.html"),
)

PARAMETER_OPTIONS: tuple[Option, ...] = (
    Option("key", Kind.STR, "", doc="dotted numeric key of the vehicle file"),
    Option("range", Kind.FLOAT_PAIR, [0.0, 1.0], doc="[low, high] in the key's units"),
    Option("values", Kind.FLOAT_LIST, [0.0], doc="grid values in the key's units"),
)

_ALL_METRICS = tuple(Metric)


@dataclass(frozen=True)
class Parameter:
    """One varied vehicle key (values in the vehicle file's edge units, e.g. degrees)."""

    key: str
    low: float
    high: float
    values: tuple[float, ...]


@dataclass(frozen=True)
class StudyConfig:
    """A validated study.

    Attributes
    ----------
    method : Method
    samples, seed : int
    surrogate : bool
    metrics : tuple of Metric
    parameters : tuple of Parameter
    run : RunConfig
        Base run configuration (its vehicle is the base vehicle unless ``vehicle_text`` differs).
    vehicle_text : str
        Text of the base vehicle file.
    coverage_grid : tuple of int
    retries, batch, best : int
    source, text : str
        Path and text of the study file.
    """

    method: Method
    samples: int
    seed: int
    surrogate: bool
    metrics: tuple[Metric, ...]
    parameters: tuple[Parameter, ...]
    run: RunConfig
    vehicle_text: str
    coverage_grid: tuple[int, int]
    retries: int
    batch: int
    best: int
    source: str
    text: str

    @property
    def names(self) -> tuple[str, ...]:
        """Parameter keys, in file order."""
        return tuple(p.key for p in self.parameters)


def vehicle_option(key: str) -> Option:
    """The vehicle-file declaration of a numeric dotted key (``section.key``).

    Raises
    ------
    InputError
        The key is not a declared numeric (float or integer) key of the vehicle file.
    """
    numeric = sorted(f"{s}.{o.key}" for s, opts in VEHICLE_SECTIONS.items() for o in opts
                     if o.kind in (Kind.FLOAT, Kind.INT))
    section, _, leaf = key.partition(".")
    for opt in VEHICLE_SECTIONS.get(section, ()):
        if opt.key == leaf and opt.kind in (Kind.FLOAT, Kind.INT):
            return opt
    raise InputError("parameter.key", f"parameter.key = {key!r} is not a numeric key of the "
                                      f"vehicle file; allowed: {', '.join(numeric)}")


def _finite(field: str, values) -> None:
    for v in values:
        if not math.isfinite(v):
            raise InputError(field, f"{field} = {v!r} must be finite")


def _parameter(table, index: int, method: Method, path: str, text: str) -> Parameter:
    section = f"parameter[{index}]"
    if not isinstance(table, dict):
        raise InputError(section, f"[[parameter]] number {index + 1} must be a table")
    if "key" not in table:
        raise InputError(f"{section}.key", f"[[parameter]] number {index + 1} needs a key")
    given = set(table)
    fields = {o.key: o for o in PARAMETER_OPTIONS}
    parse_section({k: v for k, v in table.items() if k == "key"}, PARAMETER_OPTIONS[:1],
                  section=section, path=path, text=text)
    opt = vehicle_option(table["key"])
    key = table["key"]
    if method is Method.GRID:
        if "values" not in given:
            raise InputError(f"{section}.values", f"{key}: method = \"grid\" needs values = "
                                                  "[...] for each parameter")
        want = "values"
    else:
        if "range" not in given:
            raise InputError(f"{section}.range", f"{key}: method = \"{method.value}\" needs "
                                                 "range = [low, high]")
        want = "range"
    extra = given - {"key", want}
    if extra:
        bad = sorted(extra)[0]
        allowed = "key, values" if want == "values" else "key, range"
        raise InputError(f"{section}.{bad}", f"unknown key {section}.{bad} for method "
                                             f"{method.value!r}; allowed: {allowed}")
    # the range check of the vehicle key itself, on every given number
    decl = Option(want, fields[want].kind, None, opt.lo, opt.hi)
    vals = parse_section({want: table[want]}, (decl,), section=key, path=path, text=text)[want]
    _finite(f"{key}.{want}", vals)
    if opt.kind is Kind.INT and any(float(v) != int(v) for v in vals) and want == "values":
        raise InputError(f"{key}.values", f"{key} is an integer key; values = {list(vals)}")
    if want == "values":
        if len(vals) == 0:
            raise InputError(f"{key}.values", f"{key}.values must not be empty")
        return Parameter(key, float(min(vals)), float(max(vals)), tuple(float(v) for v in vals))
    return Parameter(key, float(vals[0]), float(vals[1]), ())


def parse_study_config(text: str, *, source: str = "", base: Path | None = None
                       ) -> StudyConfig:
    """Validate a study file's text; ``base`` resolves the relative paths it names.

    Raises
    ------
    InputError
        Invalid TOML, unknown section or key, wrong type, out-of-range value, an unknown
        vehicle key or metric, a missing ``range``/``values``.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("study", f"{source or 'study'}: invalid TOML: {exc}") from exc
    for key in data:
        if key not in ("study", "parameter"):
            raise InputError(key, f"unknown section [{key}] in {source or 'the study file'}; "
                                  "allowed: [study], [[parameter]]")
    table = dict(data.get("study", {})) if isinstance(data.get("study", {}), dict) else None
    if table is None:
        raise InputError("study", "[study] must be a table")
    metrics_raw = table.pop("metrics", [m.value for m in _ALL_METRICS])
    values = parse_section(table, STUDY_OPTIONS, section="study", path=source, text=text)
    choices = [m.value for m in Metric]
    if not isinstance(metrics_raw, list) or not metrics_raw or any(
            m not in choices for m in metrics_raw):
        raise InputError("study.metrics", f"study.metrics = {metrics_raw!r} must be a non-empty "
                                          f"list of {choices}")
    metrics = tuple(m for m in Metric if m.value in metrics_raw)
    method = Method(values["method"])
    params_raw = data.get("parameter", [])
    if not isinstance(params_raw, list) or not params_raw:
        raise InputError("parameter", "the study needs at least one [[parameter]] table")
    params = tuple(_parameter(t, i, method, source, text) for i, t in enumerate(params_raw))
    keys = [p.key for p in params]
    dup = next((k for k in keys if keys.count(k) > 1), None)
    if dup:
        raise InputError("parameter.key", f"parameter.key = {dup!r} is given twice")
    if method is Method.MORRIS and len(params) < 2:
        raise InputError("parameter", "method = \"morris\" needs at least 2 parameters")

    def resolve(name: str, value: str) -> Path:
        p = Path(value)
        if not p.is_absolute() and base is not None:
            p = base / p
        if not p.is_file():
            raise InputError(f"study.{name}", f"study.{name} = {value!r}: no such file ({p})")
        return p

    run = load_run_config(resolve("run", values["run"]) if values["run"] else None)
    if values["vehicle"]:
        vp = resolve("vehicle", values["vehicle"])
        try:
            vehicle_text = vp.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError("study.vehicle", f"study.vehicle: cannot read {vp}: {exc}") from exc
    else:
        vehicle_text = run.vehicle_text
    return StudyConfig(method=method, samples=values["samples"], seed=values["seed"],
                       surrogate=values["surrogate"], metrics=metrics, parameters=params,
                       run=run, vehicle_text=vehicle_text,
                       coverage_grid=tuple(values["coverage_grid"]), retries=values["retries"],
                       batch=values["batch"], best=values["best"], source=source, text=text)


def load_study_config(path: str | Path) -> StudyConfig:
    """Read and validate a study file (see :func:`parse_study_config`)."""
    p = Path(path)
    if not p.is_file():
        raise InputError("study", f"study file {str(p)!r} does not exist or is not a file")
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError("study", f"cannot read study file {str(p)!r}: {exc}") from exc
    return parse_study_config(text, source=str(p), base=p.parent)
