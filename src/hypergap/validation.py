"""Input validation shared by every layer.

Every check raises :class:`InputError` (a :class:`ValueError`) whose message names the field,
the offending value and the allowed range, as the developers' guide asks.  In vectorized calls
the message says how many entries are bad and quotes the first one.

Two kinds of expected error are kept apart, because they call for different responses:

- :class:`InputError`: the caller's input is wrong (fix the input; the CLI exits with status 2);
- :class:`StageFailure`: the input is valid but a computation cannot complete on it (no trim,
  an infeasible ascent, an ill-posed robust-control problem); the pipeline records it in
  ``results.json`` and the report and goes on with the stages that do not need it (the CLI
  exits with status 3).

Any other exception is a bug and is never caught to be turned into either.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

__all__ = [
    "InputError",
    "OutputError",
    "StageFailure",
    "TrimInfeasible",
    "as_enum",
    "check_array",
    "check_choice",
    "check_finite",
    "check_range",
    "readonly",
]


class InputError(ValueError):
    """Invalid user or caller input.

    Parameters
    ----------
    field : str
        Name of the offending field (config key or argument name).
    message : str
        Full human-readable message; it names the value and the allowed range.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field


class OutputError(InputError):
    """An output cannot be written (``--out`` under a file, an unwritable folder, a folder in
    use by another hypergap process, a full disk).  The message starts with "cannot write".

    Parameters
    ----------
    field : str
        The path (or option, e.g. ``"--out"``) concerned.
    message : str
        Full message.
    """


class StageFailure(Exception):
    """A computation on valid input that could not complete (numerical infeasibility).

    Not an :class:`InputError` (nor a :class:`ValueError`): catching bad input must not catch
    it, and catching it must not hide bad input or bugs.

    Parameters
    ----------
    message : str
        Why the computation could not complete, with the values that matter.
    field : str
        What the failure is about (an argument or config key), ``""`` if nothing specific.
    """

    def __init__(self, message: str, *, field: str = "") -> None:
        super().__init__(message)
        self.field = field
        self.reason = message

    def __reduce__(self):
        # a failure travels back from a worker process as a value: rebuilt with its
        # attributes whatever the subclass's constructor signature (IllPosedError(field, ...))
        return _rebuild_failure, (type(self), self.reason, self.__dict__.copy())


def _rebuild_failure(cls: type, reason: str, attributes: dict) -> StageFailure:
    """A pickled :class:`StageFailure` of type ``cls`` (its ``__reduce__``)."""
    exc = cls.__new__(cls)
    Exception.__init__(exc, reason)
    exc.__dict__.update(attributes)
    return exc


class TrimInfeasible(StageFailure):
    """No trim (or no stabilizing design on it) exists at a required flight condition."""


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _as_float_array(name: str, value) -> np.ndarray:
    """``value`` as a float array; booleans, strings, bytes, None and other non-numbers are
    refused by name (``np.asarray(True, float)`` is 1.0 and ``float("3")`` is 3.0, which would
    let a flag or a text through a numeric check)."""
    if isinstance(value, bool | np.bool_ | str | bytes | np.str_ | np.bytes_) or value is None:
        raise InputError(name, f"{name} = {value!r} must be a number, not "
                               f"{type(value).__name__}")
    if isinstance(value, list | tuple):
        # np.asarray([True, 2.0]) is [1.0, 2.0]: a flag inside a list would pass as a number
        flag = _first_bool(value)
        if flag is not None:
            raise InputError(name, f"{name} = {value!r} must hold numbers only; it holds the "
                                   f"boolean {flag!r}")
    try:
        arr = np.asarray(value)
    except ValueError as exc:  # ragged nested sequences
        raise InputError(name, f"{name} must be a number or an array of numbers: {exc}"
                         ) from None
    if arr.dtype.kind not in "iuf":
        raise InputError(name, f"{name} = {value!r} must be a number or an array of numbers, "
                               f"not {arr.dtype.name} data")
    return arr.astype(float, copy=False)


def _first_bool(items):
    """The first boolean inside nested lists/tuples ``items``, or ``None``."""
    for item in items:
        if isinstance(item, bool | np.bool_):
            return item
        if isinstance(item, list | tuple):
            found = _first_bool(item)
            if found is not None:
                return found
    return None


def _bound_text(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool) -> str:
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    lo_s = "-inf" if lo is None else _fmt(lo)
    hi_s = "inf" if hi is None else _fmt(hi)
    return f"{left}{lo_s}, {hi_s}{right}"


def check_range(
    name: str,
    value,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
):
    """Check that ``value`` (scalar or array) lies in a range; return it as float or array.

    Parameters
    ----------
    name : str
        Field name used in the error message.
    value : float or array_like
        Value(s) to check. NaN is always rejected; so is infinity on an unbounded side
        (``None`` means "any finite value"). Only a closed bound at infinity
        (``hi=np.inf, hi_open=False``) admits an infinite value.
    lo, hi : float or None
        Bounds; ``None`` means unbounded.
    lo_open, hi_open : bool
        Whether the bound itself is excluded.
    unit : str
        Unit appended to the message, e.g. ``"m"``.

    Returns
    -------
    float or numpy.ndarray
        ``float`` for scalar input, a float array otherwise.

    Raises
    ------
    InputError
        If any entry is NaN, infinite or outside the range, or the value is not a number
        (booleans and strings are refused, not converted, also inside lists).
    """
    if type(value) is float or type(value) is np.float64:  # noqa: E721  (not bool, not int)
        # the one-point calls of the trim and simulation loops: the same test on a float
        x = float(value)
        if (x == x and not (hi is None and x == np.inf) and not (lo is None and x == -np.inf)
                and (lo is None or (x > lo if lo_open else x >= lo))
                and (hi is None or (x < hi if hi_open else x <= hi))):
            return x
    arr = _as_float_array(name, value)
    bad = np.isnan(arr)
    # an unbounded side (None) means "any finite value"; infinity is admitted only by an
    # explicit closed bound at infinity (e.g. transition_reynolds = inf: never transition)
    if hi is None:
        bad |= arr == np.inf
    if lo is None:
        bad |= arr == -np.inf
    if lo is not None:
        bad |= (arr <= lo) if lo_open else (arr < lo)
    if hi is not None:
        bad |= (arr >= hi) if hi_open else (arr > hi)
    if np.any(bad):
        rng = _bound_text(lo, hi, lo_open, hi_open)
        u = f" {unit}" if unit else ""
        if arr.ndim == 0:
            msg = f"{name} = {_fmt(float(arr))}{u} is outside the allowed range {rng}{u}"
            if not np.isfinite(arr):
                msg += " (it must be finite)"
        else:
            first = float(arr[bad].ravel()[0])
            msg = (
                f"{name}: {int(np.count_nonzero(bad))} of {arr.size} entries outside the "
                f"allowed range {rng}{u}; first is {_fmt(first)}"
            )
        raise InputError(name, msg)
    return float(arr) if arr.ndim == 0 else arr


def check_finite(name: str, value):
    """Reject NaN or infinite entries and non-numbers; return the float array (or float)."""
    arr = _as_float_array(name, value)
    bad = ~np.isfinite(arr)
    if np.any(bad):
        if arr.ndim == 0:
            raise InputError(name, f"{name} = {float(arr)} must be finite")
        first = float(arr[bad].ravel()[0])
        raise InputError(
            name,
            f"{name}: {int(np.count_nonzero(bad))} of {arr.size} entries are not finite; "
            f"first is {first}",
        )
    return float(arr) if arr.ndim == 0 else arr


def check_array(name: str, value, *, ndim: int | None = None, shape: tuple | None = None):
    """Convert to a float array and check its dimensions (``-1`` in ``shape`` is free);
    booleans, strings and other non-numbers are refused."""
    arr = _as_float_array(name, value)
    if ndim is not None and arr.ndim != ndim:
        raise InputError(name, f"{name} must be a {ndim}-D array, got shape {arr.shape}")
    if shape is not None:
        if arr.ndim != len(shape) or any(s not in (-1, a) for s, a in zip(shape, arr.shape)):
            want = "(" + ", ".join("n" if s == -1 else str(s) for s in shape) + ")"
            raise InputError(name, f"{name} must have shape {want}, got {arr.shape}")
    return arr


def check_choice(name: str, value, choices: Iterable):
    """Check membership in a finite set of allowed values."""
    options = list(choices)
    if value not in options:
        raise InputError(name, f"{name} = {value!r} is not one of {options}")
    return value



def readonly(value, *, copy: bool = True) -> np.ndarray:
    """A read-only float-or-int array for a frozen result (a copy unless ``copy=False``).

    ``copy=False`` freezes an array the caller has just created and owns.
    """
    arr = np.array(value, copy=True) if copy else np.asarray(value)
    arr.setflags(write=False)
    return arr


def as_enum(name: str, value, enum_type):
    """``enum_type(value)`` (member or value), or an InputError naming the allowed values."""
    if isinstance(value, enum_type):
        return value
    try:
        return enum_type(value)
    except ValueError:
        allowed = [m.value for m in enum_type]
        raise InputError(name, f"{name} = {value!r} is not one of {allowed}") from None
