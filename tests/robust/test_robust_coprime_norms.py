"""Normalized coprime factors and the H-infinity norm (hypergap.robust)."""

import control
import numpy as np
import pytest
from _robust_helpers import random_plant
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import hypergap.robust as R

W = np.concatenate([[0.0], np.logspace(-3, 3, 121)])


def fr(sys, w, dt=0.0):
    x = np.exp(1j * w * dt) if dt else 1j * w
    g = np.asarray(sys(x)).reshape(sys.noutputs, sys.ninputs, -1)
    return np.moveaxis(g, -1, 0)


@pytest.mark.parametrize("unstable", [False, True])
@pytest.mark.parametrize("feedthrough", [False, True])
@pytest.mark.parametrize("dt", [0.0, 0.05])
def test_right_factors_inner_and_coprime(unstable, feedthrough, dt):
    # Zhou, Doyle & Glover (1996), ch. 13: P = N M^-1 with N~N + M~M = I, N, M stable.
    P = random_plant(11, n=4, p=2, m=3, unstable=unstable, feedthrough=feedthrough, dt=dt)
    f = R.normalized_coprime_factors(P, side="right")
    w = W[W * dt < 3.1] if dt else W
    N, M, G = fr(f.N, w, dt), fr(f.M, w, dt), fr(P, w, dt)
    NM = np.conj(np.transpose(N, (0, 2, 1))) @ N + np.conj(np.transpose(M, (0, 2, 1))) @ M
    assert np.abs(NM - np.eye(3)).max() < 1e-10
    assert np.abs(N - G @ M).max() < 1e-9 * max(1.0, np.abs(G).max())
    poles = np.linalg.eigvals(f.A)
    assert np.all(np.abs(poles) < 1) if dt else np.all(poles.real < 0)


@pytest.mark.parametrize("unstable", [False, True])
@pytest.mark.parametrize("feedthrough", [False, True])
def test_left_factors_coinner_and_coprime(unstable, feedthrough):
    # Zhou, Doyle & Glover (1996), ch. 13: P = Mt^-1 Nt with Nt Nt~ + Mt Mt~ = I.
    P = random_plant(12, n=3, p=3, m=2, unstable=unstable, feedthrough=feedthrough)
    f = R.normalized_coprime_factors(P, side="left")
    N, M, G = fr(f.N, W), fr(f.M, W), fr(P, W)
    NM = N @ np.conj(np.transpose(N, (0, 2, 1))) + M @ np.conj(np.transpose(M, (0, 2, 1)))
    assert np.abs(NM - np.eye(3)).max() < 1e-10
    assert np.abs(M @ G - N).max() < 1e-9 * max(1.0, np.abs(G).max())
    # Gt G = 0 for the two symbols of the same plant (Vinnicombe 2001, sec. 1.3)
    fr_ = R.normalized_coprime_factors(P, side="right")
    Gr = np.concatenate([fr(fr_.N, W), fr(fr_.M, W)], axis=1)
    Gt = np.concatenate([-M, N], axis=2)
    assert np.abs(Gt @ Gr).max() < 1e-10


def test_factors_of_integrator_plant_are_stable():
    # The altitude integrator: P = 1/s has N = 1/(s+1), M = s/(s+1) (X = 1, F = -1), derived
    # from the Riccati equation -X^2 + 1 = 0 (Zhou, Doyle & Glover 1996, ch. 13).
    f = R.normalized_coprime_factors(control.tf(1, [1, 0]))
    assert f.riccati[0, 0] == pytest.approx(1.0)
    assert np.linalg.eigvals(f.A)[0] == pytest.approx(-1.0)
    assert complex(f.N(2j)) == pytest.approx(1 / (2j + 1))
    assert complex(f.M(2j)) == pytest.approx(2j / (2j + 1))


def test_nonminimal_realization_with_hidden_integrator_is_reduced():
    # An uncontrollable integrator makes the Riccati equation unsolvable; the minimal
    # realization (staircase, Van Dooren 1981) removes it first.  Transfer function 1/(s+1).
    A = np.array([[-1.0, 0.0], [0.0, 0.0]])
    B = np.array([[1.0], [0.0]])
    C = np.array([[1.0, 1.0]])
    P = control.ss(A, B, C, 0)
    f = R.normalized_coprime_factors(P)
    assert f.A.shape == (1, 1)
    assert R.nu_gap(P, control.tf(1, [1, 1])).value < 1e-9


def test_mimo_transfer_function_input():
    # python-control cannot realize MIMO transfer functions without slycot; ours element-wise.
    P = control.tf([[[1], [1, 2]], [[3], [1]]], [[[1, 1], [1, 3, 2]], [[1, 5], [1, 0]]])
    f = R.normalized_coprime_factors(P)
    w = np.array([0.1, 1.0, 10.0])
    G = fr(P, w)
    assert np.abs(fr(f.N, w) - G @ fr(f.M, w)).max() < 1e-9


# -------------------------------------------------------------------------------------------
# H-infinity norm
# -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.3, 0.05, 1e-3])
def test_hinf_resonance_closed_form(zeta):
    # 1/(s^2 + 2 zeta s + 1): peak 1/(2 zeta sqrt(1 - zeta^2)) at w = sqrt(1 - 2 zeta^2)
    # (resonant peak of a second-order system, Franklin, Powell & Emami-Naeini, Feedback Control
    # of Dynamic Systems, sec. 6.1).  A sharp peak that
    # a frequency grid misses for small zeta.
    h = R.hinf_norm(control.tf(1, [1, 2 * zeta, 1]), tol=1e-8)
    exact = 1 / (2 * zeta * np.sqrt(1 - zeta**2))
    assert h.value <= exact * (1 + 1e-12) and exact <= h.upper * (1 + 1e-12)
    assert h.peak_frequency == pytest.approx(np.sqrt(1 - 2 * zeta**2), rel=1e-3)


def test_hinf_peak_at_zero_and_infinity():
    # (s + 2)/(s + 1): |G|^2 = (w^2 + 4)/(w^2 + 1), peak 2 at w = 0;
    # (s + 1)/(s + 2): peak 1 at w = infinity (feedthrough).
    h0 = R.hinf_norm(control.tf([1, 2], [1, 1]))
    assert h0.value == pytest.approx(2.0, rel=1e-12) and h0.peak_frequency == 0.0
    hi = R.hinf_norm(control.tf([1, 1], [1, 2]))
    assert hi.value == pytest.approx(1.0, rel=1e-12) and hi.peak_frequency == np.inf


def test_hinf_unstable_is_infinite_and_mimo_matches_grid():
    assert R.hinf_norm(control.tf(1, [1, -1])).value == np.inf
    P = random_plant(5, n=5, p=2, m=3, feedthrough=True)
    h = R.hinf_norm(P)
    w = np.logspace(-3, 3, 4001)
    grid = np.linalg.svd(fr(P, w), compute_uv=False)[:, 0].max()
    assert grid <= h.upper * (1 + 1e-12)
    assert h.value >= grid * (1 - 1e-4)  # the grid is fine enough for this smooth response


def test_badly_scaled_plant_keeps_its_modes():
    # 1e-8/(s + 1000): tiny output unit, fast pole.  The minimal realization must keep the state
    # (an absolute rank tolerance would drop it and return P = 0); N M^-1 = P on a grid.
    P = control.tf(1e-8, [1, 1e3])
    f = R.normalized_coprime_factors(P)
    assert f.A.shape == (1, 1)
    w = np.array([0.0, 10.0, 1e3, 1e5])
    assert np.abs(fr(f.N, w) - fr(P, w) * fr(f.M, w)).max() < 1e-20
    # nu-gap of two such plants: chordal distance ~ |P1 - P2| for tiny gains (Def. 3.1)
    r = R.nu_gap(P, control.tf(2e-8, [1, 1e3]))
    assert r.value == pytest.approx(1e-11, rel=1e-5)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_bopt_equals_hankel_norm_formula_with_feedthrough(seed):
    # Glover & McFarlane (IEEE TAC 34, 1989): b_opt = sqrt(1 - ||[Nt, Mt]||_H^2).  The Hankel
    # norm from the gramians of the left graph symbol (scipy Lyapunov solver) checks the
    # (1 + lambda_max(X Z))^-1/2 formula, here with D != 0.
    import scipy.linalg as sla

    P = random_plant(seed, 3, 2, 2, unstable=seed % 2 == 0, feedthrough=True)
    f = R.normalized_coprime_factors(P, side="left")
    Wc = sla.solve_continuous_lyapunov(f.A, -f.B @ f.B.T)
    Wo = sla.solve_continuous_lyapunov(f.A.T, -f.C.T @ f.C)
    h2 = np.max(np.linalg.eigvals(Wc @ Wo).real)
    b = R.optimal_ncf_margin(P)
    assert float(b) == pytest.approx(np.sqrt(1 - h2), rel=1e-9)
    assert b.hankel_norm == pytest.approx(np.sqrt(h2), rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(2, 9), st.data())
def test_single_input_staircase_keeps_exactly_the_controllable_part(seed, n, data):
    # Kalman decomposition (Zhou, Doyle & Glover 1996, Thm 3.3): in coordinates
    # [[A11, A12], [0, A22]], B = [B1; 0] with (A11, B1) controllable, the controllable part
    # has order k and transfer function C1 (sI - A11)^-1 B1.  Hidden in a random orthogonal
    # basis, the single-input staircase (controller-Hessenberg form) must find order k and the
    # same frequency response (to rounding of an O(1) well-conditioned system).
    from hypergap.robust._ss import _controllable_part, freqresp

    k = data.draw(st.integers(1, n))
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A[k:, :k] = 0.0
    B = np.zeros((n, 1))
    B[:k, 0] = rng.standard_normal(k) + 0.5 * np.sign(rng.standard_normal(k))
    C = rng.standard_normal((1, n))
    T = np.linalg.qr(rng.standard_normal((n, n)))[0]
    At, Bt, Ct = T @ A @ T.T, T @ B, C @ T.T
    tol = 1e-9 * n * max(1.0, np.linalg.norm(At, 1))
    ctrb = np.hstack([np.linalg.matrix_power(A[:k, :k], i) @ B[:k] for i in range(k)])
    assume(np.linalg.svd(ctrb, compute_uv=False)[-1] > 1e-6)  # (A11, B1) clearly controllable
    a, b, c = _controllable_part(At, Bt, Ct, tol)
    assert a.shape == (k, k)
    w = np.array([0.1, 1.0, 10.0])
    d = np.zeros((1, 1))
    assert np.allclose(
        freqresp(a, b, c, d, w), freqresp(A[:k, :k], B[:k], C[:, :k], d, w), rtol=1e-7, atol=1e-9
    )
