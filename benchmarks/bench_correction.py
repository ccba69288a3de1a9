"""Cost of the local corridor correction in model evaluation (docs/surrogate-fidelity.md).

The Eq. (20)-structure model file of ``bench_trim`` evaluated (values and exact gradients) at
10 000 flight conditions, without and with a corridor correction of the default run's shape
(cubic in Mach, linear across: 28 terms for each of the four coefficients, random coefficients;
half of the points inside the window).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from benchmarks._harness import Measurement, best_time
from benchmarks.bench_trim import paper_structure_model
from hypergap.surrogate.correction import LocalCorrection, total_degree_powers
from hypergap.surrogate.polynomial import Polynomial
from hypergap.vocabulary import COEFFICIENT_NAMES

N = 10_000


def run() -> list[Measurement]:
    mf = paper_structure_model().coefficients
    rng = np.random.default_rng(0)
    powers = total_degree_powers(3, 1, ("mach",))
    corr = LocalCorrection([0.015, 0.17, 7.15, 0.5, 25e3], [0.006, 0.02, 0.75, 0.1, 1800.0],
                           [0.03, 0.12, 1.1, 0.24, 2200.0],
                           {k: Polynomial(rng.normal(size=len(powers)) * 1e-3, powers)
                            for k in COEFFICIENT_NAMES})
    corrected = dataclasses.replace(mf, correction=corr)
    lo = np.array([0.0, 0.1, 6.0, 0.3, 22e3])
    hi = np.array([0.03, 0.25, 8.3, 0.7, 28e3])
    x = (lo + (hi - lo) * rng.random((N, 5))).T
    out = []
    for label, m in (("without correction", mf), ("with correction", corrected)):
        t_v = best_time(lambda m=m: m.evaluate(*x), repeat=5)
        t_g = best_time(lambda m=m: m.gradient(*x), repeat=5)
        out += [Measurement(f"model evaluate, {N} points, {label}", t_v * 1e3, "ms"),
                Measurement(f"model gradient, {N} points, {label}", t_g * 1e3, "ms")]
    return out
