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
from hypergap.dynamics.envelope import trim_sequence
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.dynamics.trim import solve_trim
from hypergap.flightcontrol import LQIController
from hypergap.flightcontrol.lqi import LOOP_C, LOOP_D
from hypergap.robust import scale_controller, scale_plant, scale_plants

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


class _PlantFamily:
    """(V, h) -> scaled loop plant or None; ``many`` does a batch in one vectorized trim and
    linearization.  Results are memoized by condition."""

    def __init__(self, model, bounds, scaling, design, controller) -> None:
        self.model, self.bounds, self.scaling = model, bounds, scaling
        self.controller = controller
        self.design = (design.alpha, design.delta_e, design.phi)
        self.last = self.design
        # trims found by ``many``: (V, h) -> (alpha, delta_e, phi), the warm starts of the next
        self.trims = {(float(design.velocity), float(design.altitude)): self.design}
        self.cache: dict[tuple[float, float], control.StateSpace | None] = {}

    @staticmethod
    def _key(velocity, altitude) -> tuple[float, float]:
        return (round(float(velocity), 9), round(float(altitude), 6))

    def __call__(self, velocity: float, altitude: float):
        key = self._key(velocity, altitude)
        if key in self.cache:
            return self.cache[key]
        tp = trim_point(self.model, velocity, altitude, bounds=self.bounds, guess=self.last)
        if not tp.ok:
            tp = trim_point(self.model, velocity, altitude, bounds=self.bounds)
        plant = None
        if tp.ok:
            self.last = (tp.alpha, tp.delta_e, tp.phi)
            plant = loop_plant_at(self.model, tp, self.controller, self.scaling)
        self.cache[key] = plant
        return plant

    def many(self, velocities, altitudes) -> list:
        """Plants at the conditions (V_k, h_k): one vectorized trim, each condition
        warm-started from the nearest trim found so far (the design trim first; continuation
        and the lattice search with restarts where that fails,
        :func:`hypergap.dynamics.trim_sequence`), one vectorized linearization."""
        keys = [self._key(v, h) for v, h in zip(velocities, altitudes)]
        todo = sorted({k for k in keys if k not in self.cache})
        if todo:
            vel, alt = (np.array(c) for c in zip(*todo))
            sol = trim_sequence(self.model, vel, alt, bounds=self.bounds,
                                guess=self._nearest_trims(vel, alt))
            for i, (k, plant) in enumerate(zip(todo, _solution_plants(self.model, self.scaling,
                                                                       sol))):
                self.cache[k] = plant
                if plant is not None:
                    self.trims[k] = tuple(sol.z[i])
        return [self.cache[k] for k in keys]

    def _nearest_trims(self, velocities, altitudes) -> np.ndarray:
        """(n, 3) the known trim nearest each condition, distance |dV| / 100 m/s + |dh| /
        1000 m (about the same change of dynamic pressure; only the start depends on it)."""
        known = np.array(list(self.trims))
        z = np.array(list(self.trims.values()))
        dist = (np.abs(velocities[:, None] - known[None, :, 0]) / 100.0
                + np.abs(altitudes[:, None] - known[None, :, 1]) / 1000.0)
        return z[np.argmin(dist, axis=1)]


def plant_family(model: FlightModel, bounds: TrimBounds, scaling: PlantScaling,
                 design: TrimPoint, controller: LQIController
                 ) -> Callable[[float, float], control.StateSpace | None]:
    """(V [m/s], h [m]) -> scaled loop plant of ``controller`` in level flight, or None where
    no trim exists strictly inside ``bounds``.

    Each trim is warm-started from the last one found (first the design trim ``design``),
    then from the multi-start lattice; results are memoized by condition.  The returned
    family also has ``many(velocities, altitudes)``: a batch in one vectorized trim and
    linearization (what the boundary searches use).
    """
    return _PlantFamily(model, bounds, scaling, design, controller)


def _solution_plants(model: FlightModel, scaling: PlantScaling, sol) -> list:
    """Scaled loop plants at the points of a trim solution (None where not OK)."""
    ok = sol.ok
    a, b, _, _ = linearize_arrays(model, sol.states, sol.inputs, states=StateSet.CONTROL,
                                  outputs=("V", "h"))
    out: list = [None] * ok.size
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return out
    # the loop plant is (A, B) with the controller's measurements (LOOP_C, LOOP_D), the same
    # for all points: scale the stack at once, one StateSpace per plant
    for k, P in zip(idx, scale_plants(a[idx], b[idx], LOOP_C, LOOP_D, scaling.inputs,
                                      scaling.outputs)):
        out[k] = P
    return out


def scaled_plants(model: FlightModel, bounds: TrimBounds, scaling: PlantScaling, velocity,
                  altitude, gamma=0.0, *, guess=None) -> list:
    """Scaled loop plants at many conditions: one vectorized trim (warm-started from
    ``guess``, (n, 3) alpha, delta_e, phi), one vectorized linearization; None where no trim
    exists strictly inside ``bounds``."""
    return _trimmed_plants(model, bounds, scaling, velocity, altitude, gamma, guess)[0]


def _trimmed_plants(model, bounds, scaling, velocity, altitude, gamma, guess):
    """:func:`scaled_plants` and the trim status of each condition."""
    sol = solve_trim(model, velocity, altitude, gamma, bounds=bounds, guess=guess)
    return _solution_plants(model, scaling, sol), sol.status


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
