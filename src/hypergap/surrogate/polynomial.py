"""Multivariate polynomials in the five flight variables (Laurent in Mach).

A :class:`Polynomial` is a sum of terms ``c * alpha^p0 * delta_e^p1 * mach^p2 * phi^p3 *
altitude^p4`` with integer powers.  Powers are non-negative except for Mach, where negative powers
(``mach^-1``, ``mach^-2`` as in the paper's Eq. 20, Liu et al. 2023) are allowed.  Evaluation and
the exact gradient broadcast over any number of flight conditions; the gradient is the analytic
partial derivative of every term (``d/dx x^p = p x^(p-1)``), which the linearization of the
flight model needs.

The variables and their order are :data:`hypergap.vocabulary.VARIABLES`; units are SI and
radians (alpha [rad], delta_e [rad], mach [-], phi [-], altitude [m]).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hypergap.records import Record
from hypergap.surrogate.candidates import (  # noqa: F401  (candidate sets live next door)
    DEFAULT_CANDIDATES,
    PAPER_EQ20,
    PAPER_EQ20_ADDITIVE_H,
    CandidateSet,
)
from hypergap.validation import InputError
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES

__all__ = ["CandidateSet", "DEFAULT_CANDIDATES", "MACH_INDEX", "PAPER_EQ20",
           "PAPER_EQ20_ADDITIVE_H", "Polynomial", "Term", "coefficient_polynomials",
           "monomial_matrix"]

#: Column of Mach in :data:`VARIABLES` (the only variable that may carry negative powers).
MACH_INDEX: int = VARIABLES.index("mach")
_N_VAR = len(VARIABLES)


@dataclass(frozen=True)
class Term:
    """One term of a polynomial, for reading and printing.

    Attributes
    ----------
    coefficient : float
        The term's coefficient (in physical units of the variables).
    powers : Mapping[str, int]
        Non-zero integer powers by variable name; empty for the constant term.
    """

    coefficient: float
    powers: Mapping[str, int]

    def monomial_text(self) -> str:
        """The monomial without its coefficient, e.g. ``"alpha*mach^-1"`` (``"1"`` if constant)."""
        parts = []
        for name in VARIABLES:
            p = self.powers.get(name, 0)
            if p == 1:
                parts.append(name)
            elif p != 0:
                parts.append(f"{name}^{p}")
        return "*".join(parts) if parts else "1"

    def __str__(self) -> str:
        return f"{self.coefficient!r}*{self.monomial_text()}"


def _validate_powers(powers, field: str) -> np.ndarray:
    arr = np.asarray(powers)
    if arr.ndim == 1 and arr.size == 0:
        arr = arr.reshape(0, _N_VAR)
    if arr.ndim != 2 or arr.shape[1] != _N_VAR:
        raise InputError(field, f"{field} must have shape (n_terms, {_N_VAR}) over {VARIABLES}, "
                                f"got {arr.shape}")
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        as_float = np.asarray(arr, dtype=float)
        if not np.all(np.isfinite(as_float)) or np.any(as_float != np.round(as_float)):
            raise InputError(field, f"{field} must be integers")
    arr = np.asarray(arr, dtype=np.int64)
    for j, name in enumerate(VARIABLES):
        if j != MACH_INDEX and np.any(arr[:, j] < 0):
            bad = int(arr[arr[:, j] < 0, j][0])
            raise InputError(field, f"{field}: power of {name} = {bad} is outside the allowed "
                                    f"range [0, inf) (only mach may have negative powers)")
    if np.any(np.abs(arr) > 32):
        raise InputError(field, f"{field}: powers must lie in [-32, 32]")
    if arr.shape[0] != np.unique(arr, axis=0).shape[0]:
        raise InputError(field, f"{field}: duplicate terms (identical powers); combine them")
    return arr


@dataclass(frozen=True, eq=False)
class Polynomial(Record):
    """A polynomial in (alpha, delta_e, mach, phi, altitude), Laurent in Mach.

    Parameters
    ----------
    coefficients : array_like, shape (n_terms,)
        Coefficient of each term (finite).
    powers : array_like of int, shape (n_terms, 5)
        Integer power of each variable in :data:`VARIABLES` order, per term.  Negative entries
        are allowed in the Mach column only; rows must be distinct.

    Raises
    ------
    InputError
        On wrong shapes, non-integer or out-of-range powers, duplicate terms or non-finite
        coefficients.
    """

    coefficients: np.ndarray
    powers: np.ndarray

    def __post_init__(self) -> None:
        powers = _validate_powers(self.powers, "powers")
        coef = np.asarray(self.coefficients, dtype=float).reshape(-1)
        if coef.shape[0] != powers.shape[0]:
            raise InputError("coefficients", f"coefficients has {coef.shape[0]} entries but "
                                             f"powers has {powers.shape[0]} terms")
        if not np.all(np.isfinite(coef)):
            raise InputError("coefficients", "coefficients must be finite")
        coef = coef.copy()
        powers = powers.copy()
        coef.flags.writeable = False
        powers.flags.writeable = False
        object.__setattr__(self, "coefficients", coef)
        object.__setattr__(self, "powers", powers)
        # evaluation tables and the Mach check, computed once (not fields: eq/hash/records
        # see coefficients and powers only)
        object.__setattr__(self, "_tables", _power_tables(powers))
        object.__setattr__(self, "_negative_mach", bool(np.any(powers[:, MACH_INDEX] < 0)))

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def from_terms(cls, terms: Iterable[tuple[float, Mapping[str, int]]]) -> Polynomial:
        """Build from ``(coefficient, {variable: power})`` pairs; unknown names are refused."""
        coefs, rows = [], []
        for c, pw in terms:
            row = [0] * _N_VAR
            for name, p in dict(pw).items():
                if name not in VARIABLES:
                    raise InputError("powers", f"unknown variable {name!r}; allowed: "
                                               f"{', '.join(VARIABLES)}")
                row[VARIABLES.index(name)] = p
            coefs.append(float(c))
            rows.append(row)
        return cls(np.asarray(coefs, dtype=float),
                   np.asarray(rows, dtype=np.int64).reshape(-1, _N_VAR))

    @classmethod
    def zero(cls) -> Polynomial:
        """The polynomial with no terms (identically zero)."""
        return cls(np.zeros(0), np.zeros((0, _N_VAR), dtype=np.int64))

    # -- reading ------------------------------------------------------------------------------
    @property
    def n_terms(self) -> int:
        """Number of terms."""
        return int(self.coefficients.shape[0])

    @property
    def terms(self) -> tuple[Term, ...]:
        """The terms as readable :class:`Term` objects, in storage order."""
        out = []
        for c, row in zip(self.coefficients, self.powers):
            pw = {VARIABLES[j]: int(p) for j, p in enumerate(row) if p != 0}
            out.append(Term(float(c), MappingProxyType(pw)))
        return tuple(out)

    @property
    def has_negative_mach_powers(self) -> bool:
        """Whether any term carries a negative power of Mach."""
        return self._negative_mach

    def __str__(self) -> str:
        if self.n_terms == 0:
            return "0"
        return " + ".join(str(t) for t in self.terms)

    def __repr__(self) -> str:
        return f"Polynomial({self})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Polynomial):
            return NotImplemented
        return (np.array_equal(self.powers, other.powers)
                and np.array_equal(self.coefficients, other.coefficients))

    def __hash__(self) -> int:
        return hash((self.coefficients.tobytes(), self.powers.tobytes()))

    # -- evaluation ---------------------------------------------------------------------------
    def _stack(self, alpha, delta_e, mach, phi, altitude) -> list[np.ndarray]:
        return stack_variables((alpha, delta_e, mach, phi, altitude), self.has_negative_mach_powers)

    def evaluate(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Value of the polynomial, broadcast over the inputs.

        Parameters
        ----------
        alpha, delta_e : array_like
            Angle of attack and elevon deflection [rad].
        mach : array_like
            Mach number [-] (must be > 0 if the polynomial has negative Mach powers).
        phi : array_like
            Fuel equivalence ratio [-].
        altitude : array_like
            Geometric altitude [m].

        Returns
        -------
        numpy.ndarray
            Array of the broadcast shape of the inputs.
        """
        args = self._stack(alpha, delta_e, mach, phi, altitude)
        return _evaluate(self.coefficients, self.powers, args, self._tables)

    __call__ = evaluate

    def gradient(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Exact partial derivatives with respect to the five variables.

        Returns
        -------
        numpy.ndarray
            Shape ``(..., 5)``: the broadcast shape of the inputs followed by the derivative
            with respect to each variable in :data:`VARIABLES` order (per rad, per unit Mach,
            per unit phi, per m).
        """
        args = self._stack(alpha, delta_e, mach, phi, altitude)
        cache = _PowerCache(args)
        shape = args[0].shape
        out = np.zeros(shape + (_N_VAR,))
        for c, row in zip(self.coefficients, self.powers):
            for k in range(_N_VAR):
                pk = int(row[k])
                if pk == 0:
                    continue
                term = np.full(shape, c * pk)
                for j in range(_N_VAR):
                    pj = int(row[j]) - (1 if j == k else 0)
                    if pj != 0:
                        term = term * cache.get(j, pj)
                out[..., k] += term
        return out

    # -- algebra ------------------------------------------------------------------------------
    def scaled(self, factors: np.ndarray) -> Polynomial:
        """The same function of the scaled variables ``x_j / factors[j]``.

        If ``p(x) = sum c x^k`` then the returned ``q`` satisfies ``q(x / f) = p(x)``, i.e.
        ``q`` has coefficients ``c * prod f^k``.  Used to map fits on scaled inputs back to
        physical units (``fitting``).
        """
        f = np.asarray(factors, dtype=float).reshape(_N_VAR)
        scale = np.prod(f[None, :] ** self.powers.astype(float), axis=1)
        return Polynomial(self.coefficients * scale, self.powers)


def coefficient_polynomials(field: str, mapping, *, negative_mach: bool = True
                            ) -> dict[str, Polynomial]:
    """A mapping of coefficient names (a subset of CL, CD, Cm, CT) to polynomials, checked:
    unknown names, non-polynomials and (``negative_mach=False``) negative Mach powers are
    refused naming ``field.<name>``."""
    out = dict(mapping)
    for k, p in out.items():
        if k not in COEFFICIENT_NAMES:
            raise InputError(field, f"{field} key {k!r} is not one of "
                                    f"{', '.join(COEFFICIENT_NAMES)}")
        if not isinstance(p, Polynomial):
            raise InputError(f"{field}.{k}", f"{field}.{k} must be a Polynomial")
        if not negative_mach and p.has_negative_mach_powers:
            raise InputError(f"{field}.{k}", f"{field}.{k}: powers must be >= 0 (a "
                                             f"polynomial of the centred variables)")
    return out


def stack_variables(values, negative_mach: bool) -> list[np.ndarray]:
    """The five variables as broadcast float arrays; a Mach <= 0 is refused when a term has a
    negative Mach power (``negative_mach``)."""
    args = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in values))
    if negative_mach and np.any(args[MACH_INDEX] <= 0.0):
        bad = float(args[MACH_INDEX][args[MACH_INDEX] <= 0.0].ravel()[0])
        raise InputError("mach", f"mach = {bad:.6g} is outside the allowed range (0, inf) "
                                 f"of a polynomial with negative Mach powers")
    return args


class _PowerCache:
    """Integer powers of the variables, each computed once per call."""

    def __init__(self, args: list[np.ndarray]) -> None:
        self._args = args
        self._cache: dict[tuple[int, int], np.ndarray] = {}

    def get(self, j: int, p: int) -> np.ndarray:
        key = (j, p)
        val = self._cache.get(key)
        if val is None:
            x = self._args[j]
            val = 1.0 / x ** (-p) if p < 0 else x ** p
            self._cache[key] = val
        return val


def _power_tables(powers: np.ndarray) -> tuple:
    """Per variable that appears: (index j, its distinct |powers| (float), the columns with a
    negative power, each term's index into the distinct powers)."""
    out = []
    for j in range(_N_VAR):
        distinct, index = np.unique(powers[:, j], return_inverse=True)
        if distinct.size == 1 and distinct[0] == 0:
            continue  # the variable appears in no term
        negative = np.flatnonzero(distinct < 0)
        out.append((j, np.abs(distinct).astype(float), negative, index.reshape(-1)))
    return tuple(out)


def _evaluate(coefficients: np.ndarray, powers: np.ndarray, args: list[np.ndarray],
              tables=None) -> np.ndarray:
    """sum_t c_t prod_j x_j^p_tj, vectorized over the points and the terms.

    ``coefficients`` of shape (n_terms,) give the broadcast shape of the inputs; of shape
    (n_terms, k) (k polynomials on the same monomials) that shape followed by k.

    Each variable's distinct powers are computed once ((n, k_j) tables; a negative power as
    the reciprocal of the positive one; a zero power is 1, also for a NaN input, which that
    term then does not depend on); the monomials are gathered from them, (n, n_terms), and
    summed against the coefficients.  No Python loop over terms or points: the one-point
    calls of the trim and simulation loops are dominated by per-call overhead.
    """
    shape = args[0].shape
    tables = _power_tables(powers) if tables is None else tables
    mono = None
    for j, abs_powers, negative, index in tables:
        xp = args[j].reshape(-1, 1) ** abs_powers
        if negative.size:
            xp[:, negative] = 1.0 / xp[:, negative]
        col = xp[:, index]
        mono = col if mono is None else mono * col
    if mono is None:  # constant (or empty) polynomial
        return np.broadcast_to(np.sum(coefficients, axis=0), shape + coefficients.shape[1:]
                               ).copy()
    return (mono @ coefficients).reshape(shape + coefficients.shape[1:])


def monomial_matrix(powers: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Design matrix of monomials: entry (i, t) is ``prod_j X[i, j] ** powers[t, j]``.

    Parameters
    ----------
    powers : array_like of int, shape (n_terms, 5)
        Powers per term over :data:`VARIABLES`.
    X : array_like, shape (n, 5)
        Points (columns in :data:`VARIABLES` order; scaled or physical).

    Returns
    -------
    numpy.ndarray
        Shape (n, n_terms).
    """
    P = np.asarray(powers, dtype=np.int64).reshape(-1, _N_VAR)
    X = np.asarray(X, dtype=float)
    cache = _PowerCache([X[:, j] for j in range(_N_VAR)])
    out = np.ones((X.shape[0], P.shape[0]))
    for t, row in enumerate(P):
        for j in range(_N_VAR):
            if row[j] != 0:
                out[:, t] *= cache.get(j, int(row[j]))
    return out


def monomial_gradient_matrix(powers: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Partial derivatives of the monomials: entry (i, j, t) is d/dX_j of
    ``prod_k X[i, k] ** powers[t, k]`` at point i.

    The rows of a gradient-enhanced least-squares fit (:mod:`hypergap.surrogate.gradient_fit`).

    Parameters
    ----------
    powers : array_like of int, shape (n_terms, 5)
        Powers per term over :data:`VARIABLES`.
    X : array_like, shape (n, 5)
        Points (scaled or physical; the derivative is in the same variables).

    Returns
    -------
    numpy.ndarray
        Shape (n, 5, n_terms).
    """
    P = np.asarray(powers, dtype=np.int64).reshape(-1, _N_VAR)
    X = np.asarray(X, dtype=float)
    out = np.zeros((X.shape[0], _N_VAR, P.shape[0]))
    for j in range(_N_VAR):
        has = P[:, j] != 0
        if not np.any(has):
            continue
        lowered = P[has].copy()
        lowered[:, j] -= 1
        out[:, j, has] = P[has, j][None, :] * monomial_matrix(lowered, X)
    return out
