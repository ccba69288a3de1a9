"""Stacked held flights (:func:`hypergap.flightcontrol.held.held_flights`) give what each
flight gives when flown alone (:func:`hypergap.analysis.boundaries.held_divergence`, the
single-flight criterion (c)), on the toy vehicle of the boundary tests."""

import dataclasses

import numpy as np
import pytest

from hypergap.analysis.boundaries import DEFAULT_OFFSET, held_divergence
from hypergap.dynamics import StateSet, TrimBounds, trim
from hypergap.dynamics.linearize import linearize_arrays
from hypergap.flightcontrol import ActuatorLimits, design_lqi
from hypergap.flightcontrol.held import held_flights
from hypergap.units import DEG
from hypergap.validation import InputError

BOUNDS = TrimBounds(alpha=(-2 * DEG, 8 * DEG), delta_e=(-20 * DEG, 20 * DEG), phi=(0.0, 1.2))


def _trim_rows(tps):
    states = np.array([[t.altitude, t.velocity, t.alpha, t.alpha + t.gamma, 0.0] for t in tps])
    return states, np.array([[t.delta_e, t.phi] for t in tps])


@pytest.fixture(scope="module")
def design(toy):
    tp = trim(toy, 2100.0, 26_000.0, bounds=BOUNDS)
    assert tp.ok
    x = np.array([tp.altitude, tp.velocity, tp.alpha, tp.alpha + tp.gamma, 0.0])
    a, b, c, _ = linearize_arrays(toy, x, np.array([tp.delta_e, tp.phi]),
                                  states=StateSet.CONTROL)
    return design_lqi((a, b, c))


@pytest.mark.parametrize("rate_limited", [False, True])
def test_stacked_flights_match_the_single_flights(toy, design, rate_limited):
    act = ActuatorLimits() if rate_limited else ActuatorLimits(delta_e_rate=None)
    tps = [trim(toy, v, h, bounds=BOUNDS) for v, h in ((2100.0, 26_000.0), (1900.0, 24_500.0),
                                                     (2300.0, 27_500.0))]
    assert all(t.ok for t in tps)
    kw = dict(hold_time=60.0, offset=DEFAULT_OFFSET, actuator=act, abort_altitude_error=2000.0)
    alone = np.array([held_divergence(toy, t, design, **kw) for t in tps])
    stacked = held_flights(toy, *_trim_rows(tps), design, **kw)
    # the same decision, and the same ratio to the integration tolerance (rtol 1e-7 over a
    # 60 s hold: far below the 1e-4 allowed here)
    np.testing.assert_array_equal(stacked.diverged, alone > 1.0)
    np.testing.assert_allclose(stacked.ratio, alone, rtol=1e-4)
    assert not stacked.aborted.any()


def test_a_diverging_flight_is_frozen_and_does_not_spoil_the_others(toy, design):
    # zero feedback leaves the toy's unstable short period free: that flight diverges
    # (aborted or growing), the closed-loop flights beside it are unaffected
    open_loop = dataclasses.replace(design, K_x=0.0 * design.K_x, K_z=0.0 * design.K_z)
    tp = trim(toy, 2100.0, 26_000.0, bounds=BOUNDS)
    kw = dict(hold_time=60.0, offset=DEFAULT_OFFSET, actuator=ActuatorLimits(delta_e_rate=None),
              abort_altitude_error=2000.0)
    states, inputs = _trim_rows([tp, tp])
    free = held_flights(toy, states, inputs, open_loop, **kw)
    assert free.diverged.all()
    assert held_divergence(toy, tp, open_loop, **kw) > 1.0
    closed = held_flights(toy, states, inputs, design, **kw)
    assert not closed.diverged.any()
    assert closed.ratio[0] == pytest.approx(held_divergence(toy, tp, design, **kw), rel=1e-4)


def test_bad_input_names_the_field(toy, design):
    act = ActuatorLimits()
    ok = dict(hold_time=10.0, offset=DEFAULT_OFFSET, actuator=act)
    with pytest.raises(InputError, match="states"):
        held_flights(toy, np.zeros((2, 4)), np.zeros((2, 2)), design, **ok)
    with pytest.raises(InputError, match="states"):
        held_flights(toy, np.full((1, 5), np.nan), np.zeros((1, 2)), design, **ok)
    with pytest.raises(InputError, match="offset"):
        held_flights(toy, np.ones((1, 5)), np.zeros((1, 2)), design,
                     **dict(ok, offset=np.zeros(5)))
    with pytest.raises(InputError, match="hold_time"):
        held_flights(toy, np.ones((1, 5)), np.zeros((1, 2)), design, **dict(ok, hold_time=-1.0))
    for field, bad in (("samples", 0), ("samples", 10.5), ("rtol", 0.0), ("rtol", np.nan),
                       ("max_step", 0.0), ("max_step", np.inf)):
        with pytest.raises(InputError, match=field):
            held_flights(toy, np.ones((1, 5)), np.zeros((1, 2)), design, **dict(ok, **{field: bad}))


def test_batched_nonlinear_boundary_finds_the_sequential_searchs_root(toy, design):
    # criterion (c) along altitude on the toy vehicle: the loop diverges about 6.1 km above
    # the design point and trim is lost below it.  The batched search (every grid point flown
    # at once, pairs of flights to refine) and the one-flight-at-a-time bracketed bisection on
    # simulate_ascent (held_divergence) bracket the same sign change: their roots are brackets
    # no wider than the precision each, so they agree to one precision.
    from hypergap.analysis import Axis
    from hypergap.analysis._bracket import bracket_roots
    from hypergap.analysis.boundaries import nonlinear_boundary
    from hypergap.analysis.robustness import along_axis

    act = ActuatorLimits(delta_e_rate=None)
    kw = dict(hold_time=60.0, offset=DEFAULT_OFFSET, actuator=act, abort_altitude_error=2000.0)
    nl = nonlinear_boundary(toy, design, 2100.0, 26_000.0, Axis.ALTITUDE, bounds=BOUNDS,
                            max_deviation=12_000.0, step=1000.0, precision=100.0, **kw)

    def one(d):
        tp = trim(toy, *along_axis(Axis.ALTITUDE, 2100.0, 26_000.0, d), bounds=BOUNDS)
        return float("nan") if not tp.ok else (
            1.0 if held_divergence(toy, tp, design, **kw) <= 1.0 else -1.0)

    ref = bracket_roots(one, max_deviation=12_000.0, step=1000.0, precision=100.0)
    assert np.isfinite(ref.increase) and 3000.0 < ref.increase < 10_000.0
    assert nl.increase == pytest.approx(ref.increase, abs=100.0 + 1e-9)
    assert nl.decrease == ref.decrease == np.inf  # trim is lost first going down
    assert nl.limited_by_trim == (False, True) == ref.limited

