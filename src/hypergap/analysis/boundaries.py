"""Robustness boundaries checked three ways (issue #16): gap margin, linear stability, simulation.

Along altitude or velocity from a controller's design point (level flight, the other variable
held), three deviations are found by the same outward search on a grid of steps in both
directions at once, then refinement of each bracketed crossing
(:func:`hypergap.analysis._bracket.bracket_roots_batched`; every point of a round is one
vectorized trim + linearization, or one stack of flights):

(a) **gap margin**: where mu - nu vanishes (:func:`hypergap.analysis.margin_boundary`; the
    paper's section 5.3 boundary).  A *sufficient* condition: by Vinnicombe's robust stability
    theorem (Vinnicombe, *Uncertainty and Feedback*, 2001, Theorem 3.8) the loop is stable
    wherever b(P_i, K) > delta_nu(P_i, P_j), and b(P_j, K) > 0 only for a stable loop, so (a)
    can never lie beyond (b).
(b) **linear stability**: where the closed loop of the linearized off-design plant with the
    fixed controller first has a pole with Re >= 0.  Criterion f(d) = -max Re lambda(A_cl(d)),
    continuous in d, so the refinement converges to the crossing (closed-loop matrix:
    Zhou, Doyle & Glover, *Robust and Optimal Control*, 1996, Lemma 5.2).
(c) **nonlinear**: the full nonlinear closed loop held at the off-design level trim (reference
    and trim input held there, the design controller's gains) is started from the trim plus a
    small offset and flown for ``hold_time``.  It has *diverged* when the run aborts (altitude
    error above ``abort_altitude_error``, or airspeed below
    :data:`~hypergap.flightcontrol.simulate.STALL_SPEED`) or when the largest scaled
    deviation max_k |e_k(t)| / s_k over the last quarter of the window exceeds that at t = 0
    (e = [h, V, alpha, theta, q] - trim, s = the offset's scale); otherwise it has converged.
    The criterion is two-valued (+1 / -1), so every grid step is sampled (``stride=1``: no
    sign change between grid points is skipped) and the refinement is bisection.  All flights
    of a round fly at once (:func:`hypergap.flightcontrol.held.held_flights`, stacked in one
    integration).  :func:`held_divergence` (one flight on
    :func:`hypergap.flightcontrol.simulate_ascent` with a constant reference,
    :class:`HeldReference`) is kept as the independent check the stacked flights are tested
    against.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np

from hypergap.analysis._bracket import bracket_roots_batched, check_search
from hypergap.analysis.closed_loop import closed_loop_poles
from hypergap.analysis.robustness import (
    Axis,
    MarginBoundary,
    along_axis,
    batch_plants,
    margin_boundary,
)
from hypergap.dynamics.envelope import trim_sequence
from hypergap.dynamics.trim import TrimBounds
from hypergap.flightcontrol.held import held_flights
from hypergap.flightcontrol.simulate import ActuatorLimits, simulate_ascent
from hypergap.records import Record
from hypergap.validation import (
    InputError,
    TrimInfeasible,
    as_enum,
    check_array,
    check_range,
)

__all__ = [
    "AxisBoundary",
    "BoundaryValidation",
    "Criterion",
    "HeldReference",
    "linear_stability_boundary",
    "nonlinear_boundary",
    "stability_abscissa",
    "validate_boundaries",
]

#: Default initial offset of the held simulations, [h m, V m/s, alpha rad, theta rad, q rad/s].
DEFAULT_OFFSET = (10.0, 1.0, 0.0, 0.0, 0.0)


class Criterion(Enum):
    """Which boundary."""

    GAP_MARGIN = "gap_margin"
    LINEAR_STABILITY = "linear_stability"
    NONLINEAR = "nonlinear"


@dataclass(frozen=True)
class AxisBoundary(Record):
    """Deviations from the design point where one criterion is first violated.

    Attributes
    ----------
    criterion : Criterion
    axis : Axis
    decrease, increase : float
        |deviation| going down and going up [m or m/s]; ``inf`` when not found within
        ``max_deviation`` (or before the edge of trim, see ``limited_by_trim``).
    max_deviation, precision : float
        Search range and root precision [m or m/s].
    limited_by_trim : tuple of bool
        (up, down): the search stopped where no level trim exists.
    evaluations : int
        Criterion evaluations (plants, or simulations for the nonlinear criterion).
    """

    criterion: Criterion
    axis: Axis
    decrease: float
    increase: float
    max_deviation: float
    precision: float
    limited_by_trim: tuple[bool, bool]
    evaluations: int

    def as_pair(self) -> list[float | None]:
        """[decrease, increase], None where not found in the search range (for JSON)."""
        return [float(v) if np.isfinite(v) else None for v in (self.decrease, self.increase)]


def stability_abscissa(plant, controller, sign: int = -1) -> float:
    """Largest real part of the closed-loop poles of P with K [1/s]."""
    return float(np.max(closed_loop_poles(plant, controller, sign).real))


def linear_stability_boundary(plant_at: Callable, controller, design_velocity: float,
                              design_altitude: float, axis: Axis, *, max_deviation: float,
                              step: float, precision: float, sign: int = -1) -> AxisBoundary:
    """Criterion (b): first loss of closed-loop stability of the linearized plant along ``axis``.

    Parameters
    ----------
    plant_at : callable
        (velocity [m/s], altitude [m]) -> plant or None without trim (as
        :func:`hypergap.analysis.margin_boundary`).
    controller : control.StateSpace
        The fixed K, feedback u = sign * K y.
    design_velocity, design_altitude : float
        Design point [m/s], [m].
    axis : Axis
    max_deviation, step, precision : float
        Search range, bracketing step and precision [m or m/s].
    sign : {-1, +1}
    """
    axis = as_enum("axis", axis, Axis)
    check_search(max_deviation, step, precision)
    design = plant_at(float(design_velocity), float(design_altitude))
    if design is None or stability_abscissa(design, controller, sign) >= 0.0:
        raise TrimInfeasible("the design point has no trim or its closed loop is not stable",
                             field="design_point")

    def f_many(_, ds: np.ndarray) -> np.ndarray:
        at = [along_axis(axis, design_velocity, design_altitude, d) for d in ds]
        plants = batch_plants(plant_at, [v for v, _ in at], [h for _, h in at])
        return np.array([np.nan if p is None else -stability_abscissa(p, controller, sign)
                         for p in plants])

    br, = bracket_roots_batched(f_many, [(max_deviation, step, precision)])
    return AxisBoundary(Criterion.LINEAR_STABILITY, axis, br.decrease, br.increase,
                        float(max_deviation), float(precision), br.limited, br.evaluations)


@dataclass(frozen=True)
class HeldReference:
    """A constant reference: the plan interface of :func:`hypergap.flightcontrol.simulate_ascent`
    (``t``, ``states``, ``inputs``, ``delta_e``, ``duration``, ``phi_max``) held at one trim."""

    t: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    phi_max: float

    @classmethod
    def at(cls, state, inputs, duration: float, phi_max: float) -> HeldReference:
        """Hold ``state`` [h, V, alpha, theta, q] and ``inputs`` [delta_e, phi] for
        ``duration`` [s]."""
        x = check_array("state", state, shape=(5,))
        u = check_array("inputs", inputs, shape=(2,))
        for name, v in (("state", x), ("inputs", u)):
            if not np.all(np.isfinite(v)):
                raise InputError(name, f"{name} = {v.tolist()} must be finite")
        check_range("duration", duration, 0.0, None, lo_open=True, unit="s")
        return cls(np.array([0.0, float(duration)]), np.stack([x, x]), np.stack([u, u]),
                   float(phi_max))

    @property
    def duration(self) -> float:
        """Hold time [s]."""
        return float(self.t[-1])

    @property
    def delta_e(self) -> np.ndarray:
        """Trim elevon [rad] at the samples."""
        return self.inputs[:, 0]


def held_divergence(model, trim_point, controller, *, hold_time: float, offset,
                    actuator: ActuatorLimits, abort_altitude_error: float) -> float:
    """Growth ratio of the held nonlinear loop (see the module docstring, criterion (c)).

    Returns
    -------
    float
        max over the last quarter of the window of max_k |e_k| / s_k, divided by its value at
        t = 0; ``inf`` when the run aborted.  The loop has diverged when this is > 1.
    """
    x_t = np.array([trim_point.altitude, trim_point.velocity, trim_point.alpha,
                    trim_point.alpha + trim_point.gamma, 0.0])
    u_t = np.array([trim_point.delta_e, trim_point.phi])
    ref = HeldReference.at(x_t, u_t, hold_time, actuator.phi[1])
    off = np.asarray(offset, dtype=float)
    sim = simulate_ascent(model, ref, controller, actuator=actuator, initial_offset=off,
                          output_dt=hold_time / 200.0, abort_altitude_error=abort_altitude_error)
    if not sim.completed:
        return float("inf")
    scale = np.where(np.abs(off) > 0, np.abs(off), np.inf)
    e = np.max(np.abs(sim.x - x_t) / scale, axis=1)
    tail = e[sim.t >= 0.75 * hold_time]
    return float(np.max(tail) / e[0])


def nonlinear_boundary(model, controller, design_velocity: float, design_altitude: float,
                       axis: Axis, *, bounds: TrimBounds, actuator: ActuatorLimits,
                       max_deviation: float, step: float, precision: float,
                       hold_time: float = 120.0, offset=DEFAULT_OFFSET,
                       abort_altitude_error: float = 2000.0, guess=None) -> AxisBoundary:
    """Criterion (c): first divergence of the held nonlinear closed loop along ``axis``.

    Every grid point of both directions is flown at once (one vectorized trim, one stacked
    integration: :func:`hypergap.flightcontrol.held.held_flights`), then each crossing is
    refined by pairs of flights ``precision`` apart (:func:`hypergap.analysis._bracket.
    bracket_roots_batched` with every grid step sampled, so no sign change between grid
    points is skipped).

    Parameters
    ----------
    model : FlightModel
        The flown nonlinear model.
    controller : LQIController
        The design point's controller (its fixed gains are used at every deviation).
    design_velocity, design_altitude : float
        Design point [m/s], [m].
    axis : Axis
    bounds : TrimBounds
        Level-trim limits.
    actuator : ActuatorLimits
        Actuator limits of the flights.
    max_deviation, step, precision : float
        Search range, grid step and root precision [m or m/s].
    hold_time : float
        Flight time per trial [s].
    offset : array_like
        Initial offset from the trim [h m, V m/s, alpha rad, theta rad, q rad/s]; its
        non-zero entries also scale the deviations of the criterion.
    abort_altitude_error : float
        Altitude deviation that counts as divergence [m].
    guess : (alpha, delta_e, phi), optional
        Trim warm start.
    """
    axis = as_enum("axis", axis, Axis)
    check_search(max_deviation, step, precision)
    check_range("hold_time", hold_time, 0.0, 1e5, lo_open=True, unit="s")
    off = check_array("offset", offset, shape=(5,))
    if not np.any(off != 0.0):
        raise InputError("offset", "offset must have a non-zero entry (a perturbation to grow)")

    def f_many(_, ds: np.ndarray) -> np.ndarray:
        at = [along_axis(axis, design_velocity, design_altitude, d) for d in ds]
        vel, alt = (np.array(c, dtype=float) for c in zip(*at))
        sol = trim_sequence(model, vel, alt, bounds=bounds, guess=guess)
        ok = sol.ok
        out = np.full(ds.size, np.nan)  # no trim: not evaluable
        if ok.any():
            flights = held_flights(model, sol.states[ok], sol.inputs[ok], controller,
                                   hold_time=hold_time, offset=off, actuator=actuator,
                                   abort_altitude_error=abort_altitude_error)
            out[ok] = np.where(flights.diverged, -1.0, 1.0)
        return out

    br, = bracket_roots_batched(f_many, [(max_deviation, step, precision)], stride=1,
                                batch=None)
    return AxisBoundary(Criterion.NONLINEAR, axis, br.decrease, br.increase,
                        float(max_deviation), float(precision), br.limited, br.evaluations)


@dataclass(frozen=True)
class BoundaryValidation(Record):
    """The three boundaries along one axis and their ratios.

    Attributes
    ----------
    gap_margin : MarginBoundary
        (a), today's boundary.
    linear_stability, nonlinear : AxisBoundary
        (b) and (c).
    """

    gap_margin: MarginBoundary
    linear_stability: AxisBoundary
    nonlinear: AxisBoundary

    @property
    def axis(self) -> Axis:
        """The search axis."""
        return self.linear_stability.axis

    def conservatism(self) -> list[float | None]:
        """[decrease, increase] ratios (a)/(b) in [0, 1] (None where (b) was not found, or
        lies at the design point itself, where no ratio exists)."""
        a = (self.gap_margin.decrease, self.gap_margin.increase)
        b = (self.linear_stability.decrease, self.linear_stability.increase)
        return [float(x / y) if np.isfinite(y) and np.isfinite(x) and y > 0.0 else None
                for x, y in zip(a, b)]

    def gap_inside_stability(self) -> bool:
        """(a) no farther than (b) in both directions (what the theorem guarantees)."""
        tol = self.gap_margin.precision + self.linear_stability.precision
        return all(x <= y + tol for x, y in ((self.gap_margin.decrease,
                                              self.linear_stability.decrease),
                                             (self.gap_margin.increase,
                                              self.linear_stability.increase)))

    def nonlinear_agrees(self, rel_tol: float = 0.1) -> list[bool | None]:
        """[decrease, increase]: (c) within ``rel_tol`` of (b) (both found or both not)."""
        out = []
        for b, c in ((self.linear_stability.decrease, self.nonlinear.decrease),
                     (self.linear_stability.increase, self.nonlinear.increase)):
            if not np.isfinite(b) and not np.isfinite(c):
                out.append(True)
            elif np.isfinite(b) and np.isfinite(c):
                out.append(bool(abs(c - b) <= rel_tol * b + self.nonlinear.precision))
            else:
                out.append(False)
        return out


def validate_boundaries(plant_at: Callable, k_scaled, model, controller, design_velocity: float,
                        design_altitude: float, axis: Axis, *, bounds: TrimBounds,
                        actuator: ActuatorLimits, max_deviation: float, step: float,
                        precision: float, nonlinear_precision: float | None = None,
                        hold_time: float = 120.0, offset=DEFAULT_OFFSET,
                        guess=None) -> BoundaryValidation:
    """(a), (b) and (c) along one axis (see the module docstring).

    ``plant_at`` and ``k_scaled`` are the (scaled) loop plant family and controller of
    :func:`hypergap.analysis.margin_boundary`; ``model`` and ``controller`` (an
    :class:`~hypergap.flightcontrol.LQIController`) are flown for (c).
    ``nonlinear_precision`` defaults to 10 ``precision`` and the grid step of (c) is at least
    ``max_deviation / 8`` (each evaluation is a flight; the grid is flown at once).
    """
    kw = dict(max_deviation=max_deviation, step=step, precision=precision)
    gap = margin_boundary(plant_at, k_scaled, design_velocity, design_altitude, axis, **kw)
    lin = linear_stability_boundary(plant_at, k_scaled, design_velocity, design_altitude, axis,
                                    **kw)
    # each evaluation of (c) is a flight: the grid (8 steps each way) flown at once, the
    # crossing refined by pairs of flights to 10 x the precision of (a) and (b)
    nl_step = max(step, max_deviation / 8.0)
    nl_prec = min(nl_step, 10.0 * precision) if nonlinear_precision is None else \
        nonlinear_precision
    nl = nonlinear_boundary(model, controller, design_velocity, design_altitude, axis,
                            bounds=bounds, actuator=actuator, max_deviation=max_deviation,
                            step=nl_step, precision=nl_prec, hold_time=hold_time,
                            offset=offset, guess=guess)
    return BoundaryValidation(gap, lin, nl)
