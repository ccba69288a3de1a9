"""Gap-margin maps and boundaries on plant families with known answers."""

import control
import numpy as np
import pytest

from hypergap.analysis.closed_loop import (
    closed_loop_matrices,
    closed_loop_matrix,
    closed_loop_poles,
    is_internally_stable,
    loops_stable,
)
from hypergap.analysis.robustness import Axis, margin_boundary, robustness_map
from hypergap.robust import ncf_margin, nu_gap


def test_closed_loop_poles_static_and_dynamic():
    # P = 1/(s - 1), u = -2 y: closed-loop pole 1 - 2 = -1 (hand calculation).
    poles = closed_loop_poles(control.tf([1], [1, -1]), control.ss([], [], [], [[2.0]]))
    np.testing.assert_allclose(np.sort(poles.real), [-1.0])
    # K = 1/(s + 3): characteristic polynomial (s - 1)(s + 3) + 1 = s^2 + 2 s - 2,
    # roots -1 +- sqrt(3): one unstable.
    poles = closed_loop_poles(control.tf([1], [1, -1]), control.tf([1], [1, 3]))
    np.testing.assert_allclose(np.sort(poles.real), np.sort([-1 - 3**0.5, -1 + 3**0.5]))
    assert not is_internally_stable(control.tf([1], [1, -1]), control.tf([1], [1, 3]))
    # positive feedback of a stable plant with a large gain destabilizes it
    assert not is_internally_stable(control.tf([1], [1, 1]), 2.0 * control.tf([1], [1]), sign=1)


def test_stacked_loops_match_python_control_interconnection():
    # closed_loop_matrices on a stack equals closed_loop_matrix plant by plant, and the
    # stability of each loop agrees with the poles of python-control's own feedback
    # interconnection (control.feedback, independent of hypergap); loops_stable takes a mixed
    # list (state-space plants of two sizes and a static gain) in the input order
    rng = np.random.default_rng(14)
    plants = []
    for k in range(8):
        n = 3 if k < 6 else 2
        a = rng.standard_normal((n, n)) - (0.5 if k % 2 else -0.6) * n * np.eye(n)
        plants.append(control.ss(a, rng.standard_normal((n, 2)), rng.standard_normal((2, n)),
                                 0.3 * rng.standard_normal((2, 2))))
    K = control.ss(-1.0 * np.eye(2), np.eye(2), 0.4 * np.eye(2), 0.2 * np.eye(2))
    stack = [np.array([np.asarray(getattr(P, f)) for P in plants[:6]]) for f in "ABCD"]
    for sign in (-1, 1):
        M = closed_loop_matrices(*stack, K, sign)
        for k in range(6):
            np.testing.assert_allclose(M[k], closed_loop_matrix(plants[k], K, sign),
                                       rtol=1e-13, atol=1e-13)
    mixed = plants + [control.ss([], [], [], [[0.5, 0.0], [0.0, -3.0]])]  # a static gain
    got = loops_stable(mixed, K)
    cl = [control.feedback(control.series(K, control.ss(P)), np.eye(2), sign=-1)
          for P in mixed]
    expected = [bool(np.all(np.linalg.eigvals(c.A).real < -1e-9)) for c in cl]
    assert list(got) == expected == [is_internally_stable(P, K) for P in mixed]
    assert any(expected) and not all(expected)  # both kinds of loop are in the test


def family(v, h):
    """k/(s - a): gain varies with 'velocity', the pole with 'altitude' (toy family)."""
    k = 4.0 * (1.0 + 0.002 * (v - 1000.0))
    a = 0.001 + 0.0005 * (h - 25000.0)
    if k <= 0:
        return None
    return control.ss(control.tf([k], [1.0, -a]))


def test_map_matches_pointwise_values_and_the_theorem():
    # MATLAB ncfmargin documentation: P = 4/(s - 0.001), C = 1 gives b = 0.7069.
    K = control.ss([], [], [], [[1.0]])
    assert ncf_margin(family(1000.0, 25000.0), K).value == pytest.approx(0.7069, abs=2e-4)
    vel = np.linspace(700.0, 1300.0, 5)
    alt = np.linspace(23000.0, 27000.0, 5)
    rmap = robustness_map(family, K, 1000.0, 25000.0, vel, alt, name="toy")
    assert rmap.ncsm_design == pytest.approx(0.7069, abs=2e-4)
    for a, h in enumerate(alt):
        for v, vv in enumerate(vel):
            p = family(vv, h)
            assert rmap.nu_gap[a, v] == pytest.approx(nu_gap(family(1000, 25000), p).value,
                                                      abs=1e-4)
            assert rmap.ncsm[a, v] == pytest.approx(ncf_margin(p, K).value, abs=1e-4)
    np.testing.assert_allclose(rmap.gap_margin, rmap.ncsm - rmap.nu_gap)
    assert rmap.theorem.points == 25
    assert rmap.theorem.unstable_with_positive_margin == 0
    assert rmap.theorem.guaranteed <= rmap.theorem.stable
    assert rmap.nu_gap[2, 2] == pytest.approx(0.0, abs=1e-9)


def test_boundary_matches_a_dense_scan():
    K = control.ss([], [], [], [[1.0]])
    b = margin_boundary(family, K, 1000.0, 25000.0, Axis.ALTITUDE, max_deviation=6000.0,
                        step=500.0, precision=0.5)
    p0 = family(1000.0, 25000.0)

    def gm(d):
        p = family(1000.0, 25000.0 + d)
        return ncf_margin(p, K).value - nu_gap(p0, p).value

    # raising the unstable pole loses margin: mu falls from 0.707 while nu grows
    assert np.isfinite(b.increase)
    assert gm(b.increase - 1.0) > 0 > gm(b.increase + 1.0)
    # lowering it makes the plant stable and b stays 1/sqrt(2): no boundary within 6 km
    assert b.decrease == np.inf and gm(-6000.0) > 0
    assert b.precision == 0.5 and b.nearest == min(b.increase, b.decrease)


def test_boundary_reports_trim_limits():
    K = control.ss([], [], [], [[1.0]])
    # velocity at or below 500 m/s has no plant in the toy family: the downward search stops
    # there without a root; upward the gain rises, the margin stays positive to 600 m/s
    b = margin_boundary(family, K, 1000.0, 25000.0, Axis.VELOCITY, max_deviation=600.0,
                        step=100.0, precision=0.5)
    assert b.limited_by_trim == (False, True)
    assert b.increase == np.inf and b.decrease == np.inf
    # the batched search (analysis._bracket.bracket_roots_batched, every 4th grid step):
    # 400 and 600 m/s up; 400 and 600 down, 600 finds no plant, so the grid point inside
    # that cell, 500 m/s, is checked and finds none either: the edge on the same grid
    assert b.evaluations == 5


def test_points_without_a_plant_carry_the_reason_of_their_trim():
    # issue 14: every dropped map point says why; the trim outcome of each point decides it
    from hypergap.analysis.robustness import PointStatus
    from hypergap.dynamics.trim_types import TrimStatus

    K = control.ss([], [], [], [[1.0]])
    vel = np.array([900.0, 1000.0, 1100.0])
    alt = np.array([24000.0, 25000.0])
    plants = [[family(v, h) for v in vel] for h in alt]
    trims = np.full((2, 3), TrimStatus.OK, dtype=object)
    for (a, v), why in {(0, 0): TrimStatus.OUT_OF_DOMAIN, (0, 2): TrimStatus.NOT_CONVERGED,
                        (1, 0): TrimStatus.BOUND_ACTIVE, (1, 2): TrimStatus.OK}.items():
        trims[a, v] = why
        plants[a][v] = None  # (1, 2): a trim read OK whose plant was refused later
    rmap = robustness_map(family, K, 1000.0, 25000.0, vel, alt, plants=plants,
                          trim_status=trims, name="toy")
    assert [[PointStatus(int(c)) for c in row] for row in rmap.status] == [
        [PointStatus.OUT_OF_DOMAIN, PointStatus.OK, PointStatus.NOT_CONVERGED],
        [PointStatus.BOUND_ACTIVE, PointStatus.OK, PointStatus.NO_TRIM]]
    assert rmap.theorem.points == 2 and np.isnan(rmap.ncsm[0, 0])
    assert all(PointStatus.of_trim(t) is not PointStatus.OK or t is TrimStatus.OK
               for t in TrimStatus)
    assert all(s.reason for s in PointStatus if s is not PointStatus.OK)
    with pytest.raises(Exception, match="trim_status"):
        robustness_map(family, K, 1000.0, 25000.0, vel, alt, plants=plants,
                       trim_status=trims[:1], name="toy")


def test_boundary_searches_must_be_axis_to_triple():
    # bad input to the batched gap-margin boundary search names the field and the value
    from hypergap.analysis import margin_boundaries_along
    from hypergap.validation import InputError

    for bad in ([(1000.0, 50.0, 1.0)], {"velocity": (10.0, 1.0)}, {"altitude": 3.0}):
        with pytest.raises(InputError, match="searches"):
            margin_boundaries_along(None, None, 2000.0, 25e3, bad)
