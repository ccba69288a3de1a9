"""Sample designs of a study and the vehicle file of each variant.

* ``lhs``: the project's optimized Latin hypercube (Audze--Eglajs criterion, the paper's
  Eq. 14; :func:`hypergap.surrogate.sampling.latin_hypercube`).
* ``grid``: the full factorial of each parameter's ``values`` (first parameter slowest).
* ``sobol``: Saltelli's extension of the Sobol sequence, ``N (d + 2)`` samples without
  second-order indices (Saltelli 2002, Comput. Phys. Commun. 145, 280; SALib
  ``SALib.sample.sobol``).
* ``morris``: ``N`` Morris trajectories of ``d + 1`` points on a 4-level grid (Morris 1991,
  Technometrics 33, 161; Campolongo, Cariboni & Saltelli 2007; SALib ``SALib.sample.morris``).

A variant's vehicle file is the base vehicle's text with the varied keys' lines rewritten (the
comments and every other line kept), and is then parsed by the vehicle parser, which checks
every value and every combination at build time.
"""

from __future__ import annotations

import itertools
import math
import re
import tomllib

import numpy as np

from hypergap.geometry import parse_vehicle_config
from hypergap.geometry.config import VehicleConfig
from hypergap.options import Kind
from hypergap.study.config import Method, StudyConfig, vehicle_option
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.validation import InputError

__all__ = ["MORRIS_LEVELS", "salib_problem", "sample_design", "set_toml_value",
           "variant_config", "variant_text"]

#: Levels of the Morris grid (Morris 1991 recommends an even p; 4 is SALib's default).
MORRIS_LEVELS = 4


def salib_problem(study: StudyConfig) -> dict:
    """The SALib problem dictionary (names and bounds) of a study."""
    return {"num_vars": len(study.parameters), "names": list(study.names),
            "bounds": [[p.low, p.high] for p in study.parameters]}


def sample_design(study: StudyConfig) -> np.ndarray:
    """The study's sample points, shape (n_samples, n_parameters), in the keys' units.

    Raises
    ------
    InputError
        ``lhs`` with fewer than 2 samples.
    """
    if study.method is Method.GRID:
        return np.array(list(itertools.product(*(p.values for p in study.parameters))),
                        dtype=float)
    if study.method is Method.LHS:
        if study.samples < 2:
            raise InputError("study.samples", f"study.samples = {study.samples} must be >= 2 "
                                              "for method = \"lhs\"")
        bounds = np.array([[p.low, p.high] for p in study.parameters])
        return latin_hypercube(study.samples, bounds, seed=study.seed).points
    problem = salib_problem(study)
    if study.method is Method.SOBOL:
        from SALib.sample import sobol

        return sobol.sample(problem, study.samples, calc_second_order=False,
                            seed=study.seed)
    from SALib.sample import morris

    return morris.sample(problem, study.samples, num_levels=MORRIS_LEVELS, seed=study.seed)


def _toml_value(key: str, value: float) -> str:
    if vehicle_option(key).kind is Kind.INT:
        if not float(value).is_integer():
            raise InputError(key, f"{key} = {value!r} must be an integer")
        return str(int(value))
    if not math.isfinite(value):
        raise InputError(key, f"{key} = {value!r} must be finite")
    return repr(float(value))


def set_toml_value(text: str, section: str, leaf: str, literal: str) -> str:
    """``text`` with ``section.leaf = literal`` (a TOML literal) assigned.

    An existing assignment keeps its comment; a key absent from its section is added under the
    section header; a missing section is appended.
    """
    lines = text.splitlines()
    header = re.compile(rf"^\s*\[\s*{re.escape(section)}\s*\]\s*(#.*)?$")
    assign = re.compile(rf"^(\s*{re.escape(leaf)}\s*=\s*)([^#]*?)(\s*#.*)?$")
    start = next((i for i, ln in enumerate(lines) if header.match(ln)), None)
    if start is None:
        lines += ["", f"[{section}]", f"{leaf} = {literal}"]
        return "\n".join(lines) + "\n"
    end = next((i for i in range(start + 1, len(lines))
                if lines[i].lstrip().startswith("[")), len(lines))
    for i in range(start + 1, end):
        m = assign.match(lines[i])
        if m:
            lines[i] = f"{m.group(1)}{literal}{m.group(3) or ''}"
            break
    else:
        lines.insert(start + 1, f"{leaf} = {literal}")
    return "\n".join(lines) + "\n"


def variant_text(base_text: str, values: dict[str, float]) -> str:
    """The base vehicle text with ``values`` (dotted key -> number) written into it."""
    text = base_text
    for key, value in values.items():
        section, leaf = key.split(".", 1)
        text = set_toml_value(text, section, leaf, _toml_value(key, value))
    return text


def variant_config(base_text: str, values: dict[str, float]) -> tuple[str, VehicleConfig]:
    """Variant text and its validated configuration (the vehicle parser checks the ranges).

    Raises
    ------
    InputError
        A value outside its key's range (from the vehicle parser).
    """
    text = variant_text(base_text, values)
    cfg = parse_vehicle_config(tomllib.loads(text), path="variant", text=text)
    for key, value in values.items():
        section, leaf = key.split(".", 1)
        opt = vehicle_option(key)
        got = getattr(getattr(cfg, section), opt.field)
        want = value * opt.scale
        if not math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-12):  # repr round-trips
            raise InputError(key, f"{key}: the variant file holds {got!r}, expected {want!r}")
    return text, cfg
