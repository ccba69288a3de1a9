"""The model file: a TOML description of a polynomial aero-propulsive model.

The surrogate stage writes it, the flight-model stage reads it, and a user can write one by hand
for a published curve fit.  The format (``format = "hypergap-model/2"``; version 1 files,
which have no rate variable, still load) is documented with a full example in
``docs/model-file.md``.

Version 2 adds the rate variable ``q_hat = q c_bar / (2 V)`` (docs/architecture.md, Frames and
signs): a term may carry ``q_hat = 1`` in its powers (quasi-steady rate derivatives are linear in
q_hat, so the allowed power range is [0, 1]).  Each coefficient is then C = P(x) + q_hat * P_q(x)
with P_q the rate derivative dC/dq_hat (e.g. Cm_q, CL_q), a polynomial in the five flight variables.

Reading uses :mod:`tomllib` only (the file is never evaluated as code); unknown formats, keys
or variables are refused with the line number and the name.
Writing is done by hand (no TOML writer dependency), atomically (temporary file plus
:func:`os.replace`), with ``repr`` floats so that a write/read round trip is exact.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from hypergap.atmosphere import MAX_ALTITUDE
from hypergap.fileio import atomic_write_text
from hypergap.options import parse_toml, read_toml_text
from hypergap.records import Record
from hypergap.surrogate.polynomial import Polynomial
from hypergap.validation import InputError
from hypergap.vocabulary import (
    COEFFICIENT_NAMES,
    VARIABLES,
    AeroCoefficients,
    VehicleConstants,
)

__all__ = ["DOMAIN_LIMITS", "FORMAT", "FORMATS", "RATE_VARIABLE", "ModelFile", "read_model_file",
           "write_model_file", "dumps_model_file", "loads_model_file"]

#: The format tag this module writes.
FORMAT = "hypergap-model/2"
#: The format tags this module reads (version 1 has no ``q_hat`` variable).
FORMATS = ("hypergap-model/1", FORMAT)
#: Name of the rate variable of format 2: q_hat = q c_bar / (2 V) [-].
RATE_VARIABLE = "q_hat"

_TOP_KEYS = ("format", "name", "vehicle", "domain", "coefficients", "provenance")
_VEHICLE_KEYS = ("mass", "pitch_inertia", "reference_area", "reference_length", "capture_area",
                 "thrust_offset")
_VEHICLE_UNITS = ("kg", "kg m^2", "m^2   (S)", "m     (c_bar)", "m^2   (S_cap)",
                  "m     (z_T in M_y = q S c_bar Cm + z_T T)")
_VARIABLE_UNITS = {"alpha": "rad", "delta_e": "rad", "mach": "-", "phi": "-", "altitude": "m"}
_TERM_KEYS = ("c", "powers")

#: Physical limits of each domain variable [SI, rad]: angles within a quarter turn, Mach above
#: zero (negative powers of Mach are allowed), phi not negative, the altitude inside the US
#: Standard Atmosphere 1976 range of :mod:`hypergap.atmosphere` (the flight model's air data).
DOMAIN_LIMITS: Mapping[str, tuple[float, float]] = MappingProxyType({
    "alpha": (-math.pi / 2, math.pi / 2),
    "delta_e": (-math.pi / 2, math.pi / 2),
    "mach": (0.0, math.inf),
    "phi": (0.0, math.inf),
    "altitude": (0.0, MAX_ALTITUDE),
})


def _domain_problem(key: str, lo: float, hi: float) -> str | None:
    """Why ``domain.key = [lo, hi]`` is not acceptable, or None."""
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        return f"domain.{key} = [{lo!r}, {hi!r}] must be finite with lower < upper"
    plo, phi_ = DOMAIN_LIMITS[key]
    low_bad = lo <= plo if key == "mach" else lo < plo
    if low_bad or hi > phi_:
        left = "(" if key == "mach" else "["
        unit = _VARIABLE_UNITS[key]
        return (f"domain.{key} = [{lo!r}, {hi!r}] {unit} is outside the physical limits "
                f"{left}{plo:.6g}, {phi_:.6g}] {unit}")
    return None


@dataclass(frozen=True)
class ModelFile(Record):
    """A complete polynomial model: vehicle constants, four coefficient polynomials, metadata.

    Attributes
    ----------
    name : str
        Model name.
    vehicle : VehicleConstants
        Mass, inertia and reference quantities (SI).
    coefficients : Mapping[str, Polynomial]
        One polynomial per coefficient, keys exactly ``CL, CD, Cm, CT``.
    domain : Mapping[str, tuple[float, float]]
        Validity range per variable (subset of :data:`VARIABLES`; may be empty) [SI, rad].
    provenance : Mapping[str, object]
        Free-form metadata (config hash, sample count, seed, metrics, date ...): TOML values
        (str, int, float, bool, lists and nested mappings of them).
    rate_coefficients : Mapping[str, Polynomial]
        Rate derivatives dC/dq_hat per coefficient (``Cm_q``, ``CL_q`` ...), polynomials in the
        five flight variables; the coefficient is C = P + q_hat P_q with
        q_hat = q c_bar / (2 V) [-].  Missing keys are identically zero (always the case for a
        version-1 file).
    """

    name: str
    vehicle: VehicleConstants
    coefficients: Mapping[str, Polynomial]
    domain: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    provenance: Mapping[str, object] = field(default_factory=dict)
    rate_coefficients: Mapping[str, Polynomial] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise InputError("name", f"name must be a string, got {type(self.name).__name__}")
        if not isinstance(self.vehicle, VehicleConstants):
            raise InputError("vehicle", "vehicle must be a VehicleConstants")
        coefs = dict(self.coefficients)
        if set(coefs) != set(COEFFICIENT_NAMES):
            raise InputError("coefficients", f"coefficients must have exactly the keys "
                                             f"{', '.join(COEFFICIENT_NAMES)}; got "
                                             f"{', '.join(sorted(coefs))}")
        for k, p in coefs.items():
            if not isinstance(p, Polynomial):
                raise InputError(f"coefficients.{k}", f"coefficients.{k} must be a Polynomial")
        dom = {}
        for k, v in dict(self.domain).items():
            if k not in VARIABLES:
                raise InputError(f"domain.{k}", f"unknown variable {k!r} in domain; allowed: "
                                                f"{', '.join(VARIABLES)}")
            lo, hi = (float(x) for x in v)
            problem = _domain_problem(k, lo, hi)
            if problem:
                raise InputError(f"domain.{k}", problem)
            dom[k] = (lo, hi)
        rates = dict(self.rate_coefficients)
        for k, p in rates.items():
            if k not in COEFFICIENT_NAMES:
                raise InputError("rate_coefficients", f"rate_coefficients key {k!r} is not one "
                                                      f"of {', '.join(COEFFICIENT_NAMES)}")
            if not isinstance(p, Polynomial):
                raise InputError(f"rate_coefficients.{k}",
                                 f"rate_coefficients.{k} must be a Polynomial")
        object.__setattr__(self, "coefficients",
                           MappingProxyType({k: coefs[k] for k in COEFFICIENT_NAMES}))
        object.__setattr__(self, "rate_coefficients", MappingProxyType(
            {k: rates.get(k, Polynomial.zero()) for k in COEFFICIENT_NAMES}))
        object.__setattr__(self, "domain",
                           MappingProxyType({k: dom[k] for k in VARIABLES if k in dom}))
        object.__setattr__(self, "provenance", MappingProxyType(dict(self.provenance)))

    @property
    def has_rate_terms(self) -> bool:
        """Whether any coefficient depends on q_hat (a version-2 feature)."""
        return any(p.n_terms for p in self.rate_coefficients.values())

    def evaluate(self, alpha, delta_e, mach, phi, altitude, q_hat=0.0) -> AeroCoefficients:
        """The four coefficients at the given flight conditions (broadcast).

        Parameters
        ----------
        alpha, delta_e : array_like
            Angle of attack and elevon deflection [rad].
        mach, phi : array_like
            Mach number and equivalence ratio [-].
        altitude : array_like
            Geometric altitude [m].
        q_hat : array_like
            Non-dimensional pitch rate q c_bar / (2 V) [-], positive nose up; default 0.
        """
        args = (alpha, delta_e, mach, phi, altitude)
        vals = []
        for k in COEFFICIENT_NAMES:
            v = self.coefficients[k].evaluate(*args)
            rate = self.rate_coefficients[k]
            if rate.n_terms:
                v = v + np.asarray(q_hat) * rate.evaluate(*args)
            vals.append(v)
        return AeroCoefficients(*vals)

    def gradient(self, alpha, delta_e, mach, phi, altitude, q_hat=0.0) -> np.ndarray:
        """Exact partial derivatives w.r.t. the five flight variables at fixed q_hat, shape
        ``(4, ..., 5)`` (coefficient, points, variable)."""
        args = (alpha, delta_e, mach, phi, altitude)
        out = []
        for k in COEFFICIENT_NAMES:
            g = self.coefficients[k].gradient(*args)
            rate = self.rate_coefficients[k]
            if rate.n_terms:
                g = g + np.asarray(q_hat)[..., None] * rate.gradient(*args)
            out.append(g)
        return np.stack(np.broadcast_arrays(*out))

    def rate_derivatives(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """dC/dq_hat of (CL, CD, Cm, CT), shape ``(4, ...)`` [-] (exact: C is linear in q_hat)."""
        args = (alpha, delta_e, mach, phi, altitude)
        return np.stack(np.broadcast_arrays(
            *(self.rate_coefficients[k].evaluate(*args) for k in COEFFICIENT_NAMES)))

    def in_domain(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Boolean mask of the points inside every range of :attr:`domain` (broadcast)."""
        args = dict(zip(VARIABLES, np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (alpha, delta_e, mach, phi, altitude)))))
        mask = np.ones(args["alpha"].shape, dtype=bool)
        for k, (lo, hi) in self.domain.items():
            mask &= (args[k] >= lo) & (args[k] <= hi)
        return mask


# ----------------------------------------------------------------------------------------------
# reading
# ----------------------------------------------------------------------------------------------

class _Locator:
    """Find the line of a key in the TOML text (for error messages)."""

    _HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*(\]\]?)")

    def __init__(self, text: str, source: str) -> None:
        self.lines = text.splitlines()
        self.source = source
        # (line index, header name, is array-of-tables)
        self.headers = []
        for i, line in enumerate(self.lines):
            m = self._HEADER.match(line)
            if m:
                name = re.sub(r"\s*\.\s*", ".", m.group(2)).replace('"', "")
                self.headers.append((i, name, m.group(1) == "[["))

    def _block(self, section: str | None, occurrence: int = 0) -> tuple[int, int]:
        if section is None:
            end = self.headers[0][0] if self.headers else len(self.lines)
            return 0, end
        seen = -1
        for n, (i, name, _) in enumerate(self.headers):
            if name == section:
                seen += 1
                if seen == occurrence:
                    end = self.headers[n + 1][0] if n + 1 < len(self.headers) else len(self.lines)
                    return i, end
        return 0, len(self.lines)

    def line_of(self, word: str, section: str | None = None, occurrence: int = 0) -> int | None:
        """1-based line of ``word`` (as a key, else as a word) inside a section block."""
        start, end = self._block(section, occurrence)
        key_re = re.compile(r"^\s*\"?" + re.escape(word) + r"\"?\s*=")
        word_re = re.compile(r"(?<![\w-])\"?" + re.escape(word) + r"\"?(?![\w-])")
        for pattern in (key_re, word_re):
            for i in range(start, end):
                code = self.lines[i].split("#", 1)[0]
                if pattern.search(code):
                    return i + 1
        for pattern in (key_re, word_re):
            for i, line in enumerate(self.lines):
                if pattern.search(line.split("#", 1)[0]):
                    return i + 1
        return None

    def header_line(self, section: str, occurrence: int = 0) -> int | None:
        seen = -1
        for i, name, _ in self.headers:
            if name == section:
                seen += 1
                if seen == occurrence:
                    return i + 1
        return None

    def error(self, fieldname: str, message: str, line: int | None) -> InputError:
        where = f"{self.source}:{line}" if line is not None else f"{self.source}"
        return InputError(fieldname, f"{where}: {message}")


def _number(loc: _Locator, value, fieldname: str, line: int | None) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise loc.error(fieldname, f"{fieldname} must be a number, got {value!r}", line)
    if not math.isfinite(float(value)):
        raise loc.error(fieldname, f"{fieldname} = {value!r} must be finite", line)
    return float(value)


def _check_keys(loc: _Locator, table: Mapping, allowed, where: str, section: str | None,
                occurrence: int = 0) -> None:
    for key in table:
        if key not in allowed:
            raise loc.error(f"{where}{key}" if where else key,
                            f"unknown key {key!r}" + (f" in [{section}]" if section else "")
                            + f"; allowed: {', '.join(allowed)}",
                            loc.line_of(key, section, occurrence))


def _read_terms(loc: _Locator, name: str, entries, rates_allowed: bool
                ) -> tuple[Polynomial, Polynomial]:
    """The terms of one coefficient: (polynomial without q_hat, rate polynomial dC/dq_hat)."""
    section = f"coefficients.{name}"
    if not isinstance(entries, list):
        raise loc.error(section, f"{section} must be an array of tables [[{section}]]",
                        loc.line_of(name, "coefficients"))
    parts: tuple[tuple[list, list], tuple[list, list]] = (([], []), ([], []))
    for n, entry in enumerate(entries):
        hdr = loc.header_line(section, n)
        if not isinstance(entry, dict):
            raise loc.error(section, f"term {n + 1} of {section} must be a table", hdr)
        _check_keys(loc, entry, _TERM_KEYS, f"{section}.", section, n)
        if "c" not in entry:
            raise loc.error(f"{section}.c", f"term {n + 1} of {section} has no coefficient 'c'",
                            hdr)
        c_line = loc.line_of("c", section, n)
        coef = _number(loc, entry["c"], f"{section}.c", c_line)
        powers = entry.get("powers", {})
        p_line = loc.line_of("powers", section, n)
        if not isinstance(powers, dict):
            raise loc.error(f"{section}.powers", f"powers of term {n + 1} of {section} must be "
                                                 f"an inline table like {{ alpha = 1 }}", p_line)
        row = [0] * len(VARIABLES)
        rate = 0
        for var, p in powers.items():
            if var == RATE_VARIABLE:
                rate = _rate_power(loc, section, n, p, rates_allowed)
                continue
            if var not in VARIABLES:
                raise loc.error(f"{section}.powers.{var}",
                                f"unknown variable {var!r} in term {n + 1} of {section}; "
                                f"allowed: {', '.join(_allowed_variables(rates_allowed))}",
                                loc.line_of(var, section, n))
            if isinstance(p, bool) or not isinstance(p, int):
                raise loc.error(f"{section}.powers.{var}",
                                f"power of {var} in term {n + 1} of {section} must be an "
                                f"integer, got {p!r}", loc.line_of(var, section, n))
            if p < 0 and var != "mach":
                raise loc.error(f"{section}.powers.{var}",
                                f"power of {var} = {p} in term {n + 1} of {section} is outside "
                                f"the allowed range [0, inf) (only mach may be negative)",
                                loc.line_of(var, section, n))
            row[VARIABLES.index(var)] = p
        parts[rate][0].append(coef)
        parts[rate][1].append(row)
    out = []
    for coefs, rows in parts:
        try:
            out.append(Polynomial(np.asarray(coefs, dtype=float),
                                  np.asarray(rows, dtype=np.int64).reshape(-1, len(VARIABLES))))
        except InputError as exc:
            raise loc.error(section, f"{section}: {exc}", loc.header_line(section)) from None
    return out[0], out[1]


def _allowed_variables(rates_allowed: bool) -> tuple[str, ...]:
    return VARIABLES + ((RATE_VARIABLE,) if rates_allowed else ())


def _rate_power(loc: _Locator, section: str, n: int, p, rates_allowed: bool) -> int:
    line = loc.line_of(RATE_VARIABLE, section, n)
    where = f"{section}.powers.{RATE_VARIABLE}"
    if not rates_allowed:
        raise loc.error(where, f"variable {RATE_VARIABLE!r} in term {n + 1} of {section} needs "
                               f'format = "{FORMAT}" (format 1 has no rate variable)', line)
    if isinstance(p, bool) or not isinstance(p, int) or p not in (0, 1):
        raise loc.error(where, f"power of {RATE_VARIABLE} = {p!r} in term {n + 1} of {section} "
                               f"is outside the allowed range [0, 1] (quasi-steady rate terms "
                               f"are linear in q_hat)", line)
    return p


def loads_model_file(text: str, source: str = "<model file>") -> ModelFile:
    """Parse the text of a model file (see :func:`read_model_file`)."""
    loc = _Locator(text, source)
    data = parse_toml(text, field="model file", source=source)
    _check_keys(loc, data, _TOP_KEYS, "", None)
    fmt = data.get("format")
    if fmt is None:
        raise loc.error("format", f"missing format = \"{FORMAT}\"", None)
    if fmt not in FORMATS:
        raise loc.error("format", f"format = {fmt!r} is not supported; expected one of "
                                  f"{', '.join(repr(f) for f in FORMATS)}",
                        loc.line_of("format"))
    rates_allowed = fmt != FORMATS[0]
    name = data.get("name", "")
    if not isinstance(name, str):
        raise loc.error("name", f"name must be a string, got {name!r}", loc.line_of("name"))
    # vehicle
    veh = data.get("vehicle")
    if not isinstance(veh, dict):
        raise loc.error("vehicle", "missing [vehicle] table", None)
    _check_keys(loc, veh, _VEHICLE_KEYS, "vehicle.", "vehicle")
    vals = {}
    for key in _VEHICLE_KEYS:
        if key not in veh:
            if key == "thrust_offset":
                continue
            raise loc.error(f"vehicle.{key}", f"missing vehicle.{key}",
                            loc.header_line("vehicle"))
        vals[key] = _number(loc, veh[key], f"vehicle.{key}", loc.line_of(key, "vehicle"))
    try:
        vehicle = VehicleConstants(**vals)
    except InputError as exc:
        key = exc.field.split(".")[-1]
        raise loc.error(exc.field, str(exc), loc.line_of(key, "vehicle")) from None
    # domain
    dom_raw = data.get("domain", {})
    if not isinstance(dom_raw, dict):
        raise loc.error("domain", "domain must be a table", loc.line_of("domain"))
    domain = {}
    for key, v in dom_raw.items():
        line = loc.line_of(key, "domain")
        if key not in VARIABLES:
            raise loc.error(f"domain.{key}", f"unknown variable {key!r} in [domain]; allowed: "
                                             f"{', '.join(VARIABLES)}", line)
        if not isinstance(v, list) or len(v) != 2:
            raise loc.error(f"domain.{key}", f"domain.{key} must be [lower, upper]", line)
        lo = _number(loc, v[0], f"domain.{key}", line)
        hi = _number(loc, v[1], f"domain.{key}", line)
        problem = _domain_problem(key, lo, hi)
        if problem:
            raise loc.error(f"domain.{key}", problem, line)
        domain[key] = (lo, hi)
    # coefficients
    coefs_raw = data.get("coefficients")
    if not isinstance(coefs_raw, dict):
        raise loc.error("coefficients", "missing coefficient tables [[coefficients.CL]] ...",
                        None)
    _check_keys(loc, coefs_raw, COEFFICIENT_NAMES, "coefficients.", "coefficients")
    polys, rates = {}, {}
    for key in COEFFICIENT_NAMES:
        if key not in coefs_raw:
            raise loc.error(f"coefficients.{key}", f"missing [[coefficients.{key}]] terms "
                                                   f"(write {key} = [] for an identically zero "
                                                   f"coefficient)", None)
        polys[key], rates[key] = _read_terms(loc, key, coefs_raw[key], rates_allowed)
    prov = data.get("provenance", {})
    if not isinstance(prov, dict):
        raise loc.error("provenance", "provenance must be a table", loc.line_of("provenance"))
    return ModelFile(name=name, vehicle=vehicle, coefficients=polys, domain=domain,
                     provenance=prov, rate_coefficients=rates)


def read_model_file(path: str | os.PathLike) -> ModelFile:
    """Read and validate a model file.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file.

    Returns
    -------
    ModelFile

    Raises
    ------
    InputError
        On a file that cannot be read (missing, a folder, a name too long, not UTF-8), invalid
        or too deeply nested TOML, an unknown format, an unknown key or variable, a
        non-integer power, a missing table, a domain outside :data:`DOMAIN_LIMITS`; the
        message starts with ``path:line`` and names the offending key.
    """
    p = Path(path)
    return loads_model_file(read_toml_text(p, field="model file", what="model file"), str(p))


# ----------------------------------------------------------------------------------------------
# writing
# ----------------------------------------------------------------------------------------------

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    return k if _BARE_KEY.match(k) else _string(k)


def _string(s: str) -> str:
    out = ['"']
    for ch in s:
        o = ord(ch)
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif o < 0x20 or o == 0x7F:
            out.append(f"\\u{o:04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _float(x: float) -> str:
    x = float(x)
    if not math.isfinite(x):
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    return repr(x)


def _value(v) -> str:
    if isinstance(v, bool | np.bool_):
        return "true" if v else "false"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        return _float(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, Mapping):
        if not v:
            return "{}"
        return "{ " + ", ".join(f"{_key(str(k))} = {_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list | tuple | np.ndarray):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise InputError("provenance", f"cannot write a value of type {type(v).__name__} to TOML")


def dumps_model_file(model: ModelFile) -> str:
    """The text of the model file for ``model`` (the format of ``docs/model-file.md``)."""
    lines = [f'format = "{FORMAT}"', f"name = {_string(model.name)}", "",
             "[vehicle]                 # SI units"]
    for key, unit in zip(_VEHICLE_KEYS, _VEHICLE_UNITS):
        lines.append(f"{key} = {_float(getattr(model.vehicle, key))}  # {unit}")
    lines += ["", "[domain]                  # validity range of each variable"]
    for key, (lo, hi) in model.domain.items():
        lines.append(f"{key} = [{_float(lo)}, {_float(hi)}]  # {_VARIABLE_UNITS[key]}")
    lines.append("")
    lines.append("# one table per term: coefficient c and integer powers of the variables "
                 "alpha [rad],")
    lines.append("# delta_e [rad], mach [-], phi [-], altitude [m], q_hat = q c_bar / (2 V) [-];")
    lines.append("# no powers = constant")
    empty = [n for n in COEFFICIENT_NAMES
             if model.coefficients[n].n_terms == 0 and model.rate_coefficients[n].n_terms == 0]
    if empty:
        lines += ["", "[coefficients]"] + [f"{n} = []  # identically zero" for n in empty]
    for name in COEFFICIENT_NAMES:
        for poly, extra in ((model.coefficients[name], {}),
                            (model.rate_coefficients[name], {RATE_VARIABLE: 1})):
            for term in poly.terms:
                lines += ["", f"[[coefficients.{name}]]", f"c = {_float(term.coefficient)}"]
                powers = {**term.powers, **extra}
                if powers:
                    inner = ", ".join(f"{k} = {int(p)}" for k, p in powers.items())
                    lines.append(f"powers = {{ {inner} }}")
    if model.provenance:
        lines += ["", "[provenance]"]
        for key, v in model.provenance.items():
            lines.append(f"{_key(str(key))} = {_value(v)}")
    return "\n".join(lines) + "\n"


def write_model_file(model: ModelFile, path: str | os.PathLike) -> Path:
    """Write ``model`` to ``path`` atomically (temporary file in the same directory, then
    :func:`os.replace`); a write/read round trip reproduces every float exactly.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return atomic_write_text(path, dumps_model_file(model))
