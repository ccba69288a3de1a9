"""Numerical core of the trim (internal): residuals, lattice start ranking, projected LM.

The public interface is :func:`hypergap.dynamics.trim.solve_trim`; see its module docstring and
docs/dynamics.md for the method. Everything here is vectorized over N flight conditions.

The trim equations at one condition (airspeed V, altitude h, flight-path angle gamma, commanded
path acceleration a_c and path rate gamma'_c) are, with the unknowns z = (alpha, delta_e, phi),
the state x = [h, V, alpha, gamma + alpha, gamma'_c] (pitch rate equal to the path rate, so that
alpha' = q - gamma' = 0) and the input u = [delta_e, phi]::

    V'(x, u) - a_c = 0,    alpha'(x, u) = 0,    q'(x, u) = 0

evaluated by :func:`hypergap.dynamics.eom.eom_jacobian` (the equations of motion are not
re-implemented here). Level, unaccelerated flight is a_c = gamma'_c = gamma = 0. With phi held
fixed (the thrust-limited case) the V' equation is dropped and (alpha, delta_e) solve the other
two. The residuals are scaled to force / weight ratios: V'/g, alpha' V/g, q' I_y/(m g c).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.dynamics.eom import derivatives, eom_jacobian
from hypergap.dynamics.model import DerivativeMethod
from hypergap.vocabulary import State

#: Relative cost decrease below which an accepted step counts as stagnation.
FTOL = 1e-10
#: Lattice points per axis of the coarse start search.
LATTICE_POINTS = 5
#: Default number of lattice starts tried per point (restarts while a solve leaves a residual).
LATTICE_STARTS = 4

_ROWS = (1, 2, 4)   # V', alpha', q' in the state derivative vector


@dataclass(frozen=True)
class TrimProblem:
    """The trim equations at N conditions (arrays of shape (N,) unless noted).

    Attributes
    ----------
    velocity, altitude, gamma : numpy.ndarray
        V [m/s], geometric h [m], flight-path angle [rad].
    acceleration, gamma_rate : numpy.ndarray
        Commanded V' = a_c [m/s^2] and pitch rate q = gamma'_c [rad/s].
    scale : numpy.ndarray
        (N, 3) residual scales [s^2/m, s/rad, s^2/rad] to force / weight ratios.
    lo, hi : numpy.ndarray
        (N, 3) box of (alpha [rad], delta_e [rad], phi [-]); lo = hi = phi for a fixed phi.
    phi_fixed : bool
        Whether phi is held (then the V' equation is not imposed).
    """

    velocity: np.ndarray
    altitude: np.ndarray
    gamma: np.ndarray
    acceleration: np.ndarray
    gamma_rate: np.ndarray
    scale: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    phi_fixed: bool

    @property
    def size(self) -> int:
        """Number of conditions N."""
        return self.velocity.size

    @property
    def free(self) -> np.ndarray:
        """(3,) mask of the solved unknowns."""
        return np.array([True, True, not self.phi_fixed])

    @property
    def weight(self) -> np.ndarray:
        """(3,) weights of the equations in the cost (0: not imposed)."""
        return np.array([0.0 if self.phi_fixed else 1.0, 1.0, 1.0])

    def take(self, idx) -> TrimProblem:
        """The sub-problem at the conditions ``idx``."""
        return TrimProblem(*(getattr(self, n)[idx] for n in (
            "velocity", "altitude", "gamma", "acceleration", "gamma_rate", "scale", "lo",
            "hi")), phi_fixed=self.phi_fixed)

    def states(self, alpha) -> np.ndarray:
        """Flight states [h, V, alpha, gamma + alpha, gamma'_c] for ``alpha`` of shape (N, ...)."""
        shape = np.shape(alpha)
        lead = (slice(None),) + (None,) * (len(shape) - 1)
        x = np.empty(shape + (len(State),))
        x[..., State.H] = self.altitude[lead]
        x[..., State.V] = self.velocity[lead]
        x[..., State.ALPHA] = alpha
        x[..., State.THETA] = self.gamma[lead] + alpha
        x[..., State.Q] = self.gamma_rate[lead]
        return x


def residual_values(model, p: TrimProblem, z: np.ndarray) -> np.ndarray:
    """Scaled residuals (N, ..., 3) of all three equations at z (N, ..., 3), without their
    Jacobian (one evaluation of the coefficients)."""
    lead = (slice(None),) + (None,) * (z.ndim - 2)
    f = derivatives(model, p.states(z[..., 0]), z[..., 1:])
    r = f[..., list(_ROWS)]
    r[..., 0] -= p.acceleration[lead]
    return r * p.scale[lead]


def residuals(model, p: TrimProblem, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scaled residuals (N, 3) and their Jacobian (N, 3, 3) w.r.t. z (all three equations)."""
    f, jac = eom_jacobian(model, p.states(z[:, 0]), z[:, 1:], trim_columns=True)
    rows = list(_ROWS)
    r = f[:, rows]
    r[:, 0] -= p.acceleration
    r = r * p.scale
    j = np.empty((p.size, 3, 3))
    j[:, :, 0] = jac[:, rows, 2] + jac[:, rows, 3]   # alpha (theta = gamma + alpha)
    j[:, :, 1] = jac[:, rows, 5]
    j[:, :, 2] = jac[:, rows, 6]
    return r, j * p.scale[:, :, None]


def _newton_distance(r, cols, width):
    """Length of the Newton step -J^-1 r in box-width units, max over the free axes.

    ``r`` (k, ...) residual components, ``cols`` the k columns a_j = dr/dz_j, each (k, ...);
    J^-1 r by Cramer's rule (k = 2 or 3). Non-finite where J is singular.
    """
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        if len(cols) == 2:
            a0, a1 = cols
            det = np.abs(a0[0] * a1[1] - a1[0] * a0[1])
            s0 = np.abs(r[0] * a1[1] - r[1] * a1[0]) / width[0]
            s1 = np.abs(a0[0] * r[1] - a0[1] * r[0]) / width[1]
            return np.maximum(s0, s1) / det
        a0, a1, a2 = cols
        # s_k = -(r . c_k) / det, c_0 = a1 x a2, c_1 = a2 x a0, c_2 = a0 x a1, det = a0 . c_0
        dist = np.zeros(r.shape[1:])
        det = None
        for col, (p, q) in enumerate(((a1, a2), (a2, a0), (a0, a1))):
            cx = p[1] * q[2] - p[2] * q[1]
            cy = p[2] * q[0] - p[0] * q[2]
            cz = p[0] * q[1] - p[1] * q[0]
            if col == 0:
                det = np.abs(a0[0] * cx + a0[1] * cy + a0[2] * cz)
            dist = np.maximum(dist, np.abs(r[0] * cx + r[1] * cy + r[2] * cz) / width[col])
        return dist / det


def lattice_starts(model, p: TrimProblem, k: int = LATTICE_STARTS,
                   n_per_axis: int = LATTICE_POINTS) -> np.ndarray:
    """The ``k`` most promising points of a coarse lattice over the box, per condition.

    The lattice spans the free unknowns (alpha, delta_e and, unless fixed, phi) of the box.
    Candidates are ranked by the length of their Newton step to the nearest root, in units of
    the box widths: the residuals on the lattice give a finite-difference Jacobian for free
    (``numpy.gradient`` along each axis), and the step ``|J^-1 r|`` estimates how far a lattice
    point is from a trim. Ranking by the residual norm instead would be dominated by the
    lattice's own spacing in alpha (the alpha' equation is by far the most sensitive one) and
    can pick a point on the wrong side of a fold of Cm(delta_e), from which the projected
    iteration ends on a bound (a constrained local minimum of the cost). The ``k`` starts are
    chosen greedily with a non-neighbour rule (no later pick within one lattice cell of an
    earlier one) so that the restarts explore different basins; the second start is the node of
    least residual norm unless that is the first, so that with ``k >= 2`` no point that trims
    from the least-norm node is lost.

    Returns
    -------
    numpy.ndarray
        (N, k, 3) starting points, best first.
    """
    free = np.flatnonzero(p.free)
    rows = np.flatnonzero(p.weight > 0)
    lo, hi = p.lo[0], p.hi[0]   # the box is the same at every condition (phi aside)
    grids = [np.linspace(lo[i], hi[i], n_per_axis) for i in free]
    nodes = [g.ravel() for g in np.meshgrid(*grids, indexing="ij")]
    nf = free.size
    m = nodes[0].size
    n = p.size
    z = np.empty((n, m, 3))
    for axis, vals in zip(free, nodes):
        z[:, :, axis] = vals
    if p.phi_fixed:
        z[:, :, 2] = p.lo[:, 2:3]
    r = residual_values(model, p, z)
    # component-major residuals (k, n, 5, 5[, 5]): each solved equation's values on the lattice
    r = np.moveaxis(r[..., rows], -1, 0).reshape((rows.size, n) + (n_per_axis,) * nf)
    cols = [c.reshape(rows.size, n, m) for c in
            np.gradient(r, *grids, axis=tuple(range(2, 2 + nf)))]
    r = r.reshape(rows.size, n, m)
    norm2 = np.sum(r * r, axis=0)
    dist = _newton_distance(r, cols, (hi - lo)[free])
    # rank: finite distances first, then points with a singular or non-finite estimate
    dist = np.where(np.isfinite(dist), np.minimum(dist, 1e300), 1e300)
    idx = np.stack(np.meshgrid(*(np.arange(n_per_axis),) * nf, indexing="ij"), -1).reshape(m, nf)
    neighbours = np.max(np.abs(idx[:, None, :] - idx[None, :, :]), axis=-1) <= 1  # (m, m)
    k = min(k, m)
    picks = np.empty((n, k), dtype=int)
    rows_n = np.arange(n)
    least = np.argmin(np.where(np.isfinite(norm2), norm2, np.inf), axis=1)
    for t in range(k):
        best = np.argmin(dist, axis=1)
        if t == 1:
            best = np.where(least != picks[:, 0], least, best)
        picks[:, t] = best
        dist = np.where(neighbours[best], np.maximum(dist, 1e302), dist)
        dist[rows_n, best] = np.inf
    return z[rows_n[:, None], picks]


def levenberg_marquardt(model, p: TrimProblem, z, max_iter: int, tol: float, trimmed=None):
    """Projected Levenberg-Marquardt from ``z`` (N, 3).

    ``trimmed(k)``, if given, is called after each iteration with the number k of points
    trimmed so far (scaled residual <= ``tol``).

    Returns z, the scaled residuals of all three equations, the cost (over the imposed ones)
    and the iterations used per point. Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
    sections 10.3 and 16.7 (active set of variables held at their bounds when the gradient of
    the cost points out of the box); stagnation test as MINPACK's ``ftol``.

    For a model whose partials are central differences (the full model: 6 stencil points
    per Jacobian), the Jacobian of an accepted step is Broyden's rank-one secant update
    (Broyden 1965; Nocedal & Wright section 11.1) and costs one evaluation; a step that a
    quasi-Newton Jacobian gets rejected or creeping is retried from the exact Jacobian at the
    current point, and only a step from the exact Jacobian counts for the stagnation tests
    (the trims found are the same roots, to the tolerance ``tol``).
    """
    n = p.size
    w = p.weight
    broyden = getattr(model, "derivative_method", None) == DerivativeMethod.CENTRAL_DIFFERENCE
    mu = np.full(n, 1e-6)
    r, j = residuals(model, p, z)
    fresh = np.ones(n, dtype=bool)   # j is the exact Jacobian at z
    cost = _cost(r * w)
    done = np.max(np.abs(r * w), axis=-1) <= tol
    iters = np.zeros(n, dtype=int)
    for _ in range(max_iter):
        act = ~done
        if not np.any(act):
            break
        iters[act] += 1
        znew = np.where(act[:, None], _lm_step(p, z, r * w, j * w[:, None], mu, act), z)
        rn, jn = r.copy(), j.copy()
        # only the points still iterating are evaluated (the others keep their values)
        idx = np.flatnonzero(act)
        sub = p.take(idx) if idx.size < n else p
        if broyden:
            rn[idx] = residual_values(model, sub, znew[idx])
            jn[idx] = _broyden_update(j[idx], znew[idx] - z[idx], rn[idx] - r[idx])
        else:
            rn[idx], jn[idx] = residuals(model, sub, znew[idx])
        cn = _cost(rn * w)
        ok_step = act & (cn < cost)
        # stagnation at a local minimum with a residual left (on a bound or at a fold): an
        # accepted step that lowers the cost by less than FTOL of itself (the ftol test of
        # Moré's MINPACK LM); a root is approached quadratically and never trips it
        creep = ok_step & (cost - cn <= FTOL * cost)
        was_fresh = fresh.copy()
        z = np.where(ok_step[:, None], znew, z)
        r = np.where(ok_step[:, None], rn, r)
        j = np.where(ok_step[:, None, None], jn, j)
        fresh = np.where(ok_step, not broyden, fresh)
        cost = np.where(ok_step, cn, cost)
        mu = np.where(ok_step, np.maximum(mu * 0.1, 1e-12),
                      np.where(was_fresh, np.minimum(mu * 10.0, 1e12), mu))
        stalled = act & was_fresh & ((~ok_step & (mu >= 1e12)) | creep)
        refresh = np.flatnonzero(act & ~was_fresh & (~ok_step | creep))
        if refresh.size:
            r[refresh], j[refresh] = residuals(model, p.take(refresh), z[refresh])
            fresh[refresh] = True
        small = np.max(np.abs(r * w), axis=-1) <= tol
        done = done | small | stalled
        if trimmed is not None:
            trimmed(int(np.count_nonzero(small)))
    return z, r, cost, iters


def _cost(rw: np.ndarray) -> np.ndarray:
    """Half the sum of squares of the weighted residuals (inf where not finite)."""
    c = 0.5 * np.sum(rw * rw, axis=-1)
    return np.where(np.isfinite(c), c, np.inf)


def _broyden_update(j: np.ndarray, dz: np.ndarray, dr: np.ndarray) -> np.ndarray:
    """Broyden's ("good") update J + (dr - J dz) dz^T / (dz^T dz), per point; J kept where
    the step is zero (Broyden, Math. Comp. 19, 1965)."""
    den = np.einsum("ni,ni->n", dz, dz)
    u = dr - np.einsum("nij,nj->ni", j, dz)
    safe = np.where(den > 0.0, den, 1.0)
    upd = u[:, :, None] * dz[:, None, :] / safe[:, None, None]
    return np.where((den > 0.0)[:, None, None], j + upd, j)


def _lm_step(p: TrimProblem, z, rw, jw, mu, act) -> np.ndarray:
    """The projected LM step from z: variables on a bound whose cost gradient points out of
    the box (and a fixed phi) are held; the result is clipped to the box."""
    lo, hi = p.lo, p.hi
    width = hi - lo
    eye = np.eye(3)
    grad = np.einsum("nij,ni->nj", jw, rw)
    at_lo = z <= lo + 1e-12 * width
    at_hi = z >= hi - 1e-12 * width
    fixed = (at_lo & (grad > 0)) | (at_hi & (grad < 0)) | ~p.free
    free = ~fixed
    jf = jw * free[:, None, :]
    jtj = np.einsum("nki,nkj->nij", jf, jf)
    dg = np.einsum("nii->ni", jtj)
    hess = jtj + (mu[:, None] * (dg + 1e-12 * (1 + dg.max(axis=1, keepdims=True))))[
        :, :, None] * eye + fixed[:, :, None] * eye
    rhs = -np.einsum("nij,ni->nj", jf, rw)
    bad = ~(np.all(np.isfinite(hess), axis=(1, 2)) & np.all(np.isfinite(rhs), axis=1))
    hess = np.where(bad[:, None, None], eye, hess)
    rhs = np.where(bad[:, None], 0.0, rhs)
    try:
        step = np.linalg.solve(hess, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        step = np.zeros_like(z)
        for i in np.flatnonzero(act):
            step[i] = np.linalg.lstsq(hess[i], rhs[i], rcond=None)[0]
    return np.clip(z + step, lo, hi)
