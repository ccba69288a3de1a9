"""Declared, validated options for TOML configuration files (OpenMDAO-style declarations).

A configuration section is declared as a tuple of :class:`Option`; :func:`parse_section` checks a
parsed TOML table against it: unknown keys, wrong types and out-of-range values are refused with
an :class:`~hypergap.validation.InputError` naming the dotted key, the value and the allowed
range, and, where known, the line of the file.  Values are converted from their edge units
(degrees, km, kPa) to SI and radians by the option's ``scale``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum

from hypergap.validation import InputError

__all__ = ["Kind", "Option", "find_line", "parse_section"]


class Kind(Enum):
    """Type of a configuration value."""

    FLOAT = "number"
    INT = "integer"
    BOOL = "boolean"
    STR = "string"
    FLOAT_PAIR = "pair of numbers [low, high]"
    FLOAT_LIST = "list of numbers"
    INT_PAIR = "pair of integers"


_EDGE_SUFFIXES = ("_deg", "_km", "_kpa", "_kw_m2")


@dataclass(frozen=True)
class Option:
    """One declared configuration key.

    Attributes
    ----------
    key : str
        Key in its TOML table.
    kind : Kind
        Expected type.
    default : object
        Default in edge units (as written in the file).
    lo, hi : float or None
        Allowed range in edge units (for pairs and lists: every entry).
    doc : str
        One-line description with the unit, for ``docs/configuration.md``.
    scale : float
        Factor from edge units to SI (e.g. ``pi/180`` for degrees, ``1000`` for km).
    choices : tuple of str
        Allowed values of a string option (empty: free text).
    """

    key: str
    kind: Kind
    default: object
    lo: float | None = None
    hi: float | None = None
    doc: str = ""
    scale: float = 1.0
    choices: tuple[str, ...] = ()

    @property
    def field(self) -> str:
        """Name of the SI value: the key without an edge-unit suffix (``_deg``, ``_km``,
        ``_kpa``, ``_kw_m2``), since the value is converted to radians, metres, pascals or
        W/m^2."""
        for suffix in _EDGE_SUFFIXES:
            if self.key.endswith(suffix):
                return self.key[: -len(suffix)]
        return self.key




def find_line(text: str | None, key: str) -> int | None:
    """Line number (1-based) where ``key`` is first assigned in TOML ``text``, if found."""
    if not text:
        return None
    leaf = key.rsplit(".", 1)[-1]
    pattern = re.compile(rf"^\s*{re.escape(leaf)}\s*=")
    for number, line in enumerate(text.splitlines(), start=1):
        if pattern.match(line):
            return number
    return None


def _where(path: str, text: str | None, key: str) -> str:
    line = find_line(text, key)
    return f" ({path}, line {line})" if line else (f" ({path})" if path else "")


def _range_text(opt: Option) -> str:
    lo = "-inf" if opt.lo is None else f"{opt.lo:g}"
    hi = "inf" if opt.hi is None else f"{opt.hi:g}"
    return f"[{lo}, {hi}]"


def _check_number(dotted: str, value, opt: Option, where: str, integer: bool) -> float | int:
    ok_type = isinstance(value, int) if integer else isinstance(value, int | float)
    if isinstance(value, bool) or not ok_type:
        want = "an integer" if integer else "a number"
        raise InputError(dotted, f"{dotted} = {value!r} must be {want}{where}")
    if value != value or (opt.lo is not None and value < opt.lo) or (  # NaN != NaN
            opt.hi is not None and value > opt.hi):
        raise InputError(
            dotted, f"{dotted} = {value!r} is outside the allowed range {_range_text(opt)}{where}"
        )
    return value


def _convert(dotted: str, value, opt: Option, where: str):
    kind = opt.kind
    if kind is Kind.FLOAT:
        return float(_check_number(dotted, value, opt, where, False)) * opt.scale
    if kind is Kind.INT:
        return int(_check_number(dotted, value, opt, where, True))
    if kind is Kind.BOOL:
        if not isinstance(value, bool):
            raise InputError(dotted, f"{dotted} = {value!r} must be true or false{where}")
        return value
    if kind is Kind.STR:
        if not isinstance(value, str):
            raise InputError(dotted, f"{dotted} = {value!r} must be a string{where}")
        if opt.choices and value not in opt.choices:
            raise InputError(
                dotted, f"{dotted} = {value!r} is not one of {list(opt.choices)}{where}"
            )
        return value
    if not isinstance(value, list):
        raise InputError(dotted, f"{dotted} = {value!r} must be a {kind.value}{where}")
    integer = kind is Kind.INT_PAIR
    if kind in (Kind.FLOAT_PAIR, Kind.INT_PAIR) and len(value) != 2:
        raise InputError(dotted, f"{dotted} = {value!r} must be a {kind.value}{where}")
    items = [_check_number(dotted, v, opt, where, integer) for v in value]
    if kind is Kind.FLOAT_PAIR and not items[0] < items[1]:
        raise InputError(dotted, f"{dotted} = {value!r} needs low < high{where}")
    if integer:
        return tuple(int(v) for v in items)
    return tuple(float(v) * opt.scale for v in items)


def parse_section(
    table: Mapping | None,
    options: tuple[Option, ...],
    *,
    section: str,
    path: str = "",
    text: str | None = None,
) -> dict[str, object]:
    """Validate one TOML table against its declared options; return SI values by field.

    Parameters
    ----------
    table : mapping or None
        The parsed TOML table (None: all defaults).
    options : tuple of Option
        Declarations.
    section : str
        Dotted name of the table, for messages.
    path, text : str
        File path and text, to quote the line of a bad key.

    Raises
    ------
    InputError
        Unknown key, wrong type or out-of-range value.
    """
    table = {} if table is None else table
    if not isinstance(table, Mapping):
        raise InputError(section, f"[{section}] must be a table{_where(path, text, section)}")
    known = {o.key: o for o in options}
    for key in table:
        if key not in known:
            dotted = f"{section}.{key}"
            raise InputError(
                dotted,
                f"unknown key {dotted}{_where(path, text, key)}; allowed keys in [{section}]: "
                + ", ".join(sorted(known)),
            )
    out: dict[str, object] = {}
    for opt in options:
        dotted = f"{section}.{opt.key}"
        value = table.get(opt.key, opt.default)
        where = _where(path, text, opt.key) if opt.key in table else " (default)"
        out[opt.field] = _convert(dotted, value, opt, where)
    return out
