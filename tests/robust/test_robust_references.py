"""Reference values for hypergap.robust: MATLAB documentation examples and closed forms.

Every case names its source.  MATLAB figures are printed to four digits in the documentation,
so they are compared at half a unit of the last printed digit; closed forms at 1e-6 or better.
"""

import control
import numpy as np
import pytest

import hypergap.robust as R


def tf(num, den, *dt):
    return control.tf(num, den, *dt)


def assert_bracket(r, expected, slack=1e-12):
    """value <= expected <= upper and upper <= (1 + 2 tol) value (the documented contract)."""
    assert r.value <= expected * (1 + slack) + slack
    assert expected <= r.upper * (1 + slack) + slack
    assert r.upper <= (1 + 2 * r.tol) * r.value + slack


# -------------------------------------------------------------------------------------------
# MATLAB Robust Control Toolbox documentation
# -------------------------------------------------------------------------------------------


def test_matlab_gapmetric_unstable_vs_stable_first_order():
    # MATLAB doc "gapmetric", example "Compute Gap Metrics for Stable and Unstable Plant
    # Models": P1 = 1/(s - 0.001), P2 = 1/(s + 0.001) -> gap = 0.0021, nugap = 0.0020.
    # MATLAB's gap is an upper bound with  gap - tol < exact <= gap, tol = 0.001 (gapmetric doc).
    P1, P2 = tf(1, [1, -0.001]), tf(1, [1, 0.001])
    nu = R.nu_gap(P1, P2)
    assert nu.winding_ok
    assert abs(nu.value - 0.0020) <= 0.5e-4
    # closed form of the chordal distance: 2 e / (w^2 + e^2 + 1), peak at w = 0
    assert_bracket(nu, 2e-3 / (1 + 1e-6))
    assert nu.peak_frequency == pytest.approx(0.0, abs=1e-3)
    g = R.gap_metric(P1, P2)
    # MATLAB prints 0.0021, an upper bound guaranteed to within an absolute 0.001
    assert 0.0021 - 0.001 < g.lower <= g.upper <= 0.0021 + 0.5e-4
    # and nu <= gap (Vinnicombe 2001, Prop. 1.6) with the stated bisection tolerance
    assert nu.value <= g.lower + 1e-9
    assert g.upper <= (1 + 2 * g.tol) * g.lower


def test_matlab_gapmetric_two_stable_lags():
    # MATLAB doc "gapmetric": P3 = 50/(s+50), P4 = 8/(s+8) * P3 -> gap 0.6148, nugap 0.6147.
    P3 = tf(50, [1, 50])
    P4 = tf(8, [1, 8]) * P3
    nu = R.nu_gap(P3, P4)
    assert abs(nu.value - 0.6147) <= 0.5e-4
    g = R.gap_metric(P3, P4)
    assert 0.6148 - 0.001 < g.lower <= g.upper <= 0.6148 + 0.5e-4


def test_matlab_gapmetric_and_ncfmargin_second_order():
    # MATLAB doc "gapmetric", example "Compute Gap Metric and Stability Margin":
    # P1 = (s+2)/(s^2+5s+10), C = 4.4/s: ncfmargin = 0.1961;
    # P2 = (s+1)/(s^2+3s+10): gap = 0.1391, nugap = 0.1390; b1 > gap so C stabilizes P2.
    P1 = tf([1, 2], [1, 5, 10])
    P2 = tf([1, 1], [1, 3, 10])
    C = tf(4.4, [1, 0])
    b = R.ncf_margin(P1, C)
    assert b.stable
    assert abs(b.value - 0.1961) <= 0.5e-4
    nu = R.nu_gap(P1, P2)
    assert abs(nu.value - 0.1390) <= 0.5e-4
    g = R.gap_metric(P1, P2)
    assert 0.1391 - 0.001 < g.lower <= g.upper <= 0.1391 + 0.5e-4
    cl = control.feedback(P2 * C, 1)
    assert np.all(np.real(cl.poles()) < 0)


def test_matlab_ncfmargin_low_and_high_gain():
    # MATLAB doc "ncfmargin": p = 4/(s - 0.001), cL = 1 -> 0.7069, cH = 10 -> 0.0995.
    p = tf(4, [1, -0.001])
    assert abs(R.ncf_margin(p, 1.0).value - 0.7069) <= 0.5e-4
    assert abs(R.ncf_margin(p, 10.0).value - 0.0995) <= 0.5e-4
    # closed form (SISO b = inf_w |1+PC| / sqrt((1+|P|^2)(1+|C|^2)), Vinnicombe 2001 sec. 2.3):
    # C = 1: minimum at w = 0: (4 - e)/sqrt(2 (16 + e^2)); C = 10: at w = inf: 1/sqrt(101)
    e = 1e-3
    assert R.ncf_margin(p, 1.0).value == pytest.approx((4 - e) / np.sqrt(2 * (16 + e * e)), 1e-5)
    assert R.ncf_margin(p, 10.0).value == pytest.approx(1 / np.sqrt(101), rel=1e-5)


def test_ncfmargin_positive_feedback_sign():
    # MATLAB doc "ncfmargin", argument sign: +1 for u = +K y.  b(P, K, +1) = b(P, -K, -1).
    p = tf(4, [1, -0.001])
    assert R.ncf_margin(p, -1.0, sign=+1).value == pytest.approx(R.ncf_margin(p, 1.0).value)
    assert R.ncf_margin(p, 1.0, sign=+1).value == 0.0  # destabilizing: loop pole at 4.001


# -------------------------------------------------------------------------------------------
# closed forms
# -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("a", [-1.0, -0.3, 0.0, 0.5, 2.0])
def test_bopt_first_order_closed_form(a):
    # P = 1/(s - a): both Riccati equations read 2 a X - X^2 + 1 = 0, X = Z = a + sqrt(a^2+1),
    # b_opt = (1 + X Z)^-1/2 (Glover & McFarlane 1989; Zhou, Doyle & Glover 1996, ch. 18).
    # a = -1 gives cos(pi/8) = 0.92388 (closed form above).
    X = a + np.sqrt(a * a + 1)
    b = R.optimal_ncf_margin(tf(1, [1, -a]))
    assert float(b) == pytest.approx(1 / np.sqrt(1 + X * X), rel=1e-10)
    if a == -1.0:
        assert float(b) == pytest.approx(np.cos(np.pi / 8), rel=1e-10)


@pytest.mark.parametrize("k1,k2", [(0.0, 1.0), (2.0, -0.3), (-5.0, 4.0), (1.0, 1.0), (3.0, 3.5)])
def test_nu_gap_static_gains(k1, k2):
    # Vinnicombe (2001), sec. 3.1: for constant plants the nu-gap is the chordal distance
    # |k1 - k2| / sqrt((1 + k1^2)(1 + k2^2)) (the winding condition holds when 1 + k1 k2 != 0).
    expected = abs(k1 - k2) / np.sqrt((1 + k1 * k1) * (1 + k2 * k2))
    r = R.nu_gap(np.array([[k1]]), np.array([[k2]]))
    assert r.winding_ok
    assert r.value == pytest.approx(expected, abs=1e-12)
    g = R.gap_metric(np.array([[k1]]), np.array([[k2]]))
    assert g.lower - 1e-12 <= expected <= g.upper + 1e-12


def test_nu_gap_static_gains_winding_fails_at_infinity():
    # k1 k2 = -1: 1 + P2* P1 = 0, det(G2~ G1) vanishes (Vinnicombe 2001, Def. 3.1) -> nu = 1.
    r = R.nu_gap(np.array([[2.0]]), np.array([[-0.5]]))
    assert not r.winding_ok and r.value == 1.0


@pytest.mark.parametrize("k,c", [(1.0, 1.0), (2.0, -0.3), (-3.0, 0.2), (0.5, 4.0)])
def test_ncf_margin_static(k, c):
    # SISO b(P, C) = inf_w |1 + P C| / sqrt((1 + |P|^2)(1 + |C|^2)) (Vinnicombe 2001, sec. 2.3);
    # for constants and u = -c y: |1 + k c| / sqrt((1 + k^2)(1 + c^2)).
    r = R.ncf_margin(np.array([[k]]), np.array([[c]]))
    assert r.stable
    assert r.value == pytest.approx(abs(1 + k * c) / np.sqrt((1 + k * k) * (1 + c * c)), rel=1e-5)


@pytest.mark.parametrize("k1,k2", [(1.0, 2.0), (2.0, 10.0), (0.3, 0.6), (0.5, 8.0)])
def test_nu_gap_first_order_lags(k1, k2):
    # Derived from the chordal distance (Vinnicombe 2001, Def. 3.1) for P_i = k_i/(s + 1):
    # kappa^2 = (k1 - k2)^2 x / ((x + k1^2)(x + k2^2)), x = w^2 + 1, maximal at
    # x* = max(1, k1 k2); for k1 k2 >= 1 this gives nu = |k1 - k2| / (k1 + k2) at
    # w = sqrt(k1 k2 - 1).
    x = max(1.0, k1 * k2)
    expected = abs(k1 - k2) * np.sqrt(x / ((x + k1 * k1) * (x + k2 * k2)))
    r = R.nu_gap(tf(k1, [1, 1]), tf(k2, [1, 1]))
    assert r.winding_ok
    assert_bracket(r, expected)
    # a quadratic peak fixes its frequency only to about sqrt(tol) (here ~1e-3 relative)
    assert r.peak_frequency == pytest.approx(np.sqrt(x - 1.0), abs=1e-2 * max(1.0, np.sqrt(x)))
    if k1 * k2 >= 1:
        assert_bracket(r, abs(k1 - k2) / (k1 + k2))


@pytest.mark.parametrize("eps", [1e-3, 0.01, 0.5])
def test_nu_gap_integrator_vs_lag(eps):
    # P1 = 1/s (pole on the axis), P2 = 1/(s + eps): kappa = eps / sqrt((w^2+1)(w^2+1+eps^2)),
    # peak eps/sqrt(1 + eps^2) at w = 0 (derived from Vinnicombe 2001, Def. 3.1).  A grid or a
    # phase-unwrapping winding test breaks on the pole at s = 0.
    r = R.nu_gap(tf(1, [1, 0]), tf(1, [1, eps]))
    assert r.winding_ok
    assert_bracket(r, eps / np.sqrt(1 + eps * eps))


def test_nu_gap_integrator_vs_double_integrator_and_tightness():
    # 1/s vs 1/s^2: kappa = w / sqrt(w^4 + 1), peak 1/sqrt(2) at w = 1 (derived, Vinnicombe
    # 2001 Def. 3.1), winding condition satisfied.  b(1/s, 1) = 1/sqrt(2) as well (SISO formula
    # of sec. 2.3), and K = 1 leaves 1/s^2 marginally stable (s^2 + 1): the robust stability
    # theorem b > nu => stable is tight here.
    P1, P2 = tf(1, [1, 0]), tf(1, [1, 0, 0])
    r = R.nu_gap(P1, P2)
    assert r.winding_ok
    assert_bracket(r, 1 / np.sqrt(2))
    assert r.peak_frequency == pytest.approx(1.0, rel=1e-2)
    assert R.ncf_margin(P1, 1.0).value == pytest.approx(1 / np.sqrt(2), rel=1e-5)
    assert R.ncf_margin(P2, 1.0).value == 0.0


def test_nu_gap_winding_failure_with_small_chordal_distance():
    # P1 = 0.01/(s+1), P2 = 0.01/(s-1): kappa <= 0.02/(1.0001) everywhere, yet K = 0 stabilizes
    # P1 with b(P1, 0) = 1/sqrt(1 + 1e-4) and not P2, so by Vinnicombe's theorem (2001, Thm 3.8)
    # nu >= b(P1, 0) ~ 1: the winding condition fails (eta(P2) = 1, Def. 3.1) and nu = 1.
    P1, P2 = tf(0.01, [1, 1]), tf(0.01, [1, -1])
    r = R.nu_gap(P1, P2)
    assert not r.winding_ok
    assert r.value == 1.0
    assert r.chordal_max == pytest.approx(0.02 / 1.0001, rel=1e-6)
    assert R.gap_metric(P1, P2).value == pytest.approx(1.0, abs=1e-9)


def test_gap_metric_exceeds_nu_gap_against_explicit_q():
    # Georgiou & Smith (1990): dir(P1, P2) = inf_{Q in H_inf} ||G1 - G2 Q||.  For
    # P1 = 1/(s-1), P2 = 3/(s-2) the gap exceeds the nu-gap (0.4087 vs 0.4545).  Independent
    # check: an explicit stable Q (Laguerre expansion, fitted by least squares on the peak, see
    # _explicit_q_bound) gives an upper bound which must not be below the bisection's lower bound
    # and should nearly reach it; the nu-gap is a lower bound (Vinnicombe 2001, sec. 3.2).
    P1, P2 = tf(1, [1, -1]), tf(3, [1, -2])
    g = R.gap_metric(P1, P2, tol=1e-6)
    assert g.nu_gap < g.lower - 0.04
    ub = _explicit_q_bound(P1, P2)
    assert g.lower <= ub + 1e-9
    assert ub - g.upper < 2e-5
    # Georgiou & Smith (1990), Thm: if delta_g < 1 both directed gaps are equal
    assert g.directed[0] == pytest.approx(g.directed[1], rel=1e-5)


def _explicit_q_bound(P1, P2, order=10, a=1.0):
    """max_w ||G1 - G2 Q|| for a minimax Q = sum q_k ((s - a)/(s + a))^k (scipy SLSQP)."""
    import scipy.optimize as so

    f1 = R.normalized_coprime_factors(P1)
    f2 = R.normalized_coprime_factors(P2)
    w = np.concatenate([[0.0], np.logspace(-2, 2, 300)])
    s = 1j * w

    def fr(sys, s):
        return np.asarray(sys(s)).reshape(s.size)

    N1, M1, N2, M2 = (fr(x, s) for x in (f1.N, f1.M, f2.N, f2.M))
    L = np.stack([((s - a) / (s + a)) ** k for k in range(order)], 1)

    def err2(x):
        Q = L @ x[:-1]
        return np.abs(N1 - N2 * Q) ** 2 + np.abs(M1 - M2 * Q) ** 2

    x0 = np.zeros(order + 1)
    x0[-1] = 1.0
    res = so.minimize(
        lambda x: x[-1],
        x0,
        constraints=[{"type": "ineq", "fun": lambda x: x[-1] - err2(x)}],
        method="SLSQP",
        options={"maxiter": 500, "ftol": 1e-12},
    )
    wd = np.logspace(-4, 4, 20001)
    sd = 1j * wd
    Ld = np.stack([((sd - a) / (sd + a)) ** k for k in range(order)], 1)
    Q = Ld @ res.x[:-1]
    N1, M1, N2, M2 = (fr(x, sd) for x in (f1.N, f1.M, f2.N, f2.M))
    return float(np.sqrt(np.abs(N1 - N2 * Q) ** 2 + np.abs(M1 - M2 * Q) ** 2).max())


# -------------------------------------------------------------------------------------------
# discrete time
# -------------------------------------------------------------------------------------------


def test_discrete_tustin_preserves_matlab_values():
    # The Tustin map z = (1 + sT/2)/(1 - sT/2) only warps frequency (w_d = (2/T) atan(w T/2)),
    # so nu-gap and b(P, K) are unchanged (Vinnicombe 2001, sec. 1.5).  MATLAB doc values as above.
    T = 0.1
    P1 = control.c2d(tf(1, [1, -0.001]), T, "tustin")
    P2 = control.c2d(tf(1, [1, 0.001]), T, "tustin")
    assert abs(R.nu_gap(P1, P2).value - 0.0020) <= 0.5e-4
    p = control.c2d(tf(4, [1, -0.001]), T, "tustin")
    assert abs(R.ncf_margin(p, 1.0).value - 0.7069) <= 0.5e-4
    assert abs(R.ncf_margin(p, 10.0).value - 0.0995) <= 0.5e-4
    # peak frequency: 1/(s^2+0.2s+1) resonance at w = sqrt(1 - 2 zeta^2) maps to (2/T) atan(wT/2)
    Pc = tf(1, [1, 0.2, 1])
    Pd = control.c2d(Pc, T, "tustin")
    hd = R.hinf_norm(Pd)
    wc = np.sqrt(1 - 2 * 0.1**2)
    assert hd.value == pytest.approx(1 / (2 * 0.1 * np.sqrt(1 - 0.1**2)), rel=1e-6)
    assert hd.peak_frequency == pytest.approx(2 / T * np.arctan(wc * T / 2), rel=1e-3)


def test_discrete_static_and_first_order():
    # H_inf norm of 1/(z - 0.5) with T = 1: peak 1/(1 - 0.5) = 2 at z = 1 (w = 0), exact.
    h = R.hinf_norm(tf(1, [1, -0.5], 1.0))
    assert h.value == pytest.approx(2.0, rel=1e-9)
    assert h.peak_frequency == pytest.approx(0.0, abs=1e-6)
    # peak at the Nyquist frequency: 1/(z + 0.5) -> 1/(1 - 0.5) = 2 at z = -1 (w = pi/T)
    h = R.hinf_norm(tf(1, [1, 0.5], 0.2))
    assert h.value == pytest.approx(2.0, rel=1e-9)
    assert h.peak_frequency == pytest.approx(np.pi / 0.2, rel=1e-6)


def test_nu_gap_undamped_oscillator_against_definition_on_a_dense_grid():
    # Poles on the imaginary axis at +-j: P1 = 1/(s^2+1) vs P2 = 1/(s^2+0.01s+1).  The chordal
    # distance by its definition (Vinnicombe 2001, Def. 3.1, matrix square roots) on a grid that
    # is very dense around the resonance (the pole itself is excluded) must lie below the
    # certified upper bound and come within 1e-4 of it; at w = 1 the distance between infinity
    # and P2(j) = -100j is 1/sqrt(1 + 100^2).
    from _robust_helpers import chordal_direct

    P1, P2 = tf(1, [1, 0, 1]), tf(1, [1, 0.01, 1])
    r = R.nu_gap(P1, P2)
    assert r.winding_ok
    d = np.logspace(-9, -1, 400)
    w = np.concatenate([np.logspace(-2, 2, 2000), 1 + d, 1 - d])
    grid = chordal_direct(P1, P2, w).max()
    assert grid <= r.upper and r.value <= grid * (1 + 1e-4)
    assert R.chordal_distance(P1, P2, [1.0])[0] == pytest.approx(1 / np.sqrt(1 + 1e4), rel=1e-9)
    # the same pair in discrete time (Tustin) has the same gap metric (frequency warping only)
    g = R.gap_metric(P1, P2)
    T = 0.1
    gd = R.gap_metric(control.c2d(P1, T, "tustin"), control.c2d(P2, T, "tustin"))
    assert gd.lower <= g.upper and g.lower <= gd.upper
