"""Several polynomials of the same five flight variables, evaluated together.

A flight model evaluates its four coefficients (and their pitch-rate parts) at every call of a
trim or simulation loop; at one flight condition a :class:`~hypergap.surrogate.Polynomial`
call costs its per-call overhead (broadcasting, a few array operations per variable), eight
times over.  :class:`PolynomialSet` computes the union of the polynomials' monomials once and
multiplies it by the (n_monomials, k) coefficient matrix: the same sums, one call.

:meth:`PolynomialSet.evaluate_point` is the one-point path of a simulation's right-hand side:
the same monomials and sums (bit-identical to :meth:`~PolynomialSet.evaluate` at one point),
from a single (n_monomials, 5) power table instead of per-variable broadcasting.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hypergap.surrogate.polynomial import (
    MACH_INDEX,
    Polynomial,
    _evaluate,
    _power_tables,
    stack_variables,
)

__all__ = ["PolynomialSet"]


@dataclass(frozen=True, eq=False)
class PolynomialSet:
    """k polynomials on the union of their monomials.

    Attributes
    ----------
    powers : numpy.ndarray
        (n_monomials, 5) distinct integer powers over :data:`hypergap.vocabulary.VARIABLES`.
    coefficients : numpy.ndarray
        (n_monomials, k): column i holds polynomial i's coefficients (0 where it lacks the
        monomial).
    """

    powers: np.ndarray
    coefficients: np.ndarray

    @classmethod
    def of(cls, polynomials: Sequence[Polynomial]) -> PolynomialSet:
        """The set of ``polynomials``, in that order."""
        return cls._from_terms([(p.coefficients, p.powers) for p in polynomials])

    @classmethod
    def _from_terms(cls, columns, gradient: bool = True) -> PolynomialSet:
        """The set of k columns, each (coefficients (n,), powers (n, 5)); with ``gradient``
        also the set of their 5 k partial derivatives (``d/dx_j x_j^p = p x_j^(p-1)``)."""
        rows = [pw for c, pw in columns if len(c)]
        powers = (np.unique(np.concatenate(rows), axis=0) if rows else
                  np.zeros((0, 5), dtype=np.int64))
        index = {tuple(r): i for i, r in enumerate(powers.tolist())}
        coef = np.zeros((powers.shape[0], len(columns)))
        for k, (c, pw) in enumerate(columns):
            for value, r in zip(c, np.asarray(pw).tolist()):
                coef[index[tuple(r)], k] += value
        out = cls(powers, coef)
        object.__setattr__(out, "_tables", _power_tables(powers))
        object.__setattr__(out, "_negative_mach", bool(np.any(powers[:, MACH_INDEX] < 0)))
        # the one-point tables: |powers| as floats (a zero power gives 1, also for NaN) and
        # the entries whose power is negative (taken as the reciprocal of the positive one)
        object.__setattr__(out, "_abs_powers", np.abs(powers).astype(float))
        object.__setattr__(out, "_negative", powers < 0)
        object.__setattr__(out, "_any_negative", bool(np.any(powers < 0)))
        if gradient:
            derived = []
            for c, pw in columns:  # column order: polynomial, then variable
                pw = np.asarray(pw, dtype=np.int64).reshape(-1, 5)
                for j in range(5):
                    keep = pw[:, j] != 0
                    lowered = pw[keep].copy()
                    lowered[:, j] -= 1
                    derived.append((np.asarray(c)[keep] * pw[keep, j], lowered))
            object.__setattr__(out, "_gradient", cls._from_terms(derived, gradient=False))
        return out

    @property
    def size(self) -> int:
        """Number of polynomials k."""
        return self.coefficients.shape[1]

    def evaluate(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Values of the k polynomials, shape (broadcast shape of the inputs) + (k,).

        Parameters as :meth:`hypergap.surrogate.Polynomial.evaluate` (alpha, delta_e [rad],
        mach, phi [-], altitude [m]); a Mach <= 0 is refused when a monomial has a negative
        Mach power.
        """
        args = stack_variables((alpha, delta_e, mach, phi, altitude), self._negative_mach)
        return _evaluate(self.coefficients, self.powers, args, self._tables)

    def evaluate_point(self, x: np.ndarray) -> np.ndarray:
        """Values of the k polynomials at one point, shape (k,).

        Parameters
        ----------
        x : numpy.ndarray
            (5,) float [alpha rad, delta_e rad, mach -, phi -, altitude m], finite (the
            caller's check: a simulation validates its state once per right-hand side); a
            Mach <= 0 is refused when a monomial has a negative Mach power.

        Returns
        -------
        numpy.ndarray
            Equal, bit for bit, to ``evaluate(*x)``: each monomial is the product of the
            same powers in variable order (a power 0 contributes an exact 1.0) and the sum is
            the same (1, n_monomials) @ (n_monomials, k) product.
        """
        if self._negative_mach and not x[MACH_INDEX] > 0.0:
            stack_variables(x, True)  # raises the InputError naming Mach
        xp = x ** self._abs_powers  # (n_monomials, 5)
        if self._any_negative:
            np.divide(1.0, xp, out=xp, where=self._negative)
        mono = xp[:, 0] * xp[:, 1] * xp[:, 2] * xp[:, 3] * xp[:, 4]
        return (mono[None, :] @ self.coefficients)[0]

    def gradient(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Exact partial derivatives of the k polynomials with respect to the five variables,
        shape (broadcast shape) + (k, 5) (per rad, per unit Mach, per unit phi, per m)."""
        g = self._gradient.evaluate(alpha, delta_e, mach, phi, altitude)
        return g.reshape(g.shape[:-1] + (self.size, 5))
