"""Writing a :class:`ModelFile` as TOML (``docs/model-file.md``, format ``hypergap-model/2``).

Writing is done by hand (no TOML writer dependency), atomically (temporary file plus
:func:`os.replace`), with ``repr`` floats so that a write/read round trip is exact.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from hypergap.fileio import atomic_write_text
from hypergap.surrogate.modelfile_format import (
    CORRECTION_KEYS,
    FORMAT,
    FORMAT_CORRECTION,
    RATE_VARIABLE,
    VARIABLE_UNITS,
    VEHICLE_KEYS,
    VEHICLE_UNITS,
    ModelFile,
)
from hypergap.validation import InputError
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES

__all__ = ["dumps_model_file", "write_model_file"]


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
    fmt = FORMAT if model.correction is None else FORMAT_CORRECTION
    lines = [f'format = "{fmt}"', f"name = {_string(model.name)}", "",
             "[vehicle]                 # SI units"]
    for key, unit in zip(VEHICLE_KEYS, VEHICLE_UNITS):
        lines.append(f"{key} = {_float(getattr(model.vehicle, key))}  # {unit}")
    lines += ["", "[domain]                  # validity range of each variable"]
    for key, (lo, hi) in model.domain.items():
        lines.append(f"{key} = [{_float(lo)}, {_float(hi)}]  # {VARIABLE_UNITS[key]}")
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
            lines += _term_tables(f"coefficients.{name}", poly, extra)
    if model.correction is not None:
        corr = model.correction
        lines += ["", "[correction]              # C += w(x) Q(u), u = (x - center) / half_width"]
        for key in CORRECTION_KEYS:
            inner = ", ".join(f"{v} = {_float(x)}" for v, x in zip(VARIABLES, getattr(corr, key)))
            lines.append(f"{key} = {{ {inner} }}")
        for name, poly in corr.coefficients.items():
            lines += _term_tables(f"correction.{name}", poly, {})
    if model.provenance:
        lines += ["", "[provenance]"]
        for key, v in model.provenance.items():
            lines.append(f"{_key(str(key))} = {_value(v)}")
    return "\n".join(lines) + "\n"


def _term_tables(section: str, poly, extra: Mapping) -> list[str]:
    """One ``[[section]]`` table per term of ``poly`` (``extra`` powers added to each)."""
    lines = []
    for term in poly.terms:
        lines += ["", f"[[{section}]]", f"c = {_float(term.coefficient)}"]
        powers = {**term.powers, **extra}
        if powers:
            inner = ", ".join(f"{k} = {int(p)}" for k, p in powers.items())
            lines.append(f"powers = {{ {inner} }}")
    return lines


def write_model_file(model: ModelFile, path: str | os.PathLike) -> Path:
    """Write ``model`` to ``path`` atomically (temporary file in the same directory, then
    :func:`os.replace`); a write/read round trip reproduces every float exactly.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return atomic_write_text(path, dumps_model_file(model))
