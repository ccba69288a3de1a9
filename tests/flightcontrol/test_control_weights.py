"""Bryson's-rule weights and the design-point trim (hypergap.flightcontrol)."""

import numpy as np
import pytest

from hypergap.flightcontrol import DEFAULT_Q, DEFAULT_R, bryson_weights, trim_or_raise
from hypergap.units import DEG
from hypergap.validation import InputError, TrimInfeasible


def test_bryson_rule_is_inverse_squares():
    # Bryson & Ho, Applied Optimal Control (1975), section 5.4: Q_ii = 1/x_max^2
    q, r = bryson_weights((2.0, 4.0, 10.0, 100.0), (0.5, 0.25))
    np.testing.assert_allclose(np.diag(q), [0.25, 1 / 16, 0.01, 1e-4], rtol=1e-15)
    np.testing.assert_allclose(np.diag(r), [4.0, 16.0], rtol=1e-15)
    assert np.count_nonzero(q - np.diag(np.diag(q))) == 0


def test_library_defaults_are_the_documented_bryson_weights():
    # docs/control.md: 5 m/s, 50 m, 50 m, 500 m s; 5 deg, 0.2
    np.testing.assert_allclose(np.diag(DEFAULT_Q), [1 / 25, 1 / 2500, 1 / 2500, 1 / 250000],
                               rtol=1e-15)
    np.testing.assert_allclose(np.diag(DEFAULT_R), [1 / (5 * DEG) ** 2, 25.0], rtol=1e-15)


@pytest.mark.parametrize("errors, inputs", [((0.0, 1, 1, 1), (1, 1)),
                                            ((np.nan, 1, 1, 1), (1, 1)),
                                            ((1, 1, 1, 1), (np.inf, 1)),
                                            ((1, 1, 1), (1, 1))])
def test_bryson_rule_refuses_bad_limits(errors, inputs):
    with pytest.raises(InputError):
        bryson_weights(errors, inputs)


def test_trim_or_raise_names_the_design_point(toy):
    with pytest.raises(TrimInfeasible, match="no trim at the ascent start"):
        trim_or_raise(toy, 1950.0, 80_000.0, where="ascent start", field="design_point")
    tp = trim_or_raise(toy, 1950.0, 24_000.0)
    assert tp.ok


def test_tracking_requirement_is_strict_and_needs_completion():
    # the requirement is max |error| strictly below the limit, and only for a completed run
    from hypergap.flightcontrol import tracking_met

    assert tracking_met(True, 49.9, 4.9, 50.0, 5.0)
    assert not tracking_met(True, 50.0, 4.9, 50.0, 5.0)
    assert not tracking_met(True, 10.0, 5.1, 50.0, 5.0)
    assert not tracking_met(False, 1.0, 1.0, 50.0, 5.0)
