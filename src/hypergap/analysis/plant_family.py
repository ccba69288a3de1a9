"""Families of scaled loop plants of one LQI controller over flight conditions.

The gap-margin maps and boundaries (paper section 4.2) compare the loop plant P_j at each
flight condition with the design plant P_i under the controller K_i.  Each plant is the level
(or path-rate) trim there, linearized on the ``StateSet.CONTROL`` states, seen through the
controller's measurements (:func:`hypergap.flightcontrol.lqi.loop_plant`) and scaled once for all
plants (y_hat = y / D_y, u_hat = u / D_u; Skogestad & Postlethwaite 2005, sec. 1.4), since the
nu-gap depends on units.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import control
import numpy as np

from hypergap.dynamics import FlightModel, StateSet, TrimBounds, TrimPoint
from hypergap.dynamics import linearize as linearize_point
from hypergap.dynamics import trim as trim_point
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.dynamics.trim import solve_trim
from hypergap.flightcontrol import LQIController
from hypergap.flightcontrol.lqi import loop_plant
from hypergap.robust import scale_controller, scale_plant

__all__ = ["PlantScaling", "grid_plants", "loop_plant_at", "plant_family", "scaled_controller",
           "scaled_plants"]


@dataclass(frozen=True)
class PlantScaling:
    """One scaling for every plant of a family.

    Attributes
    ----------
    inputs : numpy.ndarray
        D_u of [delta_e [rad], phi [-]].
    outputs : numpy.ndarray
        D_y of [V [m/s], gamma [rad], h [m], alpha [rad], q [rad/s]].
    """

    inputs: np.ndarray
    outputs: np.ndarray


def scaled_controller(controller: LQIController, scaling: PlantScaling) -> control.StateSpace:
    """K(s) in the scaled units of the plant family."""
    return scale_controller(controller.as_system(), scaling.inputs, scaling.outputs)


def loop_plant_at(model: FlightModel, point: TrimPoint, controller: LQIController,
                  scaling: PlantScaling) -> control.StateSpace:
    """The scaled loop plant of ``controller`` about the trim ``point``: linearized on the
    ``StateSet.CONTROL`` states with outputs [V, h], seen through the controller's
    measurements and scaled by ``scaling``."""
    lin = linearize_point(model, point, states=StateSet.CONTROL, outputs=("V", "h"))
    return scale_plant(controller.loop_plant(lin), scaling.inputs, scaling.outputs)


def plant_family(model: FlightModel, bounds: TrimBounds, scaling: PlantScaling,
                 design: TrimPoint, controller: LQIController
                 ) -> Callable[[float, float], control.StateSpace | None]:
    """(V [m/s], h [m]) -> scaled loop plant of ``controller`` in level flight, or None where
    no trim exists strictly inside ``bounds``.

    Each trim is warm-started from the last one found (first the design trim ``design``),
    then from the multi-start lattice; results are memoized by condition.
    """
    cache: dict[tuple[float, float], control.StateSpace | None] = {}
    last = [(design.alpha, design.delta_e, design.phi)]

    def plant_at(velocity: float, altitude: float):
        key = (round(velocity, 9), round(altitude, 6))
        if key in cache:
            return cache[key]
        tp = trim_point(model, velocity, altitude, bounds=bounds, guess=last[0])
        if not tp.ok:
            tp = trim_point(model, velocity, altitude, bounds=bounds)
        plant = None
        if tp.ok:
            last[0] = (tp.alpha, tp.delta_e, tp.phi)
            plant = loop_plant_at(model, tp, controller, scaling)
        cache[key] = plant
        return plant

    return plant_at


def scaled_plants(model: FlightModel, bounds: TrimBounds, scaling: PlantScaling, velocity,
                  altitude, gamma=0.0, *, guess=None) -> list:
    """Scaled loop plants at many conditions: one vectorized trim (warm-started from
    ``guess``, (n, 3) alpha, delta_e, phi), one vectorized linearization; None where no trim
    exists strictly inside ``bounds``."""
    return _trimmed_plants(model, bounds, scaling, velocity, altitude, gamma, guess)[0]


def _trimmed_plants(model, bounds, scaling, velocity, altitude, gamma, guess):
    """:func:`scaled_plants` and the trim status of each condition."""
    sol = solve_trim(model, velocity, altitude, gamma, bounds=bounds, guess=guess)
    ok = sol.ok
    a, b, _, _ = linearize_arrays(model, sol.states, sol.inputs, states=StateSet.CONTROL,
                                  outputs=("V", "h"))
    return ([scale_plant(loop_plant(a[k], b[k]), scaling.inputs, scaling.outputs) if ok[k]
             else None for k in range(ok.size)], sol.status)


def grid_plants(model: FlightModel, bounds: TrimBounds, scaling: PlantScaling, velocities,
                altitudes, *, guess=None) -> tuple[list[list], np.ndarray]:
    """:func:`scaled_plants` of level flight on a (velocity, altitude) grid, ``[alt][vel]``,
    and the (n_alt, n_vel) object array of each point's :class:`~hypergap.dynamics.TrimStatus`
    (why a point has no plant: :func:`hypergap.analysis.robustness_map`'s ``trim_status``)."""
    vv, hh = np.meshgrid(velocities, altitudes)
    flat, status = _trimmed_plants(model, bounds, scaling, vv.ravel(), hh.ravel(), 0.0, guess)
    n_v = len(velocities)
    return ([flat[i * n_v:(i + 1) * n_v] for i in range(len(altitudes))],
            np.asarray(status, dtype=object).reshape(vv.shape))
