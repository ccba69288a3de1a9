"""Polynomial fits recover exact polynomials; metrics against hand-computed values.

References: least squares reproduces any function inside the span of its basis exactly (to
rounding; Golub & Van Loan, Matrix Computations, 4th ed., sec. 5.3), so a noise-free polynomial
with Mach^-1 terms must come back to ~1e-10 relative.  Metric definitions: Liu et al. (2023),
section 2.3 (VAF, RMSE, MSR), R^2 and bias the textbook definitions.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate.candidates import (
    DEFAULT_CANDIDATES,
    PAPER_EQ20,
    PAPER_EQ20_ADDITIVE_H,
    CandidateSet,
    aero_candidates,
    thrust_candidates,
)
from hypergap.surrogate.fitting import FitMethod, Selection, fit_polynomial, order_by_ranking
from hypergap.surrogate.metrics import fit_metrics
from hypergap.surrogate.polynomial import Polynomial
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.validation import InputError

DEG = np.pi / 180
BOUNDS = np.array([[-DEG, 7 * DEG], [-10 * DEG, 25 * DEG], [5.5, 10.5], [0.0, 1.2],
                   [22000.0, 31000.0]])
X = latin_hypercube(300, BOUNDS, seed=1, n_outer=5).points
XV = latin_hypercube(80, BOUNDS, seed=2, n_outer=5).points

# Paper-like structures with made-up coefficients (the paper's numbers lost their signs).
CL_TRUE = Polynomial.from_terms([
    (0.0182, {}), (2.5138, {"alpha": 1}), (0.5255, {"delta_e": 1}), (0.3347, {"mach": -1}),
    (17.9879, {"alpha": 1, "mach": -1}), (2.4639, {"delta_e": 1, "mach": -1}),
    (0.2754, {"delta_e": 2}), (-3.4, {"mach": -2}), (0.0324, {"phi": 1})])
CT_TRUE = Polynomial.from_terms([
    (1.0771, {}), (-0.2034, {"mach": 1}), (1.7564, {"alpha": 1}),
    (-0.2389, {"alpha": 1, "mach": 1}), (-5.1418, {"alpha": 2}), (0.0096, {"mach": 2}),
    (1.5e-6, {"altitude": 1, "phi": 1}), (-0.5e-6, {"altitude": 1, "phi": 1, "mach": 1}),
    (2.0e-6, {"altitude": 1, "phi": 1, "alpha": 2})])


def _coef_map(p):
    return {tuple(r): c for r, c in zip(p.powers.tolist(), p.coefficients)}


@pytest.mark.parametrize("truth,cands", [(CL_TRUE, PAPER_EQ20["CL"]),
                                         (CT_TRUE, DEFAULT_CANDIDATES["CT"])])
@pytest.mark.parametrize("method", list(FitMethod))
def test_all_terms_recover_exact_polynomial(truth, cands, method):
    f = fit_polynomial(X, truth.evaluate(*X.T), candidates=cands, selection=Selection.ALL,
                       validation=(XV, truth.evaluate(*XV.T)), method=method)
    got, want = _coef_map(f.polynomial), _coef_map(truth)
    scale = np.max(np.abs(BOUNDS), axis=1)
    for row, c in got.items():
        size = abs(c) * np.prod(scale ** np.array(row, dtype=float))   # term magnitude
        ref = want.get(row, 0.0) * np.prod(scale ** np.array(row, dtype=float))
        assert abs(size * np.sign(c) - ref) <= 1e-9 * max(1.0, abs(ref)), row
    assert f.metrics.vaf == pytest.approx(100.0, abs=1e-10)
    assert f.metrics.msr < 1e-10


def test_ranked_selection_recovers_exactly_and_stays_small():
    f = fit_polynomial(X, CL_TRUE.evaluate(*X.T), candidates=aero_candidates(),
                       ranking=[0, 1, 2, 3, 4], target_vaf=100.0,
                       validation=(XV, CL_TRUE.evaluate(*XV.T)))
    assert f.metrics.msr < 1e-10
    assert f.polynomial.n_terms <= CL_TRUE.n_terms + 3
    assert set(CL_TRUE.terms[i].monomial_text() for i in range(CL_TRUE.n_terms)) <= set(f.terms)
    assert f.target_met
    # a looser target stops early with fewer terms
    g = fit_polynomial(X, CL_TRUE.evaluate(*X.T), candidates=aero_candidates(),
                       ranking=[0, 1, 2, 3, 4], target_vaf=99.0, validation=0.25)
    assert g.polynomial.n_terms < f.polynomial.n_terms and g.metrics.vaf >= 99.0
    assert [s.accepted for s in g.history].count(True) == g.polynomial.n_terms


def test_greedy_selection_exact():
    f = fit_polynomial(X, CT_TRUE.evaluate(*X.T), candidates=thrust_candidates(),
                       selection=Selection.GREEDY, target_vaf=100.0,
                       validation=(XV, CT_TRUE.evaluate(*XV.T)))
    assert f.metrics.msr < 1e-10


def test_fitted_gradient_matches_truth():
    f = fit_polynomial(X, CL_TRUE.evaluate(*X.T), candidates=PAPER_EQ20["CL"],
                       selection=Selection.ALL, validation=0.2)
    np.testing.assert_allclose(f.polynomial.gradient(*XV.T), CL_TRUE.gradient(*XV.T),
                               rtol=1e-8, atol=1e-10)


def test_order_by_ranking_puts_top_variable_first():
    c = CandidateSet.from_terms([{"altitude": 1}, {"mach": -1}, {}, {"alpha": 1, "mach": -1},
                                 {"alpha": 1}])
    order = order_by_ranking(c, [0, 2, 1, 3, 4])
    assert [c.names[i] for i in order] == ["1", "alpha", "mach^-1", "alpha*mach^-1", "altitude"]
    with pytest.raises(InputError):
        order_by_ranking(c, [0, 0])


def test_nonfinite_rows_dropped_and_counted():
    y = CL_TRUE.evaluate(*X.T)
    y[[3, 7]] = np.nan
    f = fit_polynomial(X, y, candidates=PAPER_EQ20["CL"], selection=Selection.ALL,
                       validation=(XV, CL_TRUE.evaluate(*XV.T)))
    assert f.n_dropped == 2 and f.metrics.msr < 1e-10


def test_paper_presets_have_the_eq20_structure():
    assert PAPER_EQ20["CL"].names == ("1", "alpha", "delta_e", "mach^-1", "alpha*mach^-1",
                                      "delta_e*mach^-1", "delta_e^2", "mach^-2", "phi")
    assert len(PAPER_EQ20["CD"]) == 9 and len(PAPER_EQ20["Cm"]) == 10
    assert len(PAPER_EQ20["CT"]) == 12 and "alpha^2*phi*altitude" in PAPER_EQ20["CT"].names
    assert "altitude" in PAPER_EQ20_ADDITIVE_H["CT"].names


def test_metrics_against_hand_values():
    y = np.array([1.0, 2.0, 3.0, 4.0])
    yh = np.array([1.5, 2.0, 2.0, 4.0])
    m = fit_metrics(y, yh)
    # ||r||^2 = 0.25 + 1 = 1.25, ||y||^2 = 30, SS_tot = 5
    assert m.vaf == pytest.approx((1 - 1.25 / 30) * 100, rel=1e-15)
    assert m.rmse == pytest.approx(np.sqrt(1.25 / 4), rel=1e-15)
    assert m.msr == 1.0
    assert m.r2 == pytest.approx(1 - 1.25 / 5, rel=1e-15)
    assert m.bias == pytest.approx(-0.5 / 4, rel=1e-15)
    assert m.n == 4
    z = fit_metrics([0.0, 0.0], [0.0, 0.0])
    assert z.vaf == 100.0 and z.r2 == 1.0
    assert fit_metrics([1.0, 1.0], [1.0, 2.0]).r2 == -np.inf
    with pytest.raises(InputError):
        fit_metrics([1.0], [np.nan])


def test_bad_input():
    with pytest.raises(InputError, match="X"):
        fit_polynomial(X[:, :3], X[:, 0], candidates=aero_candidates())
    with pytest.raises(InputError, match="Mach must be > 0"):
        Xb = X.copy()
        Xb[0, 2] = 0.0
        fit_polynomial(Xb, X[:, 0], candidates=aero_candidates())
    with pytest.raises(InputError, match="only mach may have negative"):
        CandidateSet.from_terms([{"alpha": -1}])


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 50), st.integers(0, 2**31 - 1), st.floats(0.1, 10.0))
def test_metric_invariants(n, seed, k):
    rng = np.random.default_rng(seed)
    y = rng.standard_normal(n) + 1.0
    yh = y + 0.1 * rng.standard_normal(n)
    m = fit_metrics(y, yh)
    assert m.vaf <= 100.0 and m.r2 <= 1.0 and m.msr >= m.rmse * (1 - 1e-12) >= 0.0
    s = fit_metrics(k * y, k * yh)                  # VAF and R^2 are scale invariant
    assert s.vaf == pytest.approx(m.vaf, rel=1e-10, abs=1e-10)
    assert s.rmse == pytest.approx(k * m.rmse, rel=1e-12)
    assert fit_metrics(y, y).vaf == 100.0


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_random_polynomials_in_the_candidate_span_come_back(seed):
    rng = np.random.default_rng(seed)
    cands = thrust_candidates()
    pick = np.sort(rng.choice(cands.n_terms, size=int(rng.integers(1, 12)), replace=False))
    scale = np.max(np.abs(BOUNDS), axis=1)
    # coefficients of O(1) terms in the scaled variables
    c = rng.uniform(-2.0, 2.0, pick.size) / np.prod(scale ** cands.powers[pick].astype(float),
                                                    axis=1)
    truth = Polynomial(c, cands.powers[pick])
    f = fit_polynomial(X, truth.evaluate(*X.T), candidates=cands, selection=Selection.ALL,
                       validation=(XV, truth.evaluate(*XV.T)))
    assert f.metrics.msr <= 1e-9 * max(1.0, float(np.abs(truth.evaluate(*XV.T)).max()))


# -- gradient-enhanced (Hermite) least squares, issue #16 ---------------------------------------
from hypergap.surrogate.fitting import GradientData  # noqa: E402
from hypergap.surrogate.gradient_fit import gradient_enhanced_fit  # noqa: E402
from hypergap.surrogate.polynomial import monomial_gradient_matrix  # noqa: E402


@settings(max_examples=25, deadline=None)
@given(st.integers(min_value=0, max_value=10_000))
def test_monomial_gradient_matrix_sums_to_the_exact_polynomial_gradient(seed):
    """sum_t c_t d(m_t)/dx_j equals Polynomial.gradient (the power rule, term by term; both
    exact), for random coefficients of the paper-like CL structure with Mach^-1, Mach^-2."""
    rng = np.random.default_rng(seed)
    c = rng.normal(size=CL_TRUE.n_terms)
    poly = Polynomial(c, CL_TRUE.powers)
    D = monomial_gradient_matrix(CL_TRUE.powers, XV)
    np.testing.assert_allclose(D @ c, poly.gradient(*XV.T), rtol=1e-10,
                               atol=1e-12 * np.max(np.abs(c)))


def _selected_fit(truth, X_train):
    y = truth.evaluate(*X_train.T)
    return fit_polynomial(X_train, y, candidates=CandidateSet(truth.powers),
                          selection=Selection.ALL, validation=(XV, truth.evaluate(*XV.T)),
                          bounds=BOUNDS)


def test_gradient_enhanced_fit_reproduces_a_polynomial_and_its_derivatives():
    """Noise-free values and exact partials of a polynomial in the span of the terms: the
    weighted least squares has a zero residual at the true coefficients, so the fit must
    return them (Golub & Van Loan sec. 5.3; Roderick, Anitescu & Fischer 2010, Hermite
    regression), values and gradients to ~1e-9 relative."""
    base = _selected_fit(CL_TRUE, X)
    pts = XV[:20]
    data = GradientData(pts, CL_TRUE.evaluate(*pts.T), CL_TRUE.gradient(*pts.T))
    for w in (0.0, 0.3, 10.0):
        g = gradient_enhanced_fit(base, X, CL_TRUE.evaluate(*X.T), data, weight=w,
                                  validation=(XV, CL_TRUE.evaluate(*XV.T)), target_vaf=99.9)
        assert g.terms == base.terms
        np.testing.assert_allclose(g.polynomial.coefficients, CL_TRUE.coefficients,
                                   rtol=1e-8, atol=1e-10)
        probe = X[:50]
        np.testing.assert_allclose(g.polynomial.gradient(*probe.T), CL_TRUE.gradient(*probe.T),
                                   rtol=1e-8, atol=1e-9)
        assert g.metrics.vaf == pytest.approx(100.0, abs=1e-8) and g.target_met


def test_gradient_rows_identify_what_values_alone_cannot():
    """p = 0.3 + 2 alpha - 0.5 delta_e with every training point at alpha = delta_e = 0: the
    values fix only the constant; the exact partials at one point fix the slopes (Hermite
    interpolation, Davis, Interpolation and Approximation, 1963, ch. 2)."""
    truth = Polynomial.from_terms([(0.3, {}), (2.0, {"alpha": 1}), (-0.5, {"delta_e": 1})])
    Xz = X.copy()
    Xz[:, :2] = 0.0
    base = fit_polynomial(Xz, truth.evaluate(*Xz.T), candidates=CandidateSet(truth.powers),
                          selection=Selection.ALL, validation=(XV, truth.evaluate(*XV.T)),
                          bounds=BOUNDS)
    assert base.metrics.vaf < 99.0  # the slopes are not identified by the values
    one = XV[:1]
    data = GradientData(one, truth.evaluate(*one.T), truth.gradient(*one.T))
    g = gradient_enhanced_fit(base, Xz, truth.evaluate(*Xz.T), data, weight=1.0,
                              validation=(XV, truth.evaluate(*XV.T)), target_vaf=99.9)
    np.testing.assert_allclose(g.polynomial.coefficients, truth.coefficients, rtol=1e-9,
                               atol=1e-12)


def test_gradient_data_checks_shapes_and_drops_non_finite_rows():
    g = np.zeros((3, 5))
    g[1, 2] = np.nan
    data = GradientData(XV[:3], np.ones(3), g)
    assert data.n_points == 2
    with pytest.raises(InputError, match="gradient_data"):
        GradientData(XV[:3], np.ones(2), np.zeros((3, 5)))
    base = _selected_fit(CL_TRUE, X)
    with pytest.raises(InputError, match="weight"):
        gradient_enhanced_fit(base, X, CL_TRUE.evaluate(*X.T), data, weight=np.nan,
                              validation=(XV, CL_TRUE.evaluate(*XV.T)), target_vaf=99.9)
