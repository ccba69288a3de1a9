"""The gap-metric LPV grid: neighbour gaps, interpolation, off-grid validation."""

import numpy as np
import pytest

from hypergap.dynamics import StateSet, TrimStatus, linearize, trim
from hypergap.lpv import Envelope, GapKind, build_lpv_grid, physical_variables, plant_distance
from hypergap.validation import InputError


def test_every_neighbour_gap_within_eps(grid, eps):
    assert grid.converged and grid.message == ""
    assert np.all(np.isfinite(grid.gaps_v)) and np.all(np.isfinite(grid.gaps_h))
    assert grid.max_neighbour_gap <= eps
    assert grid.gaps_v.shape == (grid.shape[0] - 1, grid.shape[1])
    assert grid.gaps_h.shape == (grid.shape[0], grid.shape[1] - 1)
    # refinement happened (the corners alone are too far apart) and nodes are the square's
    assert grid.shape[0] * grid.shape[1] > 9
    assert grid.nodes_v[0] == -1.0 and grid.nodes_v[-1] == 1.0
    # a stored gap is the metric between the stored (scaled) plants
    d = plant_distance(grid.scaled(grid.plant(0, 0)), grid.scaled(grid.plant(1, 0)))
    assert d == pytest.approx(grid.gaps_v[0, 0], abs=1e-9)
    assert all(s is TrimStatus.OK for s in grid.trim_status.ravel())


def test_coarser_threshold_needs_fewer_nodes(winged_cone, envelope, grid):
    coarse = build_lpv_grid(winged_cone, envelope, 0.3)
    assert coarse.converged and coarse.max_neighbour_gap <= 0.3
    assert coarse.shape[0] * coarse.shape[1] < grid.shape[0] * grid.shape[1]


def test_interpolation_reproduces_nodes(grid):
    lpv = grid.lpv_model
    for i, j in ((0, 0), (1, 2), (grid.shape[0] - 1, grid.shape[1] - 1)):
        a, b, c, d = lpv.matrices(grid.nodes_v[i], grid.nodes_h[j])
        np.testing.assert_array_equal(a, grid.A[i, j])
        np.testing.assert_array_equal(b, grid.B[i, j])
    # linear along a cell edge: the midpoint is the mean of the two nodes
    mid = 0.5 * (grid.nodes_v[0] + grid.nodes_v[1])
    a, *_ = lpv.matrices(mid, grid.nodes_h[0])
    np.testing.assert_allclose(a, 0.5 * (grid.A[0, 0] + grid.A[1, 0]), rtol=1e-14, atol=1e-300)
    # vectorized over points
    a, b, c, d = lpv.matrices(np.array([-0.3, 0.2]), np.array([0.1, 0.9]))
    assert a.shape == (2, 5, 5) and b.shape == (2, 5, 2)
    with pytest.raises(InputError):
        lpv.matrices(1.5, 0.0)


def test_off_grid_interpolated_model_within_eps(winged_cone, envelope, grid, eps):
    # validation of the LPV model: at points between the nodes, the gap between the
    # interpolated model and the true linearization there stays below eps_max
    lpv = grid.lpv_model
    rng = np.random.default_rng(7)
    cells_v = 0.5 * (grid.nodes_v[:-1] + grid.nodes_v[1:])
    cells_h = 0.5 * (grid.nodes_h[:-1] + grid.nodes_h[1:])
    pts = [(cells_v[0], cells_h[0]), (cells_v[-1], cells_h[-1])]
    pts += [tuple(p) for p in rng.uniform(-1.0, 1.0, (6, 2))]
    worst = 0.0
    for dv, dh in pts:
        v, h = physical_variables(dv, dh, envelope)
        true = linearize(winged_cone, trim(winged_cone, v, h), states=StateSet.CONTROL)
        d = plant_distance(grid.scaled(true), grid.scaled(lpv.plant(dv, dh)))
        worst = max(worst, d)
    assert worst <= eps
    xs, us = lpv.trim(0.0, 0.0)
    assert xs.shape == (5,) and us.shape == (2,)


def test_gap_metric_variant_and_uniform(winged_cone):
    # corners differ by ~0.3 in dh and ~0.04 in dV: refinement is needed in dh only
    env = Envelope(velocity=(4550.0, 4650.0), altitude=(32000.0, 34000.0))
    g = build_lpv_grid(winged_cone, env, 0.2, metric="gap", uniform=True, initial_nodes=2)
    assert g.metric is GapKind.GAP and g.converged
    assert g.max_neighbour_gap <= 0.2
    assert g.shape[1] >= 3
    for nodes in (g.nodes_v, g.nodes_h):                     # uniform spacing
        np.testing.assert_allclose(np.diff(nodes), np.diff(nodes)[0])
    # the nu-gap never exceeds the gap metric (Vinnicombe, Uncertainty and Feedback, 2001,
    # ch. 3: 0 <= nu <= delta_g <= 1)
    nu = plant_distance(g.scaled(g.plant(0, 0)), g.scaled(g.plant(0, 1)), GapKind.NU)
    assert nu <= g.gaps_h[0, 0] + 1e-6


def test_refinement_limit_reported(winged_cone, envelope):
    g = build_lpv_grid(winged_cone, envelope, 0.01, min_spacing=1.0, initial_nodes=2)
    assert not g.converged and "min_spacing" in g.message
    assert g.max_neighbour_gap > 0.01


def test_untrimmable_nodes_reported(winged_cone):
    # the top of this envelope cannot be trimmed with phi <= 1 at the low speed end
    env = Envelope(velocity=(4300.0, 4900.0), altitude=(33000.0, 39500.0))
    from hypergap.dynamics import TrimBounds

    g = build_lpv_grid(winged_cone, env, 0.5, bounds=TrimBounds(alpha=(-0.0873, 0.09)),
                       initial_nodes=2)
    bad = [s for s in g.trim_status.ravel() if s is not TrimStatus.OK]
    assert bad and not g.converged and "could not be trimmed" in g.message
    assert np.isnan(g.gaps_h).any()


def test_bad_arguments(winged_cone, envelope):
    with pytest.raises(InputError):
        build_lpv_grid(winged_cone, envelope, 0.0)
    with pytest.raises(InputError):
        build_lpv_grid(winged_cone, envelope, 0.1, input_scale=(1.0,))
    with pytest.raises(ValueError):
        build_lpv_grid(winged_cone, envelope, 0.1, metric="euclid")
    with pytest.raises(InputError):
        build_lpv_grid(winged_cone, (1, 2), 0.1)


def test_bad_metric_and_state_set_are_named():
    # an unknown metric or state set is refused with its field and the allowed values
    from hypergap.lpv import Envelope, build_lpv_grid
    from hypergap.validation import InputError

    env = Envelope(velocity=(2000.0, 2400.0), altitude=(25e3, 27e3))
    with pytest.raises(InputError, match=r"metric = 'euclid' is not one of \['nu', 'gap'\]"):
        build_lpv_grid(None, env, 0.1, metric="euclid")
