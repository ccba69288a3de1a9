"""Flat-plate skin friction: Eckert reference temperature and van Driest II.

The reference implementation below is scalar, written from the textbook formulas with the
``math`` module only (not from the vectorized kernel):

* Eckert, "Engineering relations for friction and heat transfer to surfaces in high velocity
  flow", J. Aeronaut. Sci. 22(8), 1955; Anderson, *Hypersonic and High-Temperature Gas
  Dynamics*, 2nd ed., 2006, section 6.9 -- T*/Te = 0.5 + 0.039 Me^2 + 0.5 Tw/Te,
  cf = 0.664 sqrt(rho* mu* / (rho_e mu_e)) / sqrt(Re_x);
* White, *Viscous Fluid Flow*, 3rd ed., 2006, section 7-8.3 (van Driest II) and Eq. 6-78
  (cf_inc = 0.455 / ln^2(0.06 Re_x));
* viscosity by Sutherland's law with White's constants for air (Table 1-2: mu0 = 1.716e-5
  Pa s at T0 = 273 K, S = 111 K) -- deliberately not the US 1976 constants the code uses: the
  two laws differ by < 0.3 % in the viscosity ratios that enter cf, well inside the 2 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.aero import BoundaryLayerRegime, flat_plate_skin_friction
from hypergap.validation import InputError


def _mu_white(t: float) -> float:
    mu0, t0, s = 1.716e-5, 273.0, 111.0
    return mu0 * (t / t0) ** 1.5 * (t0 + s) / (t + s)


def _eckert_reference(mach: float, re_x: float, te: float, tw: float) -> float:
    t_star = te * (0.5 + 0.039 * mach**2 + 0.5 * tw / te)
    rho_ratio = te / t_star  # p* = p_e: rho*/rho_e = T_e/T*
    c_star = rho_ratio * _mu_white(t_star) / _mu_white(te)
    return 0.664 * math.sqrt(c_star) / math.sqrt(re_x)


def _van_driest_reference(mach: float, re_x: float, te: float, tw: float,
                          gamma: float = 1.4) -> float:
    r = 0.89
    m = 0.5 * (gamma - 1.0) * mach**2
    taw = te * (1.0 + r * m)
    a = math.sqrt(r * m * te / tw)
    b = taw / tw - 1.0
    root = math.sqrt(b**2 + 4.0 * a**2)
    big_a = (2.0 * a**2 - b) / root
    big_b = b / root
    fc = (taw / te - 1.0) / (math.asin(big_a) + math.asin(big_b)) ** 2
    f_rtheta = _mu_white(te) / _mu_white(tw)
    f_rx = f_rtheta / fc
    re_inc = f_rx * re_x
    cf_inc = 0.455 / math.log(0.06 * re_inc) ** 2
    return cf_inc / fc


MACHS = [0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0]
REYNOLDS = [1e4, 1e5, 1e6, 1e7, 1e8, 1e9]
WALL_RATIOS = [0.5, 1.0, 2.0, 4.0, 6.0]


@pytest.mark.parametrize("te", [220.0, 300.0])
def test_laminar_matches_eckert_over_the_grid(te):
    """Eckert reference temperature, 2 % over Mach 0.5-12, Re_x 1e4-1e9, Tw/Te 0.5-6."""
    m, re, tr = np.meshgrid(MACHS, REYNOLDS, WALL_RATIOS, indexing="ij")
    cf = flat_plate_skin_friction(m, re, te, tr * te, regime="laminar")
    ref = np.vectorize(lambda a, b, c: _eckert_reference(a, b, te, c * te))(m, re, tr)
    np.testing.assert_allclose(cf, ref, rtol=0.02)


@pytest.mark.parametrize("te", [220.0, 300.0])
def test_turbulent_matches_van_driest_ii_over_the_grid(te):
    """White's van Driest II, 2 % over Mach 0.5-12, Re_x 1e4-1e9, Tw/Te 0.5-6."""
    m, re, tr = np.meshgrid(MACHS, REYNOLDS, WALL_RATIOS, indexing="ij")
    cf = flat_plate_skin_friction(m, re, te, tr * te, regime=BoundaryLayerRegime.TURBULENT)
    ref = np.vectorize(lambda a, b, c: _van_driest_reference(a, b, te, c * te))(m, re, tr)
    np.testing.assert_allclose(cf, ref, rtol=0.02)


@pytest.mark.parametrize("re_x", [1e4, 1e6, 1e9])
def test_blasius_limit(re_x):
    """M -> 0, Tw = Te: T* = Te, C* = 1, the Blasius 0.664/sqrt(Re_x) (White 2006, Eq. 4-53).

    At M = 1e-4 T*/Te - 1 = 3.9e-10: 1e-8 relative is the round-off-free margin."""
    cf = flat_plate_skin_friction(1e-4, re_x, 288.15, 288.15)
    assert cf == pytest.approx(0.664 / math.sqrt(re_x), rel=1e-8)


@pytest.mark.parametrize("re_x", [1e5, 1e7, 1e9])
def test_turbulent_incompressible_limit_at_adiabatic_wall(re_x):
    """M -> 0 with Tw = Taw: F_c -> 1, F_Rx -> 1, cf -> 0.455/ln^2(0.06 Re_x) (White Eq. 6-78).

    At M = 1e-3 the corrections are O(M^2) = 1e-7 (1e-6 relative allowed)."""
    te, mach = 250.0, 1e-3
    taw = te * (1.0 + 0.89 * 0.2 * mach**2)
    cf = flat_plate_skin_friction(mach, re_x, te, taw, regime="turbulent")
    assert cf == pytest.approx(0.455 / math.log(0.06 * re_x) ** 2, rel=1e-6)


def test_scalar_in_scalar_out_and_broadcast():
    assert isinstance(flat_plate_skin_friction(6.0, 1e6, 220.0, 800.0), float)
    out = flat_plate_skin_friction(np.array([[4.0], [8.0]]), np.array([1e5, 1e6, 1e7]), 220.0,
                                   600.0, regime="turbulent")
    assert out.shape == (2, 3)


@settings(max_examples=60, deadline=None)
@given(
    mach=st.floats(0.1, 15.0),
    re_x=st.floats(1e4, 1e9),
    te=st.floats(200.0, 400.0),
    ratio=st.floats(0.3, 8.0),
)
def test_invariants(mach, re_x, te, ratio):
    """cf > 0; laminar cf scales exactly as Re_x^-1/2; both fall with Re_x; a colder wall
    gives more laminar friction (denser near-wall gas; White 2006, Fig. 7-23) -- for air above about
    200 K, where Sutherland mu/T falls with T (mu/T rises below S = 110 K).  (Van Driest II is not
    monotone in Tw at very cold walls and high Mach, so no such check for it.)"""
    tw = ratio * te
    lam = flat_plate_skin_friction(mach, re_x, te, tw)
    tur = flat_plate_skin_friction(mach, re_x, te, tw, regime="turbulent")
    assert lam > 0.0 and tur > 0.0
    assert flat_plate_skin_friction(mach, 4.0 * re_x, te, tw) == pytest.approx(lam / 2.0,
                                                                               rel=1e-12)
    assert flat_plate_skin_friction(mach, 2.0 * re_x, te, tw, regime="turbulent") < tur
    assert flat_plate_skin_friction(mach, re_x, te, 0.8 * tw) > lam


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"mach": float("nan")}, "mach"),
        ({"mach": 0.0}, "mach"),
        ({"mach": float("inf")}, "mach"),
        ({"reynolds_x": -1.0}, "reynolds_x"),
        ({"reynolds_x": float("inf")}, "reynolds_x"),
        ({"temperature": 0.0}, "temperature"),
        ({"wall_temperature": float("nan")}, "wall_temperature"),
        ({"gamma": 1.0}, "gamma"),
        ({"regime": "transitional"}, "regime"),
    ],
)
def test_bad_input_is_named(kwargs, field):
    args = {"mach": 6.0, "reynolds_x": 1e6, "temperature": 220.0, "wall_temperature": 800.0}
    args.update(kwargs)
    regime = args.pop("regime", "laminar")
    gamma = args.pop("gamma", 1.4)
    with pytest.raises(InputError) as err:
        flat_plate_skin_friction(**args, gamma=gamma, regime=regime)
    assert err.value.field == field
    assert field in str(err.value)


def test_turbulent_refuses_reynolds_below_the_law():
    with pytest.raises(InputError, match="reynolds_x"):
        flat_plate_skin_friction(6.0, 100.0, 220.0, 800.0, regime="turbulent")


@settings(max_examples=200, deadline=None)
@given(
    mach=st.floats(0.5, 12.0),
    ratio=st.floats(0.2, 8.0),
)
def test_van_driest_ii_compressibility_factor_is_the_textbook_asin_form(mach, ratio):
    """F_c = r m / (asin A + asin B)^2 (White 2006, section 7-8.3, written with ``math``) over
    cold and hot walls T_w/T_e in [0.2, 8], where the sum's cosine changes sign (the kernel
    evaluates it as one atan moved by +-pi there).  Tolerance 1e-11 relative: the same
    function along different rounding paths (asin near +-1 loses a few digits)."""
    from hypergap.aero.friction import van_driest_ii_transform

    te = 250.0
    tw = ratio * te
    r, m = 0.89, 0.2 * mach**2
    a = math.sqrt(r * m * te / tw)
    b = te * (1.0 + r * m) / tw - 1.0
    root = math.sqrt(b**2 + 4.0 * a**2)
    ref = r * m / (math.asin((2.0 * a**2 - b) / root) + math.asin(b / root)) ** 2
    f_c, _ = van_driest_ii_transform(np.array(mach), np.array(1e6), np.array(te), np.array(tw),
                                     1.4)
    assert float(f_c) == pytest.approx(ref, rel=1e-11)
