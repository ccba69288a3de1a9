"""Shared fixtures for the flight-dynamics tests: the winged-cone example and a richer
polynomial model with Mach, phi and altitude terms (exercises every Jacobian column)."""

from pathlib import Path

import numpy as np
import pytest

from hypergap.dynamics import FlightModel, load_model
from hypergap.surrogate.modelfile import ModelFile
from hypergap.surrogate.polynomial import Polynomial
from hypergap.vocabulary import VehicleConstants

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="session")
def winged_cone():
    return load_model(EXAMPLES / "winged_cone.toml")


@pytest.fixture(scope="session")
def winged_cone_undamped(winged_cone):
    """The winged cone without its published CM(q) (the q_hat terms dropped): for the hand
    derivations that assume no pitch damping."""
    mf = winged_cone.coefficients
    return FlightModel.from_model_file(ModelFile(mf.name, mf.vehicle, mf.coefficients,
                                                 mf.domain, mf.provenance))


def rich_model_file() -> ModelFile:
    """A made-up but physically shaped polynomial model (Mach^-1, phi, altitude terms)."""
    P = Polynomial.from_terms
    coefs = {
        "CL": P([(0.01, {}), (1.8, {"alpha": 1}), (0.4, {"delta_e": 1}),
                 (6.0, {"alpha": 1, "mach": -1}), (0.01, {"phi": 1})]),
        "CD": P([(0.008, {}), (0.03, {"alpha": 1}), (3.0, {"alpha": 2}),
                 (0.5, {"delta_e": 2}), (0.2, {"mach": -2}), (-0.004, {"phi": 1})]),
        "Cm": P([(0.002, {}), (0.05, {"alpha": 1}), (-0.06, {"delta_e": 1}),
                 (0.4, {"alpha": 2}), (0.05, {"alpha": 1, "mach": -1}),
                 (-0.002, {"phi": 1})]),
        "CT": P([(0.05, {}), (-0.004, {"mach": 1}), (0.6, {"phi": 1}),
                 (2.0e-6, {"altitude": 1, "phi": 1}), (0.5, {"alpha": 1, "phi": 1})]),
    }
    veh = VehicleConstants(mass=60000.0, pitch_inertia=8.0e6, reference_area=300.0,
                           reference_length=25.0, capture_area=15.0, thrust_offset=0.8)
    dom = {"alpha": (-0.1, 0.2), "delta_e": (-0.4, 0.4), "mach": (5.0, 11.0),
           "phi": (0.0, 1.0), "altitude": (20000.0, 35000.0)}
    return ModelFile(name="rich test model", vehicle=veh, coefficients=coefs, domain=dom)


@pytest.fixture(scope="session")
def rich_model():
    return FlightModel.from_model_file(rich_model_file())


class NoGradient:
    """The rich model without its gradient (forces the central-difference path)."""

    def __init__(self, mf):
        self.mf = mf
        self.domain = mf.domain

    def evaluate(self, *args):
        return self.mf.evaluate(*args)


@pytest.fixture(scope="session")
def rich_model_fd():
    mf = rich_model_file()
    return FlightModel(NoGradient(mf), mf.vehicle)


def _central_jacobian(fun, z, steps):
    """Central-difference Jacobian of fun: R^n -> R^m at z."""
    z = np.asarray(z, dtype=float)
    cols = []
    for k in range(z.size):
        dz = np.zeros_like(z)
        dz[k] = steps[k]
        cols.append((fun(z + dz) - fun(z - dz)) / (2 * steps[k]))
    return np.stack(cols, axis=-1)


@pytest.fixture(scope="session")
def central_jacobian():
    return _central_jacobian
