"""Samples of the ascent plan and the robustness map's grid (hypergap.analysis.ascent_path)."""

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hypergap.analysis.ascent_path import map_grid, path_samples


def _plan(n):
    t = np.linspace(0.0, 100.0, n)
    return SimpleNamespace(t=t, velocity=1900.0 + t, altitude=23e3 + 10 * t,
                           flight_path_angle=0.01 + 0 * t, alpha=0.02 + 0 * t,
                           delta_e=0.2 + 0 * t, phi=0.4 + 0 * t)


@given(st.integers(2, 400), st.integers(2, 100))
def test_path_samples_are_spread_and_keep_both_ends(n_plan, n_points):
    # exact limits: the first and last plan samples are always kept, indices strictly rise,
    # and there are min(n_points, n_plan) of them at most
    s = path_samples(_plan(n_plan), n_points)
    assert s.index[0] == 0 and s.index[-1] == n_plan - 1
    assert np.all(np.diff(s.index) > 0) and s.index.size <= min(n_points, n_plan)
    assert s.guess.shape == (s.index.size, 3)
    v, h, g = s.conditions
    assert np.array_equal(v, _plan(n_plan).velocity[s.index]) and g.shape == h.shape


def test_map_grid_covers_the_ascent_widened_by_the_spans():
    plan = _plan(11)
    v, h = map_grid(2000.0, 24e3, plan, velocity_span=300.0, altitude_span=1500.0,
                    grid=(41, 21))
    assert v.size == 41 and h.size == 21
    assert v[0] == pytest.approx(1900.0 - 300.0) and v[-1] == pytest.approx(2000.0 + 300.0)
    assert h[0] == pytest.approx(23e3 - 1500.0) and h[-1] == pytest.approx(24e3 + 1500.0)
    # without a plan the grid is centred on the design point
    v, h = map_grid(2000.0, 24e3, velocity_span=300.0, altitude_span=1500.0, grid=(3, 3))
    assert v == pytest.approx([1700.0, 2000.0, 2300.0]) and h[1] == pytest.approx(24e3)
