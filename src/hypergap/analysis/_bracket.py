"""Outward root bracketing along one axis, then Brent refinement (shared by the boundary searches).

A scalar criterion f(d) of the deviation d from a design point is positive inside the region
(stable, certified, ...), non-positive outside and NaN where it cannot be evaluated (no trim).
It is sampled outward in steps of ``step`` in both directions until it changes sign, and the
root is refined by Brent's method (scipy ``brentq``; Brent, *Algorithms for Minimization
without Derivatives*, 1973, ch. 4).  For a two-valued criterion (+1 / -1, e.g. "the simulation
did not diverge") Brent's interpolation steps land on the bracket midpoints, i.e. the
refinement is bisection.

:func:`bracket_roots_batched` is the same search for a criterion that is cheaper per point when
many points are evaluated in one call (a vectorized trim and linearization): it samples every
``stride``-th point of the same grid, several per direction and call, checks the grid points
inside the first cell that ends where the criterion is NaN (so that the edge of trim is found
on the same grid), and refines the crossing by inverse polynomial interpolation through the
nearest samples, certified by a pair of points ``precision`` apart that bracket the sign change
(Brent's inverse interpolation without its one-point-per-step sequence; bisection safeguard).
It finds the same root as :func:`bracket_roots` (within ``precision``) unless the criterion
changes sign twice within one coarse cell.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

__all__ = ["Bracketed", "bracket_roots", "bracket_roots_batched"]

#: Grid steps per coarse sample and coarse samples per direction and call (batched search).
STRIDE = 4
BATCH = 2


@dataclass(frozen=True)
class Bracketed:
    """Result of :func:`bracket_roots`.

    Attributes
    ----------
    increase, decrease : float
        |d| of the first sign change going up and going down [axis units]; ``inf`` when none
        within the search range (or before the criterion became NaN, see ``limited``).
    limited : tuple of bool
        (up, down): the search stopped where the criterion was NaN (edge of trim).
    evaluations : int
        Calls of the criterion.
    """

    increase: float
    decrease: float
    limited: tuple[bool, bool]
    evaluations: int


def bracket_roots(f: Callable[[float], float], *, max_deviation: float, step: float,
                  precision: float, first_steps=(None, None)) -> Bracketed:
    """First sign change of ``f`` going outward from d = 0 in both directions.

    Parameters
    ----------
    f : callable
        d [axis units] -> criterion; positive inside, <= 0 outside, NaN not evaluable.
    max_deviation, step, precision : float
        Search limit, bracketing step and root precision (Brent's ``xtol``) [axis units].
    first_steps : (float or None, float or None)
        Optional first trial |d| for (up, down), e.g. a boundary of another criterion, to
        bracket a nearby root with fewer evaluations; the regular grid of ``step`` follows.
    """
    count = [0]

    def g(d: float) -> float:
        count[0] += 1
        return float(f(d))

    roots, limited = [], []
    for direction, first in zip((1.0, -1.0), first_steps):
        trials = _grid(max_deviation, step)
        if first is not None and np.isfinite(first) and 0.0 < first < max_deviation:
            # a hinted bracket: just inside and just outside the hint, then the grid beyond it
            lo_hint, hi_hint = 0.9 * first, min(1.1 * first, max_deviation)
            trials = np.concatenate([[lo_hint, hi_hint], trials[trials > hi_hint]])
        prev_d, root, hit_nan = 0.0, np.inf, False
        for d in trials:
            val = g(direction * d)
            if np.isnan(val):
                hit_nan = True
                break
            if val <= 0.0:
                lo, hi = sorted((direction * prev_d, direction * d))
                root = abs(brentq(g, lo, hi, xtol=precision, rtol=4 * np.finfo(float).eps))
                break
            prev_d = d
        roots.append(float(root))
        limited.append(hit_nan)
    return Bracketed(roots[0], roots[1], (limited[0], limited[1]), count[0])


def _grid(max_deviation: float, step: float) -> np.ndarray:
    """The search grid |d| = step, 2 step, ... up to ``max_deviation``."""
    return np.arange(step, max_deviation + 1e-12 * max(1.0, max_deviation), step)


class _Counted:
    """A batched criterion of signed deviations that counts its points."""

    def __init__(self, f_many: Callable) -> None:
        self.f_many = f_many
        self.count = 0

    def __call__(self, d) -> np.ndarray:
        d = np.asarray(d, dtype=float).ravel()
        if d.size == 0:
            return np.empty(0)
        self.count += d.size
        return np.asarray(self.f_many(d), dtype=float).reshape(d.size)


def bracket_roots_batched(f_many: Callable[[np.ndarray], np.ndarray], *, max_deviation: float,
                          step: float, precision: float, stride: int = STRIDE,
                          batch: int = BATCH) -> Bracketed:
    """First sign change of a batched criterion going outward from d = 0 in both directions.

    Parameters
    ----------
    f_many : callable
        Signed deviations d (n,) [axis units] -> criterion (n,); positive inside, <= 0
        outside, NaN not evaluable; evaluated on many points per call.
    max_deviation, step, precision : float
        Search limit, grid step and root precision [axis units], as :func:`bracket_roots`.
    stride, batch : int
        Grid steps per coarse sample; coarse samples per direction and call.

    Returns
    -------
    Bracketed
        The root is the midpoint of a bracket no wider than ``precision``.
    """
    g = _Counted(f_many)
    grid = _grid(max_deviation, step)
    coarse = grid[stride - 1::stride]
    if coarse.size == 0 or coarse[-1] != grid[-1]:
        coarse = np.append(coarse, grid[-1])
    seen = [[(0.0, np.inf)], [(0.0, np.inf)]]   # (|d|, f) per direction, f(0) > 0
    ends: list = [None, None]                    # first coarse (|d|, f) with f <= 0 or NaN
    nxt = [0, 0]
    signs = (1.0, -1.0)
    while any(e is None and nxt[i] < coarse.size for i, e in enumerate(ends)):
        todo = [i for i in (0, 1) if ends[i] is None and nxt[i] < coarse.size]
        chunks = [coarse[nxt[i]:nxt[i] + batch] for i in todo]
        vals = g(np.concatenate([signs[i] * c for i, c in zip(todo, chunks)]))
        for i, chunk in zip(todo, chunks):
            v, vals = vals[:chunk.size], vals[chunk.size:]
            nxt[i] += chunk.size
            for d, fv in zip(chunk, v):
                if np.isnan(fv) or fv <= 0.0:
                    ends[i] = (float(d), float(fv))
                    break
                seen[i].append((float(d), float(fv)))
    _fine_check(g, grid, signs, seen, ends)
    roots = [np.inf, np.inf]
    brackets = {i: (seen[i][-1], ends[i]) for i in (0, 1)
                if ends[i] is not None and not np.isnan(ends[i][1])}
    for i, r in _refine(g, signs, seen, brackets, precision).items():
        roots[i] = r
    limited = tuple(bool(e is not None and np.isnan(e[1])) for e in ends)
    return Bracketed(float(roots[0]), float(roots[1]), limited, g.count)


def _fine_check(g, grid, signs, seen, ends) -> None:
    """Grid points inside a coarse cell that ends where the criterion is NaN: the first that
    is NaN or non-positive becomes the end (the sequential search would have stopped there)."""
    cells = {}
    for i in (0, 1):
        if ends[i] is not None and np.isnan(ends[i][1]):
            lo = seen[i][-1][0]
            inside = grid[(grid > lo * (1 + 1e-12)) & (grid < ends[i][0] * (1 - 1e-12))]
            if inside.size:
                cells[i] = inside
    if not cells:
        return
    vals = g(np.concatenate([signs[i] * c for i, c in cells.items()]))
    for i, inside in cells.items():
        v, vals = vals[:inside.size], vals[inside.size:]
        for d, fv in zip(inside, v):
            if np.isnan(fv) or fv <= 0.0:
                ends[i] = (float(d), float(fv))
                break
            seen[i].append((float(d), float(fv)))


def _estimate(points, lo: float, hi: float, precision: float, near: float) -> float:
    """Root estimate in [lo + precision/2, hi - precision/2]: inverse polynomial interpolation
    d(f) through the (up to) four finite samples nearest ``near`` (the last estimate, or the
    bracket's middle), else the bracket's middle."""
    finite = [p for p in points if np.isfinite(p[1])]
    pts = []
    for p in sorted(finite, key=lambda p: abs(p[0] - near)):
        if all(abs(p[0] - q[0]) > 0.25 * precision for q in pts):  # no near-duplicate nodes
            pts.append(p)
        if len(pts) == 4:
            break
    x = 0.5 * (lo + hi)
    fs = np.array([p[1] for p in pts])
    if len(pts) >= 2 and np.unique(fs).size == fs.size:
        ds = np.array([p[0] for p in pts])
        # Lagrange form of d(f) at f = 0
        est = sum(ds[j] * np.prod([(-fs[m]) / (fs[j] - fs[m]) for m in range(len(pts))
                                   if m != j]) for j in range(len(pts)))
        if np.isfinite(est):
            x = float(est)
    return float(np.clip(x, lo + 0.5 * precision, hi - 0.5 * precision))


def _refine(g, signs, seen, brackets: dict, precision: float) -> dict:
    """Shrink each bracket ((a, f_a > 0), (b, f_b <= 0)) to width <= ``precision``, all
    directions per call: two points ``precision`` apart around the estimate; bisection when a
    round did not halve the bracket.  NaN inside a bracket counts as outside."""
    state = {i: [a[0], b[0], list(seen[i]) + [b], 0, 0.5 * (a[0] + b[0])]
             for i, (a, b) in brackets.items()}
    roots = {}
    for _ in range(200):
        for i, (lo, hi, _, _, _) in list(state.items()):
            if hi - lo <= precision * (1 + 1e-9):
                roots[i] = 0.5 * (lo + hi)
                del state[i]
        if not state:
            break
        xs = {}
        for i, (lo, hi, pts, slow, near) in state.items():
            # bisection after two rounds in a row that did not halve the bracket
            x = 0.5 * (lo + hi) if slow >= 2 else _estimate(pts, lo, hi, precision, near)
            xs[i] = (x - 0.5 * precision, x + 0.5 * precision)
        vals = g(np.concatenate([signs[i] * np.array(xs[i]) for i in state]))
        for k, i in enumerate(list(state)):
            lo, hi, pts, slow, _ = state[i]
            (x0, x1), (f0, f1) = xs[i], vals[2 * k:2 * k + 2]
            pts += [(x0, f0), (x1, f1)]
            if not f0 > 0.0:
                new = (lo, x0)
            elif not f1 > 0.0:
                new = (x0, x1)
            else:
                new = (x1, hi)
            slow = slow + 1 if (new[1] - new[0]) > 0.5 * (hi - lo) else 0
            state[i] = [new[0], new[1], pts, slow, 0.5 * (x0 + x1)]
    return roots
