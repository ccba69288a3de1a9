"""The term selection's batched least-squares updates against one fresh solve per candidate.

References: adding or deleting one column of a least-squares problem changes its solution by
the rank-one updates of Golub & Van Loan, *Matrix Computations*, 4th ed., sections 5.2 and
6.5 (QR of the kept columns; the deleted column's coefficient removed through
``M = (R^T R)^-1``).  The reference is :meth:`TermSelector.sse` (``numpy.linalg.lstsq`` on the
equilibrated columns, one call per candidate), the implementation the selection used before the
batched one; both solve the same problems, so they agree to rounding (relative 1e-9: the
equilibrated design matrices here have condition numbers below ~1e4, and each solve's relative
error is ~eps x cond ~ 1e-12) and select the same terms.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.surrogate import fitting
from hypergap.surrogate.candidates import aero_candidates, thrust_candidates
from hypergap.surrogate.fitting import Selection, fit_polynomial
from hypergap.surrogate.polynomial import monomial_matrix
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.surrogate.term_selection import ReferenceSelector, TermSelector

DEG = np.pi / 180
BOUNDS = np.array([[-DEG, 7 * DEG], [-10 * DEG, 25 * DEG], [5.5, 10.5], [0.0, 1.2],
                   [22000.0, 31000.0]])
X = latin_hypercube(300, BOUNDS, seed=3, n_outer=2).points
XV = latin_hypercube(90, BOUNDS, seed=4, n_outer=2).points
SCALE = np.max(np.abs(BOUNDS), axis=1)


def _response(x, seed):
    """A smooth response outside every candidate span (exp, sin, 1/(M + c)), with noise."""
    rng = np.random.default_rng(seed)
    a, d, m, p, h = x.T
    c = rng.uniform(0.5, 2.0, 6)
    y = (c[0] * np.sin(3 * a + c[1] * d) + c[2] / (m + c[3]) + c[4] * p * np.exp(-a)
         + c[5] * 1e-4 * h * p * a)
    return y + 1e-4 * rng.standard_normal(y.size)


def _selector(seed, cands):
    P = cands.powers
    yt, yv = _response(X, seed), _response(XV, seed)
    return TermSelector(monomial_matrix(P, X / SCALE), yt, monomial_matrix(P, XV / SCALE),
                             yv, P, limit=cands.n_terms, target_vaf=100.0)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 12))
def test_added_and_dropped_errors_match_one_solve_per_candidate(seed, k):
    cands = thrust_candidates()
    rng = np.random.default_rng(seed)
    sel = _selector(seed, cands)
    sel.chosen = [int(t) for t in rng.choice(cands.n_terms, size=k, replace=False)]
    pool = [t for t in range(cands.n_terms) if t not in sel.chosen]
    ref = np.array([sel.sse(sel.chosen + [t]) for t in pool])
    np.testing.assert_allclose(sel.sse_added(pool), ref, rtol=1e-9, atol=0.0)
    if k >= 2:
        ref_drop = np.array([sel.sse([u for u in sel.chosen if u != t]) for t in sel.chosen])
        np.testing.assert_allclose(sel.sse_dropped(), ref_drop, rtol=1e-9, atol=0.0)


def test_a_column_in_the_span_of_the_chosen_ones_changes_nothing():
    """lstsq's minimum-norm solution of a rank-deficient problem fits exactly as the
    independent columns alone: the batched update must not divide by the (zero) residual."""
    rng = np.random.default_rng(0)
    A = rng.standard_normal((50, 3))
    A = np.column_stack([A, A[:, 0] - 2.0 * A[:, 1]])
    Av = rng.standard_normal((20, 3))
    Av = np.column_stack([Av, Av[:, 0] - 2.0 * Av[:, 1]])
    y, yv = rng.standard_normal(50), rng.standard_normal(20)
    sel = TermSelector(A, y, Av, yv, np.zeros((4, 5), int), limit=4, target_vaf=100.0)
    sel.chosen = [0, 1]
    errs = sel.sse_added([2, 3])
    assert errs[1] == pytest.approx(sel.sse([0, 1]), rel=1e-12)
    assert errs[0] == pytest.approx(sel.sse([0, 1, 2]), rel=1e-9)


@pytest.mark.parametrize("selection", [Selection.RANKED, Selection.GREEDY])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_same_terms_are_selected_as_with_one_solve_per_candidate(monkeypatch, selection,
                                                                     seed):
    cands = aero_candidates() if seed % 2 else thrust_candidates()
    kw = dict(candidates=cands, ranking=[0, 2, 1, 3, 4], target_vaf=100.0,
              validation=(XV, _response(XV, seed)), selection=selection, max_terms=20,
              min_improvement=1e-3, bounds=BOUNDS)
    fast = fit_polynomial(X, _response(X, seed), **kw)
    monkeypatch.setattr(fitting, "TermSelector", ReferenceSelector)
    ref = fit_polynomial(X, _response(X, seed), **kw)
    assert fast.terms == ref.terms
    assert [(s.term, s.accepted) for s in fast.history] == \
        [(s.term, s.accepted) for s in ref.history]
    # the final coefficients come from the same solver on the same columns
    np.testing.assert_allclose(fast.polynomial.coefficients, ref.polynomial.coefficients,
                               rtol=1e-12, atol=0.0)
    assert len(fast.terms) >= 5   # a selection with something to choose
