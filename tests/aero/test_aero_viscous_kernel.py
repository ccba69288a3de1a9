"""The friction kernel's rearranged formulas against the straightforward ones they replace.

The kernel (:mod:`hypergap.aero.viscous`, :mod:`hypergap.aero.friction`,
:mod:`hypergap.aero.edge_state`) evaluates van Driest II, Sutherland's law and the
radiative-wall Newton step in algebraically rearranged forms (fewer transcendental calls and
array passes).  Each is checked here against the textbook form, kept as the reference:

* van Driest II (White, *Viscous Fluid Flow*, 3rd ed., McGraw-Hill 2006, section 7-8.3;
  van Driest, J. Aeronaut. Sci. 18(3), 1951): F_c = r m / (asin A + asin B)^2 and
  cf = 0.455 / (F_c ln^2(0.06 F_Re Re_x)) (White Eq. 6-78), F_Re = mu_e / mu_w / F_c, evaluated
  with ``mpmath`` at 40 significant digits, so the reference carries no round-off of its own
  (the textbook asin form loses digits in double precision where A or B is near +-1);
* Sutherland's law with the US Standard Atmosphere 1976 constants (NOAA-S/T 76-1562, Eq. 51);
* Newton's method u <- u - f(u) / f'(u) on f(u) = u^4 + k u - k.

Tolerance 1e-12 relative: the same functions along different rounding paths (a few ulp
each, far below 1e-12).
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.aero.edge_state import _FLAG_CLASS, _class_indices, _rows
from hypergap.aero.friction import (
    TURBULENT_RECOVERY_FACTOR,
    _van_driest_ii_fc,
    _van_driest_ii_half_angle,
)
from hypergap.aero.scratch import FRESH
from hypergap.atmosphere import SUTHERLAND_BETA, SUTHERLAND_S

mpmath.mp.dps = 40


def _textbook_angle(rm: float, ratio: float) -> mpmath.mpf:
    """asin A + asin B (White 2006, section 7-8.3) from r m and T_e/T_w, in mpmath."""
    rm, ratio = mpmath.mpf(rm), mpmath.mpf(ratio)
    a2 = rm * ratio  # a^2 = r m T_e / T_w
    b = ratio * (1 + rm) - 1  # T_aw / T_w - 1
    root = mpmath.sqrt(b**2 + 4 * a2)
    return mpmath.asin((2 * a2 - b) / root) + mpmath.asin(b / root)


def _mu(t) -> mpmath.mpf:
    t = mpmath.mpf(t)
    return SUTHERLAND_BETA * t * mpmath.sqrt(t) / (t + SUTHERLAND_S)


def _textbook_cf(mach: float, re_x: float, te: float, tw: float) -> float:
    """cf = 0.455 / (F_c ln^2(0.06 Re_x mu_e / (mu_w F_c))), gamma = 1.4, in mpmath."""
    rm = TURBULENT_RECOVERY_FACTOR * 0.2 * mpmath.mpf(mach) ** 2
    f_c = rm / _textbook_angle(rm, mpmath.mpf(te) / tw) ** 2
    ln = mpmath.log(mpmath.mpf("0.06") * re_x * _mu(te) / (_mu(tw) * f_c))
    return float(mpmath.mpf("0.455") / (f_c * ln**2))


@settings(max_examples=300, deadline=None)
@given(mach=st.floats(0.05, 25.0), ratio=st.floats(0.02, 20.0))
def test_half_angle_is_the_textbook_asin_sum(mach, ratio):
    """2 atan(sqrt(r m) s / (1 + s)) = asin A + asin B, s = sqrt(T_e/T_w), over cold and hot
    walls T_w/T_e in [0.05, 50] (both signs of the sum's cosine)."""
    rm = TURBULENT_RECOVERY_FACTOR * 0.2 * mach**2
    ref = _textbook_angle(rm, ratio)
    half = _van_driest_ii_half_angle(np.array([np.sqrt(rm)]), np.array([ratio]))
    assert 2.0 * float(half[0]) == pytest.approx(float(ref), rel=1e-12)
    f_c = _van_driest_ii_fc(np.array([rm]), np.array([np.sqrt(rm)]), np.array([ratio]))
    assert float(f_c[0]) == pytest.approx(float(rm / ref**2), rel=1e-12)


@settings(max_examples=200, deadline=None)
@given(mach=st.floats(0.5, 20.0), log_re=st.floats(5.0, 9.0), te=st.floats(50.0, 2000.0),
       ratio=st.floats(0.1, 10.0))
def test_kernel_turbulent_cf_is_the_textbook_van_driest_ii(mach, log_re, te, ratio):
    """The kernel's turbulent cf at a wall temperature (Sutherland written into the transformed
    Reynolds number, the angle by the half-angle form) and at the adiabatic wall (closed form)
    equal the textbook van Driest II."""
    from hypergap.aero.friction import sutherland_viscosity
    from hypergap.aero.viscous import (
        MIN_TURBULENT_TRANSFORMED_RE,
        _turbulent_cf,
        _van_driest_ii_adiabatic,
    )

    re_x = 10.0**log_re
    rm = TURBULENT_RECOVERY_FACTOR * 0.2 * mach**2
    arr = [np.array([v]) for v in (rm, np.sqrt(rm), mach**2, re_x, te, ratio * te)]
    rm_a, srm, me2, re, te_a, tw = arr
    mu_e = sutherland_viscosity(te_a)
    f_c = rm / _textbook_angle(rm, 1.0 / ratio) ** 2
    if float(re_x * _mu(te) / (_mu(ratio * te) * f_c)) > 1.01 * MIN_TURBULENT_TRANSFORMED_RE:
        cf = _turbulent_cf(rm_a, srm, me2, re, te_a, mu_e, tw, FRESH)
        assert float(cf[0]) == pytest.approx(_textbook_cf(mach, re_x, te, ratio * te),
                                             rel=1e-12)
    taw = te * (1.0 + rm)
    cf_aw = _van_driest_ii_adiabatic(rm_a, re, mu_e, np.array([taw]), srm)
    assert float(cf_aw[0]) == pytest.approx(_textbook_cf(mach, re_x, te, taw), rel=1e-12)


@settings(max_examples=300, deadline=None)
@given(log_k=st.floats(-12.0, 6.0))
def test_radiative_wall_newton_step_is_the_textbook_step(log_k):
    """The kernel's step (u^4 + k/3) / (4/3 u^3 + k/3) is Newton's u - f/f' on
    f = u^4 + k u - k, from the same start and for the same number of steps."""
    from hypergap.aero.viscous import _NEWTON_STEPS, radiative_wall_ratio

    k = mpmath.mpf(10.0**log_k)
    u = max(mpmath.root(k / (1 + k), 4), mpmath.mpf("1e-3"))
    for _ in range(_NEWTON_STEPS):
        u = u - (u**4 + k * u - k) / (4 * u**3 + k)
    got = radiative_wall_ratio(np.array([float(k)]))
    assert float(got[0]) == pytest.approx(float(u), rel=1e-12)


@settings(max_examples=100, deadline=None)
@given(m=st.sampled_from([1, 2, 5, 64, 65, 130]), n=st.integers(1, 40),
       seed=st.integers(0, 2**32 - 1))
def test_panel_classes_and_rows_without_lookup_or_division(m, n, seed):
    """The live panels grouped by pressure process (comparisons on the flags) and their
    condition rows (binary search and repeat) equal the lookup-table gather and idx // n."""
    flags = np.random.default_rng(seed).integers(0, len(_FLAG_CLASS), (m, n)).astype(np.int8)
    kind = _FLAG_CLASS.take(flags.ravel())
    ref = [np.flatnonzero(kind == c) for c in (0, 1, 2)]
    parts = _class_indices(flags.ravel())
    for p, r in zip(parts, ref):
        np.testing.assert_array_equal(p, r)
    np.testing.assert_array_equal(_rows(parts, (m, n)), np.concatenate(ref) // n)


def test_round_off_vacuum_panels_carry_no_friction_and_leave_the_others_alone():
    """A leeward panel whose p_e = p_inf (1 + gamma/2 M^2 Cp) comes out <= 0 by round-off
    (Cp at or below the vacuum value -2/(gamma M^2) without the VACUUM flag) has no friction,
    and the other panels of its condition get what they get without it."""
    from hypergap.aero.pressure import PanelFlag
    from hypergap.aero.viscous import ViscousSettings, friction_stress

    m = np.array([[6.0]])
    cp_vac = -2.0 / (1.4 * 36.0)
    cp = np.array([[cp_vac * (1.0 + 1e-15), -0.01, 0.05, cp_vac * (1.0 + 1e-14)]])
    flags = np.array([[PanelFlag.LEEWARD_EXPANSION, PanelFlag.LEEWARD_EXPANSION,
                       PanelFlag.WINDWARD_SHOCK, PanelFlag.LEEWARD_EXPANSION]], dtype=np.int8)
    x = np.array([[1.0, 2.0, 3.0, 4.0]])
    p, t = np.array([[2500.0]]), np.array([[220.0]])
    assert np.all(1.0 + 0.7 * 36.0 * cp[0, [0, 3]] <= 0.0)  # the premise
    args = (287.05287, ViscousSettings())
    tau = friction_stress(m, 1.4, cp, flags, x, p, t, *args)
    live = friction_stress(m, 1.4, cp[:, 1:3], flags[:, 1:3], x[:, 1:3], p, t, *args)
    assert tau[0, 0] == 0.0 and tau[0, 3] == 0.0  # set, not computed
    np.testing.assert_allclose(tau[:, 1:3], live, rtol=1e-12)
    assert np.all(live > 0.0)
