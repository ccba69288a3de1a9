"""Local corridor correction: C1 window, analytic derivatives, a known case, model-file format 3."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate.correction import (
    LocalCorrection,
    fit_correction,
    smooth_plateau,
    total_degree_powers,
)
from hypergap.surrogate.modelfile import (
    FORMAT_CORRECTION,
    ModelFile,
    dumps_model_file,
    loads_model_file,
)
from hypergap.surrogate.polynomial import Polynomial
from hypergap.validation import InputError
from hypergap.vocabulary import VehicleConstants

VEHICLE = VehicleConstants(mass=40000.0, pitch_inertia=2e6, reference_area=160.0,
                           reference_length=30.0, capture_area=6.0, thrust_offset=1.0)
CENTER = np.array([0.012, 0.17, 7.15, 0.5, 25_000.0])
HALF = np.array([0.004, 0.02, 0.75, 0.1, 1800.0])
RAMP = np.array([0.03, 0.12, 1.1, 0.24, 2200.0])


def _shock_on_lip(x):
    """A thrust-coefficient-like function with a local feature the global fit misses: a
    smoothed slope break in Mach at M = 7.15 (as the shock-on-lip kink, width 0.2), plus
    smooth dependence on the other variables.  Returns value (n,) and exact gradient (n, 5)."""
    a, d, m, p, h = x.T
    s = np.sqrt((m - 7.15) ** 2 + 0.2**2)
    v = 0.4 - 0.05 * (m - 7.0) + 0.03 * s + 2.0 * a + 0.5 * p - 1e-5 * (h - 25e3) + 0.1 * d
    g = np.stack([np.full_like(a, 2.0), np.full_like(a, 0.1), -0.05 + 0.03 * (m - 7.15) / s,
                  np.full_like(a, 0.5), np.full_like(a, -1e-5)], axis=-1)
    return v, g


def _corridor(mach):
    """A 1-D flight corridor through the five variables, parametrized by Mach."""
    t = (mach - 6.5) / 1.3
    return np.stack([0.010 + 0.004 * t, 0.16 + 0.02 * t, mach, 0.42 + 0.15 * t,
                     23_500.0 + 3000.0 * t], axis=-1)


def test_smooth_plateau_is_c1_with_the_exact_end_values():
    """The cubic smoothstep S(t) = 3t^2 - 2t^3 has S(0) = 0, S(1) = 1, S'(0) = S'(1) = 0
    (cubic Hermite interpolation): the window is 1 on the plateau, 0 beyond the ramps, and
    value and slope are continuous at the four knots."""
    c, a, r = 2.0, 0.5, 0.25
    w, dw = smooth_plateau(np.array([1.0, 1.6, 2.0, 2.4, 2.8, 3.0]), c, a, r)
    np.testing.assert_allclose(w, [0.0, 1.0, 1.0, 1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(dw, 0.0, atol=1e-15)
    eps = 1e-7  # one-sided limits at the knots 1.25, 1.5, 2.5, 2.75
    for knot in (c - a - r, c - a, c + a, c + a + r):
        lo, dlo = smooth_plateau(knot - eps, c, a, r)
        hi, dhi = smooth_plateau(knot + eps, c, a, r)
        assert abs(lo - hi) < 1e-6 and abs(dlo - dhi) < 1e-5  # O(eps / r^2) of the slope
    # mid-ramp: S(1/2) = 1/2 and |w'| = 1.5 / r there
    w, dw = smooth_plateau(c + a + 0.5 * r, c, a, r)
    assert w == pytest.approx(0.5, abs=1e-12) and dw == pytest.approx(-1.5 / r, rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-2.5, 2.5), min_size=5, max_size=5), st.integers(0, 2**32 - 1))
def test_gradient_is_the_derivative_of_the_value(u, seed):
    """Analytic gradient of w(x) Q(u) against central differences (step 1e-6 of each scale;
    truncation error O(h^2 Q''') well below the 1e-6 relative tolerance), anywhere: on the
    plateau, in the ramps and beyond."""
    rng = np.random.default_rng(seed)
    P = total_degree_powers(3, 1, ("mach",))
    corr = LocalCorrection(CENTER, HALF, RAMP, {"CT": Polynomial(rng.normal(size=len(P)), P)})
    x = CENTER + np.asarray(u) * (HALF + RAMP) / 2.5
    g = corr.gradient("CT", *x)
    fd = np.empty(5)
    for j in range(5):
        h = 1e-6 * (HALF[j] + RAMP[j])
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        fd[j] = (corr.evaluate("CT", *xp) - corr.evaluate("CT", *xm)) / (2 * h)
    # the window is C1, not C2: at a knot w'' jumps by up to 6/r^2, so the central difference
    # may be off by h (6 |Q| / r^2 + 3 |dQ/dx| / r) there (and by O(h^2) elsewhere)
    q = corr.coefficients["CT"]
    u_x = (x - CENTER) / HALF
    qv, qg = abs(float(q.evaluate(*u_x))), np.abs(q.gradient(*u_x)) / HALF
    step = 1e-6 * (HALF + RAMP)
    atol = 2.0 * step * (6.0 * qv / RAMP**2 + 3.0 * qg / RAMP) + 1e-12
    atol = float(np.max(atol))  # one absolute floor for the five components
    np.testing.assert_allclose(g, fd, rtol=1e-6, atol=atol)
    assert np.all(corr.gradient("CL", *x) == 0.0)  # no correction of CL: zero by construction


def test_correction_recovers_value_and_slope_along_the_corridor_and_is_local():
    """Known case: a global quadratic in Mach fitted over Mach 5-10.5 misses the slope break
    of :func:`_shock_on_lip`; the correction fitted to value and gradient residuals at 24
    corridor points matches the function at the 23 points midway between them to 2.5e-3 in
    value and 1.2e-2 in dCT/dMach, at least 5x and 2x better than the global fit (a cubic in
    Mach resolves the smoothed break, whose slope changes by 0.06 over 0.4 Mach, only to about
    this accuracy), and leaves the global fit exactly unchanged outside the window."""
    from hypergap.surrogate.candidates import CandidateSet
    from hypergap.surrogate.fitting import Selection, fit_polynomial

    rng = np.random.default_rng(3)
    lo = np.array([-0.02, -0.2, 5.0, 0.0, 20e3])
    hi = np.array([0.12, 0.45, 10.5, 1.2, 31e3])
    X = lo + (hi - lo) * rng.random((400, 5))
    y, _ = _shock_on_lip(X)
    powers = np.array([[0, 0, 0, 0, 0], [1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0],
                       [0, 0, 0, 1, 0], [0, 0, 0, 0, 1], [0, 0, 2, 0, 0]])
    fit = fit_polynomial(X, y, candidates=CandidateSet(powers), selection=Selection.ALL,
                         validation=0.2, bounds=np.stack([lo, hi], 1))
    glob = fit.polynomial
    m_fit = np.linspace(6.5, 7.8, 24)
    m_judge = 0.5 * (m_fit[1:] + m_fit[:-1])  # distinct from the fitted points
    xc = _corridor(m_fit)
    v, g = _shock_on_lip(xc)
    resid = {"CT": (v - glob.evaluate(*xc.T), g - glob.gradient(*xc.T))}
    width = hi - lo
    corr = fit_correction(xc, resid, half_width=0.5 * (xc.max(0) - xc.min(0)) + 0.02 * width,
                          ramp=0.2 * width, degree=3, transverse_degree=1, along=("mach",))
    xj = _corridor(m_judge)
    vj, gj = _shock_on_lip(xj)
    v_corr = glob.evaluate(*xj.T) + corr.evaluate("CT", *xj.T)
    g_corr = glob.gradient(*xj.T) + corr.gradient("CT", *xj.T)
    slope_err_global = np.max(np.abs(glob.gradient(*xj.T)[:, 2] - gj[:, 2]))
    slope_err = np.max(np.abs(g_corr[:, 2] - gj[:, 2]))
    assert slope_err_global > 0.02  # the global fit misses the slope break
    assert slope_err < 1.2e-2 and slope_err < 0.5 * slope_err_global   # measured 0.0095
    value_err_global = np.max(np.abs(glob.evaluate(*xj.T) - vj))       # measured 0.0133
    assert np.max(np.abs(v_corr - vj)) < min(2.5e-3, 0.2 * value_err_global)  # 0.00175
    # the partials across the corridor stay within 6 % (measured 1-4.7 %; the global fit's
    # 0.3-1 %): a least-squares trade of a little of the small delta_e slope for the Mach one
    np.testing.assert_allclose(g_corr[:, [0, 1, 3, 4]], gj[:, [0, 1, 3, 4]], rtol=0.06)
    # outside the window (beyond plateau + ramp in Mach) the correction is 0 by construction
    far = _corridor(np.array([5.2, 9.9, 10.4]))
    np.testing.assert_allclose(corr.evaluate("CT", *far.T), 0.0, atol=1e-300)
    np.testing.assert_allclose(corr.gradient("CT", *far.T), 0.0, atol=1e-300)


def test_fit_refuses_points_off_the_plateau_and_bad_settings():
    xc = _corridor(np.linspace(6.5, 7.8, 8))
    resid = {"CT": (np.zeros(8), np.zeros((8, 5)))}
    with pytest.raises(InputError, match="outside the plateau"):
        fit_correction(xc, resid, half_width=HALF * 0.1, ramp=RAMP, center=CENTER)
    with pytest.raises(InputError, match="degree"):
        fit_correction(xc, resid, half_width=HALF * 2, ramp=RAMP, degree=-1)
    with pytest.raises(InputError, match="along"):
        fit_correction(xc, resid, half_width=HALF * 2, ramp=RAMP, along=("speed",))
    with pytest.raises(InputError, match=r"correction.ramp.mach = 0.0 is outside"):
        LocalCorrection(CENTER, HALF, [0.1, 0.1, 0.0, 0.1, 1.0])
    with pytest.raises(InputError, match="half_width"):
        LocalCorrection(CENTER, [np.nan] * 5, RAMP)


def _model(correction=None):
    cl = Polynomial.from_terms([(0.01, {}), (2.5, {"alpha": 1}), (18.0, {"alpha": 1,
                                                                           "mach": -1})])
    cd = Polynomial.from_terms([(0.0066, {}), (6.3, {"alpha": 2})])
    cm = Polynomial.from_terms([(-0.17, {"delta_e": 1})])
    ct = Polynomial.from_terms([(0.05, {}), (1.4e-6, {"altitude": 1, "phi": 1})])
    return ModelFile(name="corrected", vehicle=VEHICLE,
                     coefficients={"CL": cl, "CD": cd, "Cm": cm, "CT": ct},
                     domain={"mach": (5.0, 10.5)}, correction=correction)


def _correction(seed=0):
    rng = np.random.default_rng(seed)
    P = total_degree_powers(3, 1, ("mach",))
    return LocalCorrection(CENTER, HALF, RAMP, {
        "CT": Polynomial(rng.normal(size=len(P)) * 1e-2, P),
        "Cm": Polynomial(rng.normal(size=3) * 1e-4, P[:3])})


def test_model_file_round_trip_with_correction_is_exact():
    """Format 3 writes the [correction] table; reading it back gives the same model bit for
    bit (repr floats), and the model's value and gradient include the correction."""
    m = _model(_correction())
    text = dumps_model_file(m)
    assert text.startswith(f'format = "{FORMAT_CORRECTION}"') and "[correction]" in text
    back = loads_model_file(text, "c.toml")
    assert back == m
    meta, arrays = m.to_record()
    assert ModelFile.from_record(meta, arrays) == m
    x = CENTER + 0.3 * HALF
    plain = _model()
    d_ct = m.evaluate(*x).CT - plain.evaluate(*x).CT
    assert d_ct == pytest.approx(float(m.correction.evaluate("CT", *x)), rel=1e-12)
    np.testing.assert_allclose(m.gradient(*x)[3] - plain.gradient(*x)[3],
                               m.correction.gradient("CT", *x), rtol=1e-10, atol=1e-14)
    # without a correction the file stays format 2
    assert dumps_model_file(plain).startswith('format = "hypergap-model/2"')


def test_correction_needs_format_3_and_is_validated():
    text = dumps_model_file(_model(_correction()))
    old = text.replace(FORMAT_CORRECTION, "hypergap-model/2", 1)
    with pytest.raises(InputError, match=r'\[correction\] needs format = "hypergap-model/3"'):
        loads_model_file(old, "c.toml")
    line = next(ln for ln in text.splitlines() if ln.startswith("ramp = "))
    with pytest.raises(InputError, match="correction.ramp must be an inline table"):
        loads_model_file(text.replace(line, "ramp = { alpha = 0.1 }"), "c.toml")
    with pytest.raises(InputError, match="unknown key 'CY'"):
        loads_model_file(text.replace("[[correction.CT]]", "[[correction.CY]]", 1), "c.toml")
    neg = text.replace("[[correction.Cm]]\nc = ", "[[correction.Cm]]\npowers = { mach = -1 }\n"
                       "c = ", 1)
    with pytest.raises(InputError, match="correction.Cm"):
        loads_model_file(neg, "c.toml")
    bad = line.replace("alpha = ", "alpha = -", 1)
    with pytest.raises(InputError, match=r"^c.toml:\d+: .*correction.ramp.alpha"):
        loads_model_file(text.replace(line, bad), "c.toml")


def test_version_1_and_2_files_still_load():
    """Files written before the correction (formats 1 and 2) load unchanged, no correction."""
    two = dumps_model_file(_model())
    m2 = loads_model_file(two)
    assert m2.correction is None and m2 == _model()
    one = two.replace("hypergap-model/2", "hypergap-model/1", 1)
    assert loads_model_file(one) == _model()
    replaced = dataclasses.replace(_model(_correction()), correction=None)
    assert replaced == _model()
