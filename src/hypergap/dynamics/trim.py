"""Trim: steady or quasi-steady flight along a path, the one trim solver of the package.

At each flight condition (airspeed V, altitude h, flight-path angle gamma, path acceleration
a_c = V' and path rate gamma'_c) the unknowns z = (alpha, delta_e, phi) solve, with the pitch
angle theta = gamma + alpha and the pitch rate q = gamma'_c (so that alpha' = q - gamma' = 0)::

    V' = a_c,    alpha' = 0,    q' = 0

(the equations of :mod:`hypergap.dynamics.eom`). Steady level flight is the zero case
a_c = gamma'_c = gamma = 0; a steady climb has gamma != 0; the ascent plan's quasi-steady trim
(Liu et al. 2023, Eq. 33: force balance along and normal to the path, zero pitching moment)
uses all three. With ``phi`` fixed (the thrust-limited case of the ascent planner) the V'
equation is dropped, (alpha, delta_e) solve the other two, and the excess specific force
(T cos alpha - D)/m is reported. The residuals are scaled for the solver to dimensionless
force/moment ratios: V' / g (thrust minus drag over weight), alpha' V / g (normal force over
weight) and q' I_y / (m g c) (pitching moment over weight times chord).

Solver (:mod:`hypergap.dynamics.trim_solver`): a bounded (projected) Levenberg-Marquardt
iteration on the box of alpha, delta_e and phi limits with the exact Jacobian from
:func:`hypergap.dynamics.eom.eom_jacobian`, vectorized over many flight conditions (Nocedal &
Wright, *Numerical Optimization*, 2nd ed., sections 10.3 and 16.7: Gauss-Newton/LM steps with
an active set of variables held at their bounds when the gradient of the cost points out of the
box). Without a caller's guess the starts come from a coarse 5x5x5 lattice over the box (5x5
with phi fixed), ranked by the length of the Newton step each lattice point predicts to the
nearest root (box-width units, from the lattice's own finite-difference Jacobian), not by its
residual norm, which the alpha' equation's steep slope dominates; points whose solve leaves a
residual (INFEASIBLE or NOT_CONVERGED: a local minimum of the cost on a bound or at a fold of
the moment curve) are re-solved from the next lattice start, vectorized over those points, up
to ``starts`` times (multi-start; Nocedal & Wright section 11.2: the sum-of-squares merit
function can have local minimizers that are not roots). With a guess, that single start is
used. Sequences and envelope tables additionally warm-start failed points from converged
neighbours (continuation, :mod:`hypergap.dynamics.envelope`).

Every point gets a :class:`TrimStatus` and a message; nothing fails silently.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.trim_solver import (
    LATTICE_POINTS,
    LATTICE_STARTS,
    TrimProblem,
    lattice_starts,
    levenberg_marquardt,
)
from hypergap.dynamics.trim_types import (
    _NAMES,
    _RES_NAMES,
    _RES_UNITS,
    _UNITS,
    TOLERANCE,
    TrimBounds,
    TrimPoint,
    TrimStatus,
)
from hypergap.validation import InputError, check_finite, check_range
from hypergap.vocabulary import dynamic_pressure, input_vector, mach_number, state_vector

__all__ = ["TrimBounds", "TrimPoint", "TrimSolution", "TrimStatus", "solve_trim",
           "tangent_starts", "trim"]

_TRIMMED = (TrimStatus.OK, TrimStatus.BOUND_ACTIVE)


@dataclass(frozen=True, eq=False)
class TrimSolution:
    """Vectorized trim result over N flight conditions (arrays of shape (N,) unless noted).

    Attributes
    ----------
    velocity, altitude, gamma, acceleration, gamma_rate : numpy.ndarray
        The conditions: V [m/s], h [m], gamma [rad], a_c [m/s^2], gamma'_c [rad/s].
    mach, dynamic_pressure : numpy.ndarray
        [-], [Pa].
    z : numpy.ndarray
        (N, 3) solution (alpha [rad], delta_e [rad], phi [-]).
    residuals : numpy.ndarray
        (N, 3) (V' - a_c, alpha', q') [m/s^2, rad/s, rad/s^2]; with ``phi_fixed`` the first
        is not imposed.
    scaled_residual : numpy.ndarray
        Largest scaled residual of the imposed equations (force / weight).
    status, message : numpy.ndarray
        Object arrays of :class:`TrimStatus` and str.
    iterations : numpy.ndarray
        Solver iterations per point.
    excess_acceleration : numpy.ndarray
        (T cos alpha - D)/m at the solution [m/s^2].
    phi_fixed : bool
        Whether phi was held (thrust-limited trim).
    """

    velocity: np.ndarray
    altitude: np.ndarray
    gamma: np.ndarray
    mach: np.ndarray
    dynamic_pressure: np.ndarray
    z: np.ndarray
    residuals: np.ndarray
    scaled_residual: np.ndarray
    status: np.ndarray
    message: np.ndarray
    iterations: np.ndarray
    acceleration: np.ndarray
    gamma_rate: np.ndarray
    excess_acceleration: np.ndarray
    phi_fixed: bool = False

    _PER_POINT = ("z", "residuals", "scaled_residual", "status", "message", "iterations",
                  "excess_acceleration")

    @property
    def size(self) -> int:
        """Number of conditions N."""
        return self.velocity.size

    @property
    def alpha(self) -> np.ndarray:
        """Trim angle of attack [rad]."""
        return self.z[:, 0]

    @property
    def delta_e(self) -> np.ndarray:
        """Trim elevon [rad]."""
        return self.z[:, 1]

    @property
    def phi(self) -> np.ndarray:
        """Trim equivalence ratio [-]."""
        return self.z[:, 2]

    @property
    def ok(self) -> np.ndarray:
        """Mask of points with status OK."""
        return np.array([s is TrimStatus.OK for s in self.status], dtype=bool)

    @property
    def trimmed(self) -> np.ndarray:
        """Mask of points with zero residual (OK or BOUND_ACTIVE)."""
        return np.array([s in _TRIMMED for s in self.status], dtype=bool)

    @property
    def states(self) -> np.ndarray:
        """(N, 5) flight states x = [h, V, alpha, theta, q] [m, m/s, rad, rad, rad/s] with
        theta = gamma + alpha and q = gamma'_c (:class:`hypergap.vocabulary.State` order)."""
        return state_vector(altitude=self.altitude, velocity=self.velocity, alpha=self.alpha,
                            theta=self.gamma + self.alpha, pitch_rate=self.gamma_rate)

    @property
    def inputs(self) -> np.ndarray:
        """(N, 2) inputs u = [delta_e, phi] [rad, -] (:class:`hypergap.vocabulary.Input`
        order)."""
        return input_vector(delta_e=self.delta_e, phi=self.phi)

    @property
    def variables(self) -> np.ndarray:
        """(N, 5) the coefficient models' arguments (alpha, delta_e, Mach, phi, h) [rad, rad,
        -, -, m] at the trims (:data:`hypergap.vocabulary.VARIABLES` order)."""
        return np.stack([self.alpha, self.delta_e, self.mach, self.phi, self.altitude], axis=-1)

    def take(self, index) -> TrimSolution:
        """The sub-solution at the points ``index`` (indices or a mask)."""
        return dataclasses.replace(self, **{
            f.name: getattr(self, f.name)[index] for f in dataclasses.fields(self)
            if f.name != "phi_fixed"})

    def updated(self, index, other: TrimSolution) -> TrimSolution:
        """A copy with the points ``index`` replaced by the N' points of ``other``."""
        fields = {}
        for name in self._PER_POINT:
            arr = getattr(self, name).copy()
            arr[index] = getattr(other, name)
            fields[name] = arr
        return dataclasses.replace(self, **fields)

    def resolve(self, model, index, *, bounds: TrimBounds | None = None, guess=None,
                **options) -> TrimSolution:
        """:func:`solve_trim` again at the conditions ``index`` (same path rates and phi)."""
        return solve_trim(model, self.velocity[index], self.altitude[index], self.gamma[index],
                          acceleration=self.acceleration[index],
                          gamma_rate=self.gamma_rate[index],
                          phi=self.z[index, 2] if self.phi_fixed else None, bounds=bounds,
                          guess=guess, **options)

    def point(self, i: int) -> TrimPoint:
        """One point as a :class:`TrimPoint`."""
        a, de, phi = (float(v) for v in self.z[i])
        return TrimPoint(
            velocity=float(self.velocity[i]), altitude=float(self.altitude[i]),
            gamma=float(self.gamma[i]), mach=float(self.mach[i]),
            dynamic_pressure=float(self.dynamic_pressure[i]), alpha=a, delta_e=de, phi=phi,
            theta=float(self.gamma[i]) + a, residuals=self.residuals[i].copy(),
            status=self.status[i], message=str(self.message[i]),
            iterations=int(self.iterations[i]), acceleration=float(self.acceleration[i]),
            gamma_rate=float(self.gamma_rate[i]),
            excess_acceleration=float(self.excess_acceleration[i]))


def _conditions(velocity, altitude, gamma, acceleration, gamma_rate, phi):
    """Validated, broadcast and flattened (N,) arrays of the trim conditions."""
    args = [velocity, altitude, gamma, acceleration, gamma_rate]
    if phi is not None:
        args.append(phi)
    try:
        arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args))
    except ValueError as exc:
        raise InputError("velocity", "velocity, altitude, gamma, acceleration, gamma_rate"
                         f"{' and phi' if phi is not None else ''} must broadcast together: "
                         f"{exc}") from None
    arrs = [np.atleast_1d(a).ravel() for a in arrs]
    check_range("velocity", arrs[0], 0.0, None, lo_open=True, unit="m/s")
    check_range("gamma", arrs[2], -np.pi / 2, np.pi / 2, lo_open=True, hi_open=True, unit="rad")
    check_finite("acceleration", arrs[3])
    check_finite("gamma_rate", arrs[4])
    if phi is not None:
        check_finite("phi", arrs[5])
        check_range("phi", arrs[5], 0.0, None)
    return arrs if phi is not None else arrs + [None]


def _start_guess(guess, n: int) -> np.ndarray:
    """A caller's start (3,) or (N, 3) as (N, 3), refused with the field name if malformed."""
    try:
        z0 = np.asarray(guess, dtype=float)
    except (TypeError, ValueError):
        raise InputError("guess", f"guess = {guess!r} must be (alpha [rad], delta_e [rad], "
                                  f"phi [-]) as 3 numbers or an ({n}, 3) array") from None
    if z0.shape not in ((3,), (n, 3)):
        raise InputError("guess", f"guess must have shape (3,) (alpha [rad], delta_e [rad], "
                                  f"phi [-]) or ({n}, 3), got shape {z0.shape}")
    check_finite("guess", z0)
    return np.broadcast_to(z0, (n, 3))


@single_blas_threaded
def solve_trim(model, velocity, altitude, gamma=0.0, *, acceleration=0.0, gamma_rate=0.0,
               phi=None, bounds: TrimBounds | None = None, guess=None, max_iter: int = 60,
               tol: float = TOLERANCE, starts: int = LATTICE_STARTS,
               progress: Callable[[int, int], None] | None = None) -> TrimSolution:
    """Vectorized trim of N flight conditions (see the module docstring for the method).

    Parameters
    ----------
    model : FlightModel
    velocity, altitude, gamma : array_like
        Airspeed [m/s], geometric altitude [m], flight-path angle [rad]; broadcast to (N,).
    acceleration, gamma_rate : array_like
        Commanded path acceleration V' = a_c [m/s^2] and path rate gamma'_c [rad/s], which
        is also the trim pitch rate q (default 0: steady flight).
    phi : array_like, optional
        Hold the equivalence ratio at this value [-]: (alpha, delta_e) then solve alpha' = 0
        and q' = 0 only, the V' equation is not imposed (``acceleration`` is ignored), and
        ``excess_acceleration`` is the thrust-limited (T cos alpha - D)/m.
    bounds : TrimBounds, optional
        Box limits; unset limits from the model's domain.
    guess : array_like, optional
        Starting (alpha, delta_e, phi), shape (3,) or (N, 3) (with ``phi`` fixed its third
        entry is replaced by the fixed value); default: a lattice search.
    max_iter : int
        Iterations per start.
    tol : float
        Scaled residual (force / weight) below which a point is trimmed.
    starts : int
        Without a guess: lattice starts tried per point. Points whose solve leaves a residual
        (INFEASIBLE or NOT_CONVERGED) are re-solved, vectorized over those points only, from
        their next lattice candidate; the result with the least residual is kept.
    progress : callable, optional
        ``progress(done, N)``: points trimmed so far (scaled residual <= ``tol``), once
        before the start search and after each iteration of every start; it does not change
        the solve.

    Returns
    -------
    TrimSolution

    References
    ----------
    Liu et al. 2023, Eq. 33 (quasi-steady trim along the path); Nocedal & Wright, *Numerical
    Optimization*, 2nd ed., sections 10.3, 11.2 and 16.7.
    """
    v, h, gam, acc, gdot, phi_v = _conditions(velocity, altitude, gamma, acceleration,
                                              gamma_rate, phi)
    check_range("starts", starts, 1, LATTICE_POINTS ** 3)
    if int(starts) != starts:
        raise InputError("starts", f"starts = {starts!r} must be an integer in [1, "
                                   f"{LATTICE_POINTS ** 3}]")
    check_range("max_iter", max_iter, 0, None)
    n = v.size
    z0 = None if guess is None else _start_guess(guess, n)
    rho, a = model.atmosphere(h)  # validates the altitude range
    mach = mach_number(v, a)
    qbar = dynamic_pressure(rho, v)
    lo, hi = (bounds or TrimBounds()).resolve(model).as_arrays()
    lo, hi = np.tile(lo, (n, 1)), np.tile(hi, (n, 1))
    if phi_v is not None:
        lo[:, 2] = hi[:, 2] = phi_v
    veh = model.vehicle
    scale = np.stack([np.full(n, 1.0 / model.g), v / model.g,
                      np.full(n, veh.pitch_inertia / (veh.mass * model.g *
                                                      veh.reference_length))], axis=-1)
    prob = TrimProblem(velocity=v, altitude=h, gamma=gam, acceleration=acc, gamma_rate=gdot,
                       scale=scale, lo=lo, hi=hi, phi_fixed=phi_v is not None)
    if progress is not None:
        progress(0, n)
    if z0 is None:
        cands = lattice_starts(model, prob, k=int(starts))
    else:
        cands = np.clip(z0, lo, hi)[:, None, :]
    w = prob.weight

    def trimmed(others: int):  # progress of a solve of the points not among ``others``
        return None if progress is None else (lambda k: progress(others + k, n))

    z, r, cost, iters = levenberg_marquardt(model, prob, cands[:, 0], max_iter, tol,
                                            trimmed(0))
    for t in range(1, cands.shape[1]):
        left = np.flatnonzero(~(np.max(np.abs(r * w), axis=-1) <= tol))
        if left.size == 0:
            break
        zt, rt, ct, it = levenberg_marquardt(model, prob.take(left), cands[left, t], max_iter,
                                             tol, trimmed(n - left.size))
        iters[left] += it
        better = ct < cost[left]
        sel = left[better]
        z[sel], r[sel], cost[sel] = zt[better], rt[better], ct[better]
    return _classify(model, prob, mach, qbar, z, r, iters, tol)


def _fmt_bound(k, z, lo, hi):
    side = "lower" if abs(z - lo) <= abs(z - hi) else "upper"
    val = lo if side == "lower" else hi
    unit = f" {_UNITS[k]}" if _UNITS[k] else ""
    return f"{_NAMES[k]} at its {side} bound {val:.6g}{unit}"


def _classify(model, p: TrimProblem, mach, qbar, z, r, iters, tol) -> TrimSolution:
    n, h, lo, hi = p.size, p.altitude, p.lo, p.hi
    width = hi - lo
    resid = r / p.scale
    imposed = p.weight > 0
    smax = np.max(np.abs(r * p.weight), axis=-1)
    res_ok = smax <= tol
    at_lo = (z <= lo + 1e-9 * width) & p.free
    at_hi = (z >= hi - 1e-9 * width) & p.free
    at_b = at_lo | at_hi
    in_dom = model.check_condition(mach, h)
    any_b = at_b.any(axis=1)
    # statuses vectorized; messages are formatted only for the (few) points that are not OK
    codes = np.select([~in_dom, res_ok & ~any_b, res_ok, any_b], [0, 1, 2, 3], default=4)
    kinds = np.array([TrimStatus.OUT_OF_DOMAIN, TrimStatus.OK, TrimStatus.BOUND_ACTIVE,
                      TrimStatus.INFEASIBLE, TrimStatus.NOT_CONVERGED], dtype=object)
    status = kinds[codes]
    message = np.full(n, "", dtype=object)
    for i in np.flatnonzero(codes != 1):
        bounds_txt = "; ".join(_fmt_bound(k, z[i, k], lo[i, k], hi[i, k])
                               for k in range(3) if at_b[i, k])
        left = ", ".join(f"{_RES_NAMES[k]} = {resid[i, k]:.3g} {_RES_UNITS[k]}"
                         for k in range(3) if imposed[k])
        if codes[i] == 0:
            parts = []
            for var, val in (("mach", mach[i]), ("altitude", h[i])):
                bnd = model.bounds(var)
                if bnd is not None and not (bnd[0] * (1 - 1e-12) <= val <= bnd[1] * (1 + 1e-12)):
                    parts.append(f"{var} = {val:.6g} outside the model domain "
                                 f"[{bnd[0]:.6g}, {bnd[1]:.6g}]")
            message[i] = "; ".join(parts) + ("" if res_ok[i] else f"; residual left: {left}")
        elif codes[i] == 2:
            message[i] = f"trimmed with {bounds_txt}"
        elif codes[i] == 3:
            message[i] = f"no trim inside the bounds: {bounds_txt}; residual left: {left}"
        else:
            message[i] = (f"not converged after {int(iters[i])} iterations; residual left: "
                          f"{left}")
    # (T cos alpha - D)/m = V' + g(h) sin(gamma), V' from the residual at z (no evaluation)
    excess = resid[:, 0] + p.acceleration + model.gravity(h) * np.sin(p.gamma)
    return TrimSolution(velocity=p.velocity, altitude=h, gamma=p.gamma, mach=mach,
                        dynamic_pressure=qbar, z=z, residuals=resid, scaled_residual=smax,
                        status=status, message=message, iterations=iters,
                        acceleration=p.acceleration, gamma_rate=p.gamma_rate,
                        excess_acceleration=np.asarray(excess, dtype=float),
                        phi_fixed=p.phi_fixed)


@single_blas_threaded
def trim(model, velocity: float, altitude: float, gamma: float = 0.0, *,
         acceleration: float = 0.0, gamma_rate: float = 0.0,
         bounds: TrimBounds | None = None, guess=None) -> TrimPoint:
    """Trim the flight model at one flight condition.

    Parameters
    ----------
    model : FlightModel
    velocity : float
        Airspeed [m/s].
    altitude : float
        Geometric altitude [m].
    gamma : float
        Flight-path angle [rad] (climb positive).
    acceleration, gamma_rate : float
        Path acceleration V' [m/s^2] and path rate gamma' = q [rad/s] (default 0: steady).
    bounds : TrimBounds, optional
        Limits of alpha, delta_e, phi; unset limits come from the model's domain.
    guess : sequence of 3 floats, optional
        Starting (alpha [rad], delta_e [rad], phi [-]).

    Returns
    -------
    TrimPoint
        With :class:`TrimStatus` and a message naming the active bound and the residual left
        when the point is not OK.
    """
    for name, val in (("velocity", velocity), ("altitude", altitude), ("gamma", gamma),
                      ("acceleration", acceleration), ("gamma_rate", gamma_rate)):
        if np.ndim(val) != 0:
            raise InputError(name, f"{name} must be a scalar; use solve_trim or trim_envelope "
                                   f"for many conditions")
    sol = solve_trim(model, velocity, altitude, gamma, acceleration=acceleration,
                     gamma_rate=gamma_rate, bounds=bounds, guess=guess)
    return sol.point(0)


def tangent_starts(point: TrimPoint, a, b, velocity, altitude) -> np.ndarray:
    """First-order predictions of level trims near a level trim ``point``: starts for
    :func:`solve_trim` at the conditions (``velocity`` [m/s], ``altitude`` [m]).

    By the implicit function theorem on the trim equations r(z; V, h) = (V', alpha', q') = 0,
    dz = -J_z^-1 (J_V dV + J_h dh), with J from the linearization at ``point`` on the flight
    states [h, V, alpha, theta, q]: ``a`` (5, 5) and ``b`` (5, 2) (J_z: the alpha column plus
    the theta column, since theta = alpha in level flight, and the delta_e and phi columns).
    Only where a trim starts depends on it.

    Returns
    -------
    numpy.ndarray
        (n, 3) (alpha [rad], delta_e [rad], phi [-]); the point's own trim where J_z is
        singular.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    rows = [1, 2, 4]   # V', alpha', q'
    jz = np.stack([a[rows, 2] + a[rows, 3], b[rows, 0], b[rows, 1]], axis=-1)
    jvh = np.stack([a[rows, 1], a[rows, 0]], axis=-1)
    d = np.stack([np.ravel(velocity) - point.velocity, np.ravel(altitude) - point.altitude])
    z0 = np.array([point.alpha, point.delta_e, point.phi])
    try:
        dz = -np.linalg.solve(jz, jvh @ d)
    except np.linalg.LinAlgError:
        return np.tile(z0, (d.shape[1], 1))
    return z0 + dz.T
