"""The published values of the paper this toolkit follows, each with its table or figure.

Liu, Y., et al., "Robustness analysis of the ascent control of an air-breathing hypersonic
vehicle using the gap metric", Appl. Sci. 2023, 13, 5189 (/work/shared/seed/).  Every
comparison with the paper in the report and in ``results.json`` reads these constants; no other
module restates them.
"""

from __future__ import annotations

__all__ = ["ROBUSTNESS", "TABLE1", "TABLE2", "TABLE3"]

#: Table 2 (level-flight trim): Mach, altitude [km], alpha [deg], delta_e [deg], phi.
TABLE2 = (
    (6.0, 25.0, 2.1645, 14.4488, 0.391),
    (7.0, 26.0, 1.9073, 13.6513, 0.4044),
    (8.0, 27.0, 1.7253, 13.1218, 0.4393),
    (9.0, 28.0, 1.6016, 12.7670, 0.4811),
    (10.0, 29.0, 1.5224, 12.5351, 0.5309),
)

#: Table 1 (surrogate fit on held-out points): coefficient -> (VAF [%], RMSE).
TABLE1 = {"CL": (99.08, 0.0007), "CD": (98.04, 0.00008), "Cm": (98.36, 0.0022),
          "CT": (90.82, 0.0094)}

#: Table 3 (ascent phases): phase index -> (h0 [m], h1 [m] geopotential, Ma0, Ma1).
TABLE3 = {0: (23408, 25769, 6.5, 7.8), 1: (25769, 26495, 7.8, 7.8), 2: (26495, 26495, 7.8, 7.8)}

#: Section 5.3 and Figures 7-9: NCSM at the ascent start and the deviations from it where the
#: gap margin vanishes.
ROBUSTNESS = {"ncsm_design_point": 0.1, "altitude_boundary_m": 800.0,
              "velocity_boundary_mps": 210.0}
