"""Gap-margin robustness of a fixed controller over the flight envelope (paper sections 4.2, 5.3).

For a controller K_i designed on the plant P_i at design point i, and a plant P_j elsewhere in
the envelope, the paper (Liu et al. 2023, Eq. 39) defines

* mu(i, j) = b(P_j, K_i), the normalized coprime stability margin (NCSM) of the loop;
* nu(i, j) = delta_nu(P_i, P_j), Vinnicombe's nu-gap between the two plants;
* the gap margin nu_m(i, j) = mu(i, j) - nu(i, j).

By Vinnicombe's robust stability theorem (Vinnicombe, *Uncertainty and Feedback*, 2001,
Theorem 3.8), b(P_i, K) > delta_nu(P_i, P_j) implies that K stabilizes P_j.  Note that the
paper evaluates mu at the perturbed plant P_j; the theorem itself is stated with b(P_i, K)
(the design point's margin).  Both are reported: ``ncsm`` is b(P_j, K_i) as in the paper, and
the theorem check uses ``ncsm_design`` = b(P_i, K_i) against nu(i, j), cross-checked with the
closed-loop poles of P_j with K_i.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from enum import Enum

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.analysis._bracket import bracket_roots_batched, check_search
from hypergap.analysis.closed_loop import loops_stable
from hypergap.dynamics.trim_types import TrimStatus
from hypergap.records import Record
from hypergap.robust import ncf_margin, ncf_margins, nu_gap_to
from hypergap.units import to_db
from hypergap.validation import InputError, TrimInfeasible, as_enum, check_range

__all__ = [
    "Axis",
    "MarginBoundary",
    "PointStatus",
    "RobustnessMap",
    "TheoremCheck",
    "PlantMargins",
    "margin_boundary",
    "margin_boundaries_along",
    "plant_margins",
    "robustness_map",
]

#: A plant family: (velocity [m/s], altitude [m]) -> linear plant, or None where no trim exists.
PlantFamily = Callable[[float, float], object]


class PointStatus(Enum):
    """Outcome at one map point: a plant, or why the level-flight trim there gave none.

    The codes are stored in :attr:`RobustnessMap.status`; every code but ``OK`` means the
    point has no plant (no gap, no margin).  :meth:`of_trim` maps a
    :class:`~hypergap.dynamics.TrimStatus` onto them.
    """

    OK = 0
    NO_TRIM = 1        #: no trim inside the bounds (the residual is left at a bound)
    BOUND_ACTIVE = 2   #: trimmed, but alpha, delta_e or phi sits on its trim bound
    OUT_OF_DOMAIN = 3  #: Mach or altitude outside the model's domain
    NOT_CONVERGED = 4  #: the trim's Newton iterations did not converge

    @classmethod
    def of_trim(cls, status: TrimStatus) -> PointStatus:
        """The map status of a trim outcome."""
        return {TrimStatus.OK: cls.OK, TrimStatus.INFEASIBLE: cls.NO_TRIM,
                TrimStatus.BOUND_ACTIVE: cls.BOUND_ACTIVE,
                TrimStatus.OUT_OF_DOMAIN: cls.OUT_OF_DOMAIN,
                TrimStatus.NOT_CONVERGED: cls.NOT_CONVERGED}[TrimStatus(status)]

    @property
    def reason(self) -> str:
        """Why a point has no plant, in words (empty for ``OK``)."""
        return {PointStatus.OK: "",
                PointStatus.NO_TRIM: "no level-flight trim with alpha, delta_e and phi inside "
                                     "the trim bounds",
                PointStatus.BOUND_ACTIVE: "trimmed only with alpha, delta_e or phi on a trim "
                                          "bound (no control margin)",
                PointStatus.OUT_OF_DOMAIN: "Mach or altitude outside the model's domain",
                PointStatus.NOT_CONVERGED: "the trim iterations did not converge"}[self]


class Axis(Enum):
    """Direction of a boundary search from the design point."""

    ALTITUDE = "altitude"
    VELOCITY = "velocity"


@dataclass(frozen=True)
class TheoremCheck(Record):
    """Cross-check of the robust stability theorem over a map.

    Attributes
    ----------
    points : int
        Map points with a plant (trim found).
    stable : int
        Points whose closed loop (P_j with K_i) is internally stable.
    unstable_with_positive_margin : int
        Points with b(P_i, K_i) > nu(i, j) but an unstable loop; the theorem says 0.
    guaranteed : int
        Points with b(P_i, K_i) > nu(i, j) (stability guaranteed by the theorem).
    conservative : int
        Stable points that the theorem does not guarantee.
    """

    points: int
    stable: int
    unstable_with_positive_margin: int
    guaranteed: int
    conservative: int

    @property
    def conservatism(self) -> float:
        """Share of the stable points that the margin does not certify [-]."""
        return self.conservative / self.stable if self.stable else 0.0


@dataclass(frozen=True)
class RobustnessMap(Record):
    """NCSM, nu-gap and gap margin of one controller over a (velocity, altitude) grid.

    Arrays have shape (n_altitudes, n_velocities); NaN marks points without a trim (see
    ``status``).

    Attributes
    ----------
    name : str
        Label of the design point.
    design_velocity, design_altitude : float
        Design point [m/s], [m] (geometric).
    velocities, altitudes : numpy.ndarray
        Grid vectors [m/s], [m].
    ncsm : numpy.ndarray
        mu(i, j) = b(P_j, K_i) [-].
    nu_gap : numpy.ndarray
        nu(i, j) = delta_nu(P_i, P_j) [-].
    ncsm_design : float
        b(P_i, K_i) at the design point [-].
    stable : numpy.ndarray of bool
        Closed-loop internal stability of P_j with K_i (from its poles).
    status : numpy.ndarray of int
        :class:`PointStatus` values.
    theorem : TheoremCheck
        The robust stability cross-check.
    """

    name: str
    design_velocity: float
    design_altitude: float
    velocities: np.ndarray
    altitudes: np.ndarray
    ncsm: np.ndarray
    nu_gap: np.ndarray
    ncsm_design: float
    stable: np.ndarray
    status: np.ndarray
    theorem: TheoremCheck

    @property
    def gap_margin(self) -> np.ndarray:
        """nu_m(i, j) = mu(i, j) - nu(i, j) (paper Eq. 39) [-]."""
        return self.ncsm - self.nu_gap

    @property
    def certified_margin(self) -> np.ndarray:
        """b(P_i, K_i) - nu(i, j): positive where the theorem guarantees stability [-]."""
        return self.ncsm_design - self.nu_gap

    @property
    def ncsm_db(self) -> np.ndarray:
        """NCSM in dB, 20 log10 mu (the paper's Figures 7-8)."""
        with np.errstate(divide="ignore"):
            return to_db(self.ncsm)

    @property
    def nu_gap_db(self) -> np.ndarray:
        """nu-gap in dB, 20 log10 nu."""
        with np.errstate(divide="ignore"):
            return to_db(self.nu_gap)


def along_axis(axis: Axis, velocity: float, altitude: float, d: float) -> tuple[float, float]:
    """(velocity [m/s], altitude [m]) at deviation ``d`` [m/s or m] from a point along ``axis``."""
    if axis is Axis.ALTITUDE:
        return float(velocity), float(altitude + d)
    return float(velocity + d), float(altitude)


def batch_plants(plant_at: PlantFamily, velocities, altitudes) -> list:
    """Plants at many conditions: the family's vectorized ``many`` when it has one
    (:func:`hypergap.analysis.plant_family.plant_family`), else one call per point."""
    many = getattr(plant_at, "many", None)
    if many is not None:
        return many(velocities, altitudes)
    return [plant_at(float(v), float(h)) for v, h in zip(velocities, altitudes)]


def _plant_grid(plant_at: PlantFamily, velocities, altitudes):
    plants = [[None] * len(velocities) for _ in altitudes]
    for a, h in enumerate(altitudes):
        for v, vel in enumerate(velocities):
            plants[a][v] = plant_at(float(vel), float(h))
    return plants


@dataclass(frozen=True)
class PlantMargins(Record):
    """b(P_j, K) and nu(P_i, P_j) for a list of plants (None entries: no plant there).

    Attributes
    ----------
    available : numpy.ndarray of bool
        Where a plant was given.
    ncsm : numpy.ndarray
        b(P_j, K) [-] (NaN where not available).
    nu_gap, nu_gap_upper : numpy.ndarray
        nu(P_i, P_j) (an achieved lower bound) and its proven upper bound [-].
    stable : numpy.ndarray of bool
        Closed-loop internal stability of P_j with K, from the loop's poles.
    """

    available: np.ndarray
    ncsm: np.ndarray
    nu_gap: np.ndarray
    nu_gap_upper: np.ndarray
    stable: np.ndarray

    @property
    def gap_margin(self) -> np.ndarray:
        """mu - nu (paper Eq. 39) [-]."""
        return self.ncsm - self.nu_gap


@single_blas_threaded
def plant_margins(design, controller, plants, *, sign: int = -1,
                  tol: float = 1e-6) -> PlantMargins:
    """NCSM, nu-gap to the design plant and loop stability for each plant of a list.

    Parameters
    ----------
    design : control.StateSpace
        P_i, the design point's plant.
    controller : control.StateSpace
        K_i.
    plants : sequence of control.StateSpace or None
        P_j; None where there is no plant (no trim).
    sign, tol
        Feedback sign and relative H-infinity tolerance.
    """
    have = np.array([p is not None for p in plants], dtype=bool)
    ncsm = np.full(have.size, np.nan)
    gaps = np.full(have.size, np.nan)
    gaps_upper = np.full(have.size, np.nan)
    stable = np.zeros(have.size, dtype=bool)
    idx = np.flatnonzero(have)
    if idx.size:
        present = [plants[k] for k in idx]
        sweep = nu_gap_to(design, present, tol=tol)
        gaps[idx] = sweep.values
        gaps_upper[idx] = sweep.upper
        ncsm[idx] = ncf_margins(present, controller, sign=sign, tol=tol).values
        stable[idx] = loops_stable(present, controller, sign=sign)
    return PlantMargins(have, ncsm, gaps, gaps_upper, stable)


@single_blas_threaded
def robustness_map(
    plant_at: PlantFamily,
    controller,
    design_velocity: float,
    design_altitude: float,
    velocities,
    altitudes,
    *,
    plants=None,
    trim_status=None,
    name: str = "design point",
    sign: int = -1,
    tol: float = 1e-6,
) -> RobustnessMap:
    """Gap-margin map of a fixed controller over a (velocity, altitude) grid.

    Parameters
    ----------
    plant_at : callable
        (velocity [m/s], altitude [m]) -> plant (python-control system) or None without trim.
    controller : control.StateSpace
        K_i, measuring the plant's outputs, feedback u = sign * K y.
    design_velocity, design_altitude : float
        Design point i [m/s], [m].
    velocities, altitudes : array_like
        Grid vectors [m/s], [m].
    plants : nested list, optional
        Precomputed plants ``plants[a][v]`` (then ``plant_at`` only gives the design plant).
    trim_status : array_like of TrimStatus, optional
        The trim outcome behind each of ``plants`` (``[a][v]``,
        :func:`hypergap.analysis.plant_family.grid_plants`): the status of a point without a
        plant says why (:meth:`PointStatus.of_trim`); without it such a point is ``NO_TRIM``.
    name : str
        Label for reports.
    sign : {-1, +1}
        Feedback sign (default negative feedback, as MATLAB ``ncfmargin``).
    tol : float
        Relative tolerance of the H-infinity norms behind nu and b.

    Returns
    -------
    RobustnessMap
    """
    velocities = check_range("velocities", np.atleast_1d(velocities), 0.0, None, lo_open=True)
    altitudes = check_range("altitudes", np.atleast_1d(altitudes), 0.0, 86000.0)
    design = plant_at(float(design_velocity), float(design_altitude))
    if design is None:
        raise InputError(
            "design_point",
            f"no trim at the design point V = {design_velocity:.1f} m/s, "
            f"h = {design_altitude:.0f} m",
        )
    if plants is None:
        plants = _plant_grid(plant_at, velocities, altitudes)
    shape = (altitudes.size, velocities.size)
    if len(plants) != shape[0] or any(len(row) != shape[1] for row in plants):
        raise InputError("plants", f"plants must be a {shape[0]} x {shape[1]} nested list")
    b_design = float(ncf_margin(design, controller, sign=sign).value)

    flat = [p for row in plants for p in row]
    pm = plant_margins(design, controller, flat, sign=sign, tol=tol)
    have, gaps, gaps_upper, ncsm, stable = (pm.available, pm.nu_gap, pm.nu_gap_upper, pm.ncsm,
                                            pm.stable)
    why = (np.full(have.shape, PointStatus.NO_TRIM.value) if trim_status is None else
           np.array([PointStatus.of_trim(t).value for t in np.asarray(trim_status).ravel()]))
    if why.size != have.size:
        raise InputError("trim_status", f"trim_status must be a {shape[0]} x {shape[1]} array")
    # a point without a plant whose trim reads OK had it refused later (e.g. linearization)
    status = np.where(have, PointStatus.OK.value,
                      np.where(why == PointStatus.OK.value, PointStatus.NO_TRIM.value, why))
    # certified only when b exceeds the proven upper bound of nu (the values are lower bounds)
    guaranteed = have & (b_design > np.where(have, gaps_upper, np.inf))
    theorem = TheoremCheck(
        points=int(have.sum()),
        stable=int(stable.sum()),
        unstable_with_positive_margin=int(np.sum(guaranteed & ~stable)),
        guaranteed=int(guaranteed.sum()),
        conservative=int(np.sum(stable & ~guaranteed)),
    )
    return RobustnessMap(
        name=name,
        design_velocity=float(design_velocity),
        design_altitude=float(design_altitude),
        velocities=velocities,
        altitudes=altitudes,
        ncsm=ncsm.reshape(shape),
        nu_gap=gaps.reshape(shape),
        ncsm_design=b_design,
        stable=stable.reshape(shape),
        status=status.reshape(shape),
        theorem=theorem,
    )


@dataclass(frozen=True)
class MarginBoundary(Record):
    """Where the gap margin vanishes along one axis from the design point.

    Attributes
    ----------
    axis : Axis
        Altitude or velocity.
    increase, decrease : float
        Deviation from the design point [m or m/s] at which the margin vanishes going up and
        going down; ``inf`` when the margin stays positive up to ``max_deviation`` (or up to
        the last trimmable point, see ``limited_by_trim``).
    precision : float
        Bracket width of the root [m or m/s].
    max_deviation : float
        Search limit [m or m/s].
    limited_by_trim : tuple of bool
        (up, down): the search stopped at the edge of the trim-feasible region.
    evaluations : int
        Plant evaluations used.
    """

    axis: Axis
    increase: float
    decrease: float
    precision: float
    max_deviation: float
    limited_by_trim: tuple[bool, bool]
    evaluations: int

    @property
    def nearest(self) -> float:
        """The smaller of the two deviations [m or m/s]."""
        return min(self.increase, self.decrease)


@single_blas_threaded
def margin_boundary(
    plant_at: PlantFamily,
    controller,
    design_velocity: float,
    design_altitude: float,
    axis: Axis,
    *,
    max_deviation: float,
    step: float,
    precision: float,
    sign: int = -1,
    margin: str = "paper",
) -> MarginBoundary:
    """Deviation from the design point where the gap margin vanishes, by root bracketing.

    The margin f(d) = mu(d) - nu(d) along the axis is sampled outward on the grid of
    ``step`` until it changes sign, then the root is refined to ``precision``
    (:func:`hypergap.analysis._bracket.bracket_roots_batched`: every 4th grid point first,
    several per vectorized trim and linearization, then interpolation certified by a bracket
    of width ``precision``; the same root as the step-by-step search with Brent's method,
    Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4, within
    ``precision``).  :func:`margin_boundaries_along` searches both axes together.

    Parameters
    ----------
    plant_at, controller, design_velocity, design_altitude, sign
        As in :func:`robustness_map`.
    axis : Axis
        Search along altitude (velocity fixed) or velocity (altitude fixed).
    max_deviation, step, precision : float
        Search limit, bracketing step and root precision [m or m/s].
    margin : {"paper", "certified"}
        "paper": mu = b(P_j, K_i) as in the paper's Eq. 39; "certified": b(P_i, K_i).
    """
    return margin_boundaries_along(plant_at, controller, design_velocity, design_altitude,
                             {axis: (max_deviation, step, precision)}, sign=sign,
                             margin=margin)[0]


@single_blas_threaded
def margin_boundaries_along(plant_at: PlantFamily, controller, design_velocity: float,
                      design_altitude: float, searches, *, sign: int = -1,
                      margin: str = "paper") -> tuple[MarginBoundary, ...]:
    """:func:`margin_boundary` along several axes, their plants trimmed and linearized
    together (one vectorized batch per round of the search).

    Parameters
    ----------
    searches : mapping
        Axis -> (max_deviation, step, precision) [m or m/s].
    plant_at, controller, design_velocity, design_altitude, sign, margin
        As in :func:`margin_boundary`.

    Returns
    -------
    tuple of MarginBoundary
        In the order of ``searches``.
    """
    if not isinstance(searches, Mapping):
        raise InputError("searches", f"searches = {searches!r} must map an axis to "
                                     "(max_deviation, step, precision)")
    axes = [as_enum("axis", a, Axis) for a in searches]
    for axis, search in searches.items():
        if np.ndim(search) != 1 or len(search) != 3:
            raise InputError("searches", f"searches[{axis!r}] = {search!r} must be "
                                         "(max_deviation, step, precision)")
        check_search(*search)
    if margin not in ("paper", "certified"):
        raise InputError("margin", f"margin = {margin!r} is not one of ['paper', 'certified']")
    design = plant_at(float(design_velocity), float(design_altitude))
    if design is None:
        raise TrimInfeasible(f"no trim at the design point V = {design_velocity:.1f} m/s, "
                             f"h = {design_altitude:.0f} m", field="design_point")
    b_design = float(ncf_margin(design, controller, sign=sign).value)

    def f_many(which: np.ndarray, ds: np.ndarray) -> np.ndarray:
        alt = np.array([axes[k] is Axis.ALTITUDE for k in which])
        vel = design_velocity + np.where(alt, 0.0, ds)
        hgt = design_altitude + np.where(alt, ds, 0.0)
        pm = plant_margins(design, controller, batch_plants(plant_at, vel, hgt), sign=sign)
        mu = b_design if margin == "certified" else pm.ncsm
        return np.where(pm.available, mu - pm.nu_gap, np.nan)

    found = bracket_roots_batched(f_many, [tuple(map(float, v)) for v in searches.values()])
    return tuple(MarginBoundary(axis=a, increase=br.increase, decrease=br.decrease,
                                precision=float(srch[2]), max_deviation=float(srch[0]),
                                limited_by_trim=br.limited, evaluations=br.evaluations)
                 for a, srch, br in zip(axes, searches.values(), found))
