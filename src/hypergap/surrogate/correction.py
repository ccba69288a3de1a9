"""Local corridor correction of a polynomial model: a windowed polynomial added along the ascent.

A global least-squares polynomial of a few dozen terms cannot follow the full model's slopes
along the narrow flight corridor where they change quickly (the shock-on-lip kinks of the
thrust coefficient, docs/surrogate-fidelity.md).  The correction adds, per coefficient,

``C(x) = P(x) + w(x) Q(u)``,   ``u_j = (x_j - c_j) / a_j``,

with ``Q`` a polynomial in the centred, scaled variables ``u`` (non-negative powers) and ``w`` a
C1 window: the product over the five variables of plateaus that equal 1 for ``|x_j - c_j| <=
a_j``, fall to 0 by the cubic smoothstep ``1 - (3 t^2 - 2 t^3)``, ``t = (|x_j - c_j| - a_j) /
r_j``, over the ramp width ``r_j`` and stay 0 beyond.  Outside the ramps the model is exactly the
global polynomial; value and gradient are continuous everywhere (the smoothstep has zero slope
at both ends).  Derivatives are analytic: ``dC/dx_j = dP/dx_j + w (dQ/du_j) / a_j + Q dw/dx_j``.

The coefficients of ``Q`` are fitted (:func:`fit_correction`) to the residuals of ``P`` in value
and gradient at corridor points inside the plateau (w = 1, grad w = 0 there), by Hermite least
squares (Roderick, Anitescu & Fischer 2010, *Nucl. Sci. Eng.* 164, 122-139) with a small
ridge term (Tikhonov regularization; Hastie, Tibshirani & Friedman, *The Elements of
Statistical Learning*, 2nd ed. 2009, section 3.4.1) for the directions the corridor does not
determine.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from hypergap.records import Record
from hypergap.surrogate.polynomial import (
    Polynomial,
    coefficient_polynomials,
    monomial_gradient_matrix,
    monomial_matrix,
)
from hypergap.surrogate.polynomial_set import PolynomialSet
from hypergap.validation import InputError, check_array
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES

__all__ = ["LocalCorrection", "fit_correction", "smooth_plateau", "total_degree_powers"]

_N_VAR = len(VARIABLES)


def smooth_plateau(x, center: float, half_width: float, ramp: float
                   ) -> tuple[np.ndarray, np.ndarray]:
    """C1 plateau window and its derivative (module docstring).

    Parameters
    ----------
    x : array_like
        Variable values [its unit].
    center, half_width, ramp : float
        Plateau centre, half-width (>= 0) and ramp width (> 0) [its unit].

    Returns
    -------
    (w, dw/dx) : numpy.ndarray, numpy.ndarray
        1 on the plateau, 0 beyond the ramps; dw/dx [1/its unit].
    """
    d = np.asarray(x, dtype=float) - center
    t = np.clip((np.abs(d) - half_width) / ramp, 0.0, 1.0)
    dw = -6.0 * t * (1.0 - t) / ramp * np.sign(d)
    return _smoothstep_down(t), dw


def _smoothstep_down(t):
    """1 - (3 t^2 - 2 t^3) of the ramp coordinate t in [0, 1] (the window's ramp)."""
    return 1.0 - t * t * (3.0 - 2.0 * t)


def total_degree_powers(degree: int, transverse_degree: int | None = None,
                        along: tuple[str, ...] = VARIABLES) -> np.ndarray:
    """Powers (n, 5) of every monomial of total degree <= ``degree`` in the five variables
    whose powers of the variables not in ``along`` sum to at most ``transverse_degree``
    (default: no limit).  With ``along = ("mach",)`` and 1, Q is a polynomial of the corridor's
    scheduling variable whose slopes across it (alpha, delta_e, phi, altitude) are linear."""
    lim = degree if transverse_degree is None else transverse_degree
    across = [j for j, v in enumerate(VARIABLES) if v not in along]
    rows = [p for p in itertools.product(range(degree + 1), repeat=_N_VAR)
            if sum(p) <= degree and sum(p[j] for j in across) <= lim]
    rows.sort(key=lambda p: (sum(p), tuple(-v for v in p)))
    return np.asarray(rows, dtype=np.int64).reshape(-1, _N_VAR)


def _vector(name: str, v, *, positive: bool) -> np.ndarray:
    a = np.asarray(v, dtype=float).reshape(-1)
    if a.shape != (_N_VAR,) or not np.all(np.isfinite(a)):
        raise InputError(f"correction.{name}", f"correction.{name} = {a.tolist()} must be five "
                                               f"finite numbers ({', '.join(VARIABLES)})")
    if positive:
        bad = a <= 0.0
        if np.any(bad):
            j = int(np.flatnonzero(bad)[0])
            raise InputError(f"correction.{name}.{VARIABLES[j]}",
                             f"correction.{name}.{VARIABLES[j]} = {float(a[j])!r} is outside the "
                             "allowed range (0, inf)")
    a = a.copy()
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class LocalCorrection(Record):
    """A windowed polynomial correction ``w(x) Q(u)`` per coefficient (module docstring).

    Attributes
    ----------
    center : numpy.ndarray
        (5,) plateau centre c in :data:`VARIABLES` order [rad, rad, -, -, m].
    half_width : numpy.ndarray
        (5,) plateau half-widths a (> 0), also the scale of u [same units].
    ramp : numpy.ndarray
        (5,) ramp widths r (> 0) [same units].
    coefficients : Mapping[str, Polynomial]
        Q per coefficient name (a subset of CL, CD, Cm, CT), a polynomial of u (its five
        arguments are u_alpha ... u_altitude, dimensionless); non-negative powers only.
    """

    center: np.ndarray
    half_width: np.ndarray
    ramp: np.ndarray
    coefficients: Mapping[str, Polynomial] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _vector("center", self.center, positive=False))
        object.__setattr__(self, "half_width", _vector("half_width", self.half_width,
                                                       positive=True))
        object.__setattr__(self, "ramp", _vector("ramp", self.ramp, positive=True))
        coefs = coefficient_polynomials("correction", self.coefficients, negative_mach=False)
        object.__setattr__(self, "coefficients", MappingProxyType(
            {k: coefs[k] for k in COEFFICIENT_NAMES if k in coefs}))
        # the four Q evaluated in one call (not a field: eq and records see the mapping)
        object.__setattr__(self, "_set", PolynomialSet.of(
            [coefs.get(k, Polynomial.zero()) for k in COEFFICIENT_NAMES]))
        # (centre, half-width, ramp) per variable as floats, for values_point
        object.__setattr__(self, "_plateaus", tuple(zip(self.center.tolist(),
                                                        self.half_width.tolist(),
                                                        self.ramp.tolist())))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, LocalCorrection):
            return NotImplemented
        return (all(np.array_equal(getattr(self, f), getattr(other, f))
                    for f in ("center", "half_width", "ramp"))
                and dict(self.coefficients) == dict(other.coefficients))

    __hash__ = None  # mutable-looking arrays: not hashable (as other records with arrays)

    def _u(self, args) -> list[np.ndarray]:
        return [(np.asarray(x, dtype=float) - c) / a
                for x, c, a in zip(args, self.center, self.half_width)]

    def _plateaus_of(self, args) -> tuple[np.ndarray, np.ndarray]:
        """The five plateau factors and their derivatives, (..., 5) each, from one
        :func:`smooth_plateau` call on the stacked variables (elementwise: the same values as
        five calls)."""
        return smooth_plateau(np.stack(args, axis=-1), self.center, self.half_width, self.ramp)

    def window(self, alpha, delta_e, mach, phi, altitude) -> tuple[np.ndarray, np.ndarray]:
        """w(x) and its gradient (..., 5) [1/unit of each variable] (broadcast)."""
        args = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                     for v in (alpha, delta_e, mach, phi, altitude)))
        w5, dw5 = self._plateaus_of(args)
        grad = np.stack([_product([w5[..., i] if i != j else dw5[..., j]
                                   for i in range(_N_VAR)]) for j in range(_N_VAR)], axis=-1)
        return _product([w5[..., i] for i in range(_N_VAR)]), grad

    def values_point(self, x: np.ndarray) -> np.ndarray:
        """:meth:`values` at one finite point, shape (4,) (the one-point path of a
        simulation's right-hand side).

        Parameters
        ----------
        x : numpy.ndarray
            (5,) float [rad, rad, -, -, m], finite (checked by the caller).

        Returns
        -------
        numpy.ndarray
            Equal, bit for bit, to ``values(*x)``: the same plateau arithmetic on Python
            floats (``min``/``max`` are ``np.clip`` on a finite value), the window's product
            in the same order and :meth:`PolynomialSet.evaluate_point` of u.
        """
        w = 1.0
        for xj, (c, a, r) in zip(x.tolist(), self._plateaus):
            w *= _smoothstep_down(min(max((abs(xj - c) - a) / r, 0.0), 1.0))  # as _product
        return w * self._set.evaluate_point((x - self.center) / self.half_width)

    def evaluate(self, name: str, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """w(x) Q(u) of coefficient ``name`` (0 if it has no correction), broadcast."""
        return self.values(alpha, delta_e, mach, phi, altitude)[..., _index(name)]

    def gradient(self, name: str, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Exact gradient of w(x) Q(u) of ``name``, shape (..., 5) [per unit of each variable]."""
        return self.gradients(alpha, delta_e, mach, phi, altitude)[_index(name)]

    def values(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """w(x) Q(u) of (CL, CD, Cm, CT), shape (..., 4) (one window, one polynomial-set call).

        The window's values only (not its gradient) and u = (x - c) / a from the same
        differences x - c, on the stacked variables: the arithmetic of :meth:`window` and
        :meth:`_u`, element by element, in fewer array operations.
        """
        args = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                     for v in (alpha, delta_e, mach, phi, altitude)))
        d = np.stack(args, axis=-1) - self.center
        w5 = _smoothstep_down(np.clip((np.abs(d) - self.half_width) / self.ramp, 0.0, 1.0))
        w = _product([w5[..., i] for i in range(_N_VAR)])
        u = d / self.half_width
        return w[..., None] * self._set.evaluate(*(u[..., j] for j in range(_N_VAR)))

    def gradients(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Exact gradients of w(x) Q(u) of (CL, CD, Cm, CT), shape (4, ..., 5)."""
        args = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                     for v in (alpha, delta_e, mach, phi, altitude)))
        w, dw = self.window(*args)
        u = self._u(args)
        g = (w[..., None, None] * self._set.gradient(*u) / self.half_width
             + self._set.evaluate(*u)[..., None] * dw[..., None, :])
        return np.moveaxis(g, -2, 0)


def _product(factors: list[np.ndarray]) -> np.ndarray:
    """f_0 f_1 ... f_4, multiplied left to right (the order of ``np.prod`` over a leading
    axis, which :meth:`LocalCorrection.values_point` also uses)."""
    out = factors[0]
    for f in factors[1:]:
        out = out * f
    return out


def _index(name: str) -> int:
    if name not in COEFFICIENT_NAMES:
        raise InputError("name", f"coefficient {name!r} is not one of "
                                 f"{', '.join(COEFFICIENT_NAMES)}")
    return COEFFICIENT_NAMES.index(name)


def fit_correction(points, residuals: Mapping[str, tuple], *, half_width, ramp, center=None,
                   degree: int = 3, transverse_degree: int | None = 1,
                   along: tuple[str, ...] = ("mach",), ridge: float = 1e-6) -> LocalCorrection:
    """Fit Q per coefficient to value and gradient residuals at corridor points.

    Minimizes, for each coefficient, ``sum_k [(Q(u_k) - r_k)^2 + sum_j (dQ/du_j(u_k) - a_j
    g_kj)^2] + ridge * m * |q|^2`` over the coefficients q of all monomials of total degree
    <= ``degree`` in u (Hermite least squares with a ridge term, module docstring); the
    points must lie on the plateau, where w = 1 and grad w = 0, so that the fitted model
    matches ``P + r`` and ``grad P + g`` there up to the least-squares residual.

    Parameters
    ----------
    points : array_like (m, 5)
        Corridor points [rad, rad, -, -, m].
    residuals : mapping of str to (values (m,), gradients (m, 5))
        Per coefficient: full minus global model, in value [-] and gradient [per unit].
    half_width, ramp : array_like (5,)
        Plateau half-widths and ramp widths [units of the variables].
    center : array_like (5,), optional
        Plateau centre (default: the middle of the points' bounding box).
    degree : int
        Total degree of Q (>= 0).
    ridge : float
        Relative ridge weight (>= 0).

    Returns
    -------
    LocalCorrection
    """
    x = check_array("corridor", points, ndim=2)
    if x.shape[1] != _N_VAR or x.shape[0] < 1 or not np.all(np.isfinite(x)):
        raise InputError("corridor", f"corridor must be finite, shape (m, 5); got {x.shape}")
    if isinstance(degree, bool) or not isinstance(degree, int) or degree < 0:
        raise InputError("degree", f"degree = {degree!r} must be an integer >= 0")
    if not (np.isfinite(ridge) and ridge >= 0.0):
        raise InputError("ridge", f"ridge = {ridge!r} is outside the allowed range [0, inf)")
    c = 0.5 * (x.min(axis=0) + x.max(axis=0)) if center is None else center
    shell = LocalCorrection(c, half_width, ramp)
    w, _ = shell.window(*x.T)
    if np.any(w < 1.0):
        k = int(np.flatnonzero(w < 1.0)[0])
        raise InputError("corridor", f"corridor point {k} = {x[k].tolist()} is outside the "
                                     f"plateau of the window")
    U = np.stack(shell._u(x.T), axis=-1)
    unknown = [v for v in along if v not in VARIABLES]
    if unknown:
        raise InputError("along", f"along = {along!r}: unknown variable {unknown[0]!r}; "
                                  f"allowed: {', '.join(VARIABLES)}")
    P = total_degree_powers(degree, transverse_degree, tuple(along))
    A = np.vstack([monomial_matrix(P, U)]
                  + [monomial_gradient_matrix(P, U)[:, j, :] for j in range(_N_VAR)])
    m = x.shape[0]
    reg = np.sqrt(ridge * m) * np.eye(P.shape[0])
    out = {}
    for name, (values, grads) in residuals.items():
        v = np.asarray(values, dtype=float).reshape(m)
        g = np.asarray(grads, dtype=float).reshape(m, _N_VAR)
        rhs = np.concatenate([v] + [shell.half_width[j] * g[:, j] for j in range(_N_VAR)])
        ok = np.isfinite(rhs)
        coef, *_ = np.linalg.lstsq(np.vstack([A[ok], reg]),
                                   np.concatenate([rhs[ok], np.zeros(P.shape[0])]), rcond=None)
        out[name] = Polynomial(coef, P)
    return LocalCorrection(shell.center, shell.half_width, shell.ramp, out)
