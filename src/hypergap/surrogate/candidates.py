"""Candidate term sets for the polynomial fits, including the paper's Eq. 20 structure.

A :class:`CandidateSet` is an ordered set of distinct monomials (integer powers over
:data:`~hypergap.vocabulary.VARIABLES`, negative powers for Mach only).  The defaults follow
the issue and the paper's section 2.3 (Liu et al. 2023): linear, quadratic and cross terms of the
five variables, Mach^-1 and Mach^-2 and their products with alpha, delta_e, phi and h; the thrust
set adds the products of phi and h*phi with (1, M, alpha, alpha M, alpha^2, M^2) that the paper's
CT fit contains.

``PAPER_EQ20`` reproduces which terms the paper's Eq. 20 kept (structure only: the extracted
text lost signs and exponents, so its numbers are not usable):

- CL: 1, alpha, delta_e, M^-1, alpha M^-1, delta_e M^-1, delta_e^2, M^-2, phi
- CD: 1, alpha, delta_e, alpha delta_e, alpha^2, delta_e^2, M^-2, delta_e^2 M^-2, phi
- Cm: 1, alpha, delta_e, alpha delta_e, alpha^2, delta_e^2, alpha M^-1, delta_e M^-1, M^-2, phi
- CT: 1, M, alpha, alpha M, alpha^2, M^2 and h phi (1, M, alpha, alpha M, alpha^2, M^2)

The CT line of the text reads "... + 0.0096 Ma2 + 1.4256 e 6 h ϕ (1.5368 0.5322 Ma ...)": the
symbol between ``h`` and ``ϕ`` is lost, so it is either a product (``1.4256e-6 h phi (...)``, the
reading above) or a lost minus sign (``+ 1.4256e-6 h - phi (...)``).  The second reading is
``PAPER_EQ20_ADDITIVE_H`` (CT terms 1, M, alpha, alpha M, alpha^2, M^2, h, and phi times the six).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hypergap.validation import InputError
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES

__all__ = ["CandidateSet", "DEFAULT_CANDIDATES", "PAPER_EQ20", "PAPER_EQ20_ADDITIVE_H",
           "aero_candidates", "monomial_name", "thrust_candidates"]

_N_VAR = len(VARIABLES)
_MACH = VARIABLES.index("mach")


def monomial_name(row) -> str:
    """Readable name of one monomial, e.g. ``"alpha*mach^-1"``, ``"1"`` for the constant."""
    parts = []
    for name, p in zip(VARIABLES, row):
        p = int(p)
        if p == 1:
            parts.append(name)
        elif p != 0:
            parts.append(f"{name}^{p}")
    return "*".join(parts) if parts else "1"


@dataclass(frozen=True, eq=False)
class CandidateSet:
    """An ordered set of distinct candidate monomials.

    Attributes
    ----------
    powers : numpy.ndarray of int
        Shape (n_terms, 5), powers over :data:`VARIABLES` (negative for Mach only).
    name : str
        A label for reports.
    """

    powers: np.ndarray
    name: str = ""

    def __post_init__(self) -> None:
        P = np.asarray(self.powers)
        if P.size == 0:
            P = P.reshape(0, _N_VAR)
        if P.ndim != 2 or P.shape[1] != _N_VAR:
            raise InputError("candidates", f"candidate powers must have shape (n, {_N_VAR}), "
                                           f"got {P.shape}")
        P = P.astype(np.int64)
        neg = P < 0
        neg[:, _MACH] = False
        if np.any(neg):
            raise InputError("candidates", "only mach may have negative powers")
        _, first = np.unique(P, axis=0, return_index=True)
        P = P[np.sort(first)]                   # drop duplicates, keep the first occurrence
        P.flags.writeable = False
        object.__setattr__(self, "powers", P)

    @classmethod
    def from_terms(cls, terms: Iterable[Mapping[str, int]], name: str = "") -> CandidateSet:
        """From ``{variable: power}`` mappings (``{}`` is the constant)."""
        rows = []
        for t in terms:
            row = [0] * _N_VAR
            for var, p in dict(t).items():
                if var not in VARIABLES:
                    raise InputError("candidates", f"unknown variable {var!r}; allowed: "
                                                   f"{', '.join(VARIABLES)}")
                row[VARIABLES.index(var)] = int(p)
            rows.append(row)
        return cls(np.asarray(rows, dtype=np.int64).reshape(-1, _N_VAR), name)

    @property
    def n_terms(self) -> int:
        """Number of candidate terms."""
        return int(self.powers.shape[0])

    @property
    def names(self) -> tuple[str, ...]:
        """Readable name of every term."""
        return tuple(monomial_name(r) for r in self.powers)

    def union(self, other: CandidateSet, name: str = "") -> CandidateSet:
        """Terms of ``self`` followed by the new terms of ``other``."""
        return CandidateSet(np.vstack([self.powers, other.powers]), name or self.name)

    def __len__(self) -> int:
        return self.n_terms


def _t(**powers) -> dict:
    return powers


def aero_candidates() -> CandidateSet:
    """Default candidates for CL, CD, Cm: constant, linear, squares, cross terms, Mach^-1 and
    Mach^-2 with their products with alpha, delta_e, phi, h, and alpha^2, delta_e^2,
    alpha delta_e times Mach^-1 and Mach^-2 (38 terms)."""
    terms: list[dict] = [{}]
    terms += [{v: 1} for v in VARIABLES]
    terms += [{v: 2} for v in VARIABLES]
    terms += [{a: 1, b: 1} for i, a in enumerate(VARIABLES) for b in VARIABLES[i + 1:]]
    for q in (-1, -2):
        terms.append({"mach": q})
        terms += [{v: 1, "mach": q} for v in ("alpha", "delta_e", "phi", "altitude")]
        terms += [_t(alpha=2, mach=q), _t(delta_e=2, mach=q), _t(alpha=1, delta_e=1, mach=q)]
    return CandidateSet.from_terms(terms, "aero")


def thrust_candidates() -> CandidateSet:
    """Default candidates for CT: :func:`aero_candidates` plus phi and h phi times
    (M, alpha, alpha M, alpha^2, M^2) and h phi itself (the paper's CT structure)."""
    six = [{}, _t(mach=1), _t(alpha=1), _t(alpha=1, mach=1), _t(alpha=2), _t(mach=2)]
    extra = [{**t, "phi": 1} for t in six] + [{**t, "phi": 1, "altitude": 1} for t in six]
    return aero_candidates().union(CandidateSet.from_terms(extra), "thrust")


def _paper_ct(additive_h: bool) -> CandidateSet:
    six = [{}, _t(mach=1), _t(alpha=1), _t(alpha=1, mach=1), _t(alpha=2), _t(mach=2)]
    if additive_h:
        rest = [_t(altitude=1)] + [{**t, "phi": 1} for t in six]
    else:
        rest = [{**t, "phi": 1, "altitude": 1} for t in six]
    return CandidateSet.from_terms(six + rest, "paper Eq. 20 CT")


#: The paper's Eq. 20 term structure (Liu et al. 2023), one set per coefficient.
PAPER_EQ20: Mapping[str, CandidateSet] = MappingProxyType({
    "CL": CandidateSet.from_terms(
        [{}, _t(alpha=1), _t(delta_e=1), _t(mach=-1), _t(alpha=1, mach=-1),
         _t(delta_e=1, mach=-1), _t(delta_e=2), _t(mach=-2), _t(phi=1)], "paper Eq. 20 CL"),
    "CD": CandidateSet.from_terms(
        [{}, _t(alpha=1), _t(delta_e=1), _t(alpha=1, delta_e=1), _t(alpha=2), _t(delta_e=2),
         _t(mach=-2), _t(delta_e=2, mach=-2), _t(phi=1)], "paper Eq. 20 CD"),
    "Cm": CandidateSet.from_terms(
        [{}, _t(alpha=1), _t(delta_e=1), _t(alpha=1, delta_e=1), _t(alpha=2), _t(delta_e=2),
         _t(alpha=1, mach=-1), _t(delta_e=1, mach=-1), _t(mach=-2), _t(phi=1)],
        "paper Eq. 20 Cm"),
    "CT": _paper_ct(additive_h=False),
})

#: The alternative reading of the paper's CT line (additive ``h`` term, see the module doc).
PAPER_EQ20_ADDITIVE_H: Mapping[str, CandidateSet] = MappingProxyType(
    {**PAPER_EQ20, "CT": _paper_ct(additive_h=True)})

#: Default candidate sets per coefficient.
DEFAULT_CANDIDATES: Mapping[str, CandidateSet] = MappingProxyType(
    {k: (thrust_candidates() if k == "CT" else aero_candidates()) for k in COEFFICIENT_NAMES})

