"""Types of the trim (statuses, bounds, one trimmed point); the solver is
:mod:`hypergap.dynamics.trim`."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from hypergap.records import Record
from hypergap.validation import InputError, check_range

__all__ = ["TrimBounds", "TrimPoint", "TrimStatus"]

#: Fallback bounds when the model's domain does not give them [rad, rad, -].
DEFAULT_ALPHA = (np.deg2rad(-10.0), np.deg2rad(20.0))
DEFAULT_DELTA_E = (np.deg2rad(-30.0), np.deg2rad(30.0))
DEFAULT_PHI = (0.0, 1.0)
#: Scaled residual (force / weight) below which a point is trimmed.
TOLERANCE = 1e-9
_NAMES = ("alpha", "delta_e", "phi")
_UNITS = ("rad", "rad", "")
_RES_NAMES = ("V'", "alpha'", "q'")
_RES_UNITS = ("m/s^2", "rad/s", "rad/s^2")


class TrimStatus(enum.Enum):
    """Outcome of a trim at one flight condition."""

    OK = "ok"                      #: trimmed, every variable strictly inside its bounds
    BOUND_ACTIVE = "bound active"  #: trimmed, but a variable sits on a bound (no margin)
    INFEASIBLE = "infeasible"      #: no trim inside the bounds: residual left at a bound
    OUT_OF_DOMAIN = "out of domain"  #: Mach or altitude outside the model's domain
    NOT_CONVERGED = "not converged"  #: residual left with no bound active


@dataclass(frozen=True)
class TrimBounds:
    """Box limits of the trim unknowns (``None``: from the model's domain, else defaults).

    Attributes
    ----------
    alpha, delta_e : tuple of float or None
        (low, high) [rad].
    phi : tuple of float or None
        (low, high) equivalence ratio [-]; default the domain's range intersected with [0, 1].
    """

    alpha: tuple[float, float] | None = None
    delta_e: tuple[float, float] | None = None
    phi: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for name in _NAMES:
            val = getattr(self, name)
            if val is None:
                continue
            lo, hi = (float(check_range(f"bounds.{name}", v)) for v in val)
            if not lo < hi:
                raise InputError(f"bounds.{name}",
                                 f"bounds.{name} = ({lo}, {hi}) must have low < high")
            object.__setattr__(self, name, (lo, hi))

    def resolve(self, model) -> TrimBounds:
        """Fill unset limits from ``model.domain`` (then the module defaults)."""
        vals = {}
        for name, default in zip(_NAMES, (DEFAULT_ALPHA, DEFAULT_DELTA_E, DEFAULT_PHI)):
            val = getattr(self, name)
            if val is None:
                dom = model.bounds(name)
                val = tuple(dom) if dom is not None else default
                if name == "phi":
                    val = (max(val[0], 0.0), min(val[1], 1.0)) if dom is not None else val
            vals[name] = (float(val[0]), float(val[1]))
        return TrimBounds(**vals)

    def as_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper limits as arrays in the order (alpha, delta_e, phi)."""
        lo = np.array([getattr(self, n)[0] for n in _NAMES])
        hi = np.array([getattr(self, n)[1] for n in _NAMES])
        return lo, hi


@dataclass(frozen=True)
class TrimPoint(Record):
    """A trimmed (or failed) flight condition.

    Attributes
    ----------
    velocity, altitude, gamma : float
        Airspeed [m/s], geometric altitude [m], flight-path angle [rad].
    mach, dynamic_pressure : float
        Mach number [-], dynamic pressure [Pa].
    alpha, delta_e, phi, theta : float
        Trim angle of attack [rad], elevon [rad], equivalence ratio [-], pitch angle [rad].
    residuals : numpy.ndarray
        (V' - a_c, alpha', q') left at the solution [m/s^2, rad/s, rad/s^2].
    status : TrimStatus
    message : str
        Why the point is not OK (which bound, what residual), or ``""``.
    iterations : int
        Solver iterations used (summed over the lattice starts tried).
    acceleration, gamma_rate : float
        Commanded path acceleration a_c [m/s^2] and path rate gamma'_c = q [rad/s] (0 in
        steady flight).
    excess_acceleration : float
        (T cos alpha - D)/m at the solution [m/s^2] (= a_c + g sin gamma when trimmed).
    """

    velocity: float
    altitude: float
    gamma: float
    mach: float
    dynamic_pressure: float
    alpha: float
    delta_e: float
    phi: float
    theta: float
    residuals: np.ndarray
    status: TrimStatus
    message: str
    iterations: int = 0
    acceleration: float = 0.0
    gamma_rate: float = 0.0
    excess_acceleration: float = float("nan")

    @property
    def ok(self) -> bool:
        """True when trimmed strictly inside the bounds (status OK)."""
        return self.status is TrimStatus.OK

    @property
    def trimmed(self) -> bool:
        """True when the residual is zero (status OK or BOUND_ACTIVE)."""
        return self.status in (TrimStatus.OK, TrimStatus.BOUND_ACTIVE)

    @property
    def state(self) -> np.ndarray:
        """Flight state x = [h, V, alpha, theta, q] [m, m/s, rad, rad, rad/s], q = gamma'_c."""
        return np.array([self.altitude, self.velocity, self.alpha, self.theta,
                         self.gamma_rate])

    @property
    def input(self) -> np.ndarray:
        """Input u = [delta_e, phi] [rad, -]."""
        return np.array([self.delta_e, self.phi])
