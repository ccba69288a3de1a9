"""Gap-margin scheduled controllers along a planned ascent (issue #16): certify, switch, fly.

The path samples' plants P_j (scaled loop plants, the same as the gap-margin maps) are given;
:func:`schedule_ascent` designs a controller where :func:`hypergap.flightcontrol.cover_path` asks
for one, certifies it with b(P_i, K_i) and the proven upper bounds of delta_nu(P_i, P_j)
(batch: :func:`hypergap.robust.nu_gap_to`), and returns the switched controller
(:class:`hypergap.flightcontrol.SwitchedLQI`, bumpless transfer) with the coverage.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from hypergap.flightcontrol import LQIController, PathCoverage, SwitchedLQI, cover_path
from hypergap.robust import ncf_margin, nu_gap_to
from hypergap.validation import InputError, TrimInfeasible

__all__ = ["ScheduledAscent", "schedule_ascent"]


@dataclass(frozen=True, eq=False)
class ScheduledAscent:
    """Controllers chosen along the ascent and their certified margins.

    Attributes
    ----------
    t : numpy.ndarray
        Times of the path samples [s].
    coverage : PathCoverage
        Design points (sample indices), active controller and certified margin per sample.
    controllers : tuple of LQIController
        One per design point.
    switched : SwitchedLQI
        The switched controller (switch times: the design points after the first).
    """

    t: np.ndarray
    coverage: PathCoverage
    controllers: tuple[LQIController, ...]
    switched: SwitchedLQI

    @property
    def design_times(self) -> np.ndarray:
        """Times of the design points [s]."""
        return self.t[list(self.coverage.design_indices)]


def schedule_ascent(t: Sequence[float], plants: Sequence, design_at: Callable[[int], tuple],
                    *, safety: float = 0.1, tol: float = 1e-6) -> ScheduledAscent:
    """Greedy gap-margin coverage of the sampled ascent.

    Parameters
    ----------
    t : sequence of float
        Sample times [s], increasing.
    plants : sequence
        Scaled loop plant at each sample (None where no trim: never certified).
    design_at : callable
        ``design_at(j) -> (LQIController, K_scaled)``: the controller designed at sample j and
        its scaled K(s) (the units of ``plants``).
    safety : float
        Safety fraction of :func:`hypergap.flightcontrol.cover_path`.
    tol : float
        Relative tolerance of the H-infinity norms behind b and nu.
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size != len(plants) or np.any(np.diff(t) <= 0):
        raise InputError("t", "t must be increasing with one entry per plant")
    if plants[0] is None:
        raise TrimInfeasible("no plant (trim) at the first ascent sample", field="plants")
    ctrls: dict[int, LQIController] = {}

    def certify(i: int):
        if plants[i] is None:
            raise TrimInfeasible(f"no plant (trim) at ascent sample {i} (t = {t[i]:.1f} s), "
                                 f"where a controller is needed", field="plants")
        lqi, k = design_at(i)
        ctrls[i] = lqi
        b = float(ncf_margin(plants[i], k, tol=tol).value)
        later = list(range(i, len(plants)))
        nu = np.full(len(later), np.nan)
        have = [j for j in later if plants[j] is not None]
        if have:
            sweep = nu_gap_to(plants[i], [plants[j] for j in have], tol=tol)
            nu[np.array(have) - i] = sweep.upper
        return b, nu

    cov = cover_path(len(plants), certify, safety=safety)
    chosen = tuple(ctrls[i] for i in cov.design_indices)
    return ScheduledAscent(t, cov, chosen, SwitchedLQI.from_coverage(cov, t, chosen))
