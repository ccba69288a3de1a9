"""``solve_trim`` and ``trim_sequence`` report the points trimmed so far (for the progress bar
of the full-model trim stage): counts rise to the number trimmed and the solution is the same
with and without the callback."""

import numpy as np

from hypergap.dynamics import TrimBounds
from hypergap.dynamics.envelope import trim_sequence
from hypergap.dynamics.trim import solve_trim
from hypergap.units import DEG

BOUNDS = TrimBounds(alpha=(-2 * DEG, 10 * DEG), delta_e=(-20 * DEG, 20 * DEG), phi=(0.0, 1.0))


def test_progress_counts_points_trimmed_and_changes_nothing(rich_model):
    v = np.array([1900.0, 2100.0, 2300.0, 2500.0])
    h = np.array([24_000.0, 25_000.0, 26_000.0, 27_000.0])
    calls = []
    with_cb = solve_trim(rich_model, v, h, bounds=BOUNDS, progress=lambda i, n: calls.append(
        (i, n)))
    plain = solve_trim(rich_model, v, h, bounds=BOUNDS)
    np.testing.assert_array_equal(with_cb.z, plain.z)
    assert calls[0] == (0, 4) and all(n == 4 for _, n in calls)
    done = [i for i, _ in calls]
    assert done == sorted(done)
    assert done[-1] == int(np.count_nonzero(plain.scaled_residual <= 1e-9)) == 4
    seq = []
    trim_sequence(rich_model, v, h, bounds=BOUNDS, progress=lambda i, n: seq.append((i, n)))
    assert seq[-1] == (4, 4)
