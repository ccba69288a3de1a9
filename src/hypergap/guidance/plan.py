"""The result types of the ascent planner (:func:`hypergap.guidance.plan_ascent`): the plan's
time history and trim schedule, its per-phase summary, and the failure it raises.

Liu et al. (2023), section 4.1; see docs/guidance.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.validation import StageFailure
from hypergap.vocabulary import input_vector, state_vector

__all__ = ["AscentInfeasible", "AscentPlan", "PhaseSummary"]


class AscentInfeasible(StageFailure):
    """The requested ascent cannot be flown by the vehicle.

    A :class:`~hypergap.validation.StageFailure`, not an ``InputError``: the phases are valid,
    the vehicle just cannot fly them (too little thrust, no trim along the way).

    Attributes
    ----------
    reason : str
        What fails (the message).
    mach : float or None
        Mach number where it fails first.
    shortfall : float or None
        How much is missing, in ``shortfall_unit``.
    shortfall_unit : str
        Unit of the shortfall (``"N"`` of thrust, ``"-"`` of equivalence ratio, ``"rad/s"``).
    """

    def __init__(self, reason: str, *, mach: float | None = None,
                 shortfall: float | None = None, shortfall_unit: str = "",
                 field: str = "phases") -> None:
        super().__init__(reason, field=field)
        self.mach = mach
        self.shortfall = shortfall
        self.shortfall_unit = shortfall_unit


@dataclass(frozen=True)
class PhaseSummary:
    """Start and end of one phase (the analogue of the paper's Table 3).

    Altitudes are geometric [m] with the geopotential ones [m'] alongside (the paper's Table 3
    quotes geopotential altitudes).
    """

    name: str
    t_start: float
    t_end: float
    altitude_start: float
    altitude_end: float
    altitude_start_geopotential: float
    altitude_end_geopotential: float
    mach_start: float
    mach_end: float
    velocity_start: float
    velocity_end: float
    q_start: float
    q_end: float


@dataclass(frozen=True, eq=False)
class AscentPlan:
    """A planned ascent: commanded trajectory and trim schedule (arrays over time samples).

    Attributes
    ----------
    t : numpy.ndarray
        Time [s], strictly increasing from 0.
    velocity, altitude, altitude_geopotential : numpy.ndarray
        V [m/s], geometric h [m], geopotential H [m'].
    mach, dynamic_pressure : numpy.ndarray
        Mach [-] and q [Pa].
    flight_path_angle, flight_path_angle_rate : numpy.ndarray
        gamma [rad], gamma' [rad/s].
    acceleration : numpy.ndarray
        a_c = V' [m/s^2].
    alpha, delta_e, phi, theta, pitch_rate : numpy.ndarray
        Trim angle of attack [rad], elevon [rad], equivalence ratio [-], pitch angle [rad],
        pitch rate q = gamma' [rad/s].
    phase_index : numpy.ndarray
        Index into ``phases`` of each sample.
    phases : tuple
        The phases flown.
    summary : tuple of PhaseSummary
        Start/end states per phase (Table 3 analogue).
    phi_max, thrust_margin : float
        Limits used.
    gamma_rate_limits : tuple of float
        (min, max) gamma' [rad/s].
    """

    t: np.ndarray
    velocity: np.ndarray
    altitude: np.ndarray
    altitude_geopotential: np.ndarray
    mach: np.ndarray
    dynamic_pressure: np.ndarray
    flight_path_angle: np.ndarray
    flight_path_angle_rate: np.ndarray
    acceleration: np.ndarray
    alpha: np.ndarray
    delta_e: np.ndarray
    phi: np.ndarray
    theta: np.ndarray
    pitch_rate: np.ndarray
    phase_index: np.ndarray
    phases: tuple
    summary: tuple
    phi_max: float
    thrust_margin: float
    gamma_rate_limits: tuple[float, float]

    @property
    def duration(self) -> float:
        """Total time [s]."""
        return float(self.t[-1])

    @property
    def max_phi(self) -> float:
        """Largest trim equivalence ratio along the plan [-] (checked <= phi_max)."""
        return float(np.max(self.phi))

    @property
    def gamma_rate_range(self) -> tuple[float, float]:
        """(min, max) planned gamma' [rad/s] (checked inside ``gamma_rate_limits``)."""
        return float(np.min(self.flight_path_angle_rate)), \
            float(np.max(self.flight_path_angle_rate))

    @property
    def states(self) -> np.ndarray:
        """Reference flight-model states [h, V, alpha, theta, q], shape (N, 5)."""
        return state_vector(altitude=self.altitude, velocity=self.velocity, alpha=self.alpha,
                            theta=self.theta, pitch_rate=self.pitch_rate)

    @property
    def inputs(self) -> np.ndarray:
        """Trim inputs [delta_e, phi], shape (N, 2)."""
        return input_vector(delta_e=self.delta_e, phi=self.phi)

    def _at(self, t, a):
        return np.interp(np.asarray(t, dtype=float), self.t, a)

    def state_at(self, t) -> np.ndarray:
        """Reference state [h, V, alpha, theta, q] at time(s) t (linear interpolation)."""
        return state_vector(altitude=self._at(t, self.altitude),
                            velocity=self._at(t, self.velocity), alpha=self._at(t, self.alpha),
                            theta=self._at(t, self.theta), pitch_rate=self._at(t, self.pitch_rate))

    def input_at(self, t) -> np.ndarray:
        """Trim input [delta_e, phi] at time(s) t."""
        return input_vector(delta_e=self._at(t, self.delta_e), phi=self._at(t, self.phi))

    def reference_at(self, t) -> np.ndarray:
        """Commanded [V, h] at time(s) t."""
        return np.stack([self._at(t, self.velocity), self._at(t, self.altitude)], axis=-1)

    def acceleration_profile(self, phase: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(V [m/s], a_c [m/s^2]) along one phase: the acceleration profile a(V)."""
        sel = self.phase_index == phase
        return self.velocity[sel], self.acceleration[sel]
