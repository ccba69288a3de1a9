"""Outward root bracketing along one axis, then Brent refinement (shared by the boundary searches).

A scalar criterion f(d) of the deviation d from a design point is positive inside the region
(stable, certified, ...), non-positive outside and NaN where it cannot be evaluated (no trim).
It is sampled outward in steps of ``step`` in both directions until it changes sign, and the
root is refined by Brent's method (scipy ``brentq``; Brent, *Algorithms for Minimization
without Derivatives*, 1973, ch. 4).  For a two-valued criterion (+1 / -1, e.g. "the simulation
did not diverge") Brent's interpolation steps land on the bracket midpoints, i.e. the
refinement is bisection.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

__all__ = ["Bracketed", "bracket_roots"]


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
        trials = np.arange(step, max_deviation + 1e-12 * max(1.0, max_deviation), step)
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
