"""Invariants of hypergap.robust on random stable and unstable MIMO systems (hypothesis)."""

import control
import numpy as np
import pytest
from _robust_helpers import (
    chordal_direct,
    closed_loop_poles,
    lqg_controller,
    perturb,
    random_plant,
)
from hypothesis import given, settings
from hypothesis import strategies as st

import hypergap.robust as R

seeds = st.integers(0, 2**31 - 1)
dims = st.sampled_from([(1, 1, 1), (2, 1, 2), (3, 2, 2), (4, 2, 1), (2, 2, 3)])
flags = st.booleans()


@settings(max_examples=25, deadline=None)
@given(seeds, seeds, dims, flags, flags, flags)
def test_nu_gap_symmetric_zero_on_diagonal_bounded(s1, s2, d, un1, un2, ft):
    # Vinnicombe (2001), ch. 3 (delta_nu is a metric on plants): symmetric, zero for equal
    # plants, values in [0, 1].
    n, p, m = d
    P1 = random_plant(s1, n, p, m, unstable=un1, feedthrough=ft)
    P2 = random_plant(s2, max(1, n - 1), p, m, unstable=un2, feedthrough=ft)
    a, b = R.nu_gap(P1, P2), R.nu_gap(P2, P1)
    assert 0.0 <= a.value <= a.upper <= 1.0
    assert a.winding_ok == b.winding_ok
    if a.winding_ok:
        assert abs(a.value - b.value) <= 4 * a.tol * max(a.value, b.value) + 1e-12
    else:
        assert a.value == b.value == 1.0
    assert R.nu_gap(P1, P1).value < 1e-8


@settings(max_examples=10, deadline=None)
@given(seeds, seeds, dims, flags, flags)
def test_nu_gap_below_gap_metric(s1, s2, d, un1, un2):
    # Vinnicombe (2001), sec. 3.2: 0 <= delta_nu <= delta_g <= 1; Georgiou & Smith (1990):
    # if delta_g < 1 the two directed gaps are equal.
    n, p, m = d
    P1 = random_plant(s1, n, p, m, unstable=un1)
    P2 = perturb(P1, s2, 0.3) if s2 % 2 else random_plant(s2, n, p, m, unstable=un2)
    g = R.gap_metric(P1, P2, tol=1e-4)
    nu = R.nu_gap(P1, P2)
    # brackets: nu.value <= nu <= delta_g <= g.upper (tolerances differ between the calls)
    assert 0.0 <= nu.value <= g.upper + 1e-12 <= 1.0 + 1e-12
    assert g.nu_gap <= g.lower + 1e-12 <= g.upper + 1e-12
    if g.upper < 0.99:
        assert abs(g.directed[0] - g.directed[1]) <= 2e-4 * g.upper + 1e-10


@settings(max_examples=25, deadline=None)
@given(seeds, seeds, dims, flags, flags, flags)
def test_chordal_distance_matches_definition_and_bounds_grid(s1, s2, d, un1, un2, ft):
    # The chordal distance by its definition (Vinnicombe 2001, Def. 3.1, computed here with
    # matrix square roots) equals the graph-symbol evaluation; its maximum over any grid lies
    # below the certified upper bound and the reported peak attains the reported value.
    n, p, m = d
    P1 = random_plant(s1, n, p, m, unstable=un1, feedthrough=ft)
    P2 = random_plant(s2, n, p, m, unstable=un2, feedthrough=ft)
    w = np.concatenate([np.logspace(-2, 2, 61)])
    direct = chordal_direct(P1, P2, w)
    ours = R.chordal_distance(P1, P2, w)
    assert np.abs(direct - ours).max() < 1e-9
    r = R.nu_gap(P1, P2)
    wd = np.logspace(-3, 3, 3001)
    grid = R.chordal_distance(P1, P2, wd).max()
    assert grid <= min(1.0, r.upper if r.winding_ok else 1.0) + 1e-12
    assert grid <= r.chordal_max * (1 + 2 * r.tol) + 1e-12
    wp = np.array([r.peak_frequency])
    at_peak = R.chordal_distance(P1, P2, wp)[0]
    assert at_peak >= r.chordal_max * (1 - 1e-9) - 1e-12


@settings(max_examples=25, deadline=None)
@given(seeds, seeds, dims, flags, st.floats(0.01, 0.5))
def test_robust_stability_theorem(s1, s2, d, un, size):
    # Vinnicombe (2001), Thm 3.8: if b(P0, K) > delta_nu(P0, P1) then K stabilizes P1.
    # Also b(P0, K) <= b_opt(P0) (Glover & McFarlane 1989).
    n, p, m = d
    P0 = random_plant(s1, n, p, m, unstable=un)
    K = lqg_controller(P0)
    b = R.ncf_margin(P0, K)
    assert b.stable
    assert np.all(np.real(closed_loop_poles(P0, K)) < 0)
    assert b.value <= float(R.optimal_ncf_margin(P0)) * (1 + 1e-6) + 1e-12
    P1 = perturb(P0, s2, size)
    nu = R.nu_gap(P0, P1)
    b1 = R.ncf_margin(P1, K)
    poles = closed_loop_poles(P1, K)
    assert b1.stable == bool(np.all(np.real(poles) < 0))
    if b.value > nu.upper:
        assert np.all(np.real(poles) < 0)
    # Vinnicombe (2001), ch. 3: arcsin b(P1, K) >= arcsin b(P0, K) - arcsin delta_nu(P0, P1)
    if b.value > nu.upper:
        assert np.arcsin(b1.value) >= np.arcsin(b.value) - np.arcsin(nu.upper) - 1e-6


@settings(max_examples=10, deadline=None)
@given(seeds, seeds, dims)
def test_batch_equals_pairwise(s1, s2, d):
    # nu_gap_to and gap_matrix reuse cached factors; they must equal the pairwise function.
    n, p, m = d
    P0 = random_plant(s1, n, p, m, unstable=True)
    plants = [perturb(P0, s2 + k, 0.2 * k) for k in range(4)]
    sweep = R.nu_gap_to(P0, plants, tol=1e-6)
    pair = np.array([R.nu_gap(P0, P).value for P in plants])
    assert np.allclose(np.asarray(sweep, dtype=float), pair, rtol=4e-6, atol=1e-12)
    Gm = np.asarray(R.gap_matrix(plants, tol=1e-6))
    assert np.allclose(Gm, Gm.T) and np.allclose(np.diag(Gm), 0.0)
    assert np.allclose(Gm[0, 1:], [R.nu_gap(plants[0], P).value for P in plants[1:]], rtol=4e-6)


@settings(max_examples=20, deadline=None)
@given(seeds, seeds, st.integers(1, 3), st.integers(1, 3), flags, flags)
def test_algebraic_winding_agrees_with_nyquist_count(s1, s2, n1, n2, un1, un2):
    # Vinnicombe (2001), Def. 3.1 in its original form for SISO plants without imaginary-axis
    # poles: the winding condition is  wno(1 + P2~ P1) - eta(P1) + eta(P2) = 0  with wno the
    # counter-clockwise count of 1 + conj(P2(jw)) P1(jw) as w runs from -inf to +inf (the sign
    # convention fixed by MATLAB's gapmetric example, where the condition holds), eta the number
    # of open right-half-plane poles.  Here it is counted by phase unwrapping on a dense grid
    # (fine for these smooth random plants), independently of our algebraic zero count.
    from hypothesis import assume

    P1 = random_plant(s1, n1, 1, 1, unstable=un1)
    P2 = random_plant(s2, n2, 1, 1, unstable=un2)
    w = np.logspace(-3, 3, 8001)
    w = np.concatenate([-w[::-1], [0.0], w])

    def polyresp(P):  # transfer-function polynomials, evaluated vectorized
        T = control.tf(P)
        return np.polyval(T.num[0][0], 1j * w) / np.polyval(T.den[0][0], 1j * w)

    g1, g2 = polyresp(P1), polyresp(P2)
    g = 1 + np.conj(g2) * g1
    assume(np.min(np.abs(g)) > 1e-2)
    turns = (np.unwrap(np.angle(g))[-1] - np.unwrap(np.angle(g))[0]) / (2 * np.pi)
    wno = int(np.round(turns))
    assume(abs(turns - wno) < 1e-3)
    eta1 = int(np.sum(np.real(P1.poles()) > 0))
    eta2 = int(np.sum(np.real(P2.poles()) > 0))
    classic_ok = wno - eta1 + eta2 == 0
    assert R.nu_gap(P1, P2).winding_ok == classic_ok


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")  # kd -> 0 in tf2ss
@settings(max_examples=25, deadline=None)
@given(seeds, seeds, st.floats(-2.0, 2.0), flags)
def test_siso_margin_matches_pointwise_formula(s1, s2, kd, un):
    # Vinnicombe (2001), sec. 2.3: for SISO loops (u = -K y)
    # b(P, K) = inf_w |1 + P K| / sqrt((1 + |P|^2)(1 + |K|^2)) when the loop is stable.
    # P with feedthrough, K = kd + c/(s + a) (feedthrough in both: the algebraic loop is used).
    from hypothesis import assume

    P = random_plant(s1, 2, 1, 1, unstable=un, feedthrough=True)
    rng = np.random.default_rng(s2)
    K = control.tf([kd, kd * (1 + rng.random()) + rng.standard_normal()], [1, 1 + rng.random()])
    b = R.ncf_margin(P, K)
    poles = closed_loop_poles(P, control.ss(K))
    assert b.stable == bool(np.all(np.real(poles) < 0))
    assume(b.stable)
    # the grid also holds the reported peak frequency: a lightly damped loop can dip between
    # grid points (seen: a 0.1 % deep dip at 1.0043 rad/s between two of the 6001 points)
    w = np.concatenate([[0.0], np.logspace(-3, 3, 6001)])
    if np.isfinite(b.peak_frequency):
        w = np.append(w, b.peak_frequency)
    T = control.tf(P)
    p = np.polyval(T.num[0][0], 1j * w) / np.polyval(T.den[0][0], 1j * w)
    k = np.polyval(K.num[0][0], 1j * w) / np.polyval(K.den[0][0], 1j * w)
    p = np.append(p, P.D[0, 0])  # w = infinity
    k = np.append(k, kd)
    grid = np.min(np.abs(1 + p * k) / np.sqrt((1 + np.abs(p) ** 2) * (1 + np.abs(k) ** 2)))
    assert b.value <= grid * (1 + 1e-9)
    assert b.value >= grid * (1 - 1e-3)


@settings(max_examples=15, deadline=None)
@given(seeds, seeds, dims, flags, st.floats(0.01, 0.3))
def test_robust_stability_theorem_discrete(s1, s2, d, un, size):
    # Vinnicombe (2001), Thm 3.8 in discrete time (poles inside the unit circle).
    from _robust_helpers import dlqg_controller

    n, p, m = d
    P0 = random_plant(s1, n, p, m, unstable=un, dt=0.1)
    K = dlqg_controller(P0)
    b = R.ncf_margin(P0, K)
    assert b.stable
    rng = np.random.default_rng(s2)
    P1 = control.ss(P0.A + size * rng.standard_normal(P0.A.shape), P0.B, P0.C, P0.D, 0.1)
    nu = R.nu_gap(P0, P1)
    poles = closed_loop_poles(P1, K)
    assert R.ncf_margin(P1, K).stable == bool(np.all(np.abs(poles) < 1))
    if b.value > nu.upper:
        assert np.all(np.abs(poles) < 1)
