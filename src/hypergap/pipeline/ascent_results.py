"""Typed results of the three stages of issue #16 (:mod:`hypergap.pipeline.ascent_robustness`).

Each is a frozen dataclass with named fields that derives from :class:`hypergap.records.Record`
(the project's one serialization protocol: versioned ``to_record()`` -> ``(meta, arrays)`` and
``from_record()``, :class:`~hypergap.records.StaleRecord` on another format stamp), so the stage
store keeps it as JSON metadata plus named arrays and every consumer (results.json, the report,
the model chain) reads fields.  Units are SI: m, m/s, s, rad.  The results.json sections made
from them (``surrogate_fidelity``, ``scheduled_control``, ``boundary_validation``) are
documented in docs/results.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.analysis.boundaries import BoundaryValidation
from hypergap.records import Record
from hypergap.surrogate.build import TableRow
from hypergap.surrogate.modelfile_format import ModelFile

__all__ = ["AXIS_UNITS", "BoundaryValidationResult", "FidelityResult", "ScheduleResult",
           "ScheduledDesign", "finite_max", "found_pair"]

#: Unit of each boundary axis (the names of :meth:`BoundaryValidationResult.axes`).
AXIS_UNITS = {"altitude": "m", "velocity": "m/s"}


def finite_max(values) -> float | None:
    """Largest finite entry of ``values``; None when there is none."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(v.max()) if v.size else None


def found_pair(boundary) -> tuple[float | None, float | None]:
    """(decrease, increase) of a boundary [m or m/s], None where it was not found within the
    search range (the boundary records store ``inf`` there)."""
    return tuple(float(v) if np.isfinite(v) else None
                 for v in (boundary.decrease, boundary.increase))


@dataclass(frozen=True, eq=False)
class FidelityResult(Record):
    """The surrogate-fidelity stage: nu(P_surrogate, P_full) along the ascent and on a coarse
    envelope grid, before and after the database refinement (docs/surrogate-fidelity.md;
    nu-gap: Vinnicombe, *Uncertainty and Feedback*, 2001).

    Attributes
    ----------
    target : float
        Largest acceptable nu along the ascent, ``fraction`` x ``ncsm_ascent_start`` [-].
    fraction : float
        ``surrogate.max_nu_gap_fraction`` [-].
    ncsm_ascent_start : float
        b(P, K) of the ascent-start controller [-].
    met : bool
        Whether the refined surrogate meets ``target`` along the ascent.
    rounds, best_round : int
        Refinement rounds run, and the round whose surrogate was kept (0: the fitted one).
    samples_added : int
        Database samples added by the refinement.
    history : tuple of float
        Largest nu along the ascent before refinement and after each round [-].
    max_rounds, samples_per_round : int
        The refinement budget.
    database_samples : int
        Samples of the initial database.
    refined_model : ModelFile or None
        The refined surrogate; None when no round improved on the fitted one.
    table : tuple of TableRow
        Held-out metrics of the kept surrogate's fits (Table 1 analogue).
    path_t : numpy.ndarray
        Times of the judged ascent samples [s].
    path_nu_before, path_nu_after : numpy.ndarray
        nu there before and after refinement [-] (NaN where not evaluated).
    grid_mach, grid_altitude : numpy.ndarray
        Flattened (Mach [-], altitude [m]) envelope grid.
    grid_nu_before, grid_nu_after : numpy.ndarray
        nu on that grid before and after refinement [-].
    added_points : numpy.ndarray
        (n, 5) added database points (alpha [rad], delta_e [rad], Mach, phi, h [m]).
    """

    FORMAT_VERSION = 1

    target: float
    fraction: float
    ncsm_ascent_start: float
    met: bool
    rounds: int
    samples_added: int
    history: tuple[float, ...]
    best_round: int
    max_rounds: int
    samples_per_round: int
    database_samples: int
    refined_model: ModelFile | None
    table: tuple[TableRow, ...]
    path_t: np.ndarray
    path_nu_before: np.ndarray
    path_nu_after: np.ndarray
    grid_mach: np.ndarray
    grid_altitude: np.ndarray
    grid_nu_before: np.ndarray
    grid_nu_after: np.ndarray
    added_points: np.ndarray

    @property
    def max_nu_after(self) -> float | None:
        """Largest finite nu along the ascent after refinement [-] (None: none evaluated)."""
        return finite_max(self.path_nu_after)


@dataclass(frozen=True)
class ScheduledDesign(Record):
    """Where one gap-scheduled controller was designed: plan time [s], V [m/s], h [m]."""

    t: float
    velocity: float
    altitude: float


@dataclass(frozen=True, eq=False)
class ScheduleResult(Record):
    """The scheduled-control stage: gap-scheduled controllers along the ascent and their
    switched nonlinear flight (docs/robustness.md).

    Attributes
    ----------
    design_points : tuple of ScheduledDesign
        One per controller, in schedule order.
    covered : bool
        Every ascent sample certified (b_i - nu > safety b_i by its active controller).
    min_gap_margin_along_ascent : float
        Smallest certified margin b_i - nu along the ascent [-].
    safety : float
        ``control.schedule_safety`` [-].
    points : int
        Ascent samples certified.
    ncsm_design : tuple of float
        b(P_i, K_i) of each controller at its design point [-].
    max_altitude_error, max_velocity_error : float
        Largest |h - h_ref| [m] and |V - V_ref| [m/s] of the switched flight.
    completed : bool
        The flight reached the end of the plan.
    message : str
        The integrator's message.
    path_t, margin, active : numpy.ndarray
        Times of the certified samples [s], their certified margin [-] and active controller.
    sim_t, altitude_error, velocity_error : numpy.ndarray
        Time series of the switched flight [s], [m], [m/s].
    """

    FORMAT_VERSION = 1

    design_points: tuple[ScheduledDesign, ...]
    covered: bool
    min_gap_margin_along_ascent: float
    safety: float
    points: int
    ncsm_design: tuple[float, ...]
    max_altitude_error: float
    max_velocity_error: float
    completed: bool
    message: str
    path_t: np.ndarray
    margin: np.ndarray
    active: np.ndarray
    sim_t: np.ndarray
    altitude_error: np.ndarray
    velocity_error: np.ndarray


@dataclass(frozen=True)
class BoundaryValidationResult(Record):
    """The boundary-validation stage: (a) gap margin, (b) linear stability and (c) held
    nonlinear flight of the ascent-start controller along both axes (docs/robustness.md).

    Attributes
    ----------
    hold_time : float
        Flight time of each held nonlinear trial [s].
    altitude, velocity : BoundaryValidation
        The three boundaries along each axis.
    """

    FORMAT_VERSION = 1

    hold_time: float
    altitude: BoundaryValidation
    velocity: BoundaryValidation

    def axes(self) -> tuple[tuple[str, BoundaryValidation], ...]:
        """(axis name, validation) of the altitude and velocity axes, in that order."""
        return (("altitude", self.altitude), ("velocity", self.velocity))
