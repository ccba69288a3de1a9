"""Trim and linearization over a Mach-altitude grid (the analogue of Liu et al. 2023, Table 2).

All points are trimmed in one vectorized solve (:func:`hypergap.dynamics.trim.solve_trim`); points
that fail are then re-solved from their converged grid neighbours (continuation: warm starts along
the grid lines, repeated while it helps). :func:`trim_sequence` does the same along a sequence of
conditions (with path rates: the ascent plan's trim schedule). Linearization evaluates the exact
Jacobian at every grid point in one vectorized call.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.linearize import StateSet, linearize_arrays, make_statespace
from hypergap.dynamics.trim import (
    TOLERANCE,
    TrimBounds,
    TrimPoint,
    TrimSolution,
    TrimStatus,
    solve_trim,
)
from hypergap.validation import InputError, check_array, check_range, readonly

__all__ = ["EnvelopeLinearization", "TrimTable", "linearize_envelope", "trim_envelope",
           "trim_points", "trim_sequence"]


@dataclass(frozen=True)
class TrimTable:
    """Trim results on a Mach x altitude grid (arrays indexed [i_mach, j_altitude]).

    Attributes
    ----------
    mach : numpy.ndarray
        Mach grid (n_M,) [-].
    altitude : numpy.ndarray
        Geometric altitude grid (n_h,) [m].
    gamma : float
        Flight-path angle of every point [rad].
    velocity, dynamic_pressure : numpy.ndarray
        (n_M, n_h) [m/s], [Pa].
    alpha, delta_e, phi, theta : numpy.ndarray
        (n_M, n_h) trim values [rad, rad, -, rad].
    residuals : numpy.ndarray
        (n_M, n_h, 3) residual (V', alpha', q') [m/s^2, rad/s, rad/s^2].
    status : numpy.ndarray
        (n_M, n_h) of :class:`TrimStatus`.
    message : numpy.ndarray
        (n_M, n_h) of str (empty for OK points).
    """

    mach: np.ndarray
    altitude: np.ndarray
    gamma: float
    velocity: np.ndarray
    dynamic_pressure: np.ndarray
    alpha: np.ndarray
    delta_e: np.ndarray
    phi: np.ndarray
    theta: np.ndarray
    residuals: np.ndarray
    status: np.ndarray
    message: np.ndarray

    #: Column names of :meth:`rows` (SI units and radians).
    COLUMNS = ("mach", "altitude_m", "velocity_m_s", "dynamic_pressure_Pa", "alpha_rad",
               "delta_e_rad", "phi", "theta_rad", "residual_Vdot", "residual_alphadot",
               "residual_qdot", "status", "message")

    @property
    def shape(self) -> tuple[int, int]:
        """(n_M, n_h)."""
        return self.velocity.shape

    @property
    def ok(self) -> np.ndarray:
        """Mask of points with status OK."""
        return np.vectorize(lambda s: s is TrimStatus.OK, otypes=[bool])(self.status)

    @property
    def trimmed(self) -> np.ndarray:
        """Mask of points with zero residual (OK or BOUND_ACTIVE)."""
        return np.vectorize(lambda s: s in (TrimStatus.OK, TrimStatus.BOUND_ACTIVE),
                            otypes=[bool])(self.status)

    def point(self, i: int, j: int) -> TrimPoint:
        """The trim point at Mach index i, altitude index j."""
        return TrimPoint(
            velocity=float(self.velocity[i, j]), altitude=float(self.altitude[j]),
            gamma=float(self.gamma), mach=float(self.mach[i]),
            dynamic_pressure=float(self.dynamic_pressure[i, j]),
            alpha=float(self.alpha[i, j]), delta_e=float(self.delta_e[i, j]),
            phi=float(self.phi[i, j]), theta=float(self.theta[i, j]),
            residuals=np.array(self.residuals[i, j]), status=self.status[i, j],
            message=str(self.message[i, j]))

    def rows(self) -> list[tuple]:
        """One tuple per grid point in the order of :attr:`COLUMNS` (for CSV writing)."""
        out = []
        for i in range(self.shape[0]):
            for j in range(self.shape[1]):
                r = self.residuals[i, j]
                out.append((float(self.mach[i]), float(self.altitude[j]),
                            float(self.velocity[i, j]), float(self.dynamic_pressure[i, j]),
                            float(self.alpha[i, j]), float(self.delta_e[i, j]),
                            float(self.phi[i, j]), float(self.theta[i, j]),
                            float(r[0]), float(r[1]), float(r[2]),
                            self.status[i, j].value, str(self.message[i, j])))
        return out


def _retry_from_neighbours(model, sol: TrimSolution, shape, bounds, max_passes: int
                           ) -> TrimSolution:
    """Continuation: re-solve failed points from converged grid neighbours.

    ``shape`` is the grid (n_1, n_2) of the flattened points ((N, 1) for a sequence); each pass
    re-solves every failed point that has a converged neighbour not tried yet, from that
    neighbour's solution, in one vectorized call.
    """
    good_status = (TrimStatus.OK, TrimStatus.BOUND_ACTIVE)
    retry_status = (TrimStatus.NOT_CONVERGED, TrimStatus.INFEASIBLE)
    tried = np.zeros(shape + (4,), dtype=bool)
    for _ in range(max_passes):
        status = sol.status.reshape(shape)
        good = np.isin(status, good_status)
        bad = np.isin(status, retry_status)
        if not bad.any() or not good.any():
            break
        idx, sources, dirs = [], [], []
        for i, j in zip(*np.nonzero(bad)):
            for d, (di, dj) in enumerate(((-1, 0), (1, 0), (0, -1), (0, 1))):
                ii, jj = i + di, j + dj
                if (0 <= ii < shape[0] and 0 <= jj < shape[1] and good[ii, jj]
                        and not tried[i, j, d]):
                    idx.append((i, j))
                    sources.append(np.ravel_multi_index((ii, jj), shape))
                    dirs.append(d)
                    break
        if not idx:
            break
        ii, jj = np.array(idx).T
        tried[ii, jj, dirs] = True
        flat = np.ravel_multi_index((ii, jj), shape)
        new = sol.resolve(model, flat, bounds=bounds, guess=sol.z[np.array(sources)])
        keep = (new.scaled_residual < sol.scaled_residual[flat]) | np.isin(new.status,
                                                                            good_status)
        sol = sol.updated(flat[keep], new.take(keep))
    return sol


def trim_envelope(model, machs, altitudes, *, bounds: TrimBounds | None = None,
                  gamma: float = 0.0, max_passes: int = 8) -> TrimTable:
    """Trim on the grid machs x altitudes (V = M a(h)).

    Parameters
    ----------
    model : FlightModel
    machs : array_like
        Mach numbers (n_M,) [-].
    altitudes : array_like
        Geometric altitudes (n_h,) [m].
    bounds : TrimBounds, optional
    gamma : float
        Flight-path angle [rad] of every point.
    max_passes : int
        Continuation passes for points that failed in the first solve.

    Returns
    -------
    TrimTable
    """
    machs = check_range("machs", check_array("machs", machs, ndim=1), 0.0, None, lo_open=True)
    alts = check_array("altitudes", altitudes, ndim=1)
    shape = (machs.size, alts.size)
    _, a = model.atmosphere(alts)
    vel = machs[:, None] * np.asarray(a)[None, :]
    hh = np.broadcast_to(alts[None, :], shape)
    sol = solve_trim(model, vel.ravel(), hh.ravel(), gamma, bounds=bounds)
    sol = _retry_from_neighbours(model, sol, shape, bounds, max_passes)
    z = sol.z.reshape(shape + (3,))
    return TrimTable(
        mach=readonly(machs), altitude=readonly(alts), gamma=float(gamma),
        velocity=readonly(vel), dynamic_pressure=readonly(sol.dynamic_pressure.reshape(shape)),
        alpha=readonly(z[..., 0]), delta_e=readonly(z[..., 1]), phi=readonly(z[..., 2]),
        theta=readonly(z[..., 0] + gamma), residuals=readonly(sol.residuals.reshape(shape + (3,))),
        status=readonly(sol.status.reshape(shape)), message=readonly(sol.message.reshape(shape)))


@single_blas_threaded
def trim_sequence(model, velocity, altitude, gamma=0.0, *, acceleration=0.0, gamma_rate=0.0,
                  phi=None, bounds: TrimBounds | None = None, guess=None, max_passes: int = 8,
                  restart: bool = True, progress=None) -> TrimSolution:
    """Trim a sequence of flight conditions (a trajectory, an ascent plan, Table 2's points).

    All points are solved in one vectorized :func:`hypergap.dynamics.trim.solve_trim` call;
    points that fail are re-solved from their converged neighbours in the sequence
    (continuation, as for :func:`trim_envelope`); with a ``guess`` and ``restart``, the points
    still failing are then solved from the ranked lattice starts with restarts (the guess-free
    search of ``solve_trim``), keeping the result with the smaller residual.

    Parameters
    ----------
    model : FlightModel
    velocity, altitude, gamma, acceleration, gamma_rate : array_like
        Airspeed [m/s], geometric altitude [m], flight-path angle [rad], path acceleration
        [m/s^2], path rate [rad/s], broadcast together.
    phi : array_like, optional
        Fixed equivalence ratio (thrust-limited trim; see ``solve_trim``).
    bounds : TrimBounds, optional
    guess : array_like, optional
        (3,) or (N, 3) starting (alpha, delta_e, phi) for the first solve.
    max_passes : int
        Continuation passes.
    restart : bool
        Lattice restarts for the points a guess and the continuation leave unsolved.
    progress : callable, optional
        ``progress(done, N)``: points trimmed so far, during the first solve (see
        :func:`~hypergap.dynamics.trim.solve_trim`) and once at the end.

    Returns
    -------
    TrimSolution
        In the broadcast (flattened) order.
    """
    sol = solve_trim(model, velocity, altitude, gamma, acceleration=acceleration,
                     gamma_rate=gamma_rate, phi=phi, bounds=bounds, guess=guess,
                     progress=progress)
    sol = _retry_from_neighbours(model, sol, (sol.size, 1), bounds, max_passes)
    left = np.flatnonzero(np.isin(sol.status, (TrimStatus.NOT_CONVERGED,
                                                TrimStatus.INFEASIBLE)))
    if guess is not None and restart and left.size:
        new = sol.resolve(model, left, bounds=bounds)
        keep = new.scaled_residual < sol.scaled_residual[left]
        sol = sol.updated(left[keep], new.take(keep))
    if progress is not None:
        progress(int(np.count_nonzero(sol.scaled_residual <= TOLERANCE)), sol.size)
    return sol


def trim_points(model, velocity, altitude, gamma=0.0, *, bounds: TrimBounds | None = None,
                guess=None, max_passes: int = 8, progress=None) -> tuple[TrimPoint, ...]:
    """:func:`trim_sequence` of steady flight as one :class:`TrimPoint` per condition
    (``progress(done, N)``: points trimmed so far, as :func:`trim_sequence`)."""
    sol = trim_sequence(model, velocity, altitude, gamma, bounds=bounds, guess=guess,
                        max_passes=max_passes, progress=progress)
    return tuple(sol.point(i) for i in range(sol.size))


@dataclass(frozen=True)
class EnvelopeLinearization:
    """Linear models on the grid of a :class:`TrimTable`.

    Attributes
    ----------
    table : TrimTable
    states : StateSet
    outputs : tuple of str
    A, B : numpy.ndarray
        (n_M, n_h, 5, 5) and (n_M, n_h, 5, 2).
    C, D : numpy.ndarray
        (n_out, 5) and (n_out, 2), the same at every point.
    """

    table: TrimTable
    states: StateSet
    outputs: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray

    @property
    def valid(self) -> np.ndarray:
        """Mask of grid points whose trim has zero residual (linearized about a true trim)."""
        return self.table.trimmed

    def plant(self, i: int, j: int) -> control.StateSpace:
        """python-control model at Mach index i, altitude index j."""
        return make_statespace(self.A[i, j], self.B[i, j], self.C, self.D, self.states,
                               self.outputs)

    def plants(self) -> tuple[tuple[control.StateSpace, ...], ...]:
        """All models, ``plants()[i][j]``."""
        return tuple(tuple(self.plant(i, j) for j in range(self.A.shape[1]))
                     for i in range(self.A.shape[0]))


def linearize_envelope(model, machs_or_table, altitudes=None, *,
                       bounds: TrimBounds | None = None, states: StateSet = StateSet.FLIGHT,
                       outputs=("V", "h"), gamma: float = 0.0) -> EnvelopeLinearization:
    """Trim (unless a :class:`TrimTable` is given) and linearize on a Mach x altitude grid.

    Parameters
    ----------
    model : FlightModel
    machs_or_table : array_like or TrimTable
        Mach grid (then ``altitudes`` is required) or an existing trim table.
    altitudes : array_like, optional
        Geometric altitudes [m].
    bounds, gamma :
        As for :func:`trim_envelope`.
    states : StateSet
    outputs : sequence of str

    Returns
    -------
    EnvelopeLinearization
    """
    if isinstance(machs_or_table, TrimTable):
        table = machs_or_table
    else:
        if altitudes is None:
            raise InputError("altitudes", "altitudes are required with a Mach grid")
        table = trim_envelope(model, machs_or_table, altitudes, bounds=bounds, gamma=gamma)
    shape = table.shape
    x = np.stack([np.broadcast_to(table.altitude[None, :], shape), table.velocity, table.alpha,
                  table.theta, np.zeros(shape)], axis=-1)
    u = np.stack([table.delta_e, table.phi], axis=-1)
    a, b, c, d = linearize_arrays(model, x, u, states=states, outputs=outputs)
    return EnvelopeLinearization(table=table, states=StateSet(states), outputs=tuple(outputs),
                                 A=readonly(a), B=readonly(b), C=readonly(c), D=readonly(d))
