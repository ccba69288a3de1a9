"""Trim without a guess on a model whose Cm(delta_e) folds inside the box (regression).

The default vehicle's surrogate has Cm quadratic in delta_e with its maximum inside a wide
elevon box; on the far side of the fold the least-squares cost has a local minimum on a bound
(residual left). The coarse lattice ranked by the residual norm used to start there and report
INFEASIBLE although a trim strictly inside exists. This small polynomial model reproduces that
trap: Cm = 0.002 + 0.05 alpha + c1 delta_e + c2 delta_e^2, CT = 0.05 + 0.6 phi.
"""

import importlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, TrimBounds, TrimStatus, derivatives, trim
from hypergap.dynamics.trim import solve_trim
from hypergap.dynamics.trim_solver import LATTICE_POINTS, TrimProblem, lattice_starts
from hypergap.surrogate.modelfile import ModelFile
from hypergap.surrogate.polynomial import Polynomial
from hypergap.validation import InputError
from hypergap.vocabulary import VehicleConstants

CM0, CM_ALPHA = 0.002, 0.05
CT0, CT_PHI = 0.05, 0.6
VEH = VehicleConstants(mass=60000.0, pitch_inertia=8.0e6, reference_area=300.0,
                       reference_length=25.0, capture_area=15.0, thrust_offset=0.8)


def fold_model(cm_de, cm_de2) -> FlightModel:
    P = Polynomial.from_terms
    coefs = {
        "CL": P([(0.01, {}), (1.8, {"alpha": 1}), (0.4, {"delta_e": 1}),
                 (6.0, {"alpha": 1, "mach": -1})]),
        "CD": P([(0.008, {}), (3.0, {"alpha": 2}), (0.5, {"delta_e": 2}), (0.2, {"mach": -2})]),
        "Cm": P([(CM0, {}), (CM_ALPHA, {"alpha": 1}), (cm_de, {"delta_e": 1}),
                 (cm_de2, {"delta_e": 2})]),
        "CT": P([(CT0, {}), (CT_PHI, {"phi": 1})]),
    }
    dom = {"alpha": (-0.1, 0.2), "delta_e": (-0.4, 0.4), "mach": (5.0, 11.0),
           "phi": (0.0, 1.0), "altitude": (20000.0, 35000.0)}
    return FlightModel.from_model_file(ModelFile(name="Cm fold", vehicle=VEH,
                                                 coefficients=coefs, domain=dom))


def elevon_roots(cm_de, cm_de2, tp):
    """Both roots in delta_e of the pitch balance q' = 0 at the trim's alpha and phi.

    q' = 0 <=> q S c Cm + z_T q S_cap CT = 0 <=> Cm + z_T S_cap CT / (S c) = 0: a quadratic in
    delta_e, solved by the quadratic formula (exact, independent of the trim solver).
    """
    c0 = (CM0 + CM_ALPHA * tp.alpha + VEH.thrust_offset * VEH.capture_area
          * (CT0 + CT_PHI * tp.phi) / (VEH.reference_area * VEH.reference_length))
    disc = np.sqrt(cm_de * cm_de - 4.0 * cm_de2 * c0)
    return sorted(((-cm_de + disc) / (2 * cm_de2), (-cm_de - disc) / (2 * cm_de2)))


def _speed(mach, h):
    return mach * standard_atmosphere(h).speed_of_sound


# (c1, c2, delta_e box, Mach, h [m], what the old residual-ranked lattice start reported)
TRAPS = [
    (-0.03, -0.3, (-0.15, 0.4), 6.0, 30000.0, "delta_e at its lower bound -0.15"),
    (-0.03, -0.3, (-0.15, 0.4), 6.5, 30000.0, "delta_e at its lower bound -0.15"),
    (-0.08, -0.3, (-0.25, 0.4), 7.0, 26000.0, "phi at its upper bound 1"),
]


@pytest.mark.parametrize("c1, c2, de_box, mach, h, trap", TRAPS)
def test_no_guess_finds_the_interior_trim_beyond_the_fold(c1, c2, de_box, mach, h, trap):
    model = fold_model(c1, c2)
    bounds = TrimBounds(delta_e=de_box)
    v = _speed(mach, h)
    # the trap is real: started on the far side of the fold, the projected iteration stops on
    # a bound with a residual left (a constrained local minimum of the cost)
    far = trim(model, v, h, bounds=bounds, guess=(0.03, de_box[0], 1.0))
    assert far.status is TrimStatus.INFEASIBLE and trap in far.message
    tp = trim(model, v, h, bounds=bounds)
    assert tp.status is TrimStatus.OK, tp.message
    np.testing.assert_allclose(derivatives(model, tp.state, tp.input), 0.0, atol=1e-8)
    # exact check (quadratic formula): delta_e is the upper root of the pitch balance; the
    # lower root lies outside the box, so this is the only trim inside it
    low, high = elevon_roots(c1, c2, tp)
    assert tp.delta_e == pytest.approx(high, abs=1e-9)
    assert low < de_box[0]
    # and the one a warm start near it converges to
    warm = trim(model, v, h, bounds=bounds, guess=(0.0, 0.05, 0.4))
    assert warm.ok
    np.testing.assert_allclose([tp.alpha, tp.delta_e, tp.phi],
                               [warm.alpha, warm.delta_e, warm.phi], atol=1e-9)


def test_whole_grid_trims_without_a_guess():
    # with the residual-ranked lattice start none of these 63 points trimmed (all INFEASIBLE,
    # phi at its upper bound near the fold)
    model = fold_model(-0.08, -0.3)
    bounds = TrimBounds(delta_e=(-0.25, 0.4))
    mm, hh = np.meshgrid(np.linspace(6.0, 10.0, 9), np.linspace(24000.0, 30000.0, 7),
                         indexing="ij")
    sol = solve_trim(model, _speed(mm, hh).ravel(), hh.ravel(), bounds=bounds)
    assert all(s is TrimStatus.OK for s in sol.status), set(sol.message)
    assert np.max(sol.scaled_residual) <= 1e-9


def test_restart_from_the_next_lattice_start():
    # here the first-ranked lattice start lies in the basin of the lower elevon root, which
    # needs more thrust than phi = 1 gives: the solve ends INFEASIBLE on the phi bound, and the
    # restart from the next (non-neighbouring) lattice start reaches the trim inside
    model = fold_model(-0.03, -0.3)
    v, h = _speed(7.0, 26000.0), 26000.0
    first = solve_trim(model, v, h, starts=1)
    assert first.status[0] is TrimStatus.INFEASIBLE
    assert "phi at its upper bound 1" in first.message[0]
    sol = solve_trim(model, v, h)
    assert sol.status[0] is TrimStatus.OK, sol.message[0]
    assert sol.iterations[0] > first.iterations[0]   # the restart's iterations are counted
    tp = sol.point(0)
    np.testing.assert_allclose(derivatives(model, tp.state, tp.input), 0.0, atol=1e-8)
    assert tp.delta_e == pytest.approx(elevon_roots(-0.03, -0.3, tp)[1], abs=1e-9)


def test_restarts_keep_the_least_residual_when_infeasible():
    # phi <= 0.1 cannot balance the drag anywhere: every start ends INFEASIBLE; the reported
    # point is the one with the least residual over the starts
    model = fold_model(-0.08, -0.3)
    v, h = _speed(7.0, 26000.0), 26000.0
    b = TrimBounds(delta_e=(-0.25, 0.4), phi=(0.0, 0.1))
    one = solve_trim(model, v, h, bounds=b, starts=1)
    many = solve_trim(model, v, h, bounds=b, starts=6)
    assert many.status[0] is TrimStatus.INFEASIBLE
    assert "phi at its upper bound 0.1" in many.message[0]
    assert many.scaled_residual[0] <= one.scaled_residual[0]
    assert many.iterations[0] > one.iterations[0]


@settings(max_examples=15, deadline=None)
@given(mach=st.floats(6.0, 10.0), h=st.floats(24000.0, 30000.0))
def test_fold_model_trims_over_the_envelope(mach, h):
    c1, c2 = -0.08, -0.3
    model = fold_model(c1, c2)
    bounds = TrimBounds(delta_e=(-0.25, 0.4))
    tp = trim(model, _speed(mach, h), h, bounds=bounds)
    assert tp.status is TrimStatus.OK, tp.message
    assert np.all(np.abs(tp.residuals) < 1e-7)
    assert tp.delta_e == pytest.approx(elevon_roots(c1, c2, tp)[1], abs=1e-9)


@settings(max_examples=20, deadline=None)
@given(k=st.integers(1, 4), mach=st.floats(6.0, 10.0), h=st.floats(24000.0, 30000.0),
       c1=st.sampled_from([-0.08, -0.03]))
def test_lattice_starts_are_distinct_spread_lattice_points(k, mach, h, c1):
    model = fold_model(c1, -0.3)
    lo, hi = TrimBounds().resolve(model).as_arrays()
    v = np.array([_speed(mach, h)])
    scale = np.array([[1 / model.g, v[0] / model.g,
                       VEH.pitch_inertia / (VEH.mass * model.g * VEH.reference_length)]])
    zero = np.zeros(1)
    prob = TrimProblem(velocity=v, altitude=np.array([h]), gamma=zero, acceleration=zero,
                       gamma_rate=zero, scale=scale, lo=lo[None], hi=hi[None], phi_fixed=False)
    z = lattice_starts(model, prob, k=k)
    assert z.shape == (1, k, 3)
    cell = (z[0] - lo) / (hi - lo) * (LATTICE_POINTS - 1)
    np.testing.assert_allclose(cell, np.round(cell), atol=1e-9)   # on the lattice
    idx = np.round(cell).astype(int)
    assert len({tuple(i) for i in idx}) == k                      # distinct
    # the least-residual node (the former single start) is among the first two
    grids = [np.linspace(lo[i], hi[i], LATTICE_POINTS) for i in range(3)]
    lat = np.stack(np.meshgrid(*grids, indexing="ij"), -1).reshape(-1, 3)
    x = np.column_stack([np.full(len(lat), h), np.full(len(lat), v[0]), lat[:, 0], lat[:, 0],
                         np.zeros(len(lat))])
    res = derivatives(model, x, lat[:, 1:])[:, (1, 2, 4)] * scale
    least = lat[np.argmin(np.sum(res * res, axis=1))]
    if k >= 2:
        assert any(np.allclose(least, zz, atol=1e-12) for zz in z[0, :2])
    # every pick after the second lies at least two cells from all earlier picks (four picks
    # exclude at most 4 x 27 < 125 nodes, so such nodes always exist)
    for a in range(2, k):
        for b in range(a):
            assert np.max(np.abs(idx[a] - idx[b])) >= 2


def test_bad_starts_argument():
    model = fold_model(-0.03, -0.3)
    with pytest.raises(InputError, match="starts"):
        solve_trim(model, 2000.0, 26000.0, starts=0)
    with pytest.raises(InputError, match="starts"):
        solve_trim(model, 2000.0, 26000.0, starts=LATTICE_POINTS ** 3 + 1)
    with pytest.raises(InputError, match="starts"):
        solve_trim(model, 2000.0, 26000.0, starts=2.5)


def test_stagnation_stop_at_an_infeasible_minimum(monkeypatch):
    # on a bound with a residual left the iteration stops once an accepted step lowers the
    # cost by less than FTOL of itself; the point it reports matches the fully iterated
    # constrained minimum (FTOL = 0, run until the damping saturates) to the 3 digits printed
    mod = importlib.import_module("hypergap.dynamics.trim_solver")
    model = fold_model(-0.08, -0.3)
    v, h = _speed(7.0, 26000.0), 26000.0
    b = TrimBounds(delta_e=(-0.25, 0.4), phi=(0.0, 0.1))
    early = solve_trim(model, v, h, bounds=b, starts=1)
    monkeypatch.setattr(mod, "FTOL", 0.0)
    full = solve_trim(model, v, h, bounds=b, starts=1, max_iter=500)
    assert early.status[0] is full.status[0] is TrimStatus.INFEASIBLE
    assert early.iterations[0] < full.iterations[0] < 500
    np.testing.assert_allclose(early.residuals, full.residuals, rtol=1e-3)
    np.testing.assert_allclose(early.z, full.z, atol=1e-5)


def test_sequence_restarts_from_the_lattice_when_the_guess_fails():
    # a guess at the infeasible minimum on the phi bound (where a single lattice start ends)
    # cannot trim by itself; trim_sequence then re-solves from the ranked lattice starts
    from hypergap.dynamics import trim_sequence

    model = fold_model(-0.03, -0.3)
    v, h = _speed(7.0, 26000.0), 26000.0
    trap = solve_trim(model, v, h, starts=1)
    assert trap.status[0] is TrimStatus.INFEASIBLE
    stuck = solve_trim(model, v, h, guess=trap.z[0])
    assert stuck.status[0] is TrimStatus.INFEASIBLE
    sol = trim_sequence(model, v, h, guess=trap.z[0])
    assert sol.status[0] is TrimStatus.OK, sol.message[0]
    tp = sol.point(0)
    assert tp.delta_e == pytest.approx(elevon_roots(-0.03, -0.3, tp)[1], abs=1e-9)
    assert trim_sequence(model, v, h, guess=trap.z[0], restart=False).status[0] \
        is TrimStatus.INFEASIBLE
