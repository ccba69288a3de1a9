"""Reading a model file (``docs/model-file.md``) into a :class:`ModelFile`.

Reading uses :mod:`tomllib` only (the file is never evaluated as code); unknown formats, keys
or variables are refused with the line number and the name.  Version 1 files (no ``q_hat``
variable) still load.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from hypergap.options import parse_toml, read_toml_text
from hypergap.surrogate.correction import LocalCorrection
from hypergap.surrogate.modelfile_format import (
    CORRECTION_KEYS,
    FORMAT,
    FORMAT_CORRECTION,
    FORMATS,
    RATE_VARIABLE,
    TERM_KEYS,
    TOP_KEYS,
    VEHICLE_KEYS,
    ModelFile,
    domain_problem,
)
from hypergap.surrogate.polynomial import Polynomial
from hypergap.validation import InputError
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES, VehicleConstants

__all__ = ["loads_model_file", "read_model_file"]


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


def _read_terms(loc: _Locator, name: str, entries, rates_allowed: bool,
                table: str = "coefficients") -> tuple[Polynomial, Polynomial]:
    """The terms of one coefficient: (polynomial without q_hat, rate polynomial dC/dq_hat)."""
    section = f"{table}.{name}"
    if not isinstance(entries, list):
        raise loc.error(section, f"{section} must be an array of tables [[{section}]]",
                        loc.line_of(name, table))
    parts: tuple[tuple[list, list], tuple[list, list]] = (([], []), ([], []))
    for n, entry in enumerate(entries):
        hdr = loc.header_line(section, n)
        if not isinstance(entry, dict):
            raise loc.error(section, f"term {n + 1} of {section} must be a table", hdr)
        _check_keys(loc, entry, TERM_KEYS, f"{section}.", section, n)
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
    _check_keys(loc, data, TOP_KEYS, "", None)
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
    _check_keys(loc, veh, VEHICLE_KEYS, "vehicle.", "vehicle")
    vals = {}
    for key in VEHICLE_KEYS:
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
        problem = domain_problem(key, lo, hi)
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
    correction = None
    if "correction" in data:
        correction = _read_correction(loc, data["correction"], fmt)
    return ModelFile(name=name, vehicle=vehicle, coefficients=polys, domain=domain,
                     provenance=prov, rate_coefficients=rates, correction=correction)


def _read_correction(loc: _Locator, raw, fmt: str) -> LocalCorrection:
    """The ``[correction]`` table of a format-3 file (docs/model-file.md)."""
    line = loc.header_line("correction")
    if fmt != FORMAT_CORRECTION:
        raise loc.error("correction", f'[correction] needs format = "{FORMAT_CORRECTION}"',
                        line)
    if not isinstance(raw, dict):
        raise loc.error("correction", "correction must be a table", line)
    _check_keys(loc, raw, CORRECTION_KEYS + COEFFICIENT_NAMES, "correction.", "correction")
    vectors = {}
    for key in CORRECTION_KEYS:
        v = raw.get(key)
        kline = loc.line_of(key, "correction")
        if not isinstance(v, dict) or set(v) != set(VARIABLES):
            raise loc.error(f"correction.{key}", f"correction.{key} must be an inline table "
                                                 f"with the five variables "
                                                 f"{', '.join(VARIABLES)}", kline)
        vectors[key] = [_number(loc, v[n], f"correction.{key}.{n}", kline) for n in VARIABLES]
    polys = {}
    for key in COEFFICIENT_NAMES:
        if key in raw:
            polys[key], _ = _read_terms(loc, key, raw[key], False, table="correction")
    try:
        return LocalCorrection(vectors["center"], vectors["half_width"], vectors["ramp"], polys)
    except InputError as exc:
        raise loc.error(exc.field, str(exc), line) from None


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
