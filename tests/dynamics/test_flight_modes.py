"""Poles, transmission zeros and named modes."""

import control
import numpy as np
import pytest

from hypergap.dynamics import StateSet, linearize, modal_analysis, transmission_zeros, trim
from hypergap.validation import InputError


def test_transmission_zero_of_textbook_plant():
    # Skogestad & Postlethwaite, Multivariable Feedback Control (2nd ed.): the 2x2 plant
    # G(s) = [[s - 1, 4], [4.5, 2(s - 1)]] / (s + 2) has one RHP zero at s = 4
    # (by hand: det G = (2 (s - 1)^2 - 18) / (s + 2)^2 = 2 (s - 4) / (s + 2)).
    # Minimal realization: G = D + C (s + 2)^-1 B with D = diag(1, 2) and the rank-one residue
    # [[-3, 4], [4.5, -6]] = [1; -1.5] [-3, 4] (since (s - 1)/(s + 2) = 1 - 3/(s + 2)).
    sys = control.ss([[-2.0]], [[-3.0, 4.0]], [[1.0], [-1.5]], np.diag([1.0, 2.0]))
    np.testing.assert_allclose(np.asarray(sys(1.0)), [[0.0, 4 / 3], [1.5, 0.0]], atol=1e-15)
    z = transmission_zeros(sys)
    np.testing.assert_allclose(z, [4.0], rtol=1e-12)
    assert abs(np.linalg.det(np.asarray(sys(4.0)))) < 1e-12


def test_zeros_agree_with_python_control(rich_model):
    tp = trim(rich_model, 2400.0, 27000.0)
    sys = linearize(rich_model, tp)
    ours = transmission_zeros(sys)
    theirs = np.sort_complex(np.asarray(control.zeros(sys), dtype=complex))
    np.testing.assert_allclose(ours, theirs, rtol=1e-8)
    assert ours.size == 2 and np.any(ours.real > 0)  # a RHP zero, as in the paper's Fig. 5


@pytest.mark.parametrize("states", [StateSet.FLIGHT, StateSet.CONTROL])
def test_named_modes_of_unstable_airframe(winged_cone, states):
    tp = trim(winged_cone, 4590.288, 33528.0)
    ma = modal_analysis(linearize(winged_cone, tp, states=states))
    sp, ph, hm = ma.short_period, ma.phugoid, ma.height
    # the statically unstable airframe has a +/- real short-period pair (Liu et al. 2023, 5.1)
    assert np.all(sp.eigenvalues.imag == 0)
    assert sp.eigenvalues.real.min() < 0 < sp.eigenvalues.real.max()
    assert sp.unstable and set(sp.dominant_states) == {"alpha", "q"}
    # phugoid: slow, lightly damped oscillation (V, gamma/theta, h)
    assert np.all(ph.eigenvalues.imag != 0) and ph.natural_frequency < 0.1
    assert abs(hm.eigenvalues[0]) < 1e-6
    np.testing.assert_allclose(
        np.sort_complex(np.concatenate([sp.eigenvalues, ph.eigenvalues, hm.eigenvalues])),
        ma.poles, atol=1e-12)
    assert ma.unstable and ma.rhp_poles.size == 1
    np.testing.assert_allclose(ma.participation.sum(axis=0), 1.0)


def test_short_period_matches_two_state_approximation(winged_cone):
    # classic two-state short-period approximation (Etkin & Reid, Dynamics of Flight:
    # Stability and Control, 3rd ed., the short-period approximation):
    # eigenvalues of [[Z_a, 1], [M_a, M_q]] with the alpha and q rows of A (M_q from the
    # published CM(q); without it they would be the roots of s^2 - Z_a s - M_a = 0)
    tp = trim(winged_cone, 4590.288, 33528.0)
    sys = linearize(winged_cone, tp)
    a = np.asarray(sys.A)
    approx = np.sort(np.linalg.eigvals(a[np.ix_([2, 4], [2, 4])]).real)
    sp = modal_analysis(sys).short_period
    np.testing.assert_allclose(np.sort(sp.eigenvalues.real), approx, rtol=1e-2)


def test_modal_analysis_needs_statespace():
    with pytest.raises(InputError):
        modal_analysis(np.eye(2))


def test_phugoid_frequency_with_density_gradient(winged_cone_undamped):
    # (on the winged cone without its CM(q): the hand reduction below has no pitch damping)
    winged_cone = winged_cone_undamped
    # Reduced (V, gamma, h) phugoid with alpha quasi-steady, derived by hand for this model
    # (T and D both scale with qbar, CL = CL(alpha), L = W at trim):
    #   V' = -g gamma,  gamma' = (2 g / V^2) V + (g / V)(rho'/rho) h,  h' = V gamma
    # so s (s^2 + 2 (g/V)^2 - g rho'/rho) = 0: omega^2 = 2 (g/V)^2 + g / H_rho, the classic
    # Lanchester phugoid 2 (g/V)^2 plus the density-gradient term, and an exact zero root
    # (the height mode). Density scale height from US 1976 (hypergap.atmosphere).
    from hypergap.atmosphere import standard_atmosphere

    v, h, g = 4590.288, 33528.0, 9.80665
    ma = modal_analysis(linearize(winged_cone, trim(winged_cone, v, h)))
    rho = [standard_atmosphere(h + d).density for d in (-1.0, 0.0, 1.0)]
    dlnrho = (rho[2] - rho[0]) / 2.0 / rho[1]
    omega = np.sqrt(2.0 * (g / v) ** 2 - g * dlnrho)
    assert ma.phugoid.natural_frequency == pytest.approx(omega, rel=1e-3)
    assert abs(ma.height.eigenvalues[0]) < 1e-9
