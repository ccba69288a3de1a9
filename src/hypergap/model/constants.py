"""Vehicle constants and coefficient containers shared by the full model, model files and the
flight model.

These are the numbers of the paper's force model (Liu et al. 2023, Eq. 13)::

    L = q S CL,  D = q S CD,  T = q S_cap CT,  M_y = q S c Cm + z_T T

with q the dynamic pressure.  ``thrust_offset`` is z_T: the distance of the thrust line *below*
the centre of gravity [m] (positive when the thrust line lies below the CG, so that a positive
thrust gives a nose-up moment in the body frame of DESIGN.md section 3, x aft, z up, M_y
positive nose up).  The thrust acts along the body x axis, forward.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.records import Record
from hypergap.validation import check_range

__all__ = ["AeroCoefficients", "COEFFICIENT_NAMES", "VARIABLES", "VehicleConstants"]

#: Independent variables of the coefficient models, in this order everywhere
#: (angle of attack [rad], elevon deflection [rad], Mach [-], equivalence ratio [-],
#: geometric altitude [m]).
VARIABLES: tuple[str, ...] = ("alpha", "delta_e", "mach", "phi", "altitude")

#: Names of the four coefficients, in this order everywhere.
COEFFICIENT_NAMES: tuple[str, ...] = ("CL", "CD", "Cm", "CT")


@dataclass(frozen=True)
class VehicleConstants(Record):
    """Mass, inertia and reference quantities of a vehicle (the model file's ``[vehicle]``).

    Attributes
    ----------
    mass : float
        Vehicle mass [kg].
    pitch_inertia : float
        Pitch moment of inertia I_y about the CG [kg m^2].
    reference_area : float
        Aerodynamic reference area S [m^2].
    reference_length : float
        Reference (mean aerodynamic) chord c [m].
    capture_area : float
        Engine capture area S_cap that C_T is referred to [m^2].
    thrust_offset : float
        z_T, distance of the thrust line below the CG [m] (see the module docstring).
    """

    mass: float
    pitch_inertia: float
    reference_area: float
    reference_length: float
    capture_area: float
    thrust_offset: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "pitch_inertia", "reference_area", "reference_length",
                     "capture_area"):
            object.__setattr__(
                self, name, check_range(f"vehicle.{name}", getattr(self, name), 0.0, None,
                                        lo_open=True)
            )
        object.__setattr__(
            self, "thrust_offset", check_range("vehicle.thrust_offset", self.thrust_offset,
                                               -1e3, 1e3, unit="m")
        )


@dataclass(frozen=True)
class AeroCoefficients:
    """The four force/moment coefficients at one or many flight conditions (broadcast arrays).

    Attributes
    ----------
    CL, CD : numpy.ndarray
        Lift and drag coefficients on S [-].
    Cm : numpy.ndarray
        Aerodynamic pitching-moment coefficient about the CG on S c, positive nose up [-]
        (the thrust moment is *not* included; it enters as z_T T).
    CT : numpy.ndarray
        Thrust coefficient on S_cap, C_T = 2 F_T / (rho V^2 S_cap) [-].
    """

    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CT: np.ndarray

    def as_array(self) -> np.ndarray:
        """Stack as an array of shape (4, ...) in the order CL, CD, Cm, CT."""
        return np.stack(np.broadcast_arrays(self.CL, self.CD, self.Cm, self.CT))
