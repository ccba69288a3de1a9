"""The record protocol: every typed stage result survives to_record -> strict JSON + npz ->
from_record, and a record of another format version is refused as stale (so it is recomputed)."""

import io
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.analysis import Axis, MarginBoundary, RobustnessMap, TheoremCheck
from hypergap.dynamics import TrimStatus
from hypergap.dynamics.trim_types import TrimPoint
from hypergap.pipeline.stages import TrimRow, TrimRows
from hypergap.pipeline.store import to_json
from hypergap.records import StaleRecord
from hypergap.surrogate.modelfile import read_model_file

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)


def through_disk(record):
    """to_record, then the stage store's strict JSON and npz, then back."""
    meta, arrays = record.to_record()
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    buf.seek(0)
    with np.load(buf, allow_pickle=False) as data:
        loaded = {k: data[k] for k in data.files}
    return type(record).from_record(json.loads(to_json(meta)), loaded)


def same_float(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


@settings(max_examples=40, deadline=None)
@given(inc=floats, dec=floats, evals=st.integers(0, 10**6), lim=st.tuples(st.booleans(),
                                                                          st.booleans()))
def test_boundary_round_trip_keeps_inf_and_nan(inc, dec, evals, lim):
    b = MarginBoundary(Axis.VELOCITY, inc, dec, 0.5, 600.0, lim, evals)
    back = through_disk(b)
    assert back.axis is Axis.VELOCITY and back.limited_by_trim == lim
    assert same_float(back.increase, inc) and same_float(back.decrease, dec)
    assert back.evaluations == evals


@settings(max_examples=20, deadline=None)
@given(n_v=st.integers(1, 5), n_h=st.integers(1, 5), seed=st.integers(0, 2**31 - 1))
def test_map_round_trip_is_exact(n_v, n_h, seed):
    rng = np.random.default_rng(seed)
    ncsm = rng.random((n_h, n_v))
    ncsm[0, 0] = np.nan
    m = RobustnessMap("ascent start", 2000.0, 25e3, rng.random(n_v), rng.random(n_h), ncsm,
                      rng.random((n_h, n_v)), 0.1, rng.random((n_h, n_v)) > 0.5,
                      rng.integers(0, 3, (n_h, n_v)), TheoremCheck(4, 3, 0, 2, 1))
    back = through_disk(m)
    np.testing.assert_array_equal(back.ncsm, m.ncsm)  # bit-exact: npz stores float64
    assert back.stable.dtype == bool and back.theorem == m.theorem and back.name == m.name


def test_model_file_round_trip_evaluates_identically():
    mf = read_model_file("examples/winged_cone.toml")
    back = through_disk(mf)
    assert back.vehicle == mf.vehicle and dict(back.domain) == dict(mf.domain)
    x = (0.05, 0.1, 15.0, 0.5, 33528.0)
    np.testing.assert_array_equal(back.evaluate(*x).as_array(), mf.evaluate(*x).as_array())


def test_nested_tuple_of_records_and_stale_format():
    tp = TrimPoint(2000.0, 25e3, 0.0, 6.0, 9e4, 0.03, 0.2, 0.4, 0.03, np.zeros(3),
                   TrimStatus.OK, "")
    rows = TrimRows((TrimRow(6.0, 25e3, tp, None, (2.1645, 14.4488, 0.391)),
                     TrimRow(7.0, 26e3, tp, None, None)))
    back = through_disk(rows)
    assert back.rows[0].point.status is TrimStatus.OK and back.rows[1].paper is None
    assert back.rows[0].paper == (2.1645, 14.4488, 0.391)
    meta, arrays = rows.to_record()
    meta["__format__"] = "TrimRows/0"
    with pytest.raises(StaleRecord):
        TrimRows.from_record(meta, arrays)
    with pytest.raises(TypeError):   # a field the metadata cannot hold is refused, not dropped
        TrimRows((TrimRow(6.0, 25e3, tp, object(), None),)).to_record()
