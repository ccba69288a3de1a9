"""The stacked kernels (robust._stacked, robust._stacked_norms) against the one-plant kernels,
which stay the reference, and against MATLAB documentation values through the sweeps.

The stacked kernels run the one-plant algorithms with LAPACK called on stacks, so on the same
plant they take the same decisions and reach the same brackets up to the rounding of a
reordered floating-point computation: values are compared at a relative 1e-9 (the norms'
tolerance is 1e-6, so any algorithmic difference would show as ~1e-6).  The graph symbols come
from Hamiltonian eigenvectors instead of Schur vectors: compared through their frequency
responses (coordinate free) at 1e-8.
"""

import control
import numpy as np
import pytest
from _robust_helpers import lqg_controller, perturb, random_plant
from hypothesis import given, settings
from hypothesis import strategies as st

import hypergap.robust as R
from hypergap.robust._ss import Realization, freqresp, minimal
from hypergap.robust._stacked import (
    closed_loop_many,
    left_graph_many,
    minimal_many,
    right_graph_many,
    winding_many,
)
from hypergap.robust._stacked_norms import hinf_stable_many
from hypergap.robust.coprime import _left_graph, _right_graph
from hypergap.robust.gap import _ATOL, _AXIS_RTOL, _winding
from hypergap.robust.margins import _closed_loop
from hypergap.robust.norms import hinf_stable
from hypergap.validation import InputError

seeds = st.integers(0, 10_000)
REL = 1e-9  # reordered rounding only (module docstring)


def _stack(systems):
    return tuple(np.array([np.asarray(getattr(s, f), dtype=float) for s in systems])
                 for f in "ABCD")


def _stable_stack(seed, N, n, p, m, feedthrough):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((N, n, n))
    for k in range(N):  # stable, some nearly on the axis (sharp resonances)
        A[k] -= (np.linalg.eigvals(A[k]).real.max() + 10.0 ** rng.uniform(-3, 0)) * np.eye(n)
    B = rng.standard_normal((N, n, m))
    C = rng.standard_normal((N, p, n))
    D = rng.standard_normal((N, p, m)) if feedthrough else np.zeros((N, p, m))
    return A, B, C, D


@settings(max_examples=25, deadline=None)
@given(seeds, st.integers(1, 6), st.integers(1, 3), st.integers(1, 3), st.booleans(),
       st.sampled_from([1e-6, 1e-4]))
def test_stacked_hinf_equals_one_system_kernel(seed, n, p, m, ft, rtol):
    A, B, C, D = _stable_stack(seed, 5, n, p, m, ft)
    lo, hi, w = hinf_stable_many(A, B, C, D, rtol=rtol)
    for k in range(5):
        lo1, hi1, w1 = hinf_stable(A[k], B[k], C[k], D[k], rtol=rtol)
        assert lo[k] == pytest.approx(lo1, rel=REL)
        assert hi[k] == pytest.approx(hi1, rel=REL)
        assert w[k] == pytest.approx(w1, rel=REL) or (np.isinf(w[k]) and np.isinf(w1))
        # the bracket holds the supremum: no grid value above it (Bruinsma & Steinbuch 1990)
        grid = np.concatenate([[0.0], np.logspace(-3, 3, 400)])
        sig = np.linalg.svd(freqresp(A[k], B[k], C[k], D[k], grid), compute_uv=False)[:, 0]
        assert sig.max() <= hi[k] * (1 + 1e-12)
        # the documented bracket: (1 + 2 rtol), one more rtol step at a tangent crossing
        assert hi[k] <= (1 + 2 * rtol) * (1 + rtol) * lo[k] * (1 + 1e-14)


def test_stacked_hinf_closed_form_first_order_lags():
    # ||k / (s + a)||_inf = k / a at w = 0; ||(s + b)/(s + a)||_inf = max(1, b / a)
    # (Zhou, Doyle & Glover 1996, ch. 4: the peak gain of a first-order lag)
    a = np.array([0.5, 2.0, 10.0])
    A = -a[:, None, None]
    B = np.ones((3, 1, 1))
    C = np.array([3.0, 1.0, 7.0])[:, None, None]
    lo, hi, w = hinf_stable_many(A, B, C, np.zeros((3, 1, 1)), rtol=1e-8)
    assert lo == pytest.approx([6.0, 0.5, 0.7], rel=1e-12)  # achieved at the seed w = 0
    assert np.all(hi <= lo * (1 + 3e-8))
    # (s + b)/(s + a) = 1 + (b - a)/(s + a): A = -a, B = 1, C = b - a, D = 1
    b = np.array([4.0, 1.0, 1.0])
    lo, hi, w = hinf_stable_many(A, B, (b - a)[:, None, None], np.ones((3, 1, 1)), rtol=1e-8)
    assert lo == pytest.approx(np.maximum(1.0, b / a), rel=1e-12)


def _mimo_plant(seed, n, unstable):
    return random_plant(seed, n, 3, 2, unstable=unstable, feedthrough=seed % 2 == 0)


@settings(max_examples=20, deadline=None)
@given(seeds, st.integers(1, 4), st.booleans())
def test_minimal_and_graph_symbols_equal_one_plant_kernels(seed, n, unstable):
    plants = [_mimo_plant(seed + k, n, unstable) for k in range(4)]
    A, B, C, D = _stack(plants)
    Ab, Bb, Cb, Db, ok = minimal_many(A, B, C, D)
    for k, P in enumerate(plants):
        r = minimal(Realization(A[k], B[k], C[k], D[k]))
        if ok[k]:  # kept whole: exactly minimal()'s balanced realization
            assert np.allclose(Ab[k], r.A, rtol=1e-14, atol=0)
            assert np.allclose(Bb[k], r.B, rtol=1e-14, atol=0)
            assert np.allclose(Cb[k], r.C, rtol=1e-14, atol=0)
        else:  # only plants minimal() would reduce (or a differing rank profile) are left
            assert r.A.shape[0] < n or n == 1
    assert ok.sum() >= 3 or n == 1  # random plants are minimal: the stacked path is taken
    if n == 1:
        return
    G, _, poles, okg = right_graph_many(Ab, Bb, Cb, Db)
    assert okg.all()
    w = np.array([0.0, 0.3, 1.0, 7.0])
    for k in range(len(plants)):
        ref = _right_graph(Ab[k], Bb[k], Cb[k], Db[k])
        g1 = freqresp(*(x[k] for x in G), w)
        g0 = freqresp(*ref[:4], w)
        assert np.allclose(g1, g0, rtol=1e-8, atol=1e-10)
        assert np.allclose(np.sort_complex(poles[k]), np.sort_complex(ref[6]), rtol=1e-8,
                           atol=1e-10)
        # and inner: G~G = I on the axis (Zhou, Doyle & Glover 1996, ch. 13)
        gh = np.conj(np.swapaxes(g1, 1, 2)) @ g1
        assert np.allclose(gh, np.eye(2), atol=1e-9)


@settings(max_examples=15, deadline=None)
@given(seeds, st.integers(2, 4), st.booleans())
def test_left_graph_symbols_equal_one_plant_kernel(seed, n, unstable):
    plants = [_mimo_plant(seed + k, n, unstable) for k in range(4)]
    Ab, Bb, Cb, Db, _ = minimal_many(*_stack(plants))
    G, poles, ok = left_graph_many(Ab, Bb, Cb, Db)
    assert ok.all()
    w = np.array([0.0, 0.3, 1.0, 7.0])
    for k in range(len(plants)):
        ref = _left_graph(Ab[k], Bb[k], Cb[k], Db[k])
        g1 = freqresp(*(x[k] for x in G), w)
        assert np.allclose(g1, freqresp(*ref[:4], w), rtol=1e-8, atol=1e-10)
        # co-inner: Gt Gt~ = I on the axis (Zhou, Doyle & Glover 1996, ch. 13)
        assert np.allclose(g1 @ np.conj(np.swapaxes(g1, 1, 2)), np.eye(3), atol=1e-9)


@settings(max_examples=15, deadline=None)
@given(seeds, seeds, st.integers(2, 4), st.integers(2, 4), st.booleans())
def test_nu_gap_pairs_equal_pairwise_nu_gap(s1, s2, n1, n2, unstable):
    # pairs with varying plants on both sides (the LPV grid's neighbours), also of two state
    # dimensions; against the one-pair function to twice its bracket (it may take either
    # order, delta_nu being symmetric, Vinnicombe 2001, Prop. 3.2), winding exactly
    first = [_mimo_plant(s1 + k, n1, unstable) for k in range(4)]
    second = [perturb(P, s2 + k, 0.2) for k, P in enumerate(first)]
    second += [_mimo_plant(s2 + k, n2, not unstable) for k in range(2)]
    first += first[:2]
    sweep = R.nu_gap_pairs(first, second, tol=1e-6)
    for k, (P1, P2) in enumerate(zip(first, second)):
        one = R.nu_gap(P1, P2, tol=1e-6)
        assert sweep.status[k] == R.PointStatus.OK
        assert bool(sweep.winding_ok[k]) == one.winding_ok
        assert sweep.values[k] == pytest.approx(one.value, rel=4e-6, abs=1e-12)
        assert sweep.values[k] <= sweep.upper[k] <= (1 + 3e-6) * sweep.values[k] + 1e-12


def test_nu_gap_pairs_reports_mismatched_pairs():
    P = _mimo_plant(1, 3, False)
    sweep = R.nu_gap_pairs([P, P], [P, control.ss(-1.0, 1.0, 1.0, 0.0)])
    assert list(sweep.status) == [R.PointStatus.OK, R.PointStatus.INCOMPATIBLE]
    assert sweep.values[0] == pytest.approx(0.0, abs=1e-6) and np.isnan(sweep.values[1])
    assert "second[1]" in sweep.messages[1]
    with pytest.raises(InputError, match="second"):  # lengths differ: bad input
        R.nu_gap_pairs([P], [P, P])


@settings(max_examples=20, deadline=None)
@given(seeds, seeds, st.integers(2, 4), st.booleans(), st.booleans())
def test_stacked_winding_equals_one_plant_test(s1, s2, n, un1, un2):
    ref = _right_graph(*(np.asarray(getattr(_mimo_plant(s2, n, un2), f), dtype=float)
                         for f in "ABCD"))[:4]
    plants = [_mimo_plant(s1 + k, n, un1) for k in range(4)]
    G, _, _, okg = right_graph_many(*_stack(plants))
    wok, wno, decided = winding_many(tuple(x[okg] for x in G), ref, _AXIS_RTOL)
    for k, i in enumerate(np.flatnonzero(okg)):
        if decided[k]:
            ok1, wno1 = _winding(tuple(x[i] for x in G), ref)
            assert (bool(wok[k]), int(wno[k])) == (ok1, wno1)


@settings(max_examples=15, deadline=None)
@given(seeds, seeds, st.integers(2, 4), st.booleans())
def test_nu_gap_to_equals_pairwise_nu_gap(s1, s2, n, unstable):
    # the sweep (stacked) against the reference one-pair function, stable and unstable plants
    P0 = _mimo_plant(s1, n, unstable)
    plants = [perturb(P0, s2 + k, 0.15 * k) for k in range(5)] + [_mimo_plant(s2, n, True)]
    sweep = R.nu_gap_to(P0, plants, tol=1e-6)
    for k, P in enumerate(plants):
        one = R.nu_gap(P, P0, tol=1e-6)  # nu_gap_to computes delta_nu(P_k, reference)
        assert sweep.status[k] == R.PointStatus.OK
        if k == 0:
            # P_0 is the reference itself: delta_nu = 0 exactly, both kernels give their
            # round-off (a cancellation in unit-norm graph symbols, ~1e-14 seen), not each
            # other's digits; the bracket's upper end is at the H-infinity iteration's
            # absolute floor _ATOL (times 1 + tol)
            assert max(sweep.values[0], one.value) < 1e-12
            assert max(sweep.upper[0], one.upper) <= _ATOL * (1.0 + 1e-6) * (1.0 + 1e-12)
        else:
            assert sweep.values[k] == pytest.approx(one.value, rel=REL, abs=1e-14)
            assert sweep.upper[k] == pytest.approx(one.upper, rel=REL, abs=1e-14)
        assert bool(sweep.winding_ok[k]) == one.winding_ok


@settings(max_examples=15, deadline=None)
@given(seeds, st.integers(2, 4), st.booleans(), st.sampled_from([-1, 1]))
def test_ncf_margins_equal_single_margins(seed, n, unstable, sign):
    P0 = _mimo_plant(seed, n, unstable)
    K = lqg_controller(control.ss(P0.A, P0.B, P0.C, 0 * P0.D))
    if sign == 1:
        K = -K
    plants = [perturb(P0, seed + k, 0.3 * k) for k in range(6)]
    sweep = R.ncf_margins(plants, K, sign=sign, tol=1e-6)
    for k, P in enumerate(plants):
        one = R.ncf_margin(P, K, sign=sign, tol=1e-6)
        assert bool(sweep.stable[k]) == one.stable
        assert sweep.values[k] == pytest.approx(one.value, rel=REL, abs=1e-14)


def test_stacked_closed_loop_equals_one_plant_loop():
    P = [_mimo_plant(k, 3, True) for k in range(3)]
    K = lqg_controller(control.ss(P[0].A, P[0].B, P[0].C, 0 * P[0].D))
    rk = Realization(*(np.asarray(getattr(K, f), dtype=float) for f in "ABCD"))
    stacks = _stack(P)
    (A, B, C, D), ok = closed_loop_many(stacks, (rk.A, rk.B, rk.C, rk.D))
    assert ok.all()
    w = np.array([0.0, 0.5, 3.0])
    for k in range(3):
        ref = _closed_loop(Realization(*(x[k] for x in stacks)), rk)
        assert np.allclose(freqresp(A[k], B[k], C[k], D[k], w), freqresp(*ref, w),
                           rtol=1e-10, atol=1e-12)


def _diag2(P):
    """diag(P, P): a two-input two-output plant whose nu-gaps and margins are its block's
    (the chordal distance of a block-diagonal pair is the larger block's, the winding number
    of det is the sum of the blocks'; b(diag P, diag K) is the smaller block's; Vinnicombe
    2001, sec. 2.3 and 3.1)."""
    return control.append(control.ss(P), control.ss(P))


def test_sweeps_match_matlab_gapmetric_and_ncfmargin_example():
    # MATLAB doc "gapmetric", example "Compute Gap Metric and Stability Margin":
    # P1 = (s+2)/(s^2+5s+10), C = 4.4/s: ncfmargin = 0.1961; P2 = (s+1)/(s^2+3s+10):
    # nugap = 0.1390.  Through the stacked sweeps on the 2x2 block-diagonal plants (four
    # states, so the stacked kernels take them).
    P1 = _diag2(control.tf([1, 2], [1, 5, 10]))
    P2 = _diag2(control.tf([1, 1], [1, 3, 10]))
    C = _diag2(control.tf(4.4, [1, 0]))
    assert minimal_many(*_stack([P2, P2]))[4].all()
    nu = R.nu_gap_to(P1, [P2, P2, P1], tol=1e-6)
    assert np.all(np.abs(nu.values[:2] - 0.1390) <= 0.5e-4)
    assert nu.values[2] == pytest.approx(0.0, abs=1e-6)
    b = R.ncf_margins([P1, P1, P2], C, tol=1e-6)
    assert np.all(np.abs(b.values[:2] - 0.1961) <= 0.5e-4)
    assert b.stable.all()
    # b(P1, C) > delta_nu(P1, P2): C stabilizes P2 (Vinnicombe 2001, Theorem 3.8)
    assert b.values[0] > nu.upper[0]


def test_sweeps_match_matlab_ncfmargin_gains():
    # MATLAB doc "ncfmargin": p = 4/(s - 0.001), cL = 1 -> 0.7069, cH = 10 -> 0.0995;
    # diag(p, p) with diag(c, c) in the stacked sweep
    p = _diag2(control.tf(4, [1, -0.001]))
    assert abs(R.ncf_margins([p, p], np.eye(2), tol=1e-6).values[1] - 0.7069) <= 0.5e-4
    assert abs(R.ncf_margins([p, p], 10.0 * np.eye(2), tol=1e-6).values[1] - 0.0995) <= 0.5e-4
