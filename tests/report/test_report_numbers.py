"""Engineering number formatting of the report (hypergap.report.numbers, issue 14).

References: significant-figure rounding and powers of ten instead of computer ``e``
notation as NIST SP 811 (2008), section 7.9; a conjugate pair printed once as
``re ± im j`` (the usual form of eigenvalue tables, e.g. MATLAB ``damp`` output).  The
expected strings are worked by hand from the inputs.
"""

import math

from hypothesis import given
from hypothesis import strategies as st

from hypergap.report.numbers import MINUS, NA, eigenvalues_text, eng, pair_text, percent


def test_plain_and_powers_of_ten():
    assert eng(-1.317911428846492) == MINUS + "1.318"
    assert eng(0.00093, 2) == "0.00093"
    assert eng(9.325e-5, 2) == "9.3\u00d710\u207b\u2075"
    assert eng(1459511.18, 3) == "1.46\u00d710\u2076"
    assert eng(23494.55) == "23495"  # every integer digit, never 2.349e+04
    assert eng(99.94, 2) == "100"  # rounds up to 10**digits: still plain
    assert eng(0.0) == "0"
    assert eng(2.5, signed=True) == "+2.5"
    assert percent(0.15945, 3, signed=True) == "+15.9\u00a0%"


def test_missing_values():
    for bad in (None, float("nan"), float("inf"), -float("inf")):
        assert eng(bad) == NA and percent(bad) == NA


def test_eigenvalues_as_engineering_strings():
    # results.json form of the Mach 6 / 25 km modes of the default run
    phugoid = ["(-0.0002116267765035042-0.037248856056224765j)",
               "(-0.0002116267765035042+0.037248856056224765j)"]
    assert eigenvalues_text(phugoid) == f"{MINUS}0.000212\u00a0\u00b1\u00a00.0372j"
    assert eigenvalues_text([complex(-1.317911428846492), 1.2008992727398196]) == (
        f"{MINUS}1.32, 1.2")
    assert eigenvalues_text([]) == "none"
    assert pair_text(6.262780500472612 + 0j) == "6.26"


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12),
       st.integers(min_value=1, max_value=6))
def test_eng_round_trips_within_its_digits(x, digits):
    """Invariant: the printed value reads back to x within half a unit of its last digit
    (relative 5 x 10^-digits), and never shows a Python repr ('e+', 'j)', 'nan')."""
    text = eng(x, digits)
    assert "e" not in text and "(" not in text
    mant, _, exp = text.replace(MINUS, "-").partition("\u00d710")
    sup = str.maketrans("\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079",
                        "-0123456789")
    value = float(mant) * (10.0 ** int(exp.translate(sup)) if exp else 1.0)
    assert math.isclose(value, x, rel_tol=5.0 * 10.0**-digits, abs_tol=1e-300)


@given(st.complex_numbers(allow_nan=False, allow_infinity=False, max_magnitude=1e6))
def test_pairs_print_once(z):
    """Invariant: a conjugate pair prints as one entry, a real root as one number."""
    text = eigenvalues_text([z, z.conjugate()])
    if z.imag != 0.0 and abs(z.imag) > 1e-12 * max(abs(z.real), abs(z.imag)):
        assert text.count("\u00b1") == 1 and "," not in text
    assert "j)" not in text
