"""Tracking metrics of a closed-loop ascent simulation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.records import Record

__all__ = ["TrackingMetrics", "tracking_met", "tracking_metrics"]


@dataclass(frozen=True)
class TrackingMetrics(Record):
    """Figures of one simulated ascent (SI units, radians).

    Attributes
    ----------
    max_altitude_error, max_velocity_error : float
        max |h - h_r| [m], max |V - V_r| [m/s].
    rms_altitude_error, rms_velocity_error : float
        Time-weighted RMS errors (trapezoidal) [m], [m/s].
    max_alpha, min_alpha : float
        Extremes of the angle of attack [rad].
    max_abs_delta_e : float
        max |delta_e| applied [rad].
    max_phi, min_phi : float
        Extremes of the applied equivalence ratio [-].
    max_abs_delta_e_rate : float
        max |d delta_e / dt| of the applied elevon [rad/s] (finite differences).
    saturated_fraction : float
        Share of samples where a command was clipped by the actuator limits.
    completed : bool
        The simulation reached the end of the plan without aborting.
    """

    max_altitude_error: float
    max_velocity_error: float
    rms_altitude_error: float
    rms_velocity_error: float
    max_alpha: float
    min_alpha: float
    max_abs_delta_e: float
    max_phi: float
    min_phi: float
    max_abs_delta_e_rate: float
    saturated_fraction: float
    completed: bool

    def meets(self, altitude_error: float, velocity_error: float) -> bool:
        """:func:`tracking_met` of this run against ``altitude_error`` [m] and
        ``velocity_error`` [m/s] (``hypergap run`` passes its ``[requirements]``)."""
        return tracking_met(self.completed, self.max_altitude_error, self.max_velocity_error,
                            altitude_error, velocity_error)


def tracking_met(completed: bool, max_altitude_error: float, max_velocity_error: float,
                 altitude_error: float, velocity_error: float) -> bool:
    """Completed with max |h error| < ``altitude_error`` [m] and max |V error| <
    ``velocity_error`` [m/s]."""
    return bool(completed and max_altitude_error < altitude_error
                and max_velocity_error < velocity_error)


def _rms(t: np.ndarray, e: np.ndarray) -> float:
    if t.size < 2 or t[-1] <= t[0]:
        return float(np.sqrt(np.mean(e**2))) if e.size else 0.0
    return float(np.sqrt(np.trapezoid(e**2, t) / (t[-1] - t[0])))


def tracking_metrics(t, altitude_error, velocity_error, alpha, delta_e, phi, saturated,
                     completed: bool) -> TrackingMetrics:
    """Compute :class:`TrackingMetrics` from sampled histories (1-D arrays over time)."""
    t = np.asarray(t, dtype=float)
    de = np.asarray(delta_e, dtype=float)
    rate = np.abs(np.diff(de) / np.diff(t)) if t.size > 1 else np.zeros(1)
    return TrackingMetrics(
        max_altitude_error=float(np.max(np.abs(altitude_error))),
        max_velocity_error=float(np.max(np.abs(velocity_error))),
        rms_altitude_error=_rms(t, np.asarray(altitude_error, float)),
        rms_velocity_error=_rms(t, np.asarray(velocity_error, float)),
        max_alpha=float(np.max(alpha)), min_alpha=float(np.min(alpha)),
        max_abs_delta_e=float(np.max(np.abs(de))),
        max_phi=float(np.max(phi)), min_phi=float(np.min(phi)),
        max_abs_delta_e_rate=float(np.max(rate)) if rate.size else 0.0,
        saturated_fraction=float(np.mean(saturated)),
        completed=bool(completed),
    )
