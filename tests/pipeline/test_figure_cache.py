"""The report's figure cache: a changed input re-renders, an unchanged one does not (#14).

No timing assertions: the cache is judged by whether the render function runs.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from enum import Enum

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from hypergap.pipeline.ascent_results import ScheduledDesign, ScheduleResult
from hypergap.pipeline.figure_cache import FigureCache, outputs_digest, value_digest
from hypergap.pipeline.store import StageStore
from hypergap.records import Record
from hypergap.report.html import Figure


class Color(Enum):
    RED = "red"
    BLUE = "blue"


@dataclass(frozen=True)
class FakeCfg:
    hash: str = "cfg0"
    text: str = "[run]\n"
    model_text: str = ""


@dataclass(frozen=True)
class FakeResult(Record):
    """A cached-stage-like result (digested in its stored form)."""

    values: np.ndarray
    label: str
    color: Color = Color.RED


@dataclass(frozen=True)
class FakeOutputs:
    """The shape of :class:`hypergap.pipeline.outputs.Outputs` the digest relies on."""

    cfg: FakeCfg
    vehicle: object
    full: object
    result: FakeResult
    model_file: FakeResult
    plan: object = None  # recomputed every run from config and model: not digested
    failures: tuple = ()


def _outputs(values=(1.0, 2.0), **kw) -> FakeOutputs:
    kw.setdefault("model_file", FakeResult(np.array([0.5]), "model"))
    return FakeOutputs(FakeCfg(), vehicle=object(), full=object(),
                       result=FakeResult(np.asarray(values), "a"), **kw)


class Renderer:
    """Writes two figure files and returns them; counts its calls."""

    def __init__(self, figs):
        self.figs, self.calls = figs, 0

    def __call__(self):
        self.calls += 1
        self.figs.mkdir(parents=True, exist_ok=True)
        (self.figs / "one.png").write_bytes(b"\x89PNG fake one")
        (self.figs / "two.svg").write_bytes(b"<svg>two</svg>")
        return {"one": Figure("first", b"\x89PNG fake one"),
                "two": Figure("second", b"<svg>two</svg>"),
                "inline": Figure("page only", b"<svg>inline</svg>")}


def test_unchanged_inputs_hit_and_restore_files_and_captions(tmp_path):
    cache = FigureCache(tmp_path / "cache")
    key = outputs_digest(_outputs())
    first = Renderer(tmp_path / "run1" / "figures")
    figs1, hit1 = cache.figures(key, first.figs, first)
    assert (first.calls, hit1) == (1, False)

    second = Renderer(tmp_path / "run2" / "figures")
    key2 = outputs_digest(_outputs())  # equal content, new objects (vehicle/full not walked)
    figs2, hit2 = cache.figures(key2, second.figs, second)
    assert key2 == key
    assert (second.calls, hit2) == (0, True)
    assert {n: (f.caption, f.png) for n, f in figs2.items()} == \
        {n: (f.caption, f.png) for n, f in figs1.items()}
    assert sorted(p.name for p in second.figs.iterdir()) == ["one.png", "two.svg"]
    assert (second.figs / "two.svg").read_bytes() == b"<svg>two</svg>"


def test_stored_and_computed_results_digest_alike():
    """A result as loaded from the stage cache (its record round trip; NaN stored as text,
    tuples as lists) digests like the computed one; so do equal objects shared or not, and a
    recomputed (not digested) field."""
    computed = FakeResult(np.array([1.0, np.nan, -2.5]), "x", Color.BLUE)
    loaded = FakeResult.from_record(*computed.to_record())
    base = _outputs(plan=object())
    a = dataclasses.replace(base, result=computed, model_file=computed)  # shared object
    b = dataclasses.replace(base, result=loaded, model_file=FakeResult.from_record(
        *computed.to_record()), plan=object())
    assert outputs_digest(a) == outputs_digest(b)


def test_results_through_the_stage_store_digest_alike(tmp_path):
    """Saved to and loaded from the real stage store (JSON + npz, NaN as null, the store's
    completeness marker added), stage results with NaN, inf and nested records digest like
    the computed ones."""
    t = np.linspace(0.0, 1.0, 5)
    table = ScheduleResult((ScheduledDesign(0.0, 1933.0, 23494.5),), False, float("nan"), 0.1,
                           5, (float("inf"),), 1.5, 0.02, True, "done", t, t, t.astype(int),
                           t, t, t)
    store = StageStore(tmp_path)
    for value, cls in ((table, ScheduleResult), (FakeResult(np.array([np.inf, 3.0]), "r"),
                                                 FakeResult)):
        store.save("k", *value.to_record())
        got = store.load("k")
        loaded = cls.from_record(got.meta, got.arrays)
        a = _outputs(failures=(value,))
        b = _outputs(failures=(loaded,))
        assert outputs_digest(a) == outputs_digest(b), cls.__name__


def test_changed_inputs_re_render(tmp_path):
    cache = FigureCache(tmp_path / "cache")
    base = _outputs()
    changed = {
        "array value": _outputs(values=(1.0, 2.0000000000000004)),
        "array shape": _outputs(values=(1.0, 2.0, 3.0)),
        "enum": dataclasses.replace(base, result=dataclasses.replace(base.result,
                                                                     color=Color.BLUE)),
        "failures": _outputs(failures=({"stage": "ascent plan"},)),
        "config": dataclasses.replace(base, cfg=FakeCfg(hash="cfg1")),
        "model": _outputs(model_file=FakeResult(np.array([0.25]), "model")),
    }
    r = Renderer(tmp_path / "figs0")
    cache.figures(outputs_digest(base), r.figs, r)
    keys = {outputs_digest(base)}
    for what, o in changed.items():
        rr = Renderer(tmp_path / what.replace(" ", "_"))
        key = outputs_digest(o)
        _, hit = cache.figures(key, rr.figs, rr)
        assert not hit and rr.calls == 1, what
        keys.add(key)
    assert len(keys) == len(changed) + 1


def test_incomplete_or_foreign_entry_is_a_miss(tmp_path):
    cache = FigureCache(tmp_path / "cache")
    key = "figures-k"
    r = Renderer(tmp_path / "a")
    cache.figures(key, r.figs, r)
    index = tmp_path / "cache" / key / "index.json"
    data = json.loads(index.read_text())
    index.write_text(json.dumps({**data, "format": 999}))  # another layout
    r2 = Renderer(tmp_path / "b")
    assert cache.figures(key, r2.figs, r2)[1] is False and r2.calls == 1
    (tmp_path / "cache" / key / "one.png").unlink()  # a file lost after the index
    r3 = Renderer(tmp_path / "c")
    assert cache.figures(key, r3.figs, r3)[1] is False and r3.calls == 1
    index.write_text("{not json")
    r4 = Renderer(tmp_path / "d")
    assert cache.figures(key, r4.figs, r4)[1] is False and r4.calls == 1


@settings(max_examples=60, deadline=None)
@given(hnp.arrays(np.float64, hnp.array_shapes(max_dims=2, max_side=5),
                  elements=st.floats(allow_nan=False, allow_infinity=False, width=64)),
       st.integers(0, 24))
def test_digest_sees_every_element(a, where):
    """Invariant: equal arrays give equal digests; changing one element changes it."""
    assert value_digest({"x": a.copy()}) == value_digest({"x": a})
    if a.size:
        b = a.copy().ravel()
        i = where % b.size
        b[i] = np.nextafter(b[i], np.inf)
        assert value_digest({"x": b.reshape(a.shape)}) != value_digest({"x": a})
