"""Gradient-enhanced refit of a selected polynomial (values and partial derivatives).

The term structure and scaling of a :class:`~hypergap.surrogate.fitting.PolynomialFit` are
kept; only the coefficients change (Roderick, Anitescu & Fischer 2010, *Nucl. Sci. Eng.* 164,
122-139: polynomial regression with derivative information).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.surrogate.fitting import GradientData, PolynomialFit, finite_rows, fit_terms
from hypergap.surrogate.metrics import fit_metrics
from hypergap.surrogate.polynomial import monomial_gradient_matrix, monomial_matrix
from hypergap.validation import check_array, check_range
from hypergap.vocabulary import VARIABLES

__all__ = ["gradient_enhanced_fit"]

_N_VAR = len(VARIABLES)


@single_blas_threaded
def gradient_enhanced_fit(fit: PolynomialFit, X, y, data: GradientData, *, weight: float,
                          validation: tuple, target_vaf: float) -> PolynomialFit:
    """Refit the selected terms of ``fit`` to values and derivatives (Hermite least squares).

    The coefficients minimize, in the scaled variables ``s = x / f`` of ``fit``,

    ``sum_i (p(s_i) - y_i)^2 + w^2 sum_k [(p(s_k) - y_k)^2 + sum_j (dp/ds_j(s_k) - f_j g_kj)^2]``

    over the training points i and the points k of ``data`` (gradient-enhanced polynomial
    regression: Roderick, Anitescu & Fischer 2010, *Nucl. Sci. Eng.* 164, 122-139, their
    "polynomial regression with derivative information"), with
    ``w^2 = weight * n / (6 m)``: ``weight`` is the share of the derivative rows relative to
    the ``n`` value rows (6 rows per point of ``data``: value and five partials).  The term
    structure is kept, so the model-file format does not change.

    Parameters
    ----------
    fit : PolynomialFit
        The fit whose terms (``fit.selected``) and scaling (``fit.scale``) are kept.
    X, y : array_like
        Its training points (n, 5) and responses (n,); non-finite rows are dropped.
    data : GradientData
        Values and partial derivatives of the original model.
    weight : float
        Relative weight of ``data``, >= 0 (0 reproduces the plain least-squares fit).
    validation : (X_val, y_val)
        Held-out points for the metrics.
    target_vaf : float
        Held-out VAF target [%] (``target_met``).

    Returns
    -------
    PolynomialFit
        Same terms and history; new coefficients, metrics and condition number.
    """
    w2 = check_range("weight", weight, 0.0, None)
    X = check_array("X", X, ndim=2)
    y = np.asarray(y, dtype=float).reshape(-1)
    X, y, _ = finite_rows(X, y)
    Xv, yv, _ = finite_rows(check_array("validation X", validation[0], ndim=2),
                             np.asarray(validation[1], dtype=float).reshape(-1))
    P, f = fit.selected.powers, np.asarray(fit.scale, dtype=float)
    rows, rhs = [monomial_matrix(P, X / f)], [y]
    if data.n_points and w2 > 0.0:
        w = np.sqrt(w2 * X.shape[0] / (6.0 * data.n_points))
        S = data.points / f
        D = monomial_gradient_matrix(P, S)                 # (m, 5, terms): d/ds_j
        rows += [w * monomial_matrix(P, S)] + [w * D[:, j, :] for j in range(_N_VAR)]
        rhs += [w * data.values] + [w * f[j] * data.gradients[:, j] for j in range(_N_VAR)]
    A, b = np.vstack(rows), np.concatenate(rhs)
    poly, condition = fit_terms(A, b, P, f, fit.method)
    metrics = fit_metrics(yv, poly.evaluate(*Xv.T))
    return dataclasses.replace(
        fit, polynomial=poly, metrics=metrics, train_metrics=fit_metrics(y, poly.evaluate(*X.T)),
        target_met=bool(metrics.vaf >= target_vaf), condition=condition)
