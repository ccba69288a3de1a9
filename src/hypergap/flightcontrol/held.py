"""Many held closed-loop flights integrated as one system (boundary validation, criterion (c)).

A held flight starts at a trim with a small offset and flies the fixed-gain LQI law of
:mod:`hypergap.flightcontrol.simulate` with a constant reference (the trim itself) for a hold
time; the loop has diverged when the deviations grow (:func:`held_flights` returns the growth
ratio).  Searching the nonlinear stability boundary needs many such flights at different trims;
one call of the right-hand side costs about the same for one flight as for a few dozen (the
flight model, the law and the actuators are vectorized over a leading axis), so the flights of
one search step are stacked into a single ``solve_ivp`` system: N flights for about the cost of
the hardest one.

The law and the actuator model are those of :func:`~hypergap.flightcontrol.simulate_ascent`
(``_law``, ``_Loop.applied``).  What differs from N separate runs:

- a flight that aborts (altitude error above the abort threshold, airspeed below 50 m/s, a
  non-finite state) is frozen (its derivative is zero from then on) instead of ending the
  integration, and reported as diverged (ratio ``inf``);
- the step-size control sees the RMS of all N flights' error estimates, so the tolerances are
  divided by sqrt(N): the error of any one flight is held to what its own run would allow;
- the integrator is Radau IIA of order 5 (implicit, L-stable; Hairer & Wanner, *Solving
  Ordinary Differential Equations II*, 2nd ed., 1996, section IV.8; ``solve_ivp`` "Radau")
  with the block-diagonal Jacobian sparsity of independent flights (one 8 x 8 block each,
  so a finite-difference Jacobian costs 8 right-hand sides whatever N).  The explicit RK45
  of a single run is held by its stability limit, not its accuracy: the elevon's first-order
  lag (tau = 0.05 s, eigenvalue -1/tau) bounds its step by about 3.3 tau = 0.165 s (the
  measured mean step of a 120 s hold is 0.164 s), so it takes about 730 steps of six
  right-hand sides per hold where Radau's steps follow the error estimate.  On the default
  run's boundary validation the growth ratios of the two integrators agree to 6e-7
  relative, with the same divergence decisions and the same boundaries, at 0.35 of the CPU
  time (docs/control.md, benchmarks/bench_sim_stages.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import block_diag

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.eom import derivatives_rows
from hypergap.flightcontrol.simulate import STALL_SPEED, ActuatorLimits, _law, _Loop
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import ControlState, State

__all__ = ["HeldFlights", "held_flights"]

#: Absolute tolerances of one flight's [h, V, alpha, theta, q, x_eV, x_eh, delta_e], as
#: :func:`hypergap.flightcontrol.simulate_ascent`'s defaults.
_ATOL = np.array([1e-2, 1e-3, 1e-7, 1e-7, 1e-7, 1e-2, 1e-2, 1e-7])


@dataclass(frozen=True)
class HeldFlights:
    """Outcome of :func:`held_flights`, one entry per flight.

    Attributes
    ----------
    ratio : numpy.ndarray
        Growth ratio: max over the last quarter of the hold of max_k |x_k - x_trim,k| / s_k,
        divided by its value at t = 0 (s = the non-zero entries of the offset); ``inf`` for
        a flight that aborted.  The loop has diverged where this is > 1.
    aborted : numpy.ndarray of bool
        Flights that left the abort limits (altitude error, stall, non-finite state).
    """

    ratio: np.ndarray
    aborted: np.ndarray

    @property
    def diverged(self) -> np.ndarray:
        """ratio > 1."""
        return self.ratio > 1.0


class _HeldReference:
    """Constant references: flight i holds its own trim (states (N, 5), inputs (N, 2))."""

    def __init__(self, states: np.ndarray, inputs: np.ndarray) -> None:
        self.states, self.inputs = states, inputs

    def __call__(self, t):
        return self.states, self.inputs


class _HeldBatch:
    """Right-hand side of N stacked held flights (module docstring)."""

    def __init__(self, model, controller, states, inputs, act: ActuatorLimits,
                 abort_altitude_error: float) -> None:
        self.ref = _HeldReference(states, inputs)
        self.loop = _Loop(model, self.ref, act, None, None, abort_altitude_error)
        self.model, self.controller, self.act = model, controller, act
        self.abort = abort_altitude_error
        self.width = 8 if self.loop.rate_limited else 7
        self.n = states.shape[0]
        self.rows = self._trim_rows()  # (N, width) each flight's trim: the frozen stand-in

    def alive(self, y: np.ndarray) -> np.ndarray:
        """(..., N) flights still inside the abort limits, for states (..., N, width)."""
        return (np.all(np.isfinite(y), axis=-1) & (y[..., State.V] > STALL_SPEED)
                & (np.abs(y[..., State.H] - self.ref.states[:, State.H]) <= self.abort))

    def __call__(self, t, flat):
        y = flat.reshape(self.n, self.width)
        live = self.alive(y)
        # a frozen flight is evaluated at its trim (finite, valid) and its derivative zeroed
        y = np.where(live[:, None], y, self.rows)
        x, xe = y[:, :5], y[:, 5:7]
        uc, xp, r, _ = _law(self.ref, self.controller, None, t, x, xe)
        de_c, u = self.loop.applied(y, uc)
        out = np.empty_like(y)
        out[:, :5] = derivatives_rows(self.model, x, u)  # live or trim rows: checked
        out[:, 5:7] = r - xp[:, [ControlState.V, ControlState.H]]
        if self.loop.rate_limited:
            out[:, 7] = np.clip((de_c - y[:, 7]) / self.act.time_constant,
                                -self.act.delta_e_rate, self.act.delta_e_rate)
        out[~live] = 0.0
        return out.ravel()

    def _trim_rows(self) -> np.ndarray:
        rows = np.zeros((self.n, self.width))
        rows[:, :5] = self.ref.states
        if self.loop.rate_limited:
            rows[:, 7] = np.clip(self.ref.inputs[:, 0], *self.act.delta_e)
        return rows


@single_blas_threaded
def held_flights(model, states, inputs, controller, *, hold_time: float, offset,
                 actuator: ActuatorLimits, abort_altitude_error: float = 2000.0,
                 rtol: float = 1e-7, max_step: float = 1.0, samples: int = 200) -> HeldFlights:
    """Fly N held closed loops at once and measure whether each diverges.

    Parameters
    ----------
    model : FlightModel
        The flown nonlinear model.
    states : array_like
        (N, 5) trim states [h, V, alpha, theta, q] held by the flights [m, m/s, rad, rad,
        rad/s].
    inputs : array_like
        (N, 2) trim inputs [delta_e, phi] [rad, -].
    controller : LQIController
        Fixed gains (``gains_at``), the same for every flight.
    hold_time : float
        Flight time [s].
    offset : array_like
        Initial offset from the trim [h m, V m/s, alpha rad, theta rad, q rad/s], the same
        for every flight; its non-zero entries scale the deviations of the ratio.
    actuator : ActuatorLimits
        Actuator limits (the rate-limited elevon adds a state).
    abort_altitude_error : float
        Altitude deviation from the trim at which a flight is stopped as diverged [m].
    rtol, max_step : float
        Relative tolerance and largest step of one flight (the defaults of
        :func:`~hypergap.flightcontrol.simulate_ascent`); the stacked system uses rtol and the
        absolute tolerances divided by sqrt(N), integrated by Radau IIA (module docstring).
    samples : int
        Output samples over the hold (the ratio is taken on them).

    Returns
    -------
    HeldFlights
    """
    x_t = check_array("states", states, ndim=2)
    u_t = check_array("inputs", inputs, ndim=2)
    if x_t.shape[1:] != (5,) or u_t.shape != (x_t.shape[0], 2) or x_t.shape[0] == 0:
        raise InputError("states", f"states must be (N, 5) and inputs (N, 2) with N >= 1, got "
                                   f"{x_t.shape} and {u_t.shape}")
    for name, arr in (("states", x_t), ("inputs", u_t)):
        bad = ~np.isfinite(arr)
        if bad.any():
            i, j = (int(v) for v in np.argwhere(bad)[0])
            raise InputError(name, f"{name}[{i}, {j}] = {arr[i, j]!r} must be finite")
    hold = check_range("hold_time", hold_time, 0.0, 1e5, lo_open=True, unit="s")
    off = check_array("offset", offset, shape=(5,))
    if not np.any(off != 0.0):
        raise InputError("offset", "offset must have a non-zero entry (a perturbation to grow)")
    if not isinstance(actuator, ActuatorLimits):
        raise InputError("actuator", "actuator must be an ActuatorLimits")
    check_range("abort_altitude_error", abort_altitude_error, 0.0, None, lo_open=True, unit="m")
    check_range("rtol", rtol, 0.0, 0.1, lo_open=True)
    check_range("max_step", max_step, 0.0, None, lo_open=True, unit="s")
    check_range("samples", samples, 4, 1e6)
    if int(samples) != samples:
        raise InputError("samples", f"samples = {samples!r} must be an integer in [4, 1e6]")
    batch = _HeldBatch(model, controller, x_t, u_t, actuator, float(abort_altitude_error))
    y0 = batch.rows.copy()
    y0[:, :5] += off
    shrink = 1.0 / np.sqrt(batch.n)
    t_eval = np.linspace(0.0, hold, int(samples) + 1)
    # independent flights: the Jacobian is block diagonal, one (width x width) block each
    sparsity = block_diag([np.ones((batch.width, batch.width))] * batch.n, format="csc")
    sol = solve_ivp(batch, (0.0, hold), y0.ravel(), method="Radau", t_eval=t_eval,
                    rtol=rtol * shrink, atol=np.tile(_ATOL[:batch.width], batch.n) * shrink,
                    max_step=max_step, jac_sparsity=sparsity)
    if sol.status != 0:  # the solver stopped early: no flight completed
        return HeldFlights(ratio=np.full(batch.n, np.inf), aborted=np.ones(batch.n, bool))
    y = sol.y.T.reshape(sol.t.size, batch.n, batch.width)
    aborted = ~np.all(batch.alive(y), axis=0)
    scale = np.where(np.abs(off) > 0, np.abs(off), np.inf)
    e = np.max(np.abs(y[:, :, :5] - x_t) / scale, axis=2)  # (times, N)
    tail = e[sol.t >= 0.75 * hold]  # never empty: t_eval reaches hold with >= 4 samples
    ratio = np.max(tail, axis=0) / e[0]
    return HeldFlights(ratio=np.where(aborted, np.inf, ratio), aborted=aborted)
