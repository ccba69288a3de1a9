"""Input validation, error reporting, sweeps and scaling of hypergap.robust."""

import control
import numpy as np
import pytest
from _robust_helpers import lqg_controller, perturb, random_plant

import hypergap.robust as R
from hypergap.validation import InputError


def test_bad_inputs_name_the_field():
    P = control.tf(1, [1, 1])
    with pytest.raises(InputError, match="side"):
        R.normalized_coprime_factors(P, side="up")
    with pytest.raises(InputError, match="tol"):
        R.nu_gap(P, P, tol=0.0)
    with pytest.raises(InputError, match="P2"):
        R.nu_gap(P, random_plant(1, 2, 2, 1))
    with pytest.raises(InputError, match="sampling time"):
        R.nu_gap(P, control.tf(1, [1, 0.5], 0.1))
    with pytest.raises(InputError, match="K"):
        R.ncf_margin(random_plant(2, 2, 2, 1), np.ones((2, 2)))
    with pytest.raises(InputError, match="sign"):
        R.ncf_margin(P, 1.0, sign=2)
    with pytest.raises(InputError, match="omega"):
        R.chordal_distance(P, P, [-1.0])
    with pytest.raises(R.IllPosedError, match="z = -1"):  # valid plant, ill-posed problem
        R.nu_gap(control.tf(1, [1, 1], 0.1), control.tf(1, [1, 0.5], 0.1))
    with pytest.raises(InputError, match="input_scaling"):
        R.scale_plant(P, [0.0], [1.0])


def _nearly_hidden_integrator(eps):
    A = np.diag([-1.0, 0.0])
    return control.ss(A, np.array([[1.0], [eps]]), np.array([[1.0, 1.0]]), 0)


def test_ill_posed_plant_is_an_error_alone_and_a_status_in_sweeps():
    # A discrete plant with a pole at z = -1 has no Cayley-equivalent (the pole maps to
    # s = infinity): refused with a clear error alone, reported per point in sweeps.
    T = 0.1
    bad = control.tf(1, [1, 1], T)
    ref = control.tf(1, [1, -0.5], T)
    other = control.tf(2, [1, -0.5], T)
    with pytest.raises(R.IllPosedError, match="z = -1"):
        R.nu_gap(bad, ref)
    sweep = R.nu_gap_to(ref, [ref, bad, other])
    assert list(sweep.status) == [R.PointStatus.OK, R.PointStatus.ILL_POSED, R.PointStatus.OK]
    assert np.isnan(sweep.values[1]) and "z = -1" in sweep.messages[1]
    assert sweep.values[0] < 1e-9 and sweep.values[2] == pytest.approx(
        R.nu_gap(ref, other).value, rel=1e-5
    )
    gm = R.gap_matrix([ref, bad, other])
    assert np.isnan(gm.values[1]).all() and gm.values[0, 2] == pytest.approx(sweep.values[2])


@pytest.mark.parametrize("eps", [3e-9, 1e-7, 1e-3])
def test_visible_integrator_with_tiny_gain_is_exact(eps):
    # 1/(s+1) + eps/s against 1/(s+1): the integrator sends P(0) to infinity, and the chordal
    # distance between infinity and P2(0) = 1 is 1/sqrt(2) (Vinnicombe 2001, sec. 3.1); the
    # supremum is attained as w -> 0 (here at w = 0 through the graph symbols).  The Riccati
    # solution is ~1/eps: this checks the conditioning safeguards (kept coordinates, inner-ness
    # check with scipy's solver as fallback).
    r = R.nu_gap(_nearly_hidden_integrator(eps), control.tf(1, [1, 1]))
    assert r.winding_ok and r.value == pytest.approx(1 / np.sqrt(2), rel=1e-6)


def test_results_are_frozen_and_float_convertible():
    P = control.tf(1, [1, 1])
    r = R.nu_gap(P, control.tf(2, [1, 1]))
    with pytest.raises(AttributeError):
        r.value = 0.0
    assert float(R.optimal_ncf_margin(P)) == pytest.approx(np.cos(np.pi / 8))
    assert float(R.ncf_margin(P, 1.0)) == R.ncf_margin(P, 1.0).value


def test_ncf_margins_sweep_equals_single_calls():
    P0 = random_plant(4, 4, 2, 2, unstable=True)
    K = lqg_controller(P0)
    plants = [control.ss(P0.A + 0.1 * k * np.eye(4), P0.B, P0.C, P0.D) for k in range(-3, 4)]
    sweep = R.ncf_margins(plants, K)
    single = [R.ncf_margin(P, K) for P in plants]
    assert np.allclose(sweep.values, [s.value for s in single], rtol=1e-3)
    assert list(sweep.stable) == [s.stable for s in single]


def test_unitary_scaling_invariance_and_unit_dependence():
    # The chordal distance is invariant under unitary input/output transformations
    # (Vinnicombe 2001, sec. 3.1) but not under general scalings, hence the fixed scaling
    # across the envelope (Skogestad & Postlethwaite 2005, sec. 1.4).
    P1 = random_plant(7, 3, 2, 2)
    P2 = perturb(P1, 8, 0.2)
    th = 0.7
    U = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    S1, S2 = (R.scale_plant(P, U.T, U) for P in (P1, P2))
    assert R.nu_gap(S1, S2).value == pytest.approx(R.nu_gap(P1, P2).value, rel=3e-6)
    T1, T2 = (R.scale_plant(P, [10.0, 1.0], [1.0, 0.1]) for P in (P1, P2))
    assert abs(R.nu_gap(T1, T2).value - R.nu_gap(P1, P2).value) > 1e-3
    # scaled plant = Dy^-1 P Du, controller Du^-1 K Dy: the loop gain P K is similar
    K = lqg_controller(P1)
    Ks = R.scale_controller(K, [10.0, 1.0], [1.0, 0.1])
    g = np.asarray(T1(0.3j)) @ np.asarray(Ks(0.3j))
    g0 = np.diag([1.0, 10.0]) @ np.asarray(P1(0.3j)) @ np.asarray(K(0.3j)) @ np.diag([1.0, 0.1])
    assert np.allclose(g, g0)
    assert R.ncf_margin(T1, Ks).stable


def test_scale_plants_equals_scale_plant_one_by_one():
    # the stacked scaling does the arithmetic of scale_plant (Skogestad & Postlethwaite 2005,
    # sec. 1.4: P_hat = Dy^-1 P Du) once on the stacks: the same matrices, bit for bit
    rng = np.random.default_rng(3)
    A = rng.standard_normal((4, 3, 3))
    B = rng.standard_normal((4, 3, 2))
    C = rng.standard_normal((2, 3))  # shared outputs
    D = rng.standard_normal((2, 2))
    Du, Dy = [0.1, 2.0], np.array([[3.0, 0.5], [0.0, 0.2]])
    many = R.scale_plants(A, B, C, D, Du, Dy)
    for k, P in enumerate(many):
        one = R.scale_plant(control.ss(A[k], B[k], C, D), Du, Dy)
        for f in "ABCD":
            np.testing.assert_array_equal(getattr(P, f), getattr(one, f))
    with pytest.raises(InputError, match="B"):
        R.scale_plants(A, np.where(B > 1.0, np.nan, B), C, D, Du, Dy)
    with pytest.raises(InputError, match="input_scaling"):
        R.scale_plants(A, B, C, D, [0.1, 0.0], Dy)
