"""Boundary-layer edge state of panels from their own inviscid pressure process.

Step 1 of :mod:`hypergap.aero.viscous` (the "local flat plate" of HABP-type codes: Gentry,
Smyth & Oliver, AFFDL-TR-73-159, 1973; the relations of NACA Report 1135), on flat arrays of
the live panels of one chunk of conditions, with the temporaries from a
:mod:`hypergap.aero.scratch` pool.
"""

from __future__ import annotations

import numpy as np

from hypergap.aero.pressure import PanelFlag
from hypergap.aero.scratch import FRESH
from hypergap.gasdynamics.newtonian import _pitot_ratio  # p_0' / p, Rayleigh pitot

__all__ = ["edge_state", "gather", "take"]


#: Pressure process class of each PanelFlag for the edge temperature (see _edge_state):
#: 0 isentropic from the freestream, 1 behind the attached oblique shock, 2 Newtonian,
#: 3 no friction (vacuum, failed).
_FLAG_CLASS = np.zeros(len(PanelFlag), dtype=np.int8)
_FLAG_CLASS[PanelFlag.WINDWARD_SHOCK] = 1
_FLAG_CLASS[[PanelFlag.DETACHED_NEWTONIAN, PanelFlag.WINDWARD_NEWTONIAN]] = 2
_FLAG_CLASS[[PanelFlag.VACUUM, PanelFlag.FAILED]] = 3


def edge_state(mach, gamma, cp, flags, ws=FRESH):
    """Edge state of the live panels (see the module docstring, step 1).

    Returns the flat indices ``idx`` of the live panels (p_e > 0, not vacuum or failed) in
    the broadcast shape ``shape`` of the inputs, grouped by pressure process (isentropic,
    shock, Newtonian), their condition rows ``idx // n`` (2-D shapes; else None), and on them
    p_e/p_inf, M_e^2, T_e/T_inf, the freestream M^2 and gamma.

    T_e from the panel's own process, without iteration: behind an attached oblique shock the
    static-temperature jump of its normal Mach component (NACA Report 1135, Eq. 94, a rational
    function); on expansion/parallel/shadowed panels isentropic from the freestream,
    (p_e/p_inf)^((gamma-1)/gamma); on Newtonian panels isentropic from the normal-shock total
    pressure, T_0 (p_e/p_0')^((gamma-1)/gamma).  M_e^2 = 2/(gamma-1) (T_0/T_e - 1).  Each law is
    evaluated on its own panels only (contiguous runs of the grouped panels); what depends on
    the condition alone (T_0, p_0') once per condition; the power laws as exp(e ln x).
    """
    mm = mach * mach
    shape = np.broadcast_shapes(cp.shape, np.shape(mm), np.shape(gamma), np.shape(flags))
    parts = _class_indices(np.broadcast_to(flags, shape).ravel())
    idx = np.concatenate(parts)
    rows = _rows(parts, shape) if len(shape) == 2 else None
    cpl = take(np.broadcast_to(cp, shape).ravel(), idx, ws)
    pe = np.multiply(cpl, gather((0.5 * gamma) * mm, idx, shape, rows, ws), out=ws.empty(idx.size))
    pe += 1.0
    if not np.all(pe > 0.0):  # p_e <= 0 without the vacuum flag (round-off): no friction there
        keep = pe > 0.0
        bounds = np.cumsum([0] + [p.size for p in parts])
        parts = [p[keep[b0:b1]] for p, b0, b1 in zip(parts, bounds[:-1], bounds[1:])]
        idx, cpl, pe = idx[keep], cpl[keep], pe[keep]
        rows = None if rows is None else rows[keep]
    n = idx.size
    n_iso, n_shock = parts[0].size, parts[1].size
    iso, shock, newt = slice(0, n_iso), slice(n_iso, n_iso + n_shock), slice(n_iso + n_shock, n)
    m2 = gather(mm, idx, shape, rows, ws)
    g = gather(gamma, idx, shape, rows, ws)
    t0 = _per_condition(_total_temperature_ratio, shape, idx, rows, ws, mm, gamma)  # T0/T_inf
    te = ws.empty(n)

    def sel(v, part):
        return v if np.ndim(v) == 0 else v[part]

    if n_iso:
        np.log(pe[iso], out=te[iso])
        te[iso] *= _isentropic_exponent(sel(g, iso))
        np.exp(te[iso], out=te[iso])
    if n_iso + n_shock < n:
        p0n = _per_condition(_pitot_ratio, shape, idx[newt],
                             None if rows is None else rows[newt], FRESH, mach, gamma)
        te[newt] = _power(pe[newt] / p0n, _isentropic_exponent(sel(g, newt))) * t0[newt]
    if n_shock:
        mark = ws.mark()
        gs = sel(g, shock)
        mn2 = np.multiply(m2[shock] if np.ndim(m2) else m2, cpl[shock],
                          out=ws.empty(n_shock))
        mn2 *= 0.25 * (gs + 1.0)
        mn2 += 1.0
        np.maximum(mn2, 1.0, out=mn2)  # M^2 sin^2(beta)
        t2 = np.multiply(mn2, 2.0 * gs, out=te[shock])
        t2 -= gs - 1.0
        t3 = np.multiply(mn2, gs - 1.0, out=ws.empty(n_shock))
        t3 += 2.0
        t2 *= t3
        mn2 *= (gs + 1.0) ** 2
        t2 /= mn2  # T2/T1
        ws.release(mark)
    me2 = np.divide(t0, te, out=t0)
    me2 -= 1.0
    me2 *= 2.0 / (g - 1.0)
    np.maximum(me2, 1e-12, out=me2)
    return idx, rows, shape, pe, me2, te, m2, g


#: The PanelFlag values of each pressure process class 0, 1, 2 (see _FLAG_CLASS).
_CLASS_FLAGS = tuple(tuple(int(f) for f in np.flatnonzero(_FLAG_CLASS == c)) for c in (0, 1, 2))


def _class_indices(flags) -> list[np.ndarray]:
    """Flat indices of the panels of each class 0, 1, 2 (ascending), from the int8 ``flags``
    by comparisons (one byte per element, no lookup-table gather)."""
    parts = []
    for values in _CLASS_FLAGS:
        mask = flags == values[0]
        for v in values[1:]:
            mask |= flags == v
        parts.append(np.flatnonzero(mask))
    return parts


#: Most conditions per chunk for which :func:`_rows` fills each row's run by a slice (a Python
#: loop over the rows); beyond, an integer division into the result.
_ROW_SLICES = 64


def _rows(parts, shape, ws=FRESH) -> np.ndarray:
    """``idx // shape[1]`` of the concatenated ascending ``parts`` (the result from ``ws``):
    for a few rows, each part's row runs from a binary search of the row starts, each filled
    by a slice (no integer division, no temporaries); else the division itself."""
    m, n = shape
    out = ws.empty(sum(p.size for p in parts), np.int64)
    if m > _ROW_SLICES:
        return np.floor_divide(np.concatenate(parts), n, out=out)
    starts = np.arange(m + 1, dtype=np.int64) * n
    pos = 0
    for p in parts:
        bounds = (np.searchsorted(p, starts) + pos).tolist()
        for r in range(m):
            out[bounds[r]:bounds[r + 1]] = r
        pos += p.size
    return out


def _total_temperature_ratio(m2, gamma):
    """T_0 / T = 1 + (gamma-1)/2 M^2."""
    return 1.0 + 0.5 * (gamma - 1.0) * m2


def _isentropic_exponent(gamma):
    """(gamma - 1) / gamma: T ratio = p ratio ^ this."""
    return (gamma - 1.0) / gamma


def _power(x, e):
    """x ** e for x > 0 as exp(e ln x), in place on ``x`` (a temporary)."""
    np.log(x, out=x)
    x *= e
    return np.exp(x, out=x)


def _per_condition(fn, shape, idx, rows, ws, *args):
    """``fn(*args)`` on the panels ``idx``: evaluated once per condition and gathered when the
    arguments are per condition (scalars or shape (m, 1)), else on the gathered panels."""
    if any(np.shape(a) == shape for a in args if np.ndim(a)):
        return fn(*(gather(a, idx, shape, rows) for a in args))
    v = fn(*args)
    return gather(v, idx, shape, rows, ws) if np.ndim(v) else np.full(idx.size, float(v))


def take(a, idx, ws=FRESH):
    """``a.take(idx)`` of a 1-D array into an array from ``ws``."""
    return a.take(idx, out=ws.empty(idx.size, a.dtype), mode="wrap")  # idx valid: no checks


def gather(a, idx, shape, rows=None, ws=FRESH):
    """Entries ``idx`` of ``a`` broadcast to ``shape`` (flat), without materializing
    per-condition arrays of shape (m, 1) (``rows``: ``idx // shape[1]`` if already known);
    scalars pass through."""
    a = np.asarray(a)
    if a.ndim == 0:
        return a
    if a.shape == shape:
        return take(a.ravel(), idx, ws)
    if len(shape) == 2 and a.shape == (shape[0], 1):
        return take(a.ravel(), idx // shape[1] if rows is None else rows, ws)
    return take(np.broadcast_to(a, shape).ravel(), idx, ws)
