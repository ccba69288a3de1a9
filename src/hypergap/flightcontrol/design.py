"""Convenience: the design plant from a plan or a flight condition, and the LQI designed on it."""

from __future__ import annotations

import control

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.linearize import StateSet, linearize, linearize_arrays, make_statespace
from hypergap.dynamics.trim import trim
from hypergap.dynamics.trim_types import TrimBounds, TrimPoint
from hypergap.flightcontrol.lqi import LQIController, design_lqi
from hypergap.validation import TrimInfeasible, check_range
from hypergap.vocabulary import State

__all__ = ["design_lqi_at_trim", "design_lqi_on_plan", "plan_plant", "trim_or_raise",
           "trimmed_plant"]


def plan_plant(model, plan, t: float = 0.0) -> control.StateSpace:
    """Linear plant (states [V, gamma, h, alpha, q], inputs [delta_e, phi], outputs [V, h])
    about the plan's trim at time ``t`` [s] (default: the ascent start, the paper's design
    point)."""
    t = check_range("t", t, 0.0, plan.duration, unit="s")
    a, b, c, d = linearize_arrays(model, plan.state_at(t), plan.input_at(t),
                                  states=StateSet.CONTROL, outputs=("V", "h"))
    return make_statespace(a, b, c, d, StateSet.CONTROL, ("V", "h"))


def trim_or_raise(model, velocity: float, altitude: float, gamma: float = 0.0, *,
                  bounds: TrimBounds | None = None, guess=None, where: str = "",
                  field: str = "trim") -> TrimPoint:
    """The trim at (V [m/s], h [m], gamma [rad]) strictly inside ``bounds``
    (:func:`hypergap.dynamics.trim`, warm-started from ``guess`` (alpha, delta_e, phi)).

    Raises
    ------
    TrimInfeasible
        If the trim fails, naming ``where`` (e.g. "the ascent start") and ``field``; the
        message of :func:`hypergap.dynamics.trim` is passed on.
    """
    tp = trim(model, float(velocity), float(altitude), float(gamma), bounds=bounds,
              guess=guess)
    if not tp.ok:
        at = f" the {where} (" if where else " "
        end = ")" if where else ""
        raise TrimInfeasible(f"no trim at{at}V = {velocity:.1f} m/s, h = {altitude:.0f} m"
                             f"{end}: {tp.message}", field=field)
    return tp


def trimmed_plant(model, velocity: float, altitude: float) -> control.StateSpace:
    """Linear plant about the level trim at (V [m/s], h [m]) (for gain schedules).

    Raises
    ------
    TrimInfeasible
        If the trim fails (see :func:`trim_or_raise`).
    """
    tp = trim_or_raise(model, velocity, altitude)
    return linearize(model, tp, states=StateSet.CONTROL, outputs=("V", "h"))


@single_blas_threaded
def design_lqi_at_trim(model, velocity: float, altitude: float, gamma: float = 0.0, Q=None,
                       R=None, *, bounds: TrimBounds | None = None, guess=None,
                       where: str = "design point") -> tuple[TrimPoint, LQIController]:
    """Trim at (V [m/s], h [m], gamma [rad]), linearize on the paper's [dV, dgamma, dh,
    dalpha, dq] states with outputs [V, h] and design the LQI there (Liu et al. 2023,
    section 4.2).

    Returns
    -------
    (TrimPoint, LQIController)

    Raises
    ------
    TrimInfeasible
        If the trim fails (field ``design_point``; see :func:`trim_or_raise`).
    """
    tp = trim_or_raise(model, velocity, altitude, gamma, bounds=bounds, guess=guess,
                       where=where, field="design_point")
    plant = linearize(model, tp, states=StateSet.CONTROL, outputs=("V", "h"))
    return tp, design_lqi(plant, Q, R, design_velocity=velocity, design_altitude=altitude)


@single_blas_threaded
def design_lqi_on_plan(model, plan, Q=None, R=None, *, t: float = 0.0) -> LQIController:
    """:func:`design_lqi` on :func:`plan_plant` at time ``t`` of the plan (default the start)."""
    x = plan.state_at(t)
    return design_lqi(plan_plant(model, plan, t), Q, R, design_velocity=float(x[State.V]),
                      design_altitude=float(x[State.H]))

