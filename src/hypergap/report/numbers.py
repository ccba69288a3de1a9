"""Engineering number formatting of the report's tables and sentences (issue 14).

Numbers are printed with a fixed count of significant digits, without Python reprs: a float as
``-1.32`` (true minus sign), ``0.00093``, ``1.46 x 10^6`` written ``1.46×10⁶``; a complex
conjugate pair as ``-0.000212 ± 0.0372j``; a missing or non-finite value as ``n/a``.  The
rules follow the usual engineering practice of significant figures (e.g. NIST SP 811, 2008,
section 7.9: values with their unit, a fixed count of significant digits, powers of ten
instead of the computer ``e`` notation).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

__all__ = ["MINUS", "NA", "NBSP", "eigenvalues_text", "eng", "pair_text", "percent"]

MINUS = "\u2212"
"""The minus sign printed (U+2212), as typeset tables do, instead of the hyphen."""

NBSP = "\u00a0"
"""No-break space: inside a pair ``re ± im j`` and before ``%``, so a table cell wraps only
between values, never inside one."""

NA = "n/a"
"""Printed for a missing (None) or non-finite value."""

_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075"
                             "\u2076\u2077\u2078\u2079")

#: Plain decimals in [1e-4, 1e6); outside, a power of ten.
_PLAIN_RANGE = (1e-4, 1e6)


def _finite(x) -> bool:
    return x is not None and not isinstance(x, bool) and math.isfinite(float(x))


def eng(x, digits: int = 4, *, signed: bool = False) -> str:
    """``x`` to ``digits`` significant digits, plain or with a power of ten.

    Parameters
    ----------
    x : float or None
        The value; None, NaN and inf print as :data:`NA`.
    digits : int
        Significant digits (>= 1).
    signed : bool
        Print a ``+`` before positive values (deviations, changes).

    Returns
    -------
    str
        E.g. ``eng(-1.317911) == "−1.318"``, ``eng(9.3e-5, 2) == "9.3×10⁻⁵"``,
        ``eng(1459511.18, 3) == "1.46×10⁶"``, ``eng(1681) == "1681"``.
    """
    if not _finite(x):
        return NA
    x = float(x)
    sign = MINUS if x < 0 else ("+" if signed and x > 0 else "")
    a = abs(x)
    if a == 0.0:
        return "0"
    if _PLAIN_RANGE[0] <= a < _PLAIN_RANGE[1]:
        # at least the integer digits: 23494.6 to 4 digits prints 23495, not 2.349e+04
        text = f"{a:.0f}" if a >= 10.0**digits else f"{a:.{digits}g}"
        if "e" in text:  # rounded up to 10**digits (99.94 to 2 digits): an integer
            text = f"{float(text):.0f}"
        return sign + text
    mantissa, exponent = f"{a:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{sign}{mantissa}\u00d710{str(int(exponent)).translate(_SUPERSCRIPT)}"


def percent(x, digits: int = 3, *, signed: bool = False) -> str:
    """A fraction ``x`` [-] as a percentage, ``percent(0.159) == "15.9 %"``."""
    return NA if not _finite(x) else f"{eng(100.0 * float(x), digits, signed=signed)}\u00a0%"


def _as_complex(z) -> complex:
    return complex(z.replace(" ", "")) if isinstance(z, str) else complex(z)


def pair_text(z, digits: int = 3) -> str:
    """One eigenvalue: a real root as ``eng(re)``, a complex root as ``re ± |im|j`` (the
    representative of its conjugate pair)."""
    z = _as_complex(z)
    scale = max(abs(z.real), abs(z.imag))
    if scale == 0.0 or abs(z.imag) <= 1e-12 * scale:
        return eng(z.real, digits)
    return f"{eng(z.real, digits)}\u00a0\u00b1\u00a0{eng(abs(z.imag), digits)}j"


def eigenvalues_text(values: Iterable, digits: int = 3) -> str:
    """Eigenvalues or zeros [1/s] as engineering strings, a conjugate pair printed once.

    Parameters
    ----------
    values : iterable of complex, or of their ``str(complex)`` form
        The roots (as results.json stores them, or as numpy complex numbers).
    digits : int
        Significant digits.

    Returns
    -------
    str
        ``"−1.32, 1.2"`` for a real pair, ``"−0.000212 ± 0.0372j"`` for a complex pair,
        ``"none"`` when there are none.
    """
    roots = [_as_complex(v) for v in values]
    out, used = [], [False] * len(roots)
    for i, z in enumerate(roots):
        if used[i]:
            continue
        used[i] = True
        if z.imag != 0.0:  # drop its conjugate, printed as the +/- pair
            for j in range(i + 1, len(roots)):
                if not used[j] and np.isclose(roots[j], z.conjugate(), rtol=1e-9, atol=0.0):
                    used[j] = True
                    break
        out.append(pair_text(z, digits))
    return ", ".join(out) if out else "none"
