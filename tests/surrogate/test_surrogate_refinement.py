"""Sub-box sampling and refits of the surrogate (issue #16 refinement steps)."""

import numpy as np
import pytest

from hypergap.surrogate.build import SurrogateSettings, build_surrogate
from hypergap.surrogate.refinement import refit, sub_box, subbox_samples
from hypergap.validation import InputError

BOUNDS = {"alpha": (-0.05, 0.1), "delta_e": (-0.3, 0.3), "mach": (5.0, 10.0),
          "phi": (0.0, 1.0), "altitude": (20e3, 30e3)}


def test_sub_box_inside_and_shifted_at_the_edge():
    box = sub_box(BOUNDS, [0.1, 0.0, 7.5, 0.5, 25e3], 0.2)
    widths = box[:, 1] - box[:, 0]
    full = np.array([v[1] - v[0] for v in BOUNDS.values()])
    np.testing.assert_allclose(widths, 0.2 * full, rtol=1e-12)
    assert box[0, 1] == pytest.approx(0.1)  # alpha at the upper edge: shifted inside
    np.testing.assert_allclose(box[2], [7.0, 8.0])  # centred where room allows
    pts = subbox_samples(box, 16, seed=1)
    assert pts.shape == (16, 5)
    assert np.all(pts >= box[:, 0]) and np.all(pts <= box[:, 1])
    with pytest.raises(InputError, match="fraction"):
        sub_box(BOUNDS, [0, 0, 7, 0.5, 25e3], 0.0)
    with pytest.raises(InputError, match="center"):
        sub_box(BOUNDS, [np.nan, 0, 7, 0.5, 25e3], 0.5)


def kinked(x):
    """A function the default candidates cannot represent exactly: a local bump in Mach."""
    a, d, m, p, h = x.T
    bump = 0.02 * np.exp(-((m - 9.0) / 0.3) ** 2)
    cl = 0.5 * a + 0.1 * d + bump
    return np.stack([cl, 0.01 + 0.3 * cl**2, 0.01 * a - 0.02 * d, 0.03 + 0.2 * p], axis=1)


def test_refit_in_the_worst_box_reduces_the_local_error():
    s = SurrogateSettings(n_samples=60, n_validation=40, screening_iterations=16,
                          n_bootstrap=20, lhs_outer=2, max_terms=12, compare_paper=False)
    res = build_surrogate(kinked, BOUNDS, s)
    box = sub_box(BOUNDS, [0.02, 0.0, 9.0, 0.5, 25e3], 0.25)
    new = subbox_samples(box, 40, seed=3)
    ref = refit(res, kinked, new)
    assert ref.training.n_points == res.training.n_points + 40
    assert ref.screening is res.screening and ref.validation is res.validation
    probe = subbox_samples(box, 50, seed=9)

    def err(r):
        cl = r.fits["CL"].polynomial.evaluate(*probe.T)
        return float(np.sqrt(np.mean((cl - kinked(probe)[:, 0]) ** 2)))
    assert err(ref) < err(res)  # the data near the bump pull the fit towards it
    with pytest.raises(InputError, match="outside"):
        refit(res, kinked, [[0.0, 0.0, 12.0, 0.5, 25e3]])
