"""Model files for the export tests."""

import dataclasses
from pathlib import Path

from hypergap.surrogate.correction import LocalCorrection
from hypergap.surrogate.modelfile import read_model_file
from hypergap.surrogate.polynomial import Polynomial


def model_with_rates_and_correction():
    """The export test model with pitch-rate terms and a local corridor correction whose
    window (plateau and ramps) covers part of the test points."""
    mf = read_model_file(Path(__file__).with_name("model_mach6.toml"))
    rates = {"CL": Polynomial([1.5, -0.4], [[0, 0, 0, 0, 0], [1, 0, 0, 0, 0]]),
             "Cm": Polynomial([-2.0, 0.1], [[0, 0, 0, 0, 0], [0, 0, -1, 0, 0]])}
    corr = LocalCorrection(center=[0.02, 0.05, 6.0, 0.6, 26e3],
                           half_width=[0.05, 0.2, 0.6, 0.5, 3e3],
                           ramp=[0.05, 0.1, 0.8, 0.4, 2e3],
                           coefficients={"CT": Polynomial([0.01, -0.004, 0.002],
                                                          [[0, 0, 0, 0, 0], [0, 0, 1, 0, 0],
                                                           [1, 0, 2, 0, 0]]),
                                         "CD": Polynomial([3e-4], [[0, 0, 1, 0, 1]])})
    return dataclasses.replace(mf, rate_coefficients=rates, correction=corr)
