"""A small analytic hypersonic vehicle for the guidance and control tests.

Not a published vehicle: its coefficients are simple smooth functions chosen so that the
paper's ascent (Mach 6.5-7.8 at 85-95 kPa) is trimmable with magnitudes like the paper's
Table 2 (alpha ~ 2 deg, phi ~ 0.6) and a statically unstable short period (Cm_alpha > 0).
Complex-safe (polynomial/rational), so the flight model may use the complex step.
"""

from __future__ import annotations

import numpy as np

from hypergap.dynamics.model import FlightModel
from hypergap.units import DEG
from hypergap.vocabulary import AeroCoefficients, VehicleConstants


class ToyCoefficients:
    """CL, CD, Cm, CT of the toy vehicle; ``thrust_scale`` weakens the engine."""

    def __init__(self, thrust_scale: float = 1.0, mach_exponent: float = 1.0) -> None:
        self.thrust_scale = thrust_scale
        self.mach_exponent = mach_exponent
        self.domain = {"alpha": (-10 * DEG, 15 * DEG), "delta_e": (-30 * DEG, 30 * DEG),
                       "mach": (5.0, 10.0), "phi": (0.0, 1.5), "altitude": (15e3, 40e3)}

    def evaluate(self, alpha, delta_e, mach, phi, altitude):
        cl_a = 0.4 + 1.5 / mach
        cl = cl_a * alpha + 0.05 * delta_e
        cd = 0.008 + 0.5 * cl * cl + 0.05 * delta_e * delta_e
        cm = 0.003 + 0.02 * alpha - 0.02 * delta_e + 0.0 * altitude
        ct = self.thrust_scale * (0.03 + 0.265 * phi) * (7.0 / mach) ** self.mach_exponent \
            * (1.0 + 0.5 * alpha)
        return AeroCoefficients(CL=cl, CD=cd, Cm=cm, CT=ct)


TOY_VEHICLE = VehicleConstants(mass=80_000.0, pitch_inertia=5.0e6, reference_area=300.0,
                               reference_length=25.0, capture_area=15.0, thrust_offset=0.5)


def toy_model(thrust_scale: float = 1.0, mach_exponent: float = 1.0) -> FlightModel:
    """The toy vehicle as a :class:`FlightModel`."""
    coeffs = ToyCoefficients(thrust_scale, mach_exponent)
    return FlightModel(coeffs, TOY_VEHICLE, complex_safe=True, name="toy")


__all__ = ["TOY_VEHICLE", "ToyCoefficients", "np", "toy_model"]
