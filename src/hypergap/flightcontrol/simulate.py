"""Nonlinear closed-loop ascent: the flight model, the LQI law scheduled on the plan, actuators.

Integrated with ``scipy.integrate.solve_ivp`` from the plan's initial trim to its end.  State
vector: the flight-model states x = [h, V, alpha, theta, q], the two integrator states x_e and,
when the elevon is rate limited, the elevon position.  At time t the plan gives the reference
state x_r(t) and trim input u_r(t) (C2 cubic spline through its samples) and the law is::

    x_p = [V - V_r, gamma - gamma_r, h - h_r, alpha - alpha_r, q - q_r]   (gamma = theta - alpha)
    x_e' = r - [V - V_r, h - h_r]
    u_c  = u_r(t) - K_x [x_p; x_e] - K_z r,

with r(t) = [dV_r, dh_r] an optional command offset from the plan (zero by default) and the
gains K_x, K_z of the controller at the *reference* condition (V_r, h_r) (constant for a
fixed-gain design).  Actuators: delta_e = clip(u_c[0], delta_e limits); if a rate limit is
given the elevon follows delta_e' = clip((clip(u_c[0]) - delta_e)/tau, -rate, rate);
phi = clip(u_c[1], phi limits).  The integrators have no anti-windup.

Disturbances are additive rates on [h', V', alpha', theta', q'] (a callable of t); a
:class:`Perturbation` scales the coefficients and the mass/inertia of the flown model (the
controller and the plan keep the nominal ones).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.eom import derivatives_point
from hypergap.dynamics.model import FlightModel
from hypergap.flightcontrol.metrics import TrackingMetrics, tracking_metrics
from hypergap.records import Record
from hypergap.units import DEG
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import AeroCoefficients, ControlState, State

__all__ = ["ActuatorLimits", "AscentSimulation", "Perturbation", "simulate_ascent"]


def _pair(name: str, value, lo=None, hi=None) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError) as exc:
        raise InputError(name, f"{name} must be a (low, high) pair") from exc
    check_range(f"{name}[0]", a, lo, hi)
    check_range(f"{name}[1]", b, a, hi, lo_open=True)
    return a, b


@dataclass(frozen=True)
class ActuatorLimits:
    """Actuator limits.

    Attributes
    ----------
    delta_e : (float, float)
        Elevon position limits [rad]; default +-20 deg.
    delta_e_rate : float or None
        Elevon rate limit [rad/s] (None: no rate limit and no actuator state).
    time_constant : float
        First-order elevon time constant tau [s] used with the rate limit.
    phi : (float, float)
        Equivalence-ratio limits [-]; default (0, 1).
    """

    delta_e: tuple[float, float] = (-20.0 * DEG, 20.0 * DEG)
    delta_e_rate: float | None = 60.0 * DEG
    time_constant: float = 0.05
    phi: tuple[float, float] = (0.0, 1.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "delta_e", _pair("delta_e", self.delta_e, -np.pi / 2,
                                                  np.pi / 2))
        object.__setattr__(self, "phi", _pair("phi", self.phi, 0.0, 10.0))
        if self.delta_e_rate is not None:
            object.__setattr__(self, "delta_e_rate",
                               check_range("delta_e_rate", self.delta_e_rate, 0.0, None,
                                           lo_open=True, unit="rad/s"))
        object.__setattr__(self, "time_constant",
                           check_range("time_constant", self.time_constant, 0.0, 10.0,
                                       lo_open=True, unit="s"))


@dataclass(frozen=True)
class Perturbation:
    """Parameter perturbation of the flown model: CL, CD, CT scaled, Cm shifted, m and I_y
    scaled (all factors > 0)."""

    CL: float = 1.0
    CD: float = 1.0
    CT: float = 1.0
    Cm_offset: float = 0.0
    mass: float = 1.0
    pitch_inertia: float = 1.0

    def __post_init__(self) -> None:
        for name in ("CL", "CD", "CT", "mass", "pitch_inertia"):
            object.__setattr__(self, name, check_range(name, getattr(self, name), 0.0, 10.0,
                                                       lo_open=True))
        object.__setattr__(self, "Cm_offset", check_range("Cm_offset", self.Cm_offset, -1.0,
                                                          1.0))

    def apply(self, model: FlightModel) -> FlightModel:
        """The perturbed flight model."""
        veh = replace(model.vehicle, mass=model.vehicle.mass * self.mass,
                      pitch_inertia=model.vehicle.pitch_inertia * self.pitch_inertia)
        # replace() keeps g, the Earth model and its constants
        return replace(model, coefficients=_Perturbed(model, self), vehicle=veh,
                       domain=dict(model.domain), name=f"{model.name} (perturbed)")


class _Perturbed:
    def __init__(self, model: FlightModel, p: Perturbation) -> None:
        self.model = model
        self.p = p

    def evaluate(self, alpha, delta_e, mach, phi, altitude, q_hat=None) -> AeroCoefficients:
        c = self.model.evaluate(alpha, delta_e, mach, phi, altitude, q_hat=q_hat)
        return AeroCoefficients(CL=self.p.CL * np.asarray(c.CL), CD=self.p.CD * np.asarray(c.CD),
                                Cm=np.asarray(c.Cm) + self.p.Cm_offset,
                                CT=self.p.CT * np.asarray(c.CT))

    def evaluate_point(self, x: np.ndarray, q_hat: float) -> np.ndarray:
        """:meth:`evaluate` at one point (the one-point path of the flight model), (4,)."""
        c = self.model.evaluate_point(x, q_hat)
        p = self.p
        return np.array([p.CL * c[0], p.CD * c[1], c[2] + p.Cm_offset, p.CT * c[3]])

    def rate_derivatives(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """dC/dq_hat of the perturbed coefficients (the pitch damping is kept)."""
        rd = self.model.rate_derivatives(alpha, delta_e, mach, phi, altitude)
        scale = np.array([self.p.CL, self.p.CD, 1.0, self.p.CT])
        return rd * scale.reshape((4,) + (1,) * (rd.ndim - 1))


@dataclass(frozen=True, eq=False)
class AscentSimulation(Record):
    """Result of :func:`simulate_ascent` (arrays over output times).

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    x : numpy.ndarray
        Flight states [h, V, alpha, theta, q], shape (N, 5).
    u : numpy.ndarray
        Applied inputs [delta_e, phi] after the actuators, shape (N, 2).
    u_command : numpy.ndarray
        Commanded inputs u_c before the limits, shape (N, 2).
    reference : numpy.ndarray
        Commanded [V_r + dV_r, h_r + dh_r], shape (N, 2).
    x_reference : numpy.ndarray
        Plan reference states, shape (N, 5).
    integrator : numpy.ndarray
        x_e, shape (N, 2).
    velocity_error, altitude_error : numpy.ndarray
        V - V_c [m/s] and h - h_c [m] against the commanded values.
    metrics : TrackingMetrics
        Summary figures.
    message : str
        Solver / abort message.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    u_command: np.ndarray
    reference: np.ndarray
    x_reference: np.ndarray
    integrator: np.ndarray
    velocity_error: np.ndarray
    altitude_error: np.ndarray
    metrics: TrackingMetrics
    message: str

    @property
    def flight_path_angle(self) -> np.ndarray:
        """gamma = theta - alpha [rad]."""
        return self.x[:, State.THETA] - self.x[:, State.ALPHA]

    @property
    def completed(self) -> bool:
        """Whether the ascent was flown to the end."""
        return self.metrics.completed


class _Reference:
    """C2 cubic-spline interpolation of the plan's states and trim inputs.

    Linear interpolation would make the right-hand side kink at every plan sample and force
    the adaptive integrator into tiny steps; the spline passes through the same samples.
    """

    def __init__(self, plan) -> None:
        self.spline = CubicSpline(plan.t, np.hstack([plan.states, plan.inputs]), axis=0)
        self.t_end = float(plan.t[-1])
        # the one-time path (:meth:`at`): breakpoints as floats, coefficients per interval
        self._breaks = self.spline.x.tolist()
        self._coef = np.ascontiguousarray(np.moveaxis(self.spline.c, 1, 0))  # (m, 4, 7)

    def __call__(self, t):
        y = self.spline(np.clip(t, 0.0, self.t_end))
        return y[..., :5], y[..., 5:]

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`__call__` at one time [s]: the spline's interval found by bisection and its
        cubic summed as ``scipy.interpolate.PPoly`` does (c_3 + c_2 s + c_1 s^2 + c_0 s^3,
        the powers by repeated multiplication), so the values are the same bit for bit
        (tests/flightcontrol/test_control_simulate_point.py) at a tenth of the call cost."""
        tc = min(max(t, 0.0), self.t_end)
        i = min(max(bisect.bisect_right(self._breaks, tc) - 1, 0), len(self._breaks) - 2)
        s = tc - self._breaks[i]
        c = self._coef[i]
        s2 = s * s
        y = c[3] + c[2] * s + c[1] * s2 + c[0] * (s2 * s)
        return y[:5], y[5:]


def _law(ref, controller, offset, t, x, xe):
    """Commanded input, plant deviations and command offset (vectorized over t)."""
    xr, ur = ref(t)
    r = np.zeros(np.shape(t) + (2,)) if offset is None else \
        np.asarray(offset(t), dtype=float) + np.zeros(np.shape(t) + (2,))
    gam = x[..., State.THETA] - x[..., State.ALPHA]
    gam_r = xr[..., State.THETA] - xr[..., State.ALPHA]
    d = x - xr
    # x_p in the ControlState order [V, gamma, h, alpha, q] of the design plant
    xp = np.stack([d[..., State.V], gam - gam_r, d[..., State.H], d[..., State.ALPHA],
                   d[..., State.Q]], axis=-1)
    k_x, k_z = controller.gains_at(xr[..., State.V], xr[..., State.H])
    z = np.concatenate([xp, xe], axis=-1)
    du = -np.einsum("...ij,...j->...i", k_x, z) - np.einsum("...ij,...j->...i", k_z, r)
    return ur + du, xp, r, xr


_NO_OFFSET = np.zeros(2)
#: Airspeed below which a flight counts as stalled and stops [m/s] (the stall event; the held
#: flights of :mod:`hypergap.flightcontrol.held` use it too).
STALL_SPEED = 50.0


def _law_point(ref: _Reference, controller, offset, t: float, y: np.ndarray):
    """:func:`_law` at one time and state ``y`` (finite): (u_c (2,), x_p (5,), r (2,)), the
    same arithmetic on floats and the same gain products (bit-identical)."""
    xr, ur = ref.at(t)
    r = _NO_OFFSET if offset is None else np.asarray(offset(t), dtype=float) + _NO_OFFSET
    h, v, alpha, theta, q = y[:5].tolist()
    hr, vr, alpha_r, theta_r, q_r = xr.tolist()
    # x_p in the ControlState order [V, gamma, h, alpha, q] of the design plant
    xp = np.array([v - vr, (theta - alpha) - (theta_r - alpha_r), h - hr, alpha - alpha_r,
                   q - q_r])
    k_x, k_z = controller.gains_at(xr[State.V], xr[State.H])
    z = np.concatenate([xp, y[5:7]])
    du = -np.einsum("...ij,...j->...i", k_x, z) - np.einsum("...ij,...j->...i", k_z, r)
    return ur + du, xp, r


class _Loop:
    """The closed loop of one run: actuators, right-hand side and stop events.

    The integration state is y = [x (5), x_e (2)(, delta_e)] (module docstring).
    """

    def __init__(self, flown, ref, act: ActuatorLimits, disturbances, command_offset,
                 abort_altitude_error: float) -> None:
        self.flown, self.ref, self.act = flown, ref, act
        self.disturbances, self.offset = disturbances, command_offset
        self.abort_altitude_error = abort_altitude_error
        self.rate_limited = act.delta_e_rate is not None

    def applied(self, y, uc):
        """(commanded elevon after its stops, applied [delta_e, phi])."""
        (de_lo, de_hi), (ph_lo, ph_hi) = self.act.delta_e, self.act.phi
        de_c = np.clip(uc[..., 0], de_lo, de_hi)
        de = np.clip(y[..., 7], de_lo, de_hi) if self.rate_limited else de_c  # hard stops
        return de_c, np.stack([de, np.clip(uc[..., 1], ph_lo, ph_hi)], axis=-1)

    def rhs(self, ctrl):
        """dy/dt under the controller ``ctrl`` (one flight: the one-point paths
        :meth:`_Reference.at`, :func:`_law_point` and
        :func:`~hypergap.dynamics.eom.derivatives_point`, equal bit for bit to the
        vectorized :func:`_law`, :meth:`applied` and :func:`derivatives` at one time)."""
        act = self.act
        (de_lo, de_hi), (ph_lo, ph_hi) = act.delta_e, act.phi
        flown, ref, offset, disturbances = self.flown, self.ref, self.offset, self.disturbances

        def rhs(t, y):
            yl = y.tolist()
            # the state is checked here, once per call (not again in the flight model)
            if not (all(math.isfinite(v) for v in yl) and yl[State.V] > 1.0):
                return np.zeros_like(y)  # a diverged trial stage: the stall event ends the run
            uc, xp, r = _law_point(ref, ctrl, offset, t, y)
            ucl = uc.tolist()
            de_c = min(max(ucl[0], de_lo), de_hi)  # np.clip of a finite float
            de = min(max(yl[7], de_lo), de_hi) if self.rate_limited else de_c  # hard stops
            dx = derivatives_point(flown, y[:5], np.array([de, min(max(ucl[1], ph_lo), ph_hi)]))
            if disturbances is not None:
                dx = dx + np.asarray(disturbances(t), dtype=float)
            out = dx.tolist()
            out += [r[0] - xp[ControlState.V], r[1] - xp[ControlState.H]]
            if self.rate_limited:
                out.append(min(max((de_c - yl[7]) / act.time_constant, -act.delta_e_rate),
                               act.delta_e_rate))
            return np.array(out)
        return rhs

    def events(self):
        """(altitude-error abort, stall below 50 m/s), both terminal."""
        def abort(t, y):
            xr, _ = self.ref.at(t)
            r = 0.0 if self.offset is None else float(np.asarray(self.offset(t))[1])
            return self.abort_altitude_error - abs(y[State.H] - xr[State.H] - r)

        def stall(t, y):
            return y[State.V] - STALL_SPEED

        abort.terminal = True
        stall.terminal = True
        return abort, stall


def _output_times(plan, t1: float, output_dt: float | None) -> np.ndarray:
    """The output times: the plan's samples up to ``t1`` (and t1), or a uniform grid."""
    if output_dt is None:
        t_eval = plan.t[plan.t <= t1]
        return np.append(t_eval, t1) if t_eval[-1] < t1 else t_eval
    return np.linspace(0.0, t1, int(np.ceil(t1 / output_dt)) + 1)


def _ticker(progress: Callable[[int, int], None], total: int):
    """A never-triggering event function calling ``progress(seconds, total)`` each time an
    accepted step reaches a new whole second of flight time.  ``solve_ivp`` evaluates event
    functions once per accepted step (the right-hand side is also probed at trial times, e.g.
    far ahead when choosing the first step, so it cannot tell the time reached); the event
    never changes sign, so the integration is unchanged."""
    reached = [-1]

    def tick(t, y):
        second = min(int(t), total)
        if second > reached[0]:
            reached[0] = second
            progress(second, total)
        return 1.0
    return tick


def _fly(loop: _Loop, controller, segments, y0, t_eval, progress=None, **solver):
    """Integrate segment by segment; at each switch the integrators are reset for bumpless
    transfer (:meth:`SwitchedLQI.bumpless`).  Returns the per-segment times, states and
    controllers, and the last solver status, message and events.  ``progress(done, total)``
    counts the whole seconds of flight time reached of ``total`` = ceil(t_eval[-1])."""
    total = int(np.ceil(t_eval[-1]))
    ticks = () if progress is None else (_ticker(progress, total),)
    ts, ys, laws, y_start, prev = [], [], [], y0, None
    status, message, events = 0, "", None
    for k, (ta, tb, ctrl) in enumerate(segments):
        if prev is not None:
            _, xp_s, r_s, _ = _law(loop.ref, prev, loop.offset, ta, y_start[:5], y_start[5:7])
            y_start = y_start.copy()
            y_start[5:7] = controller.bumpless(y_start[5:7], xp_s, r_s, prev, ctrl)
        last = k == len(segments) - 1
        te = t_eval[(t_eval > ta) & ((t_eval <= tb) if last else (t_eval < tb))]
        te = np.concatenate([[ta], te, [] if last and te.size and te[-1] >= tb else [tb]])
        sol = solve_ivp(loop.rhs(ctrl), (ta, tb), y_start, t_eval=te,
                        events=(*loop.events(), *ticks), **solver)
        keep = slice(0 if k == 0 else 1, None)  # the segment start is the previous end
        ts.append(sol.t[keep])
        ys.append(sol.y.T[keep])
        laws.append(ctrl)
        status, message, events = sol.status, sol.message, sol.t_events[:2]
        if any(ev.size for ev in sol.t_events) or sol.status != 0:
            break
        y_start, prev = sol.y[:, -1], ctrl
    if progress is not None:
        progress(total, total)  # the flight ended (at t_end, or aborted earlier)
    return ts, ys, laws, status, message, events


@single_blas_threaded
def simulate_ascent(model: FlightModel, plan, controller, *,
                    actuator: ActuatorLimits | None = None,
                    disturbances: Callable[[float], np.ndarray] | None = None,
                    perturbation: Perturbation | None = None,
                    command_offset: Callable | None = None, initial_offset=None,
                    t_end: float | None = None, output_dt: float | None = None,
                    max_step: float = 1.0, rtol: float = 1e-7, atol=None, method: str = "RK45",
                    abort_altitude_error: float = 2000.0,
                    progress: Callable[[int, int], None] | None = None) -> AscentSimulation:
    """Fly the plan with the nonlinear model and the LQI law (see the module docstring).

    Parameters
    ----------
    model : FlightModel
        Nominal flight model.
    plan : AscentPlan
        From :func:`hypergap.guidance.plan_ascent`.
    controller : LQIController, ScheduledLQI or SwitchedLQI
        Anything with ``gains_at(velocity, altitude) -> (K_x, K_z)``, or a switched controller
        with ``segments(t_end)`` and ``bumpless(...)`` (:class:`hypergap.flightcontrol.SwitchedLQI`:
        flown segment by segment, the integrator states reset at each switch so that the
        command is continuous).
    actuator : ActuatorLimits, optional
        Default ``ActuatorLimits(phi=(0, plan.phi_max))``.
    disturbances : callable, optional
        d(t) -> additive [h', V', alpha', theta', q'] rates.
    perturbation : Perturbation, optional
        Parameter perturbation of the flown model.
    command_offset : callable, optional
        r(t) -> [dV_r, dh_r], command offsets from the plan (vectorized over t).
    initial_offset : array_like, optional
        Added to the initial trim state [h, V, alpha, theta, q].
    t_end : float, optional
        End time [s]; default the plan's duration.
    output_dt : float, optional
        Output spacing [s]; default the plan's samples.
    max_step, rtol, method :
        ``solve_ivp`` settings.
    atol : array_like, optional
        Absolute tolerances of [h, V, alpha, theta, q, x_eV, x_eh(, delta_e)]; default
        1e-2 m, 1e-3 m/s, 1e-7 rad (rad/s), 1e-2 for the integrators, 1e-7 rad (tighter
        ones change the tracking figures by < 1e-6 m at twice the cost).
    abort_altitude_error : float
        The run stops (``completed = False``) when |h - h_c| exceeds this [m].
    progress : callable, optional
        ``progress(done, total)``: whole seconds of flight time reached [s] of the run's
        ``ceil(t_end)`` [s], after each newly reached second and once at the end (it does
        not change the integration).

    Returns
    -------
    AscentSimulation
    """
    act = actuator if actuator is not None else ActuatorLimits(phi=(0.0, plan.phi_max))
    if not isinstance(act, ActuatorLimits):
        raise InputError("actuator", "actuator must be an ActuatorLimits")
    if not (callable(getattr(controller, "gains_at", None))
            or callable(getattr(controller, "segments", None))):
        raise InputError("controller", "controller must have gains_at(velocity, altitude)")
    if disturbances is not None and not callable(disturbances):
        raise InputError("disturbances", "disturbances must be a callable d(t)")
    flown = perturbation.apply(model) if perturbation is not None else model
    t1 = plan.duration if t_end is None else check_range("t_end", t_end, 0.0, None,
                                                         lo_open=True, unit="s")
    x0 = plan.states[0].copy()
    if initial_offset is not None:
        x0 = x0 + check_array("initial_offset", initial_offset, shape=(5,))
    loop = _Loop(flown, _Reference(plan), act, disturbances, command_offset,
                 abort_altitude_error)
    (de_lo, de_hi), (ph_lo, ph_hi) = act.delta_e, act.phi
    y0 = np.concatenate([x0, np.zeros(2)] + ([[np.clip(plan.delta_e[0], de_lo, de_hi)]]
                                              if loop.rate_limited else []))
    tol = np.r_[1e-2, 1e-3, 1e-7, 1e-7, 1e-7, 1e-2, 1e-2, 1e-7][:y0.size] if atol is None \
        else check_array("atol", atol, shape=(y0.size,))
    t_eval = _output_times(plan, t1, output_dt)
    # a switched controller (SwitchedLQI) is flown segment by segment, the integrators reset
    # at each switch for bumpless transfer; a fixed or interpolated one is a single segment
    segments = controller.segments(t1) if callable(getattr(controller, "segments", None)) \
        else [(0.0, t1, controller)]
    ts, ys, laws, status, message, events = _fly(
        loop, controller, segments, y0, t_eval, progress, method=method, max_step=max_step,
        rtol=rtol, atol=tol)
    t = np.concatenate(ts)
    y = np.concatenate(ys)
    x, xe = y[:, :5], y[:, 5:7]
    parts = [_law(loop.ref, c, command_offset, tk, yk[:, :5], yk[:, 5:7])
             for c, tk, yk in zip(laws, ts, ys)]
    uc, xp, r, xr = (np.concatenate([p[n] for p in parts]) for n in range(4))
    # drop the segment-end samples that are not output times (kept only for the transfer)
    on_grid = np.isin(t, t_eval) | (t == t[-1])
    t, y, x, xe, uc, xp, r, xr = (a[on_grid] for a in (t, y, x, xe, uc, xp, r, xr))
    de_c, u = loop.applied(y, uc)
    ref = np.stack([xr[:, State.V], xr[:, State.H]], axis=-1) + r
    v_err = x[:, State.V] - ref[:, 0]
    h_err = x[:, State.H] - ref[:, 1]
    aborted = any(ev.size for ev in events)
    completed = bool(status == 0 and not aborted and t.size and t[-1] >= t1 - 1e-9)
    saturated = (uc[:, 0] < de_lo) | (uc[:, 0] > de_hi) | (uc[:, 1] < ph_lo) | \
        (uc[:, 1] > ph_hi)
    if events[0].size:
        message = f"aborted at t = {events[0][0]:.2f} s: altitude error above " \
                  f"{abort_altitude_error} m"
    elif events[1].size:
        message = f"aborted at t = {events[1][0]:.2f} s: airspeed below 50 m/s"
    metrics = tracking_metrics(t, h_err, v_err, x[:, State.ALPHA], u[:, 0], u[:, 1],
                               saturated, completed)
    return AscentSimulation(t=t, x=x, u=u, u_command=uc, reference=ref, x_reference=xr,
                            integrator=xe, velocity_error=v_err, altitude_error=h_err,
                            metrics=metrics, message=message)
