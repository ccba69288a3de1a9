"""A run's second fit of the same full model reuses the first (the fidelity stage's surrogate).

Every step of ``build_surrogate`` is deterministic (seeded Latin hypercubes and screening,
fixed fits), so the fidelity stage's second ``fit_full_model`` of the same full model with
the same settings would recompute the surrogate stage's result exactly; it gets that result
instead.  A changed setting or another full model must not.
"""

from __future__ import annotations

from hypergap.config import load_run_config
from hypergap.pipeline import surrogate_stage


class _Full:
    """Stands in for a FullModel: fit_full_model only wraps it in the database function."""


def test_the_second_fit_of_the_same_model_and_settings_is_the_first(monkeypatch):
    calls = []

    def fake_build(func, bounds, settings, **kw):
        calls.append(settings)
        return object()

    monkeypatch.setattr(surrogate_stage, "build_surrogate", fake_build)
    monkeypatch.setattr(surrogate_stage, "_LAST_FIT", None)
    cfg = load_run_config(None)
    full = _Full()
    first = surrogate_stage.fit_full_model(cfg, full)
    assert surrogate_stage.fit_full_model(cfg, full) is first
    assert len(calls) == 1
    other = load_run_config(None, overrides={"database.samples": 800})
    assert surrogate_stage.fit_full_model(other, full) is not first
    assert len(calls) == 2 and calls[1].n_samples == 800
    assert surrogate_stage.fit_full_model(other, _Full()) is not first   # another model
    assert len(calls) == 3


def test_the_screening_points_skip_only_the_rates():
    """The screening database samples the full model without CL_q, Cm_q: the same CL, CD,
    Cm, CT bit for bit (the rates are extra evaluations of the rotated flow), same flags."""
    import numpy as np

    from hypergap.model import FullModel

    full = FullModel.from_config()
    cfg = load_run_config(None)
    b = np.array([surrogate_stage.surrogate_bounds(cfg)[v] for v in
                  ("alpha", "delta_e", "mach", "phi", "altitude")])
    x = b[:, 0] + np.random.default_rng(5).random((12, 5)) * (b[:, 1] - b[:, 0])
    with_rates = surrogate_stage.database_function(full)(x)
    without = surrogate_stage.database_function(full, rates=False)(x)
    assert without.CL_q is None and with_rates.CL_q is not None
    for k in ("CL", "CD", "Cm", "CT", "aero_valid"):
        assert np.array_equal(np.asarray(getattr(without, k)), np.asarray(getattr(with_rates, k)))
