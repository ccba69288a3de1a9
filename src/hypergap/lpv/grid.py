"""LPV grid chosen by the gap metric (Liu et al. 2023, section 3, Eqs. 22-23).

The envelope is mapped to (dV, dh) in [-1, 1]^2 and covered by a tensor grid. Starting from the
corners (and the centre lines), every interval whose neighbouring linear models are farther
apart than ``eps_max`` in the chosen metric — the Vinnicombe nu-gap or the gap metric
(:mod:`hypergap.robust.gap`) — along *any* grid line is bisected, and the new nodes are trimmed
and linearized (vectorized), until

    delta(G_ij, G_i+1,j) <= eps_max  and  delta(G_ij, G_i,j+1) <= eps_max   for all i, j

or the intervals reach ``min_spacing``. With ``uniform=True`` a direction is refined by halving
all of its intervals at once (the uniform spacing of the paper's Eq. 23).

Both metrics depend on the units of inputs and outputs, so the plants are compared after a fixed
diagonal scaling G_s = diag(1/output_scale) G diag(input_scale), recorded in the result.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import control
import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.linearize import StateSet, linearize_arrays, make_statespace
from hypergap.dynamics.trim import TrimBounds, TrimStatus, solve_trim
from hypergap.lpv.interpolate import LPVModel
from hypergap.lpv.scheduling import Envelope, physical_variables
from hypergap.robust import PointStatus, nu_gap_pairs
from hypergap.robust.gap import gap_metric, nu_gap
from hypergap.validation import InputError, as_enum, check_range, readonly

__all__ = ["GapKind", "LPVGrid", "build_lpv_grid", "plant_distance"]

_NU_TOL = 1e-6  # relative tolerance of the nu-gaps' H-infinity norms (nu_gap's default)


class GapKind(enum.Enum):
    """Distance between neighbouring linear models."""

    NU = "nu"     #: Vinnicombe nu-gap
    GAP = "gap"   #: gap metric (max of the directed gaps)


@single_blas_threaded
def plant_distance(p1: control.StateSpace, p2: control.StateSpace, metric=GapKind.NU) -> float:
    """nu-gap or gap metric between two plants."""
    kind = as_enum("metric", metric, GapKind)
    if kind is GapKind.NU:
        return float(nu_gap(p1, p2, tol=_NU_TOL).value)
    return float(gap_metric(p1, p2).value)


@dataclass(frozen=True)
class LPVGrid:
    """A gap-metric LPV grid.

    Attributes
    ----------
    envelope : Envelope
    eps_max : float
        Neighbour-gap threshold [-].
    metric : GapKind
    states : StateSet
    outputs : tuple of str
    nodes_v, nodes_h : numpy.ndarray
        Grid nodes in dV, dh.
    velocity, altitude : numpy.ndarray
        The same nodes in airspeed [m/s] and geometric altitude [m].
    A, B, C, D : numpy.ndarray
        Linear models at the nodes, (n_V, n_h, ...) (SI, unscaled).
    x_trim, u_trim : numpy.ndarray
        Trim states [h, V, alpha, theta, q] and inputs [delta_e, phi] at the nodes.
    trim_status : numpy.ndarray
        (n_V, n_h) of TrimStatus.
    gaps_v : numpy.ndarray
        (n_V - 1, n_h): distance between node (i, j) and (i + 1, j); NaN where a trim failed
        (see ``trim_status``).
    gaps_h : numpy.ndarray
        (n_V, n_h - 1): distance between node (i, j) and (i, j + 1).
    input_scale, output_scale : numpy.ndarray
        The fixed scaling used for the metric.
    converged : bool
        Every neighbour gap <= eps_max and every trim OK or BOUND_ACTIVE.
    message : str
        Why not converged, or ``""``.
    n_gap_evaluations : int
        Number of metric evaluations done.
    """

    envelope: Envelope
    eps_max: float
    metric: GapKind
    states: StateSet
    outputs: tuple[str, ...]
    nodes_v: np.ndarray
    nodes_h: np.ndarray
    velocity: np.ndarray
    altitude: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x_trim: np.ndarray
    u_trim: np.ndarray
    trim_status: np.ndarray
    gaps_v: np.ndarray
    gaps_h: np.ndarray
    input_scale: np.ndarray
    output_scale: np.ndarray
    converged: bool
    message: str
    n_gap_evaluations: int

    @property
    def shape(self) -> tuple[int, int]:
        """(n_V, n_h)."""
        return (self.nodes_v.size, self.nodes_h.size)

    @property
    def max_neighbour_gap(self) -> float:
        """Largest finite neighbour distance."""
        vals = np.concatenate([self.gaps_v.ravel(), self.gaps_h.ravel()])
        vals = vals[np.isfinite(vals)]
        return float(vals.max()) if vals.size else 0.0

    def plant(self, i: int, j: int) -> control.StateSpace:
        """Linear model at node (i, j) (unscaled)."""
        return make_statespace(self.A[i, j], self.B[i, j], self.C[i, j], self.D[i, j],
                               self.states, self.outputs)

    @property
    def lpv_model(self) -> LPVModel:
        """The bilinear LPV model on this grid."""
        return LPVModel(envelope=self.envelope, nodes_v=self.nodes_v, nodes_h=self.nodes_h,
                        A=self.A, B=self.B, C=self.C, D=self.D, x_trim=self.x_trim,
                        u_trim=self.u_trim, states=self.states, outputs=self.outputs)

    def scaled(self, sys: control.StateSpace) -> control.StateSpace:
        """Apply this grid's metric scaling to a plant with the grid's inputs/outputs."""
        return _scale(np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C),
                      np.asarray(sys.D), self.input_scale, self.output_scale)


def _scale(a, b, c, d, su, sy) -> control.StateSpace:
    return control.ss(a, b * su[None, :], c / sy[:, None], d * su[None, :] / sy[:, None])


class _NodeCache:
    """Trim + linearization per (dV, dh) node, computed in vectorized batches."""

    def __init__(self, model, envelope, states, outputs, bounds, gamma):
        self.model, self.envelope = model, envelope
        self.states, self.outputs = states, outputs
        self.bounds, self.gamma = bounds, gamma
        self.data: dict[tuple[float, float], tuple] = {}

    def ensure(self, nodes_v, nodes_h) -> None:
        keys = [(v, h) for v in nodes_v for h in nodes_h if (v, h) not in self.data]
        if not keys:
            return
        dv, dh = np.array(keys).T
        vel, alt = physical_variables(dv, dh, self.envelope)
        sol = solve_trim(self.model, vel, alt, self.gamma, bounds=self.bounds)
        x = np.stack([alt, vel, sol.z[:, 0], sol.z[:, 0] + self.gamma, np.zeros_like(vel)],
                     axis=-1)
        u = sol.z[:, 1:]
        a, b, c, d = linearize_arrays(self.model, x, u, states=self.states,
                                      outputs=self.outputs)
        for k, key in enumerate(keys):
            self.data[key] = (a[k], b[k], c, d, x[k], u[k], sol.status[k])


def _good(status) -> bool:
    return status in (TrimStatus.OK, TrimStatus.BOUND_ACTIVE)


@single_blas_threaded
def build_lpv_grid(model, envelope: Envelope, eps_max: float, metric="nu", *,
                   states: StateSet = StateSet.CONTROL, outputs=("V", "h"),
                   bounds: TrimBounds | None = None, gamma: float = 0.0,
                   input_scale=None, output_scale=None, initial_nodes: int = 3,
                   min_spacing: float = 2.0 / 64, uniform: bool = False) -> LPVGrid:
    """Choose the (dV, dh) grid so that neighbouring linear models are within ``eps_max``.

    Parameters
    ----------
    model : FlightModel
    envelope : Envelope
        Velocity [m/s] and altitude [m] ranges.
    eps_max : float
        Threshold on the neighbour gap, in (0, 1).
    metric : {"nu", "gap"} or GapKind
        Vinnicombe nu-gap or gap metric.
    states, outputs :
        Linear-model state set and output names (:func:`hypergap.dynamics.linearize.linearize`).
    bounds : TrimBounds, optional
    gamma : float
        Flight-path angle of the trim points [rad].
    input_scale, output_scale : sequence of float, optional
        Fixed scaling for the metric: inputs are multiplied by ``input_scale`` (default ones:
        delta_e in rad, phi), outputs divided by ``output_scale`` (default ones: SI).
    initial_nodes : int
        Nodes per direction to start from (>= 2).
    min_spacing : float
        Smallest interval in dV or dh; refinement stops there (then ``converged`` is False).
    uniform : bool
        Halve every interval of a direction when any of them violates (paper's Eq. 23).

    Returns
    -------
    LPVGrid
    """
    kind = as_enum("metric", metric, GapKind)
    if not isinstance(envelope, Envelope):
        raise InputError("envelope", "envelope must be a hypergap.lpv.Envelope")
    eps_max = check_range("eps_max", eps_max, 0.0, 1.0, lo_open=True, hi_open=True)
    min_spacing = check_range("min_spacing", min_spacing, 1e-6, 2.0)
    if int(initial_nodes) < 2:
        raise InputError("initial_nodes", f"initial_nodes = {initial_nodes} must be >= 2")
    states = as_enum("states", states, StateSet)
    outputs = tuple(outputs)
    su, sy = _scales(input_scale, output_scale, len(outputs))
    cache = _NodeCache(model, envelope, states, outputs, bounds, gamma)
    dist = _Distances(cache, su, sy, kind)
    nodes_v, nodes_h, gv, gh, limited = _refine(cache, dist, int(initial_nodes), eps_max,
                                                min_spacing, uniform)
    keys = [[(v, h) for h in nodes_h] for v in nodes_v]
    get = lambda k: np.array([[cache.data[key][k] for key in row] for row in keys])  # noqa: E731
    status = np.empty((len(nodes_v), len(nodes_h)), dtype=object)
    for i, row in enumerate(keys):
        for j, key in enumerate(row):
            status[i, j] = cache.data[key][6]
    n_fail = sum(not _good(s) for s in status.ravel())
    msgs = []
    if n_fail:
        msgs.append(f"{n_fail} grid node(s) could not be trimmed (see trim_status); their "
                    "neighbour gaps are undefined")
    if limited:
        msgs.append(f"refinement stopped at min_spacing = {min_spacing:.4g} with neighbour "
                    f"gaps above eps_max = {eps_max:.4g}")
    nv_arr, nh_arr = np.array(nodes_v), np.array(nodes_h)
    vel, _ = physical_variables(nv_arr, np.zeros_like(nv_arr), envelope)
    _, alt = physical_variables(np.zeros_like(nh_arr), nh_arr, envelope)
    return LPVGrid(
        envelope=envelope, eps_max=float(eps_max), metric=kind, states=states, outputs=outputs,
        nodes_v=readonly(nv_arr), nodes_h=readonly(nh_arr), velocity=readonly(vel),
        altitude=readonly(alt), A=readonly(get(0)), B=readonly(get(1)), C=readonly(get(2)),
        D=readonly(get(3)), x_trim=readonly(get(4)), u_trim=readonly(get(5)),
        trim_status=readonly(status), gaps_v=readonly(gv), gaps_h=readonly(gh),
        input_scale=readonly(su), output_scale=readonly(sy), converged=not msgs,
        message="; ".join(msgs), n_gap_evaluations=dist.evaluations)


def _scales(input_scale, output_scale, n_outputs: int) -> tuple[np.ndarray, np.ndarray]:
    """The metric's fixed input and output scaling (default ones), checked positive."""
    su = np.ones(2) if input_scale is None else np.asarray(input_scale, dtype=float)
    sy = np.ones(n_outputs) if output_scale is None else np.asarray(output_scale, float)
    if su.shape != (2,) or np.any(~(su > 0)):
        raise InputError("input_scale", f"input_scale = {su.tolist()} must be 2 positive numbers")
    if sy.shape != (n_outputs,) or np.any(~(sy > 0)):
        raise InputError("output_scale", f"output_scale = {sy.tolist()} must be {n_outputs} "
                                         "positive numbers")
    return su, sy


class _Distances:
    """Memoized metric between two grid nodes' scaled plants (NaN if either is untrimmed)."""

    def __init__(self, cache: _NodeCache, su, sy, kind: GapKind) -> None:
        self.cache, self.su, self.sy, self.kind = cache, su, sy, kind
        self.gaps: dict[tuple, float] = {}
        self.scaled: dict[tuple, control.StateSpace] = {}

    @property
    def evaluations(self) -> int:
        """Number of node pairs whose distance was asked for."""
        return len(self.gaps)

    def _scaled(self, key):
        if key not in self.scaled:
            a, b, c, d = self.cache.data[key][:4]
            self.scaled[key] = _scale(a, b, c, d, self.su, self.sy)
        return self.scaled[key]

    def prefetch(self, pairs) -> None:
        """Compute the nu-gaps of the node pairs not memoized yet in one stacked sweep
        (:func:`hypergap.robust.nu_gap_pairs`, the value of :func:`plant_distance` to the
        norms' tolerance); the gap metric is left to :meth:`__call__`, pair by pair."""
        if self.kind is not GapKind.NU:
            return
        data = self.cache.data
        todo = list(dict.fromkeys(p for p in pairs if p not in self.gaps
                                  and _good(data[p[0]][6]) and _good(data[p[1]][6])))
        if todo:
            sweep = nu_gap_pairs([self._scaled(a) for a, _ in todo],
                                 [self._scaled(b) for _, b in todo], tol=_NU_TOL)
            for pair, value, status in zip(todo, sweep.values, sweep.status):
                if status == PointStatus.OK:
                    self.gaps[pair] = float(value)

    def __call__(self, k1, k2) -> float:
        pair = (k1, k2)
        if pair not in self.gaps:
            data = self.cache.data
            if _good(data[k1][6]) and _good(data[k2][6]):
                self.gaps[pair] = plant_distance(self._scaled(k1), self._scaled(k2), self.kind)
            else:
                self.gaps[pair] = np.nan
        return self.gaps[pair]


def _refine(cache: _NodeCache, dist: _Distances, initial_nodes: int, eps_max: float,
            min_spacing: float, uniform: bool):
    """Bisect every interval whose neighbour distance exceeds ``eps_max`` along any grid line
    (all of a direction's intervals with ``uniform``) until none does or ``min_spacing`` is
    reached.  Returns (nodes_v, nodes_h, gaps_v, gaps_h, limited)."""
    nodes_v = list(np.linspace(-1.0, 1.0, initial_nodes))
    nodes_h = list(np.linspace(-1.0, 1.0, initial_nodes))
    limited = False
    while True:
        cache.ensure(nodes_v, nodes_h)
        # neighbour pairs along V (interval i, line h) and along h (line v, interval j)
        pv = [[((nodes_v[i], h), (nodes_v[i + 1], h)) for h in nodes_h]
              for i in range(len(nodes_v) - 1)]
        ph = [[((v, nodes_h[j]), (v, nodes_h[j + 1])) for j in range(len(nodes_h) - 1)]
              for v in nodes_v]
        dist.prefetch([q for row in pv + ph for q in row])  # one sweep for every pair
        gv = np.array([[dist(*q) for q in row] for row in pv])
        gh = np.array([[dist(*q) for q in row] for row in ph])
        with np.errstate(invalid="ignore"):
            bad_v = np.nanmax(np.where(np.isnan(gv), -1.0, gv), axis=1) > eps_max
            bad_h = np.nanmax(np.where(np.isnan(gh), -1.0, gh), axis=0) > eps_max
        new_v, new_h = [], []
        for nodes, bad, new in ((nodes_v, bad_v, new_v), (nodes_h, bad_h, new_h)):
            if uniform and bad.any():
                bad = np.ones_like(bad)
            for k in np.flatnonzero(bad):
                if nodes[k + 1] - nodes[k] > min_spacing * (1 + 1e-9):
                    new.append(0.5 * (nodes[k] + nodes[k + 1]))
                else:
                    limited = True
        if not new_v and not new_h:
            return nodes_v, nodes_h, gv, gh, limited
        nodes_v = sorted(set(nodes_v) | set(new_v))
        nodes_h = sorted(set(nodes_h) | set(new_h))
