"""Convenience: the design plant from a plan or a flight condition, and the LQI designed on it."""

from __future__ import annotations

import control

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.linearize import StateSet, linearize, linearize_arrays, make_statespace
from hypergap.dynamics.trim import trim
from hypergap.flightcontrol.lqi import LQIController, design_lqi
from hypergap.validation import TrimInfeasible, check_range

__all__ = ["design_lqi_on_plan", "plan_plant", "trimmed_plant"]


def plan_plant(model, plan, t: float = 0.0) -> control.StateSpace:
    """Linear plant (states [V, gamma, h, alpha, q], inputs [delta_e, phi], outputs [V, h])
    about the plan's trim at time ``t`` [s] (default: the ascent start, the paper's design
    point)."""
    t = check_range("t", t, 0.0, plan.duration, unit="s")
    a, b, c, d = linearize_arrays(model, plan.state_at(t), plan.input_at(t),
                                  states=StateSet.CONTROL, outputs=("V", "h"))
    return make_statespace(a, b, c, d, StateSet.CONTROL, ("V", "h"))


def trimmed_plant(model, velocity: float, altitude: float) -> control.StateSpace:
    """Linear plant about the level trim at (V [m/s], h [m]) (for gain schedules).

    Raises
    ------
    TrimInfeasible
        If the trim fails (the message of :func:`hypergap.dynamics.trim` is passed on).
    """
    tp = trim(model, float(velocity), float(altitude))
    if not tp.ok:
        raise TrimInfeasible(f"no trim at V = {velocity} m/s, h = {altitude} m: {tp.message}",
                             field="trim")
    return linearize(model, tp, states=StateSet.CONTROL, outputs=("V", "h"))


@single_blas_threaded
def design_lqi_on_plan(model, plan, Q=None, R=None, *, t: float = 0.0) -> LQIController:
    """:func:`design_lqi` on :func:`plan_plant` at time ``t`` of the plan (default the start)."""
    x = plan.state_at(t)
    return design_lqi(plan_plant(model, plan, t), Q, R, design_velocity=float(x[1]),
                      design_altitude=float(x[0]))

