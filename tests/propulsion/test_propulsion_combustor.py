"""Combustor (generalized Rayleigh flow) and isentropic area change against tables."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hypergap.gasdynamics import rayleigh_mach_from_total_temperature_ratio, rayleigh_ratios
from hypergap.propulsion.combustor import combustor, heat_addition, limiting_phi
from hypergap.propulsion.nozzle import isentropic_area_change
from hypergap.propulsion.parameters import CombustionParameters
from hypergap.propulsion.stations import GasState

R = 287.05


def _state(mach, gamma=1.4, t=600.0, p=5.0e4):
    v = mach * np.sqrt(gamma * R * t)
    return GasState(np.asarray(p, float), np.asarray(t, float), np.asarray(v, float), gamma, R)


# Rayleigh table, gamma = 1.4 (Anderson, Modern Compressible Flow, 3rd ed., Table A.3;
# NACA Report 1135, Eqs. 122-127): M: (T0/T0*, p/p*, T/T*)
RAYLEIGH = {
    3.0: (0.6540, 0.1765, 0.2803),
    2.0: (0.7934, 0.3636, 0.5289),
    1.5: (0.9093, 0.5783, 0.7525),
}


@pytest.mark.parametrize("m_out", [2.0, 1.5])
def test_heat_addition_matches_rayleigh_table(m_out):
    # Anderson MCF Table A.3 (Rayleigh flow): heat raising T0 by (T0/T0*)(M2)/(T0/T0*)(M1)
    # takes M1 = 3 to M2; p and T ratios follow from the table columns (4 significant digits).
    s = _state(3.0)
    t0_ratio = RAYLEIGH[m_out][0] / RAYLEIGH[3.0][0]
    q = s.cp * s.total_temperature * (t0_ratio - 1.0)
    out, choked = heat_addition(s, 0.0, q)
    assert not choked
    assert out.mach == pytest.approx(m_out, rel=1e-3)
    assert out.pressure / s.pressure == pytest.approx(RAYLEIGH[m_out][1] / RAYLEIGH[3.0][1],
                                                      rel=1e-3)
    assert out.temperature / s.temperature == pytest.approx(
        RAYLEIGH[m_out][2] / RAYLEIGH[3.0][2], rel=1e-3)


def test_heat_addition_chokes_exactly_at_t0_star():
    # Rayleigh: the maximum heat addition brings T0 to T0* (M = 1); Anderson MCF section 3.8,
    # T0/T0* = (g+1) M^2 (2 + (g-1) M^2) / (1 + g M^2)^2 (Eq. 3.93; table value 0.6540 at M 3).
    g, m = 1.4, 3.0
    t0_ratio = (g + 1) * m**2 * (2 + (g - 1) * m**2) / (1 + g * m**2) ** 2
    assert t0_ratio == pytest.approx(RAYLEIGH[3.0][0], abs=5e-5)
    s = _state(m)
    q_max = s.cp * s.total_temperature * (1.0 / t0_ratio - 1.0)
    out, choked = heat_addition(s, 0.0, q_max * (1 - 1e-8))
    assert not choked
    assert out.mach == pytest.approx(1.0, abs=2e-3)
    _, choked = heat_addition(s, 0.0, q_max * 1.01)
    assert choked


@settings(max_examples=40, deadline=None)
@given(m=st.floats(1.3, 8.0), dm=st.floats(0.0, 0.05), frac=st.floats(0.0, 0.95))
def test_heat_addition_conserves_mass_momentum_energy(m, dm, frac):
    s = _state(m, gamma=1.3)
    assume(not heat_addition(s, dm, 0.0)[1])  # mass addition alone can choke near M = 1
    # heat up to a fraction of the choking amount at this dm (found by bisection)
    lo, hi = 0.0, 5e7
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if heat_addition(s, dm, mid)[1] else (mid, hi)
    q = frac * lo
    out, choked = heat_addition(s, dm, q)
    assert not choked
    assert out.mass_flux == pytest.approx(s.mass_flux * (1 + dm), rel=1e-10)
    assert out.impulse_flux == pytest.approx(s.impulse_flux, rel=1e-10)
    assert (1 + dm) * out.total_enthalpy == pytest.approx(s.total_enthalpy + q, rel=1e-10)
    assert out.mach >= 1.0 - 1e-9


def test_limiting_phi_closed_form_equals_bisection():
    p = CombustionParameters()
    s = _state(np.array([2.0, 3.0, 4.5]), gamma=1.3, t=np.array([900.0, 700.0, 500.0]))
    lim = limiting_phi(s, 1.0, 1.0, p)
    f, h = p.fuel_air_stoichiometric, p.heating_value * p.combustion_efficiency
    _, below = heat_addition(s, lim * f * (1 - 1e-7), lim * f * h * (1 - 1e-7))
    _, above = heat_addition(s, lim * f * (1 + 1e-6), lim * f * h * (1 + 1e-6))
    assert not below.any() and above.all()


def test_stepped_limiting_phi_brackets_choking():
    p = CombustionParameters(combustor_steps=4)
    s = _state(np.array([2.5, 3.5]), gamma=1.3, t=700.0)
    lim = limiting_phi(s, 1.0, 1.6, p)
    assert not combustor(s, 1.0, 1.6, lim * (1 - 1e-6), p)[1].any()
    assert combustor(s, 1.0, 1.6, lim * (1 + 1e-4), p)[1].all()
    # a diverging stepped combustor accepts more fuel than a constant-area one
    assert np.all(lim > limiting_phi(s, 1.0, 1.0, CombustionParameters()))


def test_isentropic_area_change_matches_table():
    # NACA Report 1135 / Anderson MCF Table A.1, gamma = 1.4: A/A*(2) = 1.6875,
    # A/A*(3) = 4.2346, p/p0: 0.1278 (M 2), 0.02722 (M 3); T/T0: 0.5556, 0.3571.
    s = _state(2.0)
    out, choked = isentropic_area_change(s, 4.2346 / 1.6875)
    assert not choked
    assert out.mach == pytest.approx(3.0, rel=2e-4)
    assert out.pressure / s.pressure == pytest.approx(0.02722 / 0.1278, rel=1e-3)
    assert out.temperature / s.temperature == pytest.approx(0.3571 / 0.5556, rel=1e-3)
    assert out.total_temperature == pytest.approx(s.total_temperature, rel=1e-12)
    # contraction below A*: the duct chokes (reported, sonic exit)
    out, choked = isentropic_area_change(s, 0.5)
    assert choked and out.mach == pytest.approx(1.0)


@settings(max_examples=40, deadline=None)
@given(m=st.floats(1.2, 8.0), frac=st.floats(0.0, 0.999), g=st.floats(1.2, 1.4))
def test_heat_addition_agrees_with_rayleigh_relations(m, frac, g):
    # dm = 0: the step is Rayleigh flow; compare with the closed-form Rayleigh relations of
    # hypergap.gasdynamics (Shapiro 1953 ch. 8, independent implementation)
    s = _state(m, gamma=g)
    r1 = rayleigh_ratios(m, g)
    t0_ratio_out = r1.total_temperature_ratio + frac * (1.0 - r1.total_temperature_ratio)
    q = s.cp * s.total_temperature * (t0_ratio_out / r1.total_temperature_ratio - 1.0)
    out, choked = heat_addition(s, 0.0, q)
    m_ref = rayleigh_mach_from_total_temperature_ratio(t0_ratio_out, g, supersonic=True)
    assert not choked
    assert out.mach == pytest.approx(m_ref, rel=1e-7, abs=1e-7)
    r2 = rayleigh_ratios(m_ref, g)
    assert out.pressure / s.pressure == pytest.approx(
        r2.pressure_ratio / r1.pressure_ratio, rel=1e-7)


@settings(max_examples=40, deadline=None)
@given(st.floats(1.5, 5.0), st.floats(400.0, 1200.0), st.floats(1.0, 2.5),
       st.integers(2, 8))
def test_stepped_limit_lies_in_its_closed_form_bracket_and_equals_bisection(mach, t, ratio,
                                                                            steps):
    """The stepped combustor's choking phi lies in [phi_1, n phi_1], phi_1 the closed-form
    single-step limit at the entry state (the first of n steps burns phi / n there, so it
    chokes exactly at n phi_1: Shapiro 1953 ch. 8 with the module's quadratic), and it is the
    root of the smallest step margin to 1e-10 relative: an independent bisection of
    ``combustor``'s choking flag (60 halvings from [0, 50]) lands on the same phi."""
    p = CombustionParameters(combustor_steps=steps)
    s = _state(np.array(mach), gamma=1.3, t=t)
    lim = float(limiting_phi(s, 1.0, ratio, p))
    one = float(limiting_phi(s, 1.0, 1.0, CombustionParameters(combustor_steps=1)))
    assume(lim < 50.0)
    assert one * (1 - 1e-12) <= lim <= steps * one * (1 + 1e-9)
    lo, hi = 0.0, 50.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if combustor(s, 1.0, ratio, np.array(mid), p)[1]:
            hi = mid
        else:
            lo = mid
    assert lim == pytest.approx(lo, rel=1e-10)
