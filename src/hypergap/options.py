"""Declared, validated options for TOML configuration files (OpenMDAO-style declarations).

A configuration section is declared as a tuple of :class:`Option`; :func:`parse_section` checks a
parsed TOML table against it: unknown keys, wrong types and out-of-range values are refused with
an :class:`~hypergap.validation.InputError` naming the dotted key, the value and the allowed
range, and, where known, the line of the file.  Values are converted from their edge units
(degrees, km, kPa) to SI and radians by the option's ``scale``.
"""

from __future__ import annotations

import errno
import math
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

from hypergap.validation import InputError

__all__ = [
    "MAX_TOML_DEPTH",
    "Kind",
    "Option",
    "find_line",
    "add_flag",
    "flag_value",
    "parse_section",
    "parse_toml",
    "parse_value",
    "read_toml_text",
]

#: Deepest nesting of arrays and tables accepted in a TOML file (hypergap's files need 4).
MAX_TOML_DEPTH = 16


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


def read_toml_text(path: str | Path, *, field: str, what: str = "file") -> str:
    """The UTF-8 text of a user's TOML file, or an InputError naming ``field`` and the path.

    Every way a path can fail to give text is refused with one line: missing, a folder,
    unreadable, a name longer than the file system allows (``ENAMETOOLONG``), not UTF-8 (a
    binary file).

    Parameters
    ----------
    path : str or Path
        The file.
    field : str
        Key or flag that named the file (``"config"``, ``"run.vehicle"`` ...).
    what : str
        Description used in the message (``"config file"``, ``"vehicle file"`` ...).
    """
    p = Path(path)
    shown = str(p) if len(str(p)) <= 200 else str(p)[:100] + "..." + str(p)[-40:]
    try:
        data = p.read_bytes()
    except OSError as exc:
        reason = {errno.ENOENT: "does not exist", errno.EISDIR: "is a folder, not a file",
                  errno.ENAMETOOLONG: "the path is longer than the file system allows",
                  errno.EACCES: "permission denied", errno.ENOTDIR: "a parent is not a folder",
                  }.get(exc.errno, exc.strerror or str(exc))
        raise InputError(field, f"{field}: cannot read {what} {shown!r}: {reason}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(field, f"{field}: {what} {shown!r} is not UTF-8 text (byte "
                                f"{exc.start}); is it a binary file?") from None


def _depth(value) -> int:
    """Nesting depth of arrays and tables (iterative: no recursion on hostile input)."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, Mapping):
            stack.extend((x, d + 1) for x in v.values())
        elif isinstance(v, list):
            stack.extend((x, d + 1) for x in v)
        else:
            deepest = max(deepest, d)
            continue
        deepest = max(deepest, d + 1)
        if deepest > MAX_TOML_DEPTH:
            break
    return deepest


def parse_toml(text: str, *, field: str, source: str) -> dict:
    """Parse TOML text with :mod:`tomllib` (never evaluated); InputError on any problem.

    Invalid syntax, NUL or other control characters, and nesting deeper than
    :data:`MAX_TOML_DEPTH` (which would exhaust the interpreter's recursion limit) are refused
    with one line naming ``field`` and ``source``.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(field, f"{source}: invalid TOML: {exc}") from None
    except RecursionError:
        raise InputError(field, f"{source}: invalid TOML: arrays or tables nested too deeply "
                                f"(at most {MAX_TOML_DEPTH} levels)") from None
    if _depth(data) > MAX_TOML_DEPTH:
        raise InputError(field, f"{source}: arrays or tables nested deeper than "
                                f"{MAX_TOML_DEPTH} levels")
    return data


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
    if line:
        return f" ({path}, line {line})" if path else f" (line {line})"
    return f" ({path})" if path else ""


def _range_text(opt: Option) -> str:
    def text(x: float) -> str:
        return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else f"{x:g}"

    lo = "-inf" if opt.lo is None else text(opt.lo)
    hi = "inf" if opt.hi is None else text(opt.hi)
    return f"[{lo}, {hi}]"


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_number(dotted: str, value, opt: Option, where: str, integer: bool) -> float | int:
    ok_type = isinstance(value, int) if integer else isinstance(value, int | float)
    if isinstance(value, bool) or not ok_type:
        want = "an integer" if integer else "a number"
        raise InputError(dotted, f"{dotted} = {_short(value)} must be {want}{where}")
    if isinstance(value, float) and not math.isfinite(value):
        raise InputError(dotted, f"{dotted} = {_short(value)} must be a finite number in "
                                 f"{_range_text(opt)}{where}")
    if (opt.lo is not None and value < opt.lo) or (opt.hi is not None and value > opt.hi):
        raise InputError(
            dotted,
            f"{dotted} = {_short(value)} is outside the allowed range {_range_text(opt)}{where}",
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
            raise InputError(dotted, f"{dotted} = {_short(value)} must be true or false{where}")
        return value
    if kind is Kind.STR:
        if not isinstance(value, str):
            raise InputError(dotted, f"{dotted} = {_short(value)} must be a string{where}")
        if opt.choices and value not in opt.choices:
            raise InputError(
                dotted, f"{dotted} = {_short(value)} is not one of {list(opt.choices)}{where}"
            )
        return value
    if not isinstance(value, list):
        raise InputError(dotted, f"{dotted} = {_short(value)} must be a {kind.value}{where}")
    integer = kind is Kind.INT_PAIR
    if kind in (Kind.FLOAT_PAIR, Kind.INT_PAIR) and len(value) != 2:
        raise InputError(dotted, f"{dotted} = {_short(value)} must be a {kind.value}{where}")
    items = [_check_number(dotted, v, opt, where, integer) for v in value]
    if kind is Kind.FLOAT_PAIR and not items[0] < items[1]:
        raise InputError(dotted, f"{dotted} = {_short(value)} needs low < high{where}")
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


def parse_value(opt: Option, value, *, name: str, where: str = ""):
    """Check one value against its declaration and convert it to SI (as in a TOML file).

    Parameters
    ----------
    opt : Option
        The declaration (type, range, edge unit).
    value : object
        The value as written (edge units).
    name : str
        Key or flag named in a message.
    where : str
        Suffix of a message, e.g. ``" (run.toml, line 3)"``.

    Raises
    ------
    InputError
        Wrong type, non-finite number or out-of-range value.
    """
    return _convert(name, value, opt, where)


_FLAG_PARSERS = {Kind.INT: int, Kind.FLOAT: float}


def add_flag(parser, flag: str, opt: Option, *, dotted: str | None, help: str | None = None,
             metavar: str | None = None) -> None:
    """Add a command-line flag declared by ``opt``.

    A numeric flag (:attr:`Kind.INT`, :attr:`Kind.FLOAT`) overrides the configuration key
    ``dotted``: it is read as text and checked by :func:`flag_value` with the key's
    declaration, so a flag and its configuration key share one type, range and unit (one
    declaration per option); its argparse default is None (not given).  A text flag
    (:attr:`Kind.STR`) takes the declared choices; one that overrides a configuration key also
    defaults to None (the key's value holds), one with no key (``dotted`` None, e.g. ``--out``)
    defaults to the declared default.
    """
    doc = help or opt.doc
    if opt.kind is Kind.STR:
        also = f"; overrides {dotted}" if dotted else ""
        parser.add_argument(flag, default=None if dotted else opt.default,
                            metavar=metavar if metavar or opt.choices else "TEXT",
                            choices=list(opt.choices) or None,
                            help=f"{doc}{also} (default {opt.default})".replace("%", "%%"))
        return
    if opt.kind not in _FLAG_PARSERS:
        raise TypeError(f"{dotted}: only integer, number and text options can be flags")
    if dotted is None:
        raise TypeError(f"{flag}: a numeric flag overrides a configuration key (dotted)")
    parser.add_argument(flag, default=None, metavar=metavar or opt.kind.name,
                        help=f"{doc}; overrides {dotted}, allowed {_range_text(opt)} "
                             f"(default {opt.default})".replace("%", "%%"))


def flag_value(text: str | None, opt: Option, *, flag: str, dotted: str):
    """The SI value of a flag added by :func:`add_flag` (None when the flag was not given).

    Raises
    ------
    InputError
        Text that is not an integer (or number), non-finite, or outside the key's range; the
        message names the flag, the value and the range, and the configuration key.
    """
    if text is None:
        return None
    where = f" (the range of {dotted})"
    try:
        value = _FLAG_PARSERS[opt.kind](str(text).strip())
    except ValueError:
        want = "an integer" if opt.kind is Kind.INT else "a number"
        raise InputError(flag, f"{flag} {_short(text)} must be {want} in "
                               f"{_range_text(opt)}{where}") from None
    return _convert(flag, value, opt, where)
