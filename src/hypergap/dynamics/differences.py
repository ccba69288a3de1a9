"""Finite-difference partials of a coefficient object from ONE stacked evaluation (internal).

Used by :meth:`hypergap.dynamics.model.FlightModel.coefficients_and_gradient` for models
without a gradient (the full model).  The stencil points of all variables (and the centre
when needed) are stacked on a new leading axis and evaluated in one vectorized call: the full
model costs about 36 ms of CPU for one condition and 8.5 ms per further condition of a call,
so one central-difference Jacobian at one condition costs about 0.12 s instead of
11 x 36 ms (docs/dynamics.md, Jacobian).

Steps are ``eps^(1/3) * max(|x|, typical)`` per variable (central: truncation ~ step^2,
round-off ~ eps/step).  The stencil never leaves the range ``[lo, hi]`` it is given
(physical limits phi, Mach, h >= 0 and the model's ``hard_limits``): second-order one-sided
formulas there (central), a backward step at an upper limit (forward).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from hypergap.vocabulary import COEFFICIENT_NAMES, AeroCoefficients

__all__ = ["as_stack", "central_difference", "forward_difference"]

#: Typical magnitudes of (alpha [rad], delta_e [rad], mach [-], phi [-], altitude [m]) for the
#: step sizes.
TYPICAL = np.array([1.0, 1.0, 1.0, 1.0, 1000.0])
#: Relative step, ~ eps^(1/3).
REL_STEP = 6.0e-6


def as_stack(c, shape) -> np.ndarray:
    """(CL, CD, Cm, CT) of a coefficient result as one (4, *shape) array."""
    if not isinstance(c, AeroCoefficients):
        c = getattr(c, "coefficients", c)
    return np.stack([np.broadcast_to(np.asarray(getattr(c, n)), shape)
                     for n in COEFFICIENT_NAMES])


def _evaluate_points(stacked: Callable, points: list) -> np.ndarray:
    """(4, n_points, ...) coefficients at the points (lists of 5 arrays), one call."""
    return stacked(*(np.stack([p[j] for p in points]) for j in range(5)))


def forward_difference(stacked: Callable, args, variables, hi_lim
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Values (4, ...) and one-sided first-order partials (4, ..., 5) (NaN outside
    ``variables``) from the centre and one point per variable, stepping down at ``hi_lim``.

    ``stacked(alpha, delta_e, mach, phi, altitude)`` returns the (4, ...) coefficients of
    broadcast arrays; ``args`` are the five broadcast (...) arrays.
    """
    points, steps = [list(args)], {}
    for k in variables:
        x = args[k]
        step = REL_STEP * np.maximum(np.abs(x), TYPICAL[k])
        steps[k] = np.where(x + step > hi_lim[k], -step, step)
        z = list(args)
        z[k] = x + steps[k]
        points.append(z)
    vals = _evaluate_points(stacked, points)
    out = np.full(vals.shape[:1] + vals.shape[2:] + (5,), np.nan)
    for i, k in enumerate(variables):
        out[..., k] = (vals[:, i + 1] - vals[:, 0]) / steps[k]
    return vals[:, 0], out


def central_difference(stacked: Callable, args, variables, lo_lim, hi_lim, value: bool
                       ) -> tuple[np.ndarray | None, np.ndarray]:
    """Values (4, ...) when ``value`` (else None) and central-difference partials
    (4, ..., 5) (NaN outside ``variables``); second-order one-sided formulas where a step
    would leave [``lo_lim``, ``hi_lim``] (they also need the centre).  Arguments as
    :func:`forward_difference`."""
    steps, fwd, bwd, points = {}, {}, {}, []
    for k in variables:
        x = args[k]
        step = REL_STEP * np.maximum(np.abs(x), TYPICAL[k])
        fwd[k] = x - step < lo_lim[k]
        bwd[k] = ~fwd[k] & (x + step > hi_lim[k])
        za = list(args)
        zb = list(args)
        za[k] = np.where(bwd[k], x - step, x + step)
        zb[k] = np.where(fwd[k], x + 2.0 * step, np.where(bwd[k], x - 2.0 * step, x - step))
        points += [za, zb]
        steps[k] = step
    one_sided = any(bool(np.any(fwd[k] | bwd[k])) for k in variables)
    centre = value or one_sided
    if centre:
        points.append(list(args))
    vals = _evaluate_points(stacked, points)
    c0 = vals[:, -1] if centre else None
    out = np.full(vals.shape[:1] + vals.shape[2:] + (5,), np.nan)
    for i, k in enumerate(variables):
        fa, fb = vals[:, 2 * i], vals[:, 2 * i + 1]
        d = (fa - fb) / (2.0 * steps[k])
        if one_sided:
            d = np.where(fwd[k], (-3.0 * c0 + 4.0 * fa - fb) / (2.0 * steps[k]), d)
            d = np.where(bwd[k], (3.0 * c0 - 4.0 * fa + fb) / (2.0 * steps[k]), d)
        out[..., k] = d
    return (c0 if value else None), out
