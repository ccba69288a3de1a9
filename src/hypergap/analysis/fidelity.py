"""Surrogate fidelity judged by the nu-gap, and its adaptive refinement (issue #16).

At a flight condition (V, h, gamma) both the surrogate's and the full model's flight models
are trimmed (each its own trim) and linearized with the same states, inputs and outputs; the
fidelity is Vinnicombe's nu-gap between the two scaled loop plants (Vinnicombe, *Uncertainty
and Feedback*, 2001, ch. 3; the scaling of :mod:`hypergap.robust.scaling`).  A fit whose
nu-gap is a sizeable share of the design margin b(P, K) costs the controller that share of its
robustness: by the robust stability theorem (ibid., Theorem 3.8) a controller with
b(P_sur, K) > nu stabilizes the full model's plant.  The target is therefore stated relative
to b at the ascent start: ``nu <= fraction * b``.

Refinement (:func:`refine_surrogate`): while the largest nu along the conditions exceeds the
target and the budget allows, an optimized Latin hypercube of ``samples_per_round`` points is
drawn in the sub-box of the database domain centred on the full model's trim (alpha,
delta_e, Mach, phi, h) at the worst condition (:func:`hypergap.surrogate.refinement.sub_box`),
the original model is evaluated there, and the fits are redone with the run's screening and
term selection (:func:`hypergap.surrogate.refinement.refit`).  With corridor data, each
round's fits also get the local corridor correction
(:func:`hypergap.surrogate.refinement.corridor_correction`): a windowed polynomial fitted to
the fits' residuals in value and gradient at the corridor points, the full model's own trims
at flight conditions between the judged ones (:func:`corridor_trims`; docs/surrogate-fidelity.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import control
import numpy as np

from hypergap.dynamics import FlightModel, StateSet, TrimBounds
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.dynamics.trim import solve_trim
from hypergap.robust import nu_gap, scale_plant
from hypergap.surrogate.fitting import GradientData
from hypergap.surrogate.refinement import (
    CorrectionSettings,
    corridor_correction,
    refit,
    sub_box,
    subbox_samples,
)
from hypergap.units import G0
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import COEFFICIENT_NAMES
from hypergap.workers import map_forked

__all__ = ["FidelityRefinement", "LoopPlants", "ModelGap", "corridor_gradients", "corridor_trims",
           "loop_plants", "model_gap", "refine_surrogate"]


@dataclass(frozen=True, eq=False)
class LoopPlants:
    """Scaled loop plants at many flight conditions (None where no trim).

    Attributes
    ----------
    plants : list
        control.StateSpace (inputs [delta_e, phi], outputs the five CONTROL states, scaled) or
        None where no trim exists strictly inside the bounds.
    ok : numpy.ndarray of bool
    points : numpy.ndarray
        (N, 5) trim in database coordinates (alpha, delta_e, Mach, phi, h) [rad, rad, -, -, m].
    """

    plants: list
    ok: np.ndarray
    points: np.ndarray


def loop_plants(model: FlightModel, velocity, altitude, gamma=0.0, *, bounds: TrimBounds,
                input_scale, output_scale, guess=None) -> LoopPlants:
    """One vectorized trim (warm-started from ``guess``) and one vectorized linearization
    (CONTROL states, the loop plant of :meth:`hypergap.flightcontrol.LQIController.loop_plant`),
    scaled by D_u, D_y (:func:`hypergap.robust.scale_plant`)."""
    return _scaled_plants(_trim_and_linearize(model, velocity, altitude, gamma, bounds=bounds,
                                              guess=guess), input_scale, output_scale)


def _trim_and_linearize(model: FlightModel, velocity, altitude, gamma, *, bounds: TrimBounds,
                        guess) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The arrays of :func:`loop_plants`: trimmed flags, trims in database coordinates and the
    CONTROL-state A (N, 5, 5) and B (N, 5, 2) (plain arrays: they pickle across processes)."""
    sol = solve_trim(model, velocity, altitude, gamma, bounds=bounds, guess=guess)
    a, b, _, _ = linearize_arrays(model, sol.states, sol.inputs, states=StateSet.CONTROL,
                                  outputs=("V", "h"))
    return sol.ok, sol.variables, a, b


def _scaled_plants(arrays, input_scale, output_scale) -> LoopPlants:
    """:class:`LoopPlants` of :func:`_trim_and_linearize`'s arrays, scaled by D_u, D_y."""
    ok, points, a, b = arrays
    du, dy = np.asarray(input_scale, float), np.asarray(output_scale, float)
    plants = [scale_plant(control.ss(a[k], b[k], np.eye(5), np.zeros((5, 2))), du, dy)
              if ok[k] else None for k in range(ok.size)]
    return LoopPlants(plants, ok, points)


@dataclass(frozen=True, eq=False)
class ModelGap:
    """nu-gap between two models' linearizations at the same conditions.

    Attributes
    ----------
    nu, nu_upper : numpy.ndarray
        delta_nu (achieved lower end) and its proven upper bound [-]; NaN where either model
        has no trim.
    ok : numpy.ndarray of bool
        Both trimmed.
    points : numpy.ndarray
        (N, 5) the *reference* (full) model's trims in database coordinates.
    """

    nu: np.ndarray
    nu_upper: np.ndarray
    ok: np.ndarray
    points: np.ndarray

    @property
    def worst(self) -> int:
        """Index of the largest nu (among trimmed points)."""
        return int(np.nanargmax(np.where(self.ok, self.nu_upper, np.nan)))

    @property
    def max_nu(self) -> float:
        """Largest proven upper bound of nu over the trimmed points [-]."""
        return float(np.nanmax(np.where(self.ok, self.nu_upper, np.nan)))


def model_gap(model: FlightModel, reference: FlightModel, velocity, altitude, gamma=0.0, *,
              bounds: TrimBounds, input_scale, output_scale, guess=None,
              reference_plants: LoopPlants | None = None) -> ModelGap:
    """delta_nu(P_model, P_reference) at each (V [m/s], h [m], gamma [rad]).

    ``reference_plants`` may be given to reuse the reference model's (expensive) trims and
    linearizations over refinement rounds.
    """
    kw = dict(bounds=bounds, input_scale=input_scale, output_scale=output_scale, guess=guess)
    mine = loop_plants(model, velocity, altitude, gamma, **kw)
    ref = reference_plants if reference_plants is not None else \
        loop_plants(reference, velocity, altitude, gamma, **kw)
    if ref.ok.size != mine.ok.size:
        raise InputError("reference_plants", "reference_plants do not match the conditions")
    ok = mine.ok & ref.ok
    nu = np.full(ok.size, np.nan)
    up = np.full(ok.size, np.nan)
    for k in np.flatnonzero(ok):  # one small dense problem per condition
        r = nu_gap(mine.plants[k], ref.plants[k])
        nu[k], up[k] = r.value, r.upper
    return ModelGap(nu, up, ok, ref.points)


@dataclass(frozen=True, eq=False)
class FidelityRefinement:
    """Outcome of :func:`refine_surrogate`.

    Attributes
    ----------
    before, after : ModelGap
        nu along the conditions with the initial and with the final surrogate.
    grid_before, grid_after : ModelGap or None
        The same on the extra (envelope-grid) conditions, if given.
    target : float
        Largest acceptable nu [-].
    met : bool
        max nu (upper bound) along the conditions <= target with the final surrogate.
    rounds : int
        Refinement rounds done (0: the initial surrogate met the target).
    samples_added : int
        Database points added.
    added_points : numpy.ndarray
        (samples_added, 5) the points [rad, rad, -, -, m].
    history : tuple of float
        max nu after each round (the first entry: before refinement).
    surrogate : object
        The SurrogateResult of the best round (smallest max nu; the initial one if no round
        improved it).
    best_round : int
        Its round (0: the initial surrogate).
    """

    before: ModelGap
    after: ModelGap
    grid_before: ModelGap | None
    grid_after: ModelGap | None
    target: float
    met: bool
    rounds: int
    samples_added: int
    added_points: np.ndarray
    history: tuple[float, ...]
    surrogate: object
    best_round: int = 0


def corridor_trims(reference: FlightModel, velocity, altitude, gamma=0.0, *,
                   bounds: TrimBounds, guess=None) -> np.ndarray:
    """The reference model's own trims at flight conditions of the corridor.

    The judged plants are linearized at each model's steady trim (no acceleration) at the
    judged conditions, so the corridor data belong at the same kind of trim, not at the
    ascent plan's schedule, which is trimmed for the plan's acceleration (on the default run
    its phi is 0.87 where the steady trims need 0.42-0.57; docs/surrogate-fidelity.md).

    Parameters
    ----------
    reference : FlightModel
        The full model.
    velocity, altitude, gamma : array_like
        Corridor conditions [m/s, m, rad] (e.g. between the judged ascent samples).
    bounds : TrimBounds
    guess : array_like, optional
        Warm start (N, 3) (alpha [rad], delta_e [rad], phi [-]).

    Returns
    -------
    numpy.ndarray
        (m, 5) the trims that converged, database coordinates (alpha, delta_e, Mach, phi, h)
        [rad, rad, -, -, m].
    """
    sol = solve_trim(reference, velocity, altitude, gamma, bounds=bounds, guess=guess)
    return sol.variables[sol.ok]


def _corridor_points(points) -> np.ndarray:
    """Corridor points as a finite (m, 5) array (InputError otherwise)."""
    x = check_array("corridor", points, ndim=2)
    if x.shape[1] != 5 or not np.all(np.isfinite(x)):
        raise InputError("corridor", f"corridor must be finite, shape (m, 5); got {x.shape}")
    return x


def corridor_gradients(reference: FlightModel, points) -> dict[str, GradientData]:
    """The reference model's coefficients and their partial derivatives at ``points``.

    Parameters
    ----------
    reference : FlightModel
        The original (full) model; its partials are central differences
        (:meth:`hypergap.dynamics.FlightModel.coefficients_and_gradient`: values and partials
        from one stacked evaluation).
    points : array_like (m, 5)
        Database coordinates (alpha, delta_e, Mach, phi, h) [rad, rad, -, -, m].

    Returns
    -------
    dict of str to GradientData
        Per coefficient (``CL``, ``CD``, ``Cm``, ``CT``).
    """
    x = _corridor_points(points)
    values, grad = reference.coefficients_and_gradient(*x.T)  # (4, m), (4, m, 5): one call
    return {k: GradientData(x, np.asarray(values[i], dtype=float), grad[i])
            for i, k in enumerate(COEFFICIENT_NAMES)}


def refine_surrogate(result, func: Callable, vehicle, reference: FlightModel, velocity,
                     altitude, gamma=0.0, *, target: float, bounds: TrimBounds, input_scale,
                     output_scale, max_rounds: int, samples_per_round: int,
                     box_fraction: float = 0.25, seed: int = 0, guess=None,
                     grid=None, g: float = G0, earth=None, cache_dir=None,
                     cache_key: object = "", corridor=None, gradient_weight: float = 0.0,
                     selection_vaf: float | None = None,
                     correction: CorrectionSettings | None = None,
                     progress: Callable[[int, int], None] | None = None
                     ) -> FidelityRefinement:
    """Refine the surrogate until its nu-gap to the full model meets ``target`` (module doc).

    Parameters
    ----------
    result : SurrogateResult
        The run's surrogate.
    func : callable
        The original model as given to ``build_surrogate``.
    vehicle : VehicleConstants
        For the surrogate's model file.
    reference : FlightModel
        The full model's flight model.
    velocity, altitude, gamma : array_like
        Conditions along the ascent [m/s, m, rad].
    target : float
        Largest acceptable nu [-] (e.g. 0.25 b(P, K) at the ascent start).
    bounds, input_scale, output_scale
        Trim bounds and the robustness scaling (as the gap-margin maps).
    max_rounds, samples_per_round : int
        Budget: rounds and points per round.
    box_fraction : float
        Sub-box side relative to the database domain.
    seed : int
        Seed of the sub-box Latin hypercubes (round k uses seed + k).
    guess : array_like, optional
        Trim warm start (N, 3).
    grid : (velocity, altitude, gamma) arrays, optional
        Extra conditions (the envelope grid) reported before and after, not refined on.
    g, earth
        Gravity [m/s^2] and Earth model of the surrogate's flight models (as ``reference``).
    cache_dir, cache_key
        Database cache, as ``build_surrogate``.
    corridor : array_like (m, 5), optional
        Points of the flight corridor in database coordinates (alpha, delta_e, Mach, phi, h)
        [rad, rad, -, -, m], e.g. the planned ascent's schedule between the judged
        conditions.  With ``gradient_weight`` > 0 the reference model's coefficients and
        partial derivatives there (:func:`corridor_gradients`) join the fits from the first
        round on (gradient-enhanced least squares, module doc).
    gradient_weight : float
        Weight of the corridor rows relative to the database's value rows, >= 0.
    correction : CorrectionSettings, optional
        With ``corridor``: each round's fits also get the local corridor correction fitted
        there (:func:`hypergap.surrogate.refinement.corridor_correction`).
    selection_vaf : float, optional
        Held-out VAF at which the refits' term selection stops (default: the surrogate's
        ``target_vaf``).
    progress : callable, optional
        ``progress(done, total)`` over the steps: the reference plants along the ascent (and,
        with ``grid``, on the grid), the nu-gap before, each round's refit and nu-gap
        (``max_rounds`` of them; rounds not needed are counted done when the target is met)
        and, with ``grid``, the grid after.  It does not change the computation.
    """
    target = check_range("target", target, 0.0, 1.0, lo_open=True)
    for name, v, lo in (("max_rounds", max_rounds, 0), ("samples_per_round", samples_per_round,
                                                        2)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < lo:
            raise InputError(name, f"{name} = {v!r} must be an integer >= {lo}")
    kw = dict(bounds=bounds, input_scale=input_scale, output_scale=output_scale)
    weight = check_range("gradient_weight", gradient_weight, 0.0, None)
    use = corridor is not None and (weight > 0.0 or correction is not None)
    corridor = _corridor_points(corridor) if use else None

    def flight(res):
        kw_e = {} if earth is None else {"earth": earth}
        return FlightModel.from_model_file(res.model_file(vehicle), g=g, **kw_e)

    steps = 2 + max_rounds + 2 * (grid is not None)
    report = progress if progress is not None else (lambda done, total: None)
    first = 1 + (grid is not None)  # steps done before the nu-gap of the fitted surrogate
    # the full model's work that does not depend on the surrogate: its loop plants along the
    # ascent and on the grid, and its values and partials at the corridor points, side by
    # side on the cores (independent; the same code in whichever process runs it)
    jobs = [lambda: _trim_and_linearize(reference, velocity, altitude, gamma, bounds=bounds,
                                        guess=guess)]
    if grid is not None:
        jobs.append(lambda: _trim_and_linearize(reference, *grid, bounds=bounds, guess=None))
    if use:
        jobs.append(lambda: corridor_gradients(reference, corridor))
    done = map_forked(lambda job: job(), jobs,
                      progress=lambda i, n: report(min(i, first), steps))
    ref_path = _scaled_plants(done[0], input_scale, output_scale)
    ref_grid = _scaled_plants(done[1], input_scale, output_scale) if grid is not None else None
    grads = done[-1] if use else {}
    current = result
    fm = flight(current)  # one flight model per surrogate, for the path and the grid
    before = model_gap(fm, reference, velocity, altitude, gamma, guess=guess,
                       reference_plants=ref_path, **kw)
    grid_before = model_gap(fm, reference, *grid, reference_plants=ref_grid,
                            **kw) if grid is not None else None
    report(first + 1, steps)
    gap, history, added, rounds = before, [before.max_nu], [], 0
    best = (before.max_nu, 0, before, current, fm)
    while gap.max_nu > target and rounds < max_rounds:
        box = sub_box(current.bounds, gap.points[gap.worst], box_fraction)
        pts = subbox_samples(box, samples_per_round, seed=seed + rounds)
        enhanced = rounds == 0 and weight > 0.0
        current = refit(current, func, pts, cache_dir=cache_dir, cache_key=cache_key,
                        gradient_data=grads if enhanced else None,
                        gradient_weight=weight if enhanced else None,
                        selection_vaf=selection_vaf)
        if grads and correction is not None:
            current = corridor_correction(current, grads, correction)
        added.append(pts)
        rounds += 1
        fm = flight(current)
        gap = model_gap(fm, reference, velocity, altitude, gamma, guess=guess,
                        reference_plants=ref_path, **kw)
        history.append(gap.max_nu)
        if gap.max_nu < best[0]:
            best = (gap.max_nu, rounds, gap, current, fm)
        report(first + 1 + rounds, steps)
    # a round may make the fit worse where it matters: the best surrogate is kept
    _, best_round, gap, current, fm = best
    grid_after = (grid_before if best_round == 0 else
                  model_gap(fm, reference, *grid, reference_plants=ref_grid, **kw)
                  ) if grid is not None else None
    report(steps, steps)
    pts = np.vstack(added) if added else np.zeros((0, 5))
    return FidelityRefinement(before, gap, grid_before, grid_after, float(target),
                              bool(gap.max_nu <= target), rounds, int(pts.shape[0]), pts,
                              tuple(history), current, best_round)
