"""Finite-difference partials from one stacked evaluation, and the quasi-Newton trim of a
model without a gradient (issue #17: a full-model sample within 10 s).

References: the exact polynomial gradient of the rich model (its own analytic partials) for
the partials; Broyden's secant condition J+ dz = dr (Broyden, Math. Comp. 19, 1965, eq. 2.4;
Nocedal & Wright, *Numerical Optimization*, 2nd ed., eq. 11.27) for the update; and the trim
of the same model with its exact gradient (a Levenberg-Marquardt with exact Jacobians) for the
roots.
"""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import FlightModel, TrimStatus, solve_trim
from hypergap.dynamics.eom import eom_jacobian
from hypergap.dynamics.trim_solver import _broyden_update

X = [26000.0, 2200.0, 0.03, 0.03, 0.0]
U = [0.05, 0.5]


class Counting:
    """A coefficient object (no gradient) that counts its evaluate calls and conditions."""

    def __init__(self, mf):
        self.mf, self.domain = mf, mf.domain
        self.calls, self.points = 0, 0

    def evaluate(self, *args):
        self.calls += 1
        self.points += np.broadcast(*args).size
        return self.mf.evaluate(*args)


@pytest.fixture()
def counted(rich_model_fd):
    c = Counting(rich_model_fd.coefficients.mf)
    return c, FlightModel(c, rich_model_fd.vehicle)


def test_one_stacked_evaluation_per_jacobian(rich_model, counted):
    """The 10 central-difference points and the centre go through ONE evaluate call (the
    full model is vectorized over conditions); the partials agree with the exact gradient to
    the truncation of the 6e-6 relative step (scaled by each row's largest entry)."""
    c, fd = counted
    ja = eom_jacobian(rich_model, X, U)[1]
    jf = eom_jacobian(fd, X, U)[1]
    assert (c.calls, c.points) == (1, 11)
    scale = np.max(np.abs(ja), axis=1, keepdims=True)
    np.testing.assert_allclose(jf / scale, ja / scale, atol=1e-7)
    xs = np.tile(X, (7, 1))
    xs[:, 1] = np.linspace(1800.0, 2600.0, 7)
    c.calls = c.points = 0
    jv = eom_jacobian(fd, xs, U)[1]
    assert (c.calls, c.points) == (1, 77)
    for i in range(7):   # vectorized over conditions = one condition at a time
        np.testing.assert_allclose(jv[i], eom_jacobian(fd, xs[i], U)[1], rtol=1e-12,
                                   atol=1e-14)


def test_trim_iteration_matrix_is_one_sided_and_partial(rich_model, counted):
    """trim_columns: the centre and 3 one-sided points in one call; the alpha, theta, q,
    delta_e and phi columns within the one-sided truncation h |C''| / 2 of the exact ones
    (h = 6e-6 rad; the rich model's CD = 3 alpha^2 gives 1.8e-5 against dCD/dalpha ~ 0.2:
    ~1e-4 of the row scale, bound 3e-4); the h and V columns are not computed (NaN)."""
    c, fd = counted
    ja = eom_jacobian(rich_model, X, U)[1]
    f, jt = eom_jacobian(fd, X, U, trim_columns=True)
    assert (c.calls, c.points) == (1, 4)
    assert np.all(np.isnan(jt[[1, 2, 4]][:, :2]))
    cols = [2, 3, 4, 5, 6]
    scale = np.max(np.abs(ja[:, cols]), axis=1, keepdims=True)
    np.testing.assert_allclose(jt[:, cols] / scale, ja[:, cols] / scale, atol=3e-4)
    np.testing.assert_allclose(f, eom_jacobian(rich_model, X, U)[0], rtol=1e-12, atol=1e-14)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=21, max_size=21))
def test_broyden_update_satisfies_the_secant_condition(v):
    """J+ dz = dr exactly, and J+ w = J w for every w orthogonal to dz (the least change)."""
    a = np.array(v)
    j = a[:9].reshape(1, 3, 3)
    dz = a[9:12].reshape(1, 3) + np.array([[1.5, 0.0, 0.0]])   # |dz| > 0
    dr = a[12:15].reshape(1, 3)
    jn = _broyden_update(j, dz, dr)
    np.testing.assert_allclose(jn[0] @ dz[0], dr[0], atol=1e-12)
    w = np.cross(dz[0], a[15:18] + np.array([0.0, 1.0, 0.0]))
    np.testing.assert_allclose(jn[0] @ w, j[0] @ w, atol=1e-12)
    # a zero step keeps the matrix
    np.testing.assert_array_equal(_broyden_update(j, np.zeros((1, 3)), dr), j)


@settings(max_examples=15, deadline=None)
@given(st.floats(5.5, 9.0), st.floats(22000.0, 32000.0), st.floats(-0.03, 0.03))
@example(7.0, 26000.0, 0.0)  # a condition that trims: the roots are compared at least here
def test_quasi_newton_trim_finds_the_exact_newton_trim(rich_model, rich_model_fd, mach, h,
                                                       gamma):
    """The same model trimmed with its exact gradient and with finite differences (Broyden
    updates after a one-sided start): the same statuses and the same roots to the trim's
    scaled tolerance (1e-9 force / weight; the roots then agree to ~1e-8 rad and phi)."""
    v = mach * standard_atmosphere(h).speed_of_sound
    exact = solve_trim(rich_model, v, h, gamma)
    quasi = solve_trim(rich_model_fd, v, h, gamma)
    assert quasi.status[0] is exact.status[0]
    if (mach, h, gamma) == (7.0, 26000.0, 0.0):
        assert exact.status[0] is TrimStatus.OK
    if exact.status[0] is TrimStatus.OK:
        assert quasi.scaled_residual[0] <= 1e-9
        np.testing.assert_allclose(quasi.z, exact.z, atol=1e-7)


def test_tangent_starts_are_first_order_accurate(rich_model):
    """tangent_starts is the implicit-function-theorem tangent of the trim curve: its error
    against the exact trims falls as the square of the offset (halving the offset divides it
    by about 4, here within [3, 5]), and it is exact at the point itself."""
    from hypergap.dynamics import StateSet, linearize, trim
    from hypergap.dynamics.trim import tangent_starts

    h0 = 26000.0
    v0 = 7.0 * standard_atmosphere(h0).speed_of_sound
    tp = trim(rich_model, v0, h0)
    lin = linearize(rich_model, tp, states=StateSet.FLIGHT)
    errors = []
    for scale in (1.0, 0.5, 0.25):
        dv, dh = 80.0 * scale, 800.0 * scale
        pred = tangent_starts(tp, lin.A, lin.B, [v0 + dv, v0], [h0, h0 + dh])
        exact = solve_trim(rich_model, [v0 + dv, v0], [h0, h0 + dh])
        errors.append(np.max(np.abs(pred - exact.z)))
    np.testing.assert_allclose(tangent_starts(tp, lin.A, lin.B, [v0], [h0])[0],
                               [tp.alpha, tp.delta_e, tp.phi], atol=1e-15)
    for big, small in zip(errors, errors[1:]):
        assert 3.0 <= big / small <= 5.0
