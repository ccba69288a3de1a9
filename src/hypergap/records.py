"""One serialization protocol for result dataclasses: JSON-able metadata plus named arrays.

A frozen dataclass that derives from :class:`Record` gets

- ``to_record() -> (meta, arrays)``: ``meta`` holds the scalar, string, enum and tuple fields
  (JSON-able; non-finite floats as the strings ``"inf"``, ``"-inf"``, ``"nan"``, since strict
  JSON has no such numbers) and a ``"__format__"`` stamp ``"ClassName/FORMAT_VERSION"``;
  ``arrays`` holds the :class:`numpy.ndarray` fields.  Fields that are themselves records
  (alone, in a tuple, or as the values of a mapping) nest: their metadata under the field name,
  their arrays under ``"field.key"`` (``"field.i.key"``, ``"field.name.key"``).
- ``from_record(meta, arrays)``: the inverse, driven by the field type hints; it raises
  :class:`StaleRecord` when the stamp is not the class's current one, so a cache written by an
  older layout is recomputed instead of misread.

A class whose layout changes bumps ``FORMAT_VERSION``.  A class with a field the generic rules
cannot express overrides both methods.  The stage cache of ``hypergap run``
(:mod:`hypergap.pipeline.runner`) stores every stage result this way; nothing is pickled.
"""

from __future__ import annotations

import math
import types
import typing
from collections.abc import Mapping
from dataclasses import fields
from enum import Enum
from typing import Any, ClassVar

import numpy as np

__all__ = ["FORMAT_KEY", "Record", "StaleRecord"]

#: Key of the format stamp in a record's metadata.
FORMAT_KEY = "__format__"
_NONFINITE = {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}


class StaleRecord(ValueError):
    """A stored record was written in another format (or is not a record of this class)."""


def _encode(value):
    """JSON-able form of a scalar, enum or nested tuple/list/mapping of them."""
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool | int | str) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else ("nan" if math.isnan(value) else
                                                   ("inf" if value > 0 else "-inf"))
    if isinstance(value, tuple | list):
        return [_encode(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): _encode(v) for k, v in value.items()}
    raise TypeError(f"cannot store a {type(value).__name__} in a record's metadata")


def _strip_optional(hint):
    """``X | None`` -> X (a record field may be None)."""
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return hint


def _decode(value, hint):
    """Inverse of :func:`_encode` for a field of type ``hint``."""
    if value is None:
        return None
    hint = _strip_optional(hint)
    origin = typing.get_origin(hint)
    if isinstance(hint, type) and issubclass(hint, Enum):
        return hint(value)
    if hint is float:
        return _NONFINITE[value] if isinstance(value, str) else float(value)
    if origin is tuple or hint is tuple:
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_decode(v, args[0]) for v in value)
        if args and len(args) == len(value):
            return tuple(_decode(v, a) for v, a in zip(value, args))
        return tuple(_decode_any(v) for v in value)
    if hint is Any or hint is object:
        return _decode_any(value)
    return value


def _decode_any(value):
    if isinstance(value, list):
        return tuple(_decode_any(v) for v in value)
    if isinstance(value, str) and value in _NONFINITE:
        return _NONFINITE[value]
    return value


def _sub(arrays: Mapping, prefix: str) -> dict:
    n = len(prefix) + 1
    return {k[n:]: v for k, v in arrays.items() if k.startswith(prefix + ".")}


def _record_type(hint):
    return isinstance(hint, type) and issubclass(hint, Record)


class Record:
    """Mixin of frozen result dataclasses: ``to_record`` / ``from_record`` (module docstring)."""

    #: Layout version of the class; bump it when the stored fields change.
    FORMAT_VERSION: ClassVar[int] = 1

    @classmethod
    def format_stamp(cls) -> str:
        """``"ClassName/FORMAT_VERSION"``, stored in the metadata and checked on load."""
        return f"{cls.__name__}/{cls.FORMAT_VERSION}"

    def to_record(self) -> tuple[dict, dict[str, np.ndarray]]:
        """``(meta, arrays)``: JSON-able metadata with the format stamp, and named arrays."""
        meta: dict = {FORMAT_KEY: self.format_stamp()}
        arrays: dict[str, np.ndarray] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                arrays[f.name] = value
            elif isinstance(value, Record):
                meta[f.name], sub = value.to_record()
                arrays.update({f"{f.name}.{k}": a for k, a in sub.items()})
            elif isinstance(value, tuple | list) and value and all(
                    isinstance(v, Record) for v in value):
                meta[f.name] = []
                for i, v in enumerate(value):
                    m, sub = v.to_record()
                    meta[f.name].append(m)
                    arrays.update({f"{f.name}.{i}.{k}": a for k, a in sub.items()})
            elif isinstance(value, Mapping) and value and all(
                    isinstance(v, Record) for v in value.values()):
                meta[f.name] = {}
                for k, v in value.items():
                    meta[f.name][k], sub = v.to_record()
                    arrays.update({f"{f.name}.{k}.{n}": a for n, a in sub.items()})
            else:
                meta[f.name] = _encode(value)
        return meta, arrays

    @classmethod
    def from_record(cls, meta: Mapping, arrays: Mapping[str, np.ndarray]):
        """Rebuild an instance from :meth:`to_record` output.

        Raises
        ------
        StaleRecord
            The metadata's format stamp is not this class's current one.
        """
        stamp = meta.get(FORMAT_KEY) if isinstance(meta, Mapping) else None
        if stamp != cls.format_stamp():
            raise StaleRecord(f"stored {stamp!r}, expected {cls.format_stamp()!r}")
        hints = typing.get_type_hints(cls)
        values = {}
        for f in fields(cls):
            if not f.init:
                continue
            hint = _strip_optional(hints[f.name])
            if f.name in arrays and f.name not in meta:
                values[f.name] = np.asarray(arrays[f.name])
                continue
            if f.name not in meta:
                continue  # a field with a default that the stored layout did not have
            raw = meta[f.name]
            args = typing.get_args(hint)
            if raw is not None and _record_type(hint):
                values[f.name] = hint.from_record(raw, _sub(arrays, f.name))
            elif (raw is not None and typing.get_origin(hint) is tuple and len(args) == 2
                  and args[1] is Ellipsis and _record_type(args[0])):
                values[f.name] = tuple(args[0].from_record(m, _sub(arrays, f"{f.name}.{i}"))
                                       for i, m in enumerate(raw))
            elif (raw and typing.get_origin(hint) in (Mapping, dict) and len(args) == 2
                  and _record_type(args[1])):
                values[f.name] = {k: args[1].from_record(m, _sub(arrays, f"{f.name}.{k}"))
                                  for k, m in raw.items()}
            else:
                values[f.name] = _decode(raw, hint)
        return cls(**values)
