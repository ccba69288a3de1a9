"""Boundaries three ways on a first-order plant family with closed-form answers.

Family: P_a = 1/(s - a) with the static controller K = k (u = -k y).  For first-order SISO
systems the chordal distance, the nu-gap and b(P, K) have closed forms (Vinnicombe,
*Uncertainty and Feedback*, 2001, ch. 3: delta_nu = sup_w kappa(P1(jw), P2(jw)) when the
winding condition holds; b(P, K) = inf_w |1 + P K| / sqrt((1 + |P|^2)(1 + |K|^2)) for a
stabilizing SISO K, ch. 2):

* closed-loop pole a - k: stable iff a < k;
* kappa(w) = |a1 - a2| / sqrt((w^2 + 1 + a1^2)(w^2 + 1 + a2^2)), largest at w = 0, so
  delta_nu(P_a1, P_a2) = |a1 - a2| / sqrt((1 + a1^2)(1 + a2^2)) (a1 a2 > 0: the same number
  of unstable poles and 1 + P2~ P1 > 0 on the axis, so the winding condition holds);
* b(w)^2 = (w^2 + (k - a)^2) / ((w^2 + 1 + a^2)(1 + k^2)) is monotone in w^2, so
  b(P_a, k) = min(|k - a| / sqrt(1 + a^2), 1) / sqrt(1 + k^2);
* the certified boundary b0 = delta_nu(P_a0, P_a) solves (a - a0)^2 = beta^2 (1 + a^2) with
  beta = b0 sqrt(1 + a0^2): a = (a0 +- beta sqrt(1 + a0^2 - beta^2)) / (1 - beta^2).
"""

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from hypergap.analysis import Axis, margin_boundary
from hypergap.analysis._bracket import bracket_roots, bracket_roots_batched
from hypergap.analysis.boundaries import (
    AxisBoundary,
    BoundaryValidation,
    Criterion,
    HeldReference,
    linear_stability_boundary,
    stability_abscissa,
)
from hypergap.robust import ncf_margin, nu_gap
from hypergap.validation import InputError

A0 = 0.5  # design pole [1/s]; the "altitude" axis shifts it by d * 1e-3 per metre


def first_order(a0=A0):
    def plant_at(v, h):
        return control.ss(control.tf([1.0], [1.0, -(a0 + 1e-3 * (h - 25000.0))]))
    return plant_at


def b_closed(a, k):
    return min(abs(k - a) / np.sqrt(1 + a * a), 1.0) / np.sqrt(1 + k * k)


def nu_closed(a1, a2):
    return abs(a1 - a2) / np.sqrt((1 + a1 * a1) * (1 + a2 * a2))


def certified_roots(a0, k):
    beta = b_closed(a0, k) * np.sqrt(1 + a0 * a0)
    s = beta * np.sqrt(1 + a0 * a0 - beta * beta)
    return (a0 - s) / (1 - beta * beta), (a0 + s) / (1 - beta * beta)


@pytest.mark.parametrize("k", [1.5, 3.0])
def test_b_and_nu_match_the_closed_forms(k):
    K = control.ss([], [], [], [[k]])
    for a in (0.2, 0.5, 1.2):
        assert ncf_margin(control.tf([1], [1, -a]), K).value == pytest.approx(
            b_closed(a, k), rel=1e-5)  # tolerance: the H-inf bisection's rtol 1e-6
        assert nu_gap(control.tf([1], [1, -A0]), control.tf([1], [1, -a])).value == \
            pytest.approx(nu_closed(A0, a), abs=1e-6)


def test_linear_stability_boundary_is_the_pole_crossing():
    # closed-loop pole a - k crosses 0 at a = k: d = (k - a0) / 1e-3 m going up, none down
    k = 2.0
    K = control.ss([], [], [], [[k]])
    lin = linear_stability_boundary(first_order(), K, 1000.0, 25000.0, Axis.ALTITUDE,
                                    max_deviation=3000.0, step=100.0, precision=0.01)
    assert lin.increase == pytest.approx((k - A0) / 1e-3, abs=0.02)  # 2 x precision
    assert lin.decrease == np.inf
    assert lin.as_pair() == [None, pytest.approx(1500.0, abs=0.02)]
    assert stability_abscissa(first_order()(0, 25000.0), K) == pytest.approx(A0 - k, abs=1e-12)


def test_certified_gap_boundary_matches_the_closed_form_and_lies_inside():
    k = 2.0
    K = control.ss([], [], [], [[k]])
    lo, hi = certified_roots(A0, k)
    gap = margin_boundary(first_order(), K, 1000.0, 25000.0, Axis.ALTITUDE,
                          max_deviation=3000.0, step=20.0, precision=0.01, margin="certified")
    # tolerance: Brent xtol 0.01 m plus the nu-gap's 1e-6 tolerance through d(nu)/dd ~ 1e-3/m
    assert gap.increase == pytest.approx((hi - A0) / 1e-3, abs=0.05)
    assert gap.decrease == pytest.approx((A0 - lo) / 1e-3, abs=0.05)
    lin = linear_stability_boundary(first_order(), K, 1000.0, 25000.0, Axis.ALTITUDE,
                                    max_deviation=3000.0, step=20.0, precision=0.01)
    dummy = AxisBoundary(Criterion.NONLINEAR, Axis.ALTITUDE, np.inf, lin.increase, 3000.0, 0.1,
                         (False, False), 0)
    val = BoundaryValidation(gap, lin, dummy)
    assert val.gap_inside_stability()
    ratio_down, ratio_up = val.conservatism()
    assert ratio_down is None  # no stability boundary going down (a < k for all a < a0)
    assert ratio_up == pytest.approx((hi - A0) / (k - A0), rel=1e-4)


@settings(max_examples=25, deadline=None)
@given(a0=st.floats(0.05, 3.0), gain=st.floats(1.05, 5.0))
def test_gap_boundary_never_beyond_stability_boundary(a0, gain):
    """Vinnicombe 2001, Theorem 3.8: b(P0, K) > nu(P0, P) implies a stable loop, so the
    certified root lies at or below the pole crossing a = k (closed forms, any a0 < k).  It is
    tight when b is attained at w = 0 ((k - a0)^2 <= 1 + a0^2): then b(P0, K) =
    kappa(P0(0), -1/K) = delta_nu(P0, P_k), the plant on the stability boundary (the
    theorem's tightness, Vinnicombe 2001, ch. 3)."""
    k = gain * a0 + 0.1
    lo, hi = certified_roots(a0, k)
    assert lo < a0 < hi <= k * (1 + 1e-12)
    if (k - a0) ** 2 <= 1 + a0 * a0:
        assert hi == pytest.approx(k, rel=1e-9)
    else:
        assert hi < k
    # and the bracketing machinery finds the closed-form root of the closed-form margin
    br = bracket_roots(lambda d: b_closed(a0, k) - nu_closed(a0, a0 + d),
                       max_deviation=10.0, step=0.05, precision=1e-9)
    assert br.increase == pytest.approx(hi - a0, abs=1e-8)  # Brent xtol 1e-9, 10x margin


def test_bracketing_reports_nan_edge_and_hint():
    # criterion positive up to d = 7, undefined beyond 5 going down
    f = lambda d: np.nan if d < -5 else 7.0 - d  # noqa: E731
    br = bracket_roots(f, max_deviation=20.0, step=1.0, precision=1e-6, first_steps=(6.5, None))
    assert br.increase == pytest.approx(7.0, abs=1e-6)
    assert br.decrease == np.inf and br.limited == (False, True)


def test_bisection_on_a_simulated_first_order_loop():
    """Two-valued criterion from simulation of x' = (a - k) x (a = a0 + d): it diverges iff
    d > k - a0; the bracketed bisection lands on the exact crossing within the precision plus
    the finite-window bias (growth rate (d - d*) must exceed ~ ln(2)/T to be seen)."""
    k, T = 2.0, 200.0

    def diverges(d):
        sol = solve_ivp(lambda t, x: (A0 + d - k) * x, (0, T), [1.0], rtol=1e-8)
        return 1.0 if abs(sol.y[0, -1]) <= 1.0 else -1.0

    br = bracket_roots(diverges, max_deviation=5.0, step=0.5, precision=1e-3,
                       first_steps=(1.5, None))
    assert br.increase == pytest.approx(k - A0, abs=2e-3)
    assert br.evaluations < 25


def test_held_reference_and_bad_input():
    ref = HeldReference.at([25e3, 2000.0, 0.03, 0.03, 0.0], [0.2, 0.5], 60.0, 1.0)
    assert ref.duration == 60.0 and ref.states.shape == (2, 5)
    with pytest.raises(InputError, match="state"):
        HeldReference.at([np.nan, 0, 0, 0, 0], [0, 0], 10.0, 1.0)
    with pytest.raises(InputError, match="precision"):
        linear_stability_boundary(first_order(), 2.0, 1000.0, 25000.0, Axis.ALTITUDE,
                                  max_deviation=10.0, step=1.0, precision=2.0)


def test_held_nonlinear_loop_converges_with_the_design_gains_and_diverges_without(toy):
    """Criterion (c) on the toy vehicle (statically unstable short period): the LQI designed
    at the trim brings the 10 m / 1 m/s offset back (ratio < 1); zero feedback leaves the
    unstable short period free, so the offset grows (ratio > 1)."""
    import dataclasses

    from hypergap.analysis.boundaries import DEFAULT_OFFSET, held_divergence
    from hypergap.dynamics import StateSet, TrimBounds, trim
    from hypergap.dynamics.linearize import linearize_arrays
    from hypergap.flightcontrol import ActuatorLimits, design_lqi
    from hypergap.units import DEG

    bounds = TrimBounds(alpha=(-2 * DEG, 8 * DEG), delta_e=(-20 * DEG, 20 * DEG),
                        phi=(0.0, 1.2))
    tp = trim(toy, 2100.0, 26_000.0, bounds=bounds)
    assert tp.ok
    x = np.array([tp.altitude, tp.velocity, tp.alpha, tp.alpha + tp.gamma, 0.0])
    a, b, c, _ = linearize_arrays(toy, x, np.array([tp.delta_e, tp.phi]),
                                  states=StateSet.CONTROL)
    lqi = design_lqi((a, b, c))
    act = ActuatorLimits(delta_e_rate=None)
    kw = dict(hold_time=60.0, offset=DEFAULT_OFFSET, actuator=act, abort_altitude_error=2000.0)
    assert held_divergence(toy, tp, lqi, **kw) < 1.0
    open_loop = dataclasses.replace(lqi, K_x=0.0 * lqi.K_x, K_z=0.0 * lqi.K_z)
    assert held_divergence(toy, tp, open_loop, **kw) > 1.0


def test_conservatism_has_no_ratio_where_stability_is_lost_at_the_design_point():
    # (a)/(b) is undefined when (b) = 0 (the closed loop is already unstable at the design
    # point): no ratio, not a ZeroDivisionError; not found (inf) gives none either
    from types import SimpleNamespace

    def pair(dec, inc):
        return SimpleNamespace(decrease=dec, increase=inc)

    val = BoundaryValidation(gap_margin=pair(0.0, 800.0),
                             linear_stability=pair(0.0, 1600.0),
                             nonlinear=pair(np.inf, np.inf))
    assert val.conservatism()[0] is None
    assert val.conservatism()[1] == pytest.approx(0.5, rel=1e-12)  # 800 / 1600 exactly


# ------------------------------------------------------------------ the batched search
def _batched(f, max_deviation, step, precision):
    """bracket_roots_batched of a scalar f (one search), with the calls it made."""
    calls = []

    def f_many(which, ds):
        calls.append(ds.size)
        return np.array([f(d) for d in ds])

    br, = bracket_roots_batched(f_many, [(max_deviation, step, precision)])
    return br, calls


@settings(max_examples=40, deadline=None)
@given(st.floats(0.2, 4.0), st.floats(0.5, 6.0))
def test_batched_search_finds_the_closed_form_root_of_the_margin(a0, gain):
    """The certified margin of the first-order family (closed forms of the module docstring,
    Vinnicombe 2001 ch. 2-3) has its roots at certified_roots(a0, k): the batched search
    (every 4th grid step, interpolation certified by a bracket of width precision) lands on
    them within the precision, as the sequential search with Brent's method does."""
    k = a0 + gain
    a_lo, a_hi = certified_roots(a0, k)

    def margin(d):
        return b_closed(a0, k) - nu_closed(a0, a0 + d)

    br, calls = _batched(margin, 20.0, 0.5, 1e-6)
    seq = bracket_roots(margin, max_deviation=20.0, step=0.5, precision=1e-6)
    for got, ref, exact in ((br.increase, seq.increase, a_hi - a0),
                            (br.decrease, seq.decrease, a0 - a_lo)):
        if exact <= 20.0 - 0.5:
            assert got == pytest.approx(exact, abs=1e-6)
            assert got == pytest.approx(ref, abs=2e-6)
        else:
            assert not np.isfinite(ref) or got == pytest.approx(ref, abs=2e-6)
    assert br.evaluations == sum(calls)


def test_batched_search_stops_at_the_first_grid_point_without_trim():
    """NaN from |d| >= 6.5 (no trim) and a root at 9 beyond it: the sequential search stops
    at the grid point 7 (limited, no root); the batched one samples 4 and 8 first, then the
    grid inside (4, 8) and stops at 7 as well.  Downward the root at -2.5 is found."""
    def f(d):
        if d >= 6.5:
            return np.nan
        return 9.0 - d if d > 0 else 2.5 + d

    br, calls = _batched(f, 20.0, 1.0, 1e-6)
    seq = bracket_roots(f, max_deviation=20.0, step=1.0, precision=1e-6)
    assert br.limited == seq.limited == (True, False)
    assert br.increase == seq.increase == np.inf
    assert br.decrease == pytest.approx(2.5, abs=1e-6)
    assert seq.decrease == pytest.approx(2.5, abs=1e-6)
    assert calls[0] == 4   # 4 and 8 in each direction, one call


def test_batched_search_of_two_axes_in_one_call_per_round():
    """Two searches with their own grids and precisions are sampled together: every call of
    the criterion carries points of both (until one is done), and each root is within its
    own precision of the exact one (sqrt(2) and -3; 40 and -25)."""
    seen = []

    def f_many(which, ds):
        seen.append(set(which.tolist()))
        return np.where(which == 0, np.where(ds > 0, 2.0 - ds * ds, 3.0 + ds),
                        np.where(ds > 0, 40.0 - ds, 25.0 + ds))

    a, b = bracket_roots_batched(f_many, [(5.0, 0.25, 1e-4), (100.0, 5.0, 0.5)])
    assert a.increase == pytest.approx(np.sqrt(2.0), abs=1e-4)
    assert a.decrease == pytest.approx(3.0, abs=1e-4)
    assert b.increase == pytest.approx(40.0, abs=0.5)
    assert b.decrease == pytest.approx(25.0, abs=0.5)
    assert seen[0] == {0, 1}
