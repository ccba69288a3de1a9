"""Error messages name the field, the value and the allowed range."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.validation import InputError, check_array, check_choice, check_range


def test_scalar_message():
    msg = r"altitude = 90000 m is outside the allowed range \[0, 86000\]"
    with pytest.raises(InputError, match=msg):
        check_range("altitude", 90000.0, 0.0, 86000.0, unit="m")


def test_vector_message_counts_bad_entries():
    with pytest.raises(InputError, match="2 of 4 entries.*first is -1"):
        check_range("mach", np.array([2.0, -1.0, 3.0, -2.0]), 1.0, None, lo_open=True)


def test_nan_rejected():
    with pytest.raises(InputError):
        check_range("x", float("nan"))


def test_ok_passthrough():
    assert check_range("x", 3, 0, 5) == 3.0
    np.testing.assert_array_equal(check_range("x", [1, 2], 0, 5), [1.0, 2.0])


def test_shape_and_choice():
    with pytest.raises(InputError, match=r"shape \(n, 3\)"):
        check_array("vertices", np.zeros((4, 2)), shape=(-1, 3))
    with pytest.raises(InputError, match="side = 'up'"):
        check_choice("side", "up", ["left", "right"])


@settings(max_examples=400, deadline=None, database=None)
@given(x=st.floats(allow_nan=True, allow_infinity=True),
       lo=st.one_of(st.none(), st.floats(-1e3, 1e3), st.just(-np.inf)),
       hi=st.one_of(st.none(), st.floats(-1e3, 1e3), st.just(np.inf)),
       lo_open=st.booleans(), hi_open=st.booleans())
def test_check_range_float_path_agrees_with_the_array_path(x, lo, hi, lo_open, hi_open):
    # a Python float takes a fast path (trim and simulation loops); it must accept and refuse
    # exactly what the array path does
    def outcome(value):
        try:
            out = check_range("x", value, lo, hi, lo_open=lo_open, hi_open=hi_open)
        except InputError as exc:
            assert exc.field == "x"
            return ("refused", None)
        return ("ok", float(np.asarray(out).ravel()[0]))

    assert outcome(x) == outcome(np.array([x]))
