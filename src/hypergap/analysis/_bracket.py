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

from hypergap.validation import check_range

__all__ = ["Bracketed", "bracket_roots", "bracket_roots_batched", "check_search"]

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


def check_search(max_deviation, step, precision) -> None:
    """A search's range, grid step and precision: 0 < precision <= step <= max_deviation,
    each refused naming its field and value (NaN and infinity included)."""
    check_range("max_deviation", max_deviation, 0.0, None, lo_open=True)
    check_range("step", step, 0.0, max_deviation, lo_open=True)
    check_range("precision", precision, 0.0, step, lo_open=True)


def _grid(max_deviation: float, step: float) -> np.ndarray:
    """The search grid |d| = step, 2 step, ... up to ``max_deviation``."""
    return np.arange(step, max_deviation + 1e-12 * max(1.0, max_deviation), step)


class _Direction:
    """One outward search: its grid, sign, precision, samples and state (internal)."""

    def __init__(self, search: int, sign: float, max_deviation: float, step: float,
                 precision: float, stride: int) -> None:
        self.search, self.sign, self.precision = search, sign, float(precision)
        self.grid = _grid(max_deviation, step)
        coarse = self.grid[stride - 1::stride]
        if coarse.size == 0 or coarse[-1] != self.grid[-1]:
            coarse = np.append(coarse, self.grid[-1])
        self.coarse = coarse
        self.next = 0
        self.seen = [(0.0, np.inf)]   # (|d|, f) with f > 0, outward; f(0) > 0
        self.end = None               # first (|d|, f) with f <= 0 or NaN
        self.root = np.inf

    def scan(self, ds, values) -> None:
        """Take samples in outward order until the first one that is NaN or <= 0."""
        for d, fv in zip(ds, values):
            if np.isnan(fv) or fv <= 0.0:
                self.end = (float(d), float(fv))
                return
            self.seen.append((float(d), float(fv)))

    @property
    def limited(self) -> bool:
        """The search stopped where the criterion is NaN."""
        return self.end is not None and bool(np.isnan(self.end[1]))


class _Batched:
    """Evaluates the points of several directions in one call and counts them per search."""

    def __init__(self, f_many: Callable, n_searches: int) -> None:
        self.f_many = f_many
        self.count = [0] * n_searches

    def __call__(self, requests: dict) -> dict:
        """{direction: |d| array} -> {direction: values}, one call of ``f_many``."""
        requests = {k: np.asarray(v, dtype=float) for k, v in requests.items() if len(v)}
        if not requests:
            return {}
        which = np.concatenate([np.full(v.size, k.search) for k, v in requests.items()])
        d = np.concatenate([k.sign * v for k, v in requests.items()])
        for k, v in requests.items():
            self.count[k.search] += v.size
        vals = np.asarray(self.f_many(which, d), dtype=float).reshape(d.size)
        out, i = {}, 0
        for k, v in requests.items():
            out[k], i = vals[i:i + v.size], i + v.size
        return out


def bracket_roots_batched(f_many: Callable[[np.ndarray, np.ndarray], np.ndarray], searches, *,
                          stride: int = STRIDE, batch: int | None = BATCH) -> list[Bracketed]:
    """First sign change going outward from d = 0 in both directions, for several searches
    (e.g. both axes) whose points are evaluated together.

    Parameters
    ----------
    f_many : callable
        (search index (n,) int, signed deviation d (n,) [axis units]) -> criterion (n,);
        positive inside, <= 0 outside, NaN not evaluable; many points per call.
    searches : sequence of (max_deviation, step, precision)
        Search limit, grid step and root precision of each search [its axis units], as
        :func:`bracket_roots`.
    stride, batch : int
        Grid steps per coarse sample; coarse samples per direction and call (``None``: all of
        them in the first call, e.g. when a call costs about the same for any number of
        points).

    Returns
    -------
    list of Bracketed
        One per search; each root is the midpoint of a bracket no wider than its
        ``precision``.
    """
    dirs = [_Direction(k, sign, *srch, stride) for k, srch in enumerate(searches)
            for sign in (1.0, -1.0)]
    g = _Batched(f_many, len(dirs) // 2)
    while True:
        todo = {d: d.coarse[d.next:None if batch is None else d.next + batch] for d in dirs
                if d.end is None and d.next < d.coarse.size}
        if not todo:
            break
        for d, vals in g(todo).items():
            d.next += todo[d].size
            d.scan(todo[d], vals)
    # grid points inside a coarse cell that ends where the criterion is NaN: the sequential
    # search would have stopped at the first of them that is NaN or non-positive
    cells = {}
    for d in dirs:
        if d.limited:
            lo, hi = d.seen[-1][0], d.end[0]
            cells[d] = d.grid[(d.grid > lo * (1 + 1e-12)) & (d.grid < hi * (1 - 1e-12))]
    for d, vals in g(cells).items():
        coarse_end, d.end = d.end, None
        d.scan(cells[d], vals)
        if d.end is None:
            d.end = coarse_end
    _refine(g, [d for d in dirs if d.end is not None and not d.limited])
    return [Bracketed(float(up.root), float(down.root), (up.limited, down.limited),
                      g.count[k]) for k, (up, down) in enumerate(zip(dirs[::2], dirs[1::2]))]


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


def _refine(g: _Batched, dirs: list) -> None:
    """Shrink each bracket ((a, f_a > 0), (b, f_b <= 0)) to width <= its precision, all
    directions per call: two points ``precision`` apart around the estimate; bisection after
    two rounds in a row that did not halve the bracket.  NaN inside a bracket counts as
    outside.  Sets ``root`` of each direction to the final bracket's midpoint."""
    state = {d: [d.seen[-1][0], d.end[0], list(d.seen) + [d.end], 0,
                 0.5 * (d.seen[-1][0] + d.end[0])] for d in dirs}
    for _ in range(200):
        for d, (lo, hi, _, _, _) in list(state.items()):
            if hi - lo <= d.precision * (1 + 1e-9):
                d.root = 0.5 * (lo + hi)
                del state[d]
        if not state:
            return
        pairs = {}
        for d, (lo, hi, pts, slow, near) in state.items():
            x = 0.5 * (lo + hi) if slow >= 2 else _estimate(pts, lo, hi, d.precision, near)
            pairs[d] = np.array([x - 0.5 * d.precision, x + 0.5 * d.precision])
        for d, (f0, f1) in g(pairs).items():
            lo, hi, pts, slow, _ = state[d]
            x0, x1 = pairs[d]
            pts += [(x0, f0), (x1, f1)]
            if not f0 > 0.0:
                new = (lo, x0)
            elif not f1 > 0.0:
                new = (x0, x1)
            else:
                new = (x1, hi)
            slow = slow + 1 if (new[1] - new[0]) > 0.5 * (hi - lo) else 0
            state[d] = [new[0], new[1], pts, slow, 0.5 * (x0 + x1)]
