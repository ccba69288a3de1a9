"""Controllers scheduled by the certified gap margin along a planned ascent (issue #16).

**Design points.**  Greedy from the path samples j = 0..n-1 (time ordered): a controller K_i is
designed at sample i and certifies every later sample j with

    c_ij = b(P_i, K_i) - delta_nu(P_i, P_j) > s * b(P_i, K_i)

(``s`` the safety fraction; delta_nu its proven upper bound).  By Vinnicombe's robust
stability theorem (Vinnicombe, *Uncertainty and Feedback*, 2001, Theorem 3.8) K_i then
stabilizes P_j with margin.  K_i is kept while the samples are certified; the next design
point is the last certified sample (so the switch happens where both controllers certify the
plant), and so on to the end of the path.  If not even the next sample is certified the path
is too coarsely sampled there: the next design point is the next sample and the coverage is
reported as broken.

**Switching with bumpless transfer.**  The LQI law is u = u_r - K_p x_p - K_I x_e - K_z r
(:mod:`hypergap.flightcontrol.simulate`).  At a switch from controller a to b at time t_s the
incoming controller's integrator state is reset so that the command is continuous,

    K_I^b x_e^+ = K_I^a x_e^- + (K_p^a - K_p^b) x_p + (K_z^a - K_z^b) r,

the integrator-state initialization of the incoming controller that makes its output equal
the outgoing one (bumpless transfer; the conditioning technique of Hanus, Kinnaert & Henrotte,
*Automatica* 23(6), 1987, reduces to this reset for a controller whose only states are the
integrators and whose integrator gain K_I is invertible).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from hypergap.flightcontrol.lqi import LQIController
from hypergap.validation import InputError, check_array, check_range

__all__ = ["PathCoverage", "SwitchedLQI", "cover_path"]


@dataclass(frozen=True)
class PathCoverage:
    """Greedy gap-margin coverage of a sampled path.

    Attributes
    ----------
    design_indices : tuple of int
        Path samples where a controller is designed (the first is 0).
    active : numpy.ndarray of int
        For each sample, the position in ``design_indices`` of its controller.
    ncsm_design : numpy.ndarray
        b(P_i, K_i) of each design point [-].
    certified_margin : numpy.ndarray
        b(P_i, K_i) - delta_nu_upper(P_i, P_j) of the active controller at each sample [-].
    safety : float
        Safety fraction s [-].
    covered : bool
        Every sample has certified_margin > s * b(P_i, K_i) (and no plant is missing).
    """

    design_indices: tuple[int, ...]
    active: np.ndarray
    ncsm_design: np.ndarray
    certified_margin: np.ndarray
    safety: float
    covered: bool

    @property
    def min_margin(self) -> float:
        """Smallest certified margin along the path [-]."""
        return float(np.min(self.certified_margin))

    @property
    def switch_indices(self) -> tuple[int, ...]:
        """Samples where the controller changes (the design indices after the first)."""
        return self.design_indices[1:]


def cover_path(n: int, certify: Callable[[int], tuple[float, np.ndarray]], *,
               safety: float = 0.1) -> PathCoverage:
    """Choose design points along a path so that each sample has a certified controller.

    Parameters
    ----------
    n : int
        Number of path samples (time ordered).
    certify : callable
        ``certify(i) -> (b_i, nu)``: the NCSM b(P_i, K_i) of the controller designed at sample
        i and the proven upper bounds delta_nu(P_i, P_j) for j = i..n-1 (NaN where there is
        no plant: never certified).
    safety : float
        Safety fraction s in [0, 1): sample j is certified by K_i when
        b_i - nu_ij > s * b_i.

    Returns
    -------
    PathCoverage
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise InputError("n", f"n = {n!r} must be an integer >= 1")
    safety = check_range("safety", safety, 0.0, 1.0, hi_open=True)
    design, b_list = [], []
    active = np.zeros(n, dtype=int)
    margin = np.full(n, np.nan)
    covered = True
    i = 0
    while True:
        b_i, nu = certify(i)
        nu = np.asarray(nu, dtype=float).reshape(-1)
        if nu.size != n - i:
            raise InputError("certify", f"certify({i}) returned {nu.size} gaps, expected {n - i}")
        c = b_i - nu
        ok = np.isfinite(c) & (c > safety * b_i)
        k = len(design)
        design.append(i)
        b_list.append(float(b_i))
        bad = np.flatnonzero(~ok)
        end = n if bad.size == 0 else i + int(bad[0])  # first uncertified sample
        active[i:end] = k
        margin[i:end] = c[:end - i]
        if end >= n:
            break
        if end - 1 > i:
            i = end - 1  # the next design point: the last certified sample
        else:
            covered = False  # the next sample is not certified by K_i: a hole in the cover
            active[end] = k
            margin[end] = c[end - i]
            i = end
    return PathCoverage(tuple(design), active, np.array(b_list), margin, float(safety),
                        bool(covered and np.all(np.isfinite(margin))))


@dataclass(frozen=True, eq=False)
class SwitchedLQI:
    """Fixed-gain LQI controllers switched at given times, with bumpless transfer.

    Attributes
    ----------
    switch_times : numpy.ndarray
        Increasing times t_1 < ... < t_{m-1} [s]; controller k is active on [t_k, t_{k+1}).
    controllers : tuple of LQIController
        The m controllers.
    """

    switch_times: np.ndarray
    controllers: tuple[LQIController, ...]

    def __post_init__(self) -> None:
        ctrls = tuple(self.controllers)
        if not ctrls or not all(isinstance(c, LQIController) for c in ctrls):
            raise InputError("controllers", "controllers must be a non-empty sequence of "
                                            "LQIController")
        ts = check_array("switch_times", np.atleast_1d(np.asarray(self.switch_times, float))
                         if len(ctrls) > 1 else np.zeros(0), ndim=1)
        if ts.size != len(ctrls) - 1 or not np.all(np.isfinite(ts)) or np.any(np.diff(ts) <= 0):
            raise InputError("switch_times", f"switch_times must be {len(ctrls) - 1} finite, "
                                             f"increasing times")
        for k, c in enumerate(ctrls):
            if np.linalg.cond(c.K_x[:, 5:]) > 1e12:
                raise InputError("controllers", f"controller {k} has a singular integrator gain "
                                                f"(no bumpless transfer)")
        object.__setattr__(self, "controllers", ctrls)
        object.__setattr__(self, "switch_times", ts)

    @classmethod
    def from_coverage(cls, coverage: PathCoverage, t: Sequence[float],
                      controllers: Sequence[LQIController]) -> SwitchedLQI:
        """Switch at the path times of ``coverage.switch_indices``."""
        t = np.asarray(t, dtype=float)
        return cls(t[list(coverage.switch_indices)], tuple(controllers))

    def index_at(self, t) -> np.ndarray:
        """Active controller index at time(s) t."""
        return np.searchsorted(self.switch_times, np.asarray(t, float), side="right")

    def segments(self, t_end: float) -> list[tuple[float, float, LQIController]]:
        """(start, end, controller) of each active interval up to ``t_end`` [s]."""
        edges = np.concatenate([[0.0], self.switch_times[self.switch_times < t_end], [t_end]])
        return [(float(a), float(b), self.controllers[k])
                for k, (a, b) in enumerate(zip(edges[:-1], edges[1:]))]

    def gains_at(self, velocity=None, altitude=None):
        """Not defined without the time: the switched law is flown segment by segment."""
        raise InputError("controller", "a SwitchedLQI has no gains at a flight condition; use "
                                       "segments() (simulate_ascent does)")

    @staticmethod
    def bumpless(x_e, x_p, r, outgoing: LQIController, incoming: LQIController) -> np.ndarray:
        """Incoming integrator state that keeps u continuous (module docstring) [m s, m]."""
        xe, xp = np.asarray(x_e, float), np.asarray(x_p, float)
        r = np.zeros(2) if r is None else np.asarray(r, float)
        ka, kb = outgoing.K_x, incoming.K_x
        rhs = ka[:, 5:] @ xe + (ka[:, :5] - kb[:, :5]) @ xp + (outgoing.K_z - incoming.K_z) @ r
        return np.linalg.solve(kb[:, 5:], rhs)
