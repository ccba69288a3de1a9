"""One controller along the planned ascent, and the flight-condition grid around it.

The paper (Liu et al. 2023, section 4.2, end, and Figures 7-9) judges each design point's
controller K_i on the plants P_j met along the velocity-driven ascent and on a
(velocity, altitude) map that contains that ascent.  This module samples the plan
(:func:`path_samples`), evaluates b(P_j, K_i), nu(P_i, P_j) and loop stability at the samples
(:func:`path_margins`, with the plants of :mod:`hypergap.analysis.plant_family`) and lays out
the map's grid (:func:`map_grid`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.analysis.plant_family import (
    PlantScaling,
    plant_family,
    scaled_controller,
    scaled_plants,
)
from hypergap.analysis.robustness import PlantMargins, plant_margins
from hypergap.dynamics import FlightModel, TrimBounds, TrimPoint
from hypergap.flightcontrol import LQIController
from hypergap.records import Record

__all__ = ["PathMargins", "PathSamples", "map_grid", "path_margins", "path_samples"]


@dataclass(frozen=True)
class PathSamples:
    """Samples of an ascent plan, evenly spread in time (first and last included).

    Attributes
    ----------
    index : numpy.ndarray
        Plan sample indices (int).
    t, velocity, altitude, gamma : numpy.ndarray
        Time [s], airspeed [m/s], geometric altitude [m] and flight-path angle [rad] there.
    guess : numpy.ndarray
        (n, 3) the plan's trim (alpha [rad], delta_e [rad], phi [-]), a warm start for
        re-trimming the samples.
    """

    index: np.ndarray
    t: np.ndarray
    velocity: np.ndarray
    altitude: np.ndarray
    gamma: np.ndarray
    guess: np.ndarray

    @property
    def conditions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(velocity, altitude, gamma), the trim conditions of the samples."""
        return self.velocity, self.altitude, self.gamma


def path_samples(plan, n_points: int) -> PathSamples:
    """``n_points`` samples of ``plan`` (a :class:`hypergap.guidance.AscentPlan`) evenly
    spread over its sample indices (fewer when the plan has fewer samples)."""
    idx = np.unique(np.linspace(0, plan.t.size - 1, n_points).round().astype(int))
    t, vel, alt, gam = (np.asarray(a)[idx] for a in (plan.t, plan.velocity, plan.altitude,
                                                     plan.flight_path_angle))
    guess = np.stack([np.asarray(a)[idx] for a in (plan.alpha, plan.delta_e, plan.phi)], -1)
    return PathSamples(idx, t, vel, alt, gam, guess)


@dataclass(frozen=True)
class PathMargins(Record):
    """NCSM, nu-gap and gap margin of one controller along the planned ascent.

    Attributes
    ----------
    t, velocity, altitude, gamma : numpy.ndarray
        Plan samples [s, m/s, m, rad]; the plants are trimmed at the plan's flight-path angle.
    margins : PlantMargins
        b(P_j, K_i), nu(P_i, P_j) and loop stability at each sample (NaN where no trim).
    """

    t: np.ndarray
    velocity: np.ndarray
    altitude: np.ndarray
    gamma: np.ndarray
    margins: PlantMargins


def path_margins(model: FlightModel, bounds: TrimBounds, scaling: PlantScaling,
                 design: TrimPoint, controller: LQIController, plan,
                 n_points: int = 60) -> PathMargins:
    """Evaluate ``controller`` (designed at ``design``) along the ascent ``plan``.

    The design plant P_i is the level trim at the design point's (V, h) (as on the maps); each
    P_j is trimmed at a plan sample with the plan's flight-path angle, warm-started from the
    plan's own trim (Liu et al. 2023, section 4.2, end).

    Parameters
    ----------
    model : FlightModel
    bounds : TrimBounds
        Trim limits; no plant where no trim exists strictly inside them.
    scaling : PlantScaling
        The one scaling of every plant.
    design : TrimPoint
        The controller's design trim.
    controller : LQIController
    plan : AscentPlan
    n_points : int
        Plan samples (:func:`path_samples`).
    """
    s = path_samples(plan, n_points)
    plants = scaled_plants(model, bounds, scaling, *s.conditions, guess=s.guess)
    design_plant = plant_family(model, bounds, scaling, design, controller)(design.velocity,
                                                                             design.altitude)
    k = scaled_controller(controller, scaling)
    return PathMargins(s.t, s.velocity, s.altitude, s.gamma,
                       plant_margins(design_plant, k, plants))


def map_grid(velocity: float, altitude: float, plan=None, *, velocity_span: float,
             altitude_span: float, grid: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """(velocities [m/s], altitudes [m]) of a robustness map.

    With a plan, the grid covers the whole planned ascent (its (V, h) bounding box) widened by
    ``velocity_span`` [m/s] and ``altitude_span`` [m], so that every design point's map shows
    the ascent path, the design points and the region around them (as the paper's Figures
    7-9); without one it is centred on the design point (``velocity``, ``altitude``).
    ``grid`` is the number of (velocity, altitude) points.
    """
    if plan is None:
        v_lo = v_hi = velocity
        h_lo = h_hi = altitude
    else:
        v_lo, v_hi = float(np.min(plan.velocity)), float(np.max(plan.velocity))
        h_lo, h_hi = float(np.min(plan.altitude)), float(np.max(plan.altitude))
    velocities = np.linspace(v_lo - velocity_span, v_hi + velocity_span, grid[0])
    altitudes = np.linspace(h_lo - altitude_span, h_hi + altitude_span, grid[1])
    return velocities, altitudes
