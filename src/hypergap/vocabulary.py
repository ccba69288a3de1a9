"""The shared vocabulary of the flight-model stages: named vectors, operating points, vehicle
constants and coefficient sets.

Every stage above :mod:`hypergap.atmosphere` that speaks of a flight condition, a state or input
vector, a vehicle or its coefficients uses these types and index names, so that an order such
as ``[h, V, alpha, theta, q]`` is written down once (docs/architecture.md, "Vocabulary").

* :class:`State` and :class:`Input` index the flight-model vectors x = [h, V, alpha, theta, q]
  and u = [delta_e, phi]; :class:`ControlState` indexes the control-design state set
  [V, gamma, h, alpha, q] of Liu et al. (2023, section 4.2) with gamma = theta - alpha.
* :func:`dynamic_pressure` (q = rho V^2 / 2) and :func:`mach_number` (M = V / a) are the one
  computation of each; :class:`OperatingPoint` bundles a US 1976 atmosphere state, V and alpha
  with these derived quantities (after AeroSandbox's ``OperatingPoint``, Sharpe 2021, read for
  the design, no code taken).
* :class:`VehicleConstants` and :class:`AeroCoefficients` are the numbers of the paper's force
  model (Liu et al. 2023, Eq. 13)::

      L = q S CL,  D = q S CD,  T = q S_cap CT,  M_y = q S c Cm + z_T T

  with q the dynamic pressure.  ``thrust_offset`` is z_T: the distance of the thrust line
  *below* the centre of gravity [m] (positive when the thrust line lies below the CG, so that a
  positive thrust gives a nose-up moment in the body frame of docs/architecture.md, x aft,
  z up, M_y positive nose up).  The thrust acts along the body x axis, forward.

References
----------
Liu et al., "Rapid Parametric Modeling and Robust Analysis for the Hypersonic Ascent Based on
Gap Metrics", Appl. Sci. 13 (2023) 5189.  U.S. Standard Atmosphere, 1976 (NOAA/NASA/USAF).
q = rho V^2 / 2 and M = V / a are definitions (Anderson, *Fundamentals of Aerodynamics*,
5th ed., 2011, sections 1.5 and 8.3).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from hypergap.atmosphere import AtmosphereState, standard_atmosphere
from hypergap.records import Record
from hypergap.validation import check_range

__all__ = [
    "AeroCoefficients",
    "EarthModel",
    "COEFFICIENT_NAMES",
    "CONTROL_STATE_NAMES",
    "ControlState",
    "INPUT_NAMES",
    "Input",
    "OperatingPoint",
    "STATE_NAMES",
    "State",
    "VARIABLES",
    "VehicleConstants",
    "dynamic_pressure",
    "input_vector",
    "mach_number",
    "state_vector",
]


class EarthModel(enum.Enum):
    """Shape of the Earth in the equations of motion (see :mod:`hypergap.dynamics.eom`; a
    configuration key, ``run.earth``)."""

    FLAT = "flat"
    SPHERICAL = "spherical"


class State(enum.IntEnum):
    """Indices of the flight-model state vector x [m, m/s, rad, rad, rad/s]."""

    H = 0  #: geometric altitude [m]
    V = 1  #: airspeed [m/s]
    ALPHA = 2  #: angle of attack [rad]
    THETA = 3  #: pitch angle [rad]
    Q = 4  #: pitch rate [rad/s], positive nose up


class Input(enum.IntEnum):
    """Indices of the flight-model input vector u [rad, -]."""

    DELTA_E = 0  #: elevon deflection [rad], positive trailing edge down
    PHI = 1  #: fuel equivalence ratio [-]


class ControlState(enum.IntEnum):
    """Indices of the control-design state vector [V, gamma, h, alpha, q] (gamma = theta - alpha)
    of Liu et al. (2023, section 4.2)."""

    V = 0  #: airspeed [m/s]
    GAMMA = 1  #: flight-path angle [rad]
    H = 2  #: geometric altitude [m]
    ALPHA = 3  #: angle of attack [rad]
    Q = 4  #: pitch rate [rad/s]


#: Names of the flight-model states, in the order of :class:`State`.
STATE_NAMES: tuple[str, ...] = ("h", "V", "alpha", "theta", "q")
#: Names of the inputs, in the order of :class:`Input`.
INPUT_NAMES: tuple[str, ...] = ("delta_e", "phi")
#: Names of the control-design states, in the order of :class:`ControlState`.
CONTROL_STATE_NAMES: tuple[str, ...] = ("V", "gamma", "h", "alpha", "q")

#: Independent variables of the coefficient models, in this order everywhere
#: (angle of attack [rad], elevon deflection [rad], Mach [-], equivalence ratio [-],
#: geometric altitude [m]).
VARIABLES: tuple[str, ...] = ("alpha", "delta_e", "mach", "phi", "altitude")

#: Names of the four coefficients, in this order everywhere.
COEFFICIENT_NAMES: tuple[str, ...] = ("CL", "CD", "Cm", "CT")


def state_vector(*, altitude, velocity, alpha, theta, pitch_rate) -> np.ndarray:
    """The flight-model state x [m, m/s, rad, rad, rad/s], shape (..., 5) in :class:`State`
    order, from its named components (broadcast together)."""
    parts = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                  (altitude, velocity, alpha, theta, pitch_rate)))
    x = np.empty(parts[0].shape + (len(State),))
    for index, part in zip((State.H, State.V, State.ALPHA, State.THETA, State.Q), parts):
        x[..., index] = part
    return x


def input_vector(*, delta_e, phi) -> np.ndarray:
    """The input u [rad, -], shape (..., 2) in :class:`Input` order (broadcast together)."""
    parts = np.broadcast_arrays(np.asarray(delta_e, dtype=float), np.asarray(phi, dtype=float))
    u = np.empty(parts[0].shape + (len(Input),))
    u[..., Input.DELTA_E], u[..., Input.PHI] = parts
    return u


def dynamic_pressure(density, velocity):
    """Dynamic pressure q = rho V^2 / 2 [Pa] (a definition; broadcast over arrays).

    Parameters
    ----------
    density : float or array_like
        Air density rho [kg/m^3].
    velocity : float or array_like
        Airspeed V [m/s].
    """
    v = np.asarray(velocity, dtype=float)
    return 0.5 * np.asarray(density, dtype=float) * v * v


def mach_number(velocity, speed_of_sound):
    """Mach number M = V / a [-] (a definition; broadcast over arrays).

    Parameters
    ----------
    velocity : float or array_like
        Airspeed V [m/s].
    speed_of_sound : float or array_like
        Speed of sound a [m/s].
    """
    return np.asarray(velocity, dtype=float) / np.asarray(speed_of_sound, dtype=float)


@dataclass(frozen=True)
class OperatingPoint:
    """A flight condition: geometric altitude, airspeed and angle of attack (broadcast arrays).

    The atmosphere is US 1976 at the geometric altitude (:func:`hypergap.atmosphere.
    standard_atmosphere`); the dynamic pressure and Mach number derive from it.

    Attributes
    ----------
    altitude : float or numpy.ndarray
        Geometric altitude h [m], in [0, 86 km] (US 1976).
    velocity : float or numpy.ndarray
        Airspeed V [m/s], > 0.
    alpha : float or numpy.ndarray
        Angle of attack [rad], positive nose up; 0 by default.
    """

    altitude: float | np.ndarray
    velocity: float | np.ndarray
    alpha: float | np.ndarray = 0.0

    def __post_init__(self) -> None:
        check_range("velocity", self.velocity, 0.0, np.inf, lo_open=True, hi_open=True,
                    unit="m/s")
        check_range("alpha", self.alpha, -np.pi / 2, np.pi / 2, unit="rad")
        _ = self.atmosphere  # validates the altitude range now, not on first use

    @classmethod
    def from_mach(cls, mach, altitude, alpha=0.0) -> OperatingPoint:
        """The operating point flying at Mach ``mach`` [-] at geometric ``altitude`` [m]."""
        check_range("mach", mach, 0.0, np.inf, lo_open=True, hi_open=True)
        a = standard_atmosphere(altitude).speed_of_sound
        return cls(altitude=altitude, velocity=np.asarray(mach, dtype=float) * a, alpha=alpha)

    @cached_property
    def atmosphere(self) -> AtmosphereState:
        """US 1976 state at :attr:`altitude`."""
        return standard_atmosphere(self.altitude)

    @property
    def dynamic_pressure(self):
        """q = rho V^2 / 2 [Pa]."""
        return dynamic_pressure(self.atmosphere.density, self.velocity)

    @property
    def mach(self):
        """M = V / a [-]."""
        return mach_number(self.velocity, self.atmosphere.speed_of_sound)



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
                self, name, check_range(f"vehicle.{name}", getattr(self, name), 0.0, np.inf,
                                        lo_open=True, hi_open=True)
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
