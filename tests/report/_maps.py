"""A synthetic robustness map for the figure tests (analytic fields, two untrimmed corners)."""

import numpy as np

from hypergap.analysis.robustness import PointStatus, RobustnessMap, TheoremCheck


def synthetic_map(name: str = "ascent start", n: int = 21, n_bad: int = 2) -> RobustnessMap:
    """A map shaped like the report's (NCSM peak at the design point, nu-gap valley along
    the ascent) with ``n_bad`` untrimmed points in the top-left corner."""
    v = np.linspace(1633.0, 2633.0, n)
    h = np.linspace(22e3, 28.1e3, n)
    vv, hh = np.meshgrid(v, h)
    v0, h0 = 1933.0, 23.49e3
    d = np.hypot((vv - v0) / 400.0, (hh - h0) / 3000.0)
    ncsm = 0.09 - 0.03 * d**2 / (1.0 + d**2)
    nu = np.clip(0.3 * np.abs((vv - v0) / 800.0 - (hh - h0) / 6000.0) + 0.02 * d, 1e-4, 1.0)
    status = np.full(vv.shape, PointStatus.OK.value)
    status[-1, :n_bad] = PointStatus.NO_TRIM.value
    bad = status != PointStatus.OK.value
    ncsm[bad] = np.nan
    nu[bad] = np.nan
    good = n * n - n_bad
    return RobustnessMap(name, v0, h0, v, h, ncsm, nu, 0.09, ~bad, status,
                         TheoremCheck(good, good, 0, good // 4, good - good // 4))
