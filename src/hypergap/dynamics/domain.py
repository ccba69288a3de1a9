"""Validity domains of coefficient models: ``variable -> (low, high)`` mappings
(:func:`normalize_domain`), shared by :class:`hypergap.dynamics.model.FlightModel` and the
full-model adapters of :mod:`hypergap.dynamics.full_adapter`."""

from __future__ import annotations

import types
from collections.abc import Mapping

import numpy as np

from hypergap.validation import InputError
from hypergap.vocabulary import VARIABLES

__all__ = ["normalize_domain"]


def _pair(name: str, value) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError) as exc:
        raise InputError(name, f"{name} must be a (low, high) pair, got {value!r}") from exc
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo > hi:
        raise InputError(name, f"{name} = ({lo}, {hi}) must be finite with low <= high")
    return lo, hi


def normalize_domain(domain) -> Mapping[str, tuple[float, float]]:
    """Turn a domain description into a read-only mapping ``variable -> (low, high)``.

    Accepted: ``None`` (empty), a mapping from variable names to pairs, an object with a
    ``bounds`` mapping, an object with one attribute per variable (a pair, or an object with
    ``low``/``high`` or ``lo``/``hi``), or an object with ``lower``/``upper`` sequences in the
    order of :data:`hypergap.vocabulary.VARIABLES`.
    """
    if domain is None:
        return types.MappingProxyType({})
    if isinstance(domain, Mapping):
        items = dict(domain)
    elif isinstance(getattr(domain, "bounds", None), Mapping):
        items = dict(domain.bounds)
    elif hasattr(domain, "lower") and hasattr(domain, "upper"):
        items = {v: (lo, hi) for v, lo, hi in zip(VARIABLES, domain.lower, domain.upper)}
    else:
        items = {}
        for v in VARIABLES:
            if not hasattr(domain, v):
                continue
            b = getattr(domain, v)
            if b is None:
                continue
            for lo_n, hi_n in (("low", "high"), ("lo", "hi"), ("lower", "upper")):
                if hasattr(b, lo_n) and hasattr(b, hi_n):
                    b = (getattr(b, lo_n), getattr(b, hi_n))
                    break
            items[v] = b
    out = {}
    for key, val in items.items():
        if key not in VARIABLES:
            raise InputError("domain", f"domain variable {key!r} is not one of {list(VARIABLES)}")
        if val is None:
            continue
        out[key] = _pair(f"domain.{key}", val)
    return types.MappingProxyType(out)
