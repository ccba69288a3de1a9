"""Optimized Latin hypercube: stratification, reproducibility, the Audze-Eglajs criterion.

References: Audze & Eglajs (1977) potential energy E = sum_{i<j} 1/d_ij^2 (Liu et al. 2023,
Eq. 14), checked against a brute-force double loop; scipy.stats.qmc.LatinHypercube (plain and
optimization="random-cd") as the independent baseline the issue asks us to beat.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import qmc

from hypergap.surrogate.sampling import audze_eglais, latin_hypercube
from hypergap.validation import InputError

BOUNDS = np.array([[-0.05, 0.15], [-0.3, 0.3], [4.0, 10.0], [0.1, 1.0], [2.0e4, 3.5e4]])


def _brute_force_e(x):
    return sum(1.0 / float(np.sum((x[i] - x[j]) ** 2))
               for i, j in itertools.combinations(range(len(x)), 2))


def test_criterion_matches_brute_force():
    x = np.random.default_rng(3).uniform(size=(37, 4))
    assert audze_eglais(x) == pytest.approx(_brute_force_e(x), rel=1e-13)
    # two points at distance 0.5 on a line: E = 1/0.25 = 4
    assert audze_eglais([[0.0, 0.0], [0.5, 0.0]]) == 4.0


@settings(max_examples=12, deadline=None)
@given(st.integers(2, 40), st.integers(1, 6), st.integers(0, 2**31 - 1))
def test_stratified_in_bounds_and_criterion_consistent(n, d, seed):
    b = np.column_stack([np.arange(d) - 1.0, np.arange(d) + 2.0 ** np.arange(d)])
    r = latin_hypercube(n, b, seed=seed, n_outer=3)
    assert r.points.shape == (n, d)
    for k in range(d):
        strata = np.floor(r.unit_points[:, k] * n).astype(int)
        assert sorted(strata) == list(range(n))  # one point per stratum, every column
        assert np.all((r.points[:, k] >= b[k, 0]) & (r.points[:, k] <= b[k, 1]))
    np.testing.assert_allclose((r.points - b[:, 0]) / (b[:, 1] - b[:, 0]), r.unit_points,
                               atol=1e-12)
    assert r.criterion == pytest.approx(_brute_force_e(r.unit_points), rel=1e-10)
    assert r.criterion <= r.initial_criterion * (1 + 1e-12)


def test_reproducible_with_seed():
    a = latin_hypercube(60, BOUNDS, seed=7, n_outer=5)
    b = latin_hypercube(60, BOUNDS, seed=7, n_outer=5)
    c = latin_hypercube(60, BOUNDS, seed=8, n_outer=5)
    np.testing.assert_array_equal(a.points, b.points)
    assert a.criterion == b.criterion
    assert not np.array_equal(a.points, c.points)


def test_beats_scipy_plain_and_random_cd_on_the_same_criterion():
    n, d = 80, 5
    ours = latin_hypercube(n, np.tile([0.0, 1.0], (d, 1)), seed=11)
    plain = audze_eglais(qmc.LatinHypercube(d, seed=11).random(n))
    cd = audze_eglais(qmc.LatinHypercube(d, seed=11, optimization="random-cd").random(n))
    assert ours.criterion < plain
    assert ours.criterion < cd
    assert ours.criterion < 0.97 * ours.initial_criterion


def test_bad_input_refused():
    with pytest.raises(InputError, match="n = 1"):
        latin_hypercube(1, BOUNDS, seed=0)
    with pytest.raises(InputError, match="bounds"):
        latin_hypercube(10, [[1.0, 0.0]], seed=0)
    with pytest.raises(InputError, match="bounds"):
        latin_hypercube(10, [1.0, 0.0], seed=0)


@pytest.mark.parametrize("kwargs,field", [({"n_candidates": 0}, "n_candidates = 0"),
                                          ({"n_candidates": -2}, "n_candidates = -2"),
                                          ({"n_inner": 0}, "n_inner = 0")])
def test_bad_search_sizes_refused_naming_the_field(kwargs, field):
    # J = 0 candidate exchanges once divided by zero in the default n_inner; each size is
    # refused by name with its value
    with pytest.raises(InputError, match=field):
        latin_hypercube(10, BOUNDS, seed=0, **kwargs)
