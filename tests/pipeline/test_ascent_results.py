"""Typed results of the #16 stages (surrogate fidelity, scheduled control, boundary
validation): each survives the stage store (strict JSON + npz) unchanged, a record of another
format is refused as stale (so the runner recomputes it), and results.json made from a cached
result is the one made from the computed result.

The values are stored, not computed, so the round trips are checked bit for bit (the JSON text
of a float is its shortest exact repr; npz keeps float64): any difference is a lossy store.
"""

from __future__ import annotations

import math
import tempfile
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from hypergap.analysis import Axis, MarginBoundary
from hypergap.analysis.boundaries import AxisBoundary, BoundaryValidation, Criterion
from hypergap.pipeline.ascent_results import (
    BoundaryValidationResult,
    FidelityResult,
    ScheduledDesign,
    ScheduleResult,
    finite_max,
    found_pair,
)
from hypergap.pipeline.results import _issue16_results
from hypergap.pipeline.store import StageStore, to_json
from hypergap.records import StaleRecord
from hypergap.surrogate.build import TableRow
from hypergap.surrogate.modelfile import dumps_model_file, read_model_file

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
finite = st.floats(-1e6, 1e6, allow_nan=False)
vectors = hnp.arrays(np.float64, st.integers(0, 6), elements=floats)


def through_store(record):
    """Saved to and loaded from the real stage store, as the runner does."""
    with tempfile.TemporaryDirectory() as folder:
        store = StageStore(folder)
        store.save("k", *record.to_record())
        got = store.load("k")
        return type(record).from_record(got.meta, got.arrays)


def same(a, b) -> bool:
    """Equal, NaN equal to NaN (floats, tuples of floats)."""
    if isinstance(a, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b


def fidelity(hist, arr, met=True, model=None) -> FidelityResult:
    row = TableRow("CL", "selected", 7, 99.95, 1e-4, 1e-8, 0.9995, -2e-6, 400, True)
    return FidelityResult(
        target=0.017, fraction=0.25, ncsm_ascent_start=0.068, met=met, rounds=len(hist),
        samples_added=64 * len(hist), history=tuple(hist), best_round=len(hist) // 2,
        max_rounds=3, samples_per_round=64, database_samples=1600, refined_model=model,
        table=(row,), path_t=np.arange(arr.size, dtype=float), path_nu_before=arr,
        path_nu_after=arr[::-1].copy(), grid_mach=arr.copy(), grid_altitude=arr[::-1].copy(),
        grid_nu_before=arr, grid_nu_after=-arr, added_points=np.zeros((arr.size, 5)))


def schedule(margin, designs) -> ScheduleResult:
    return ScheduleResult(
        design_points=tuple(ScheduledDesign(*d) for d in designs), covered=True,
        min_gap_margin_along_ascent=margin, safety=0.1, points=60,
        ncsm_design=tuple(d[0] for d in designs), max_altitude_error=1.58,
        max_velocity_error=0.0205, completed=True, message="end of the integration interval",
        path_t=np.linspace(0.0, 276.0, 4), margin=np.array([margin, 0.02, np.nan, 0.03]),
        active=np.array([0, 0, 1, 1]), sim_t=np.linspace(0.0, 276.0, 7),
        altitude_error=np.zeros(7), velocity_error=np.ones(7))


def validation(axis: Axis, gap, lin, non, lim) -> BoundaryValidation:
    return BoundaryValidation(
        MarginBoundary(axis, gap[1], gap[0], 1.0, 3000.0, lim, 40),
        AxisBoundary(Criterion.LINEAR_STABILITY, axis, lin[0], lin[1], 3000.0, 1.0, lim, 30),
        AxisBoundary(Criterion.NONLINEAR, axis, non[0], non[1], 3000.0, 10.0, lim, 16))


def assert_arrays_equal(a, b, names) -> None:
    for n in names:
        x, y = getattr(a, n), getattr(b, n)
        assert x.dtype == y.dtype and x.shape == y.shape, n
        np.testing.assert_array_equal(x, y, err_msg=n)  # bit-exact store (module docstring)


@settings(max_examples=15, deadline=None)
@given(hist=st.lists(floats, min_size=1, max_size=4), arr=vectors, met=st.booleans())
def test_fidelity_round_trip(hist, arr, met):
    f = fidelity(hist, arr, met)
    back = through_store(f)
    assert same(back.history, f.history) and back.met is met and back.refined_model is None
    assert back.table == f.table and isinstance(back.table[0], TableRow)
    assert (back.rounds, back.best_round, back.samples_added) == (f.rounds, f.best_round,
                                                                   f.samples_added)
    assert_arrays_equal(back, f, ("path_t", "path_nu_before", "path_nu_after", "grid_mach",
                                  "grid_altitude", "grid_nu_before", "grid_nu_after",
                                  "added_points"))
    assert back.max_nu_after == f.max_nu_after  # from the bit-identical array (or both None)


def test_refined_model_round_trip_writes_the_same_model_file():
    """model.toml of a cached run (the refined surrogate loaded from the store) is the text
    the computing run wrote."""
    mf = read_model_file("examples/winged_cone.toml")
    back = through_store(fidelity([0.05, 0.02], np.array([0.01, 0.02]), model=mf))
    assert dumps_model_file(back.refined_model) == dumps_model_file(mf)


@settings(max_examples=15, deadline=None)
@given(margin=floats, designs=st.lists(st.tuples(finite, finite, finite), max_size=4))
def test_schedule_round_trip(margin, designs):
    s = schedule(margin, designs)
    back = through_store(s)
    assert same(back.min_gap_margin_along_ascent, margin)
    assert back.design_points == s.design_points and same(back.ncsm_design, s.ncsm_design)
    assert all(isinstance(d, ScheduledDesign) for d in back.design_points)
    assert (back.covered, back.points, back.message) == (s.covered, s.points, s.message)
    assert_arrays_equal(back, s, ("path_t", "margin", "active", "sim_t", "altitude_error",
                                  "velocity_error"))


#: A boundary is a distance from the (stable) design point: positive, inf when not found
#: within the search range, NaN when not evaluated.
distances = st.floats(1e-3, 1e5) | st.sampled_from([math.inf, math.nan])
pairs = st.tuples(distances, distances)


@settings(max_examples=15, deadline=None)
@given(gap=pairs, lin=pairs, non=pairs, lim=st.tuples(st.booleans(), st.booleans()))
def test_boundary_round_trip_keeps_not_found(gap, lin, non, lim):
    """inf (not found within the search range) and NaN survive, and so does everything the
    report and results.json derive from them."""
    r = BoundaryValidationResult(120.0, validation(Axis.ALTITUDE, gap, lin, non, lim),
                                 validation(Axis.VELOCITY, lin, gap, non, lim))
    back = through_store(r)
    for (name, v), (name_b, w) in zip(r.axes(), back.axes()):
        assert name == name_b == v.axis.value == w.axis.value
        for crit in ("gap_margin", "linear_stability", "nonlinear"):
            a, b = getattr(v, crit), getattr(w, crit)
            assert same((b.decrease, b.increase), (a.decrease, a.increase))
            assert b.limited_by_trim == lim and b.evaluations == a.evaluations
        assert same(tuple(w.conservatism()), tuple(v.conservatism()))
        assert w.gap_inside_stability() == v.gap_inside_stability()
        assert w.nonlinear_agrees() == v.nonlinear_agrees()


def test_found_pair_and_finite_max_exact_limits():
    """Not found (inf) and not evaluated (NaN) print as None; the largest finite value."""
    b = SimpleNamespace(decrease=math.inf, increase=862.5)
    assert found_pair(b) == (None, 862.5)
    assert finite_max([np.nan, 0.25, np.inf, 0.5]) == 0.5
    assert finite_max([np.nan, np.inf]) is None and finite_max([]) is None


def test_cached_results_json_equals_computed():
    """results.json's three sections from a result loaded from the store are the ones from the
    computed result (the keys of docs/results.md)."""
    inf = math.inf
    o = SimpleNamespace(
        fidelity=fidelity([0.054, 0.027], np.array([0.009, np.nan, 0.013])),
        schedule=schedule(0.0137, [(0.0, 1933.0, 23494.5), (90.8, 2152.3, 24854.1)]),
        boundaries=BoundaryValidationResult(
            120.0, validation(Axis.ALTITUDE, (862.6, 987.6), (inf, inf), (inf, inf),
                              (False, False)),
            validation(Axis.VELOCITY, (150.9, 173.8), (300.0, inf), (310.0, inf),
                       (False, True))),
        lpv=SimpleNamespace(nodes_v=np.zeros(9), nodes_h=np.zeros(10)),
        cfg=SimpleNamespace(requirements=SimpleNamespace(max_altitude_error_m=50.0,
                                                         max_velocity_error_mps=5.0)))
    cached = SimpleNamespace(**{**vars(o), **{k: through_store(getattr(o, k)) for k in (
        "fidelity", "schedule", "boundaries")}})
    computed = _issue16_results(o)
    assert to_json(_issue16_results(cached)) == to_json(computed)
    assert set(computed["scheduled_control"]) == {
        "design_points", "covered", "min_gap_margin_along_ascent", "max_altitude_error_m",
        "max_velocity_error_mps", "safety", "points", "ncsm_design", "completed", "message",
        "meets_requirements", "controllers", "lpv_nodes"}
    vel = computed["boundary_validation"]["velocity"]
    assert vel["linear_stability"] == [300.0, None] and vel["search_range"] == 3000.0
    assert vel["conservatism"] == [pytest.approx(150.9 / 300.0, rel=1e-12), None]
    assert computed["surrogate_fidelity"]["max_nu_gap_along_ascent"] == pytest.approx(
        0.013, rel=1e-12)  # the largest finite nu after refinement (NaN: not evaluated)
    assert computed["scheduled_control"]["meets_requirements"] is True


@pytest.mark.parametrize("record", [
    fidelity([0.05], np.array([0.01])), schedule(0.01, [(0.0, 1.0, 2.0)]),
    BoundaryValidationResult(120.0, validation(Axis.ALTITUDE, (1.0, 2.0), (3.0, 4.0),
                                               (3.0, 4.0), (False, False)),
                             validation(Axis.VELOCITY, (1.0, 2.0), (3.0, 4.0), (3.0, 4.0),
                                        (False, False)))], ids=lambda r: type(r).__name__)
def test_stale_stamp_refused(record):
    """Another format version, the generic record it replaces (StageTables/1), and a stale
    nested record are all refused, so a cache of an older layout is recomputed."""
    meta, arrays = record.to_record()
    cls = type(record)
    assert cls.from_record(meta, arrays) is not None
    for stamp in (f"{cls.__name__}/{cls.FORMAT_VERSION + 1}", "StageTables/1", None):
        with pytest.raises(StaleRecord):
            cls.from_record({**meta, "__format__": stamp}, arrays)
    nested = next(k for k, v in meta.items() if isinstance(v, dict | list) and v
                  and isinstance(v[0] if isinstance(v, list) else v, dict))
    bad = dict(meta)
    inner = meta[nested]
    bad[nested] = ([{**inner[0], "__format__": "X/0"}, *inner[1:]] if isinstance(inner, list)
                   else {**inner, "__format__": "X/0"})
    with pytest.raises(StaleRecord):
        cls.from_record(bad, arrays)
