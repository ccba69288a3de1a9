"""The JSBSim functions are the model file's polynomials, term by term (no JSBSim needed).

The XML of :func:`hypergap.export.jsbsim.polynomial_xml` is parsed with ElementTree and evaluated
by the JSBSim semantics of <sum>, <product>, <pow>, <value>, <property> (JSBSim reference manual,
"Functions"); hypothesis draws polynomials and points, and the result must equal
Polynomial.evaluate to round-off (1e-12 relative to the sum of |terms|: only the summation order
differs).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.export.jsbsim import polynomial_xml
from hypergap.surrogate.polynomial import Polynomial
from hypergap.validation import InputError
from hypergap.vocabulary import VARIABLES

from ._models import model_with_rates_and_correction

PROPS = {"aero/alpha-rad": "alpha", "fcs/elevator-pos-rad": "delta_e", "velocities/mach": "mach",
         "fcs/equivalence-ratio": "phi", "aero/hypergap/altitude-m": "altitude",
         "aero/hypergap/q-hat": "q_hat"}


def evaluate(node, values):
    tag = node.tag
    if tag == "value":
        return float(node.text)
    if tag == "property":
        return values[PROPS[node.text]]
    args = [evaluate(child, values) for child in node]
    if tag == "sum":
        return math.fsum(args)
    if tag == "product":
        return math.prod(args)
    if tag == "pow":
        return args[0] ** args[1]
    if tag == "difference":
        return args[0] - math.fsum(args[1:])
    if tag == "quotient":
        return args[0] / args[1]
    if tag == "abs":
        return abs(args[0])
    if tag == "min":
        return min(args)
    if tag == "max":
        return max(args)
    raise AssertionError(f"unexpected element {tag}")


power_rows = st.tuples(st.integers(0, 3), st.integers(0, 2), st.integers(-2, 2),
                       st.integers(0, 2), st.integers(0, 1))


@settings(max_examples=60, deadline=None)
@given(rows=st.lists(power_rows, min_size=1, max_size=8, unique=True),
       coefs=st.lists(st.floats(-10, 10, allow_nan=False), min_size=8, max_size=8),
       point=st.tuples(st.floats(-0.2, 0.3), st.floats(-0.3, 0.3), st.floats(4.0, 9.0),
                       st.floats(0.0, 1.5), st.floats(2e4, 3.5e4)))
def test_xml_equals_polynomial(rows, coefs, point):
    poly = Polynomial(np.array(coefs[: len(rows)]), np.array(rows))
    root = ET.fromstring(polynomial_xml(poly, VARIABLES))
    values = dict(zip(VARIABLES, point, strict=True))
    got = evaluate(root, values)
    want = float(poly.evaluate(*point))
    scale = sum(abs(c) * abs(math.prod(v**p for v, p in zip(point, r, strict=True)))
                for c, r in zip(coefs, rows, strict=False)) + 1e-300
    assert abs(got - want) <= 1e-12 * scale


def test_q_hat_variable_maps_to_its_property():
    # a model with a q_hat variable (a sixth column): the term reads aero/hypergap/q-hat
    poly = SimpleNamespace(coefficients=np.array([2.5]), powers=np.array([[1, 0, 0, 0, 0, 1]]))
    xml = polynomial_xml(poly, (*VARIABLES, "q_hat"))
    root = ET.fromstring(xml)
    values = {"alpha": 0.1, "q_hat": 0.01}
    assert evaluate(root, values) == pytest.approx(2.5 * 0.1 * 0.01, rel=1e-15)


def test_unknown_variable_refused():
    poly = SimpleNamespace(coefficients=np.array([1.0]), powers=np.array([[1]]))
    with pytest.raises(InputError, match="beta"):
        polynomial_xml(poly, ("beta",))


@settings(max_examples=80, deadline=None, database=None)
@given(point=st.tuples(st.floats(-0.1, 0.2), st.floats(-0.35, 0.35), st.floats(4.0, 8.0),
                       st.floats(0.0, 1.5), st.floats(2e4, 3.5e4), st.floats(-0.01, 0.01)))
def test_coefficient_xml_is_the_model_files_coefficient(point):
    # C = P + q_hat P_q + w Q(u): every part of a format-3 model file is in its function
    from hypergap.export.jsbsim import coefficient_xml
    from hypergap.vocabulary import COEFFICIENT_NAMES

    mf = model_with_rates_and_correction()
    *x, q_hat = point
    values = dict(zip(VARIABLES, x, strict=True), q_hat=q_hat)
    want = mf.evaluate(*x, q_hat=q_hat)
    for name in COEFFICIENT_NAMES:
        got = evaluate(ET.fromstring(coefficient_xml(mf, name)), values)
        # the same sums in another order: round-off of the largest term (|C| < 10 here)
        assert got == pytest.approx(float(getattr(want, name)), rel=1e-11, abs=1e-13), name
