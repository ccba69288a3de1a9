"""The surrogate stage: database, IFFD screening and polynomial fits of the full model.

One driver for ``hypergap run`` and ``hypergap surrogate`` (paper section 2.3): the same
settings (``[database]``, ``[surrogate]``, ``[run] seed``), bounds, cache key (the content
hash of the vehicle text), figure condition and writers.  The result is a
:class:`SurrogateStage` record, cached by the pipeline's stage runner.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap import __version__
from hypergap.config import RunConfig
from hypergap.fileio import atomic_write_bytes
from hypergap.hashing import content_hash
from hypergap.model import FullModel
from hypergap.model.full import DEFAULT_RATE_METHOD
from hypergap.pipeline.runner import Runner
from hypergap.records import Record
from hypergap.report.surrogate_plots import fit_figure_png
from hypergap.surrogate.build import (
    SurrogateResult,
    SurrogateSettings,
    TableRow,
    build_surrogate,
    write_table_csv,
    write_table_json,
)
from hypergap.surrogate.fit_options import FitMethod, Selection
from hypergap.surrogate.modelfile import ModelFile
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES

__all__ = ["FULL_MODEL_REVISION", "ScreeningSummary", "SurrogateStage", "database_function",
           "fit_figure", "fit_figures", "fit_full_model",
           "run_surrogate_stage", "surrogate_bounds", "surrogate_settings", "vehicle_hash",
           "write_fit_figures", "write_table1"]

#: Flight condition of the fit-versus-model curves.  The paper plots Mach 4, 25.9 km (its
#: Figures 2-3), below this run's database; we keep its altitude and use a Mach inside it.
CURVE_MACH = 7.0
CURVE_ALTITUDE = 25.9e3
CURVE_PHI = 0.5
CURVE_ALPHAS_DEG = np.linspace(-1.0, 7.0, 17)
CURVE_DELTAS_DEG = np.array([-10.0, 0.0, 10.0, 20.0])
MODEL_NAME = "hypergap default-vehicle surrogate"


@dataclass(frozen=True, eq=False)
class ScreeningSummary(Record):
    """IFFD screening of one coefficient (paper section 2.3).

    Attributes
    ----------
    coefficient : str
        CL, CD, Cm or CT.
    ranking : tuple of int
        Variable indices (:data:`~hypergap.vocabulary.VARIABLES` order), most important
        first.
    main_effects, quadratic_effects, importance : numpy.ndarray
        Per variable [coefficient units].
    """

    coefficient: str
    ranking: tuple[int, ...]
    main_effects: np.ndarray
    quadratic_effects: np.ndarray
    importance: np.ndarray

    def as_dict(self) -> dict:
        """Named by variable, as ``table1.json`` writes it."""
        return {"ranking": [VARIABLES[i] for i in self.ranking],
                "main_effects": dict(zip(VARIABLES, self.main_effects.tolist())),
                "quadratic_effects": dict(zip(VARIABLES, self.quadratic_effects.tolist())),
                "importance": dict(zip(VARIABLES, self.importance.tolist()))}


@dataclass(frozen=True, eq=False)
class SurrogateStage(Record):
    """What the surrogate stage produced.

    Attributes
    ----------
    model_file : ModelFile
        The selected fits as a model file.
    table : tuple of TableRow
        Held-out metrics, selected structure and the paper's Eq. 20 structure (Table 1).
    screening : tuple of ScreeningSummary
        One per coefficient.
    n_samples, n_validation : int
        Training and held-out sample counts.
    n_failed_training, n_failed_validation, n_failed_screening : int
        Points where the full model did not give a valid value.
    cache_key : str
        The database cache key.
    validation_model, validation_fit : numpy.ndarray
        (n_valid, 4) held-out values of the full model and of the fit.
    curve_condition : tuple of float
        (Mach, altitude [m], phi) of the fit-versus-model curves.
    curve_alphas, curve_deltas : numpy.ndarray
        Their alpha and delta_e [rad].
    curves_model, curves_fit : numpy.ndarray
        (4, n_delta, n_alpha) full model and fit along the curves.
    """

    model_file: ModelFile
    table: tuple[TableRow, ...]
    screening: tuple[ScreeningSummary, ...]
    n_samples: int
    n_validation: int
    n_failed_training: int
    n_failed_validation: int
    n_failed_screening: int
    cache_key: str
    validation_model: np.ndarray
    validation_fit: np.ndarray
    curve_condition: tuple[float, float, float]
    curve_alphas: np.ndarray
    curve_deltas: np.ndarray
    curves_model: np.ndarray
    curves_fit: np.ndarray

    def selected(self) -> dict[str, TableRow]:
        """The selected structure's row per coefficient."""
        return {r.coefficient: r for r in self.table if r.structure == "selected"}


#: Revision of what the full model gives the database and the flight model (bumped when that
#: changes without a change of the vehicle text: 2 = pitch damping CL_q, Cm_q, issue #15;
#: 3 = the rate method, analytic by default, is part of the key).
FULL_MODEL_REVISION = 3


def vehicle_hash(cfg: RunConfig) -> str:
    """Content hash of the vehicle text: the database cache key and the stages' upstream.

    It includes the full model's rate method (:data:`hypergap.model.full.DEFAULT_RATE_METHOD`,
    the pipeline's models use the default): CL_q, Cm_q of the analytic and the difference
    methods differ at the difference's truncation, so no run mixes the two."""
    return content_hash("vehicle", cfg.vehicle_text, __version__, FULL_MODEL_REVISION,
                        DEFAULT_RATE_METHOD.value)


def database_function(full: FullModel, *, rates: bool = True):
    """The function the databases sample: the full model's whole result at an (n, 5) array of
    points, with the rate derivatives CL_q, Cm_q unless ``rates`` is false (the database reads
    them and the per-point ``aero_valid`` flags).  CL, CD, Cm, CT do not depend on ``rates``
    (the rates come from extra evaluations of the rotated flow; tested)."""
    def func(x):
        return full.evaluate(x[:, 0], x[:, 1], x[:, 2], x[:, 3], x[:, 4], rates=rates)

    return func


def surrogate_settings(cfg: RunConfig) -> SurrogateSettings:
    """The build settings of the run configuration."""
    db, sg = cfg.database, cfg.surrogate
    return SurrogateSettings(
        n_samples=db.samples, n_validation=db.validation_samples, seed=cfg.run.seed,
        target_vaf=sg.target_vaf, screening_iterations=sg.screening_iterations,
        max_terms=sg.max_terms, method=FitMethod(sg.method), selection=Selection(sg.selection),
    )


def surrogate_bounds(cfg: RunConfig) -> dict[str, tuple[float, float]]:
    """Database range of each variable [SI, rad] (``[database]``)."""
    return {v: tuple(float(x) for x in getattr(cfg.database, v)) for v in VARIABLES}


#: The last :func:`fit_full_model` result of this process: (full model, key, result).  A run
#: needs the same surrogate twice (the surrogate stage, then the fidelity stage refines it);
#: the second call gets the first one's result instead of redoing the same Latin hypercubes,
#: screening and fits (every step is deterministic: the same inputs give the same result).
_LAST_FIT: tuple[weakref.ref, str, SurrogateResult] | None = None


def fit_full_model(cfg: RunConfig, full: FullModel, *, progress=None,
                   cache_dir: Path | None = None) -> SurrogateResult:
    """Database, IFFD screening and polynomial fits of ``full`` with the run's settings and
    bounds (paper section 2.3); databases cached in ``cache_dir`` by :func:`vehicle_hash`.

    A second call with the same ``full`` object, settings and bounds in the same process
    returns the first call's result (:data:`_LAST_FIT`).
    """
    global _LAST_FIT
    settings, bounds = surrogate_settings(cfg), surrogate_bounds(cfg)
    key = content_hash("hypergap-fit-full-model/1", vehicle_hash(cfg), settings.as_dict(),
                       sorted(bounds.items()))
    last = _LAST_FIT
    if last is not None and last[0]() is full and last[1] == key:
        return last[2]
    # the screening reads CL, CD, Cm, CT only: its points skip the rate derivatives
    res = build_surrogate(database_function(full), bounds, settings, progress=progress,
                          cache_dir=cache_dir, cache_key=vehicle_hash(cfg),
                          screening_func=database_function(full, rates=False))
    _LAST_FIT = (weakref.ref(full), key, res)
    return res


def _compute(cfg: RunConfig, full: FullModel, progress, cache: Path) -> SurrogateStage:
    res = fit_full_model(cfg, full, progress=progress, cache_dir=cache / "database")
    mf = res.model_file(full.vehicle_constants, name=MODEL_NAME, config_hash=cfg.hash)
    val = res.validation
    x = val.points[val.valid]
    fitted = mf.evaluate(*x.T).as_array().T
    model_vals = np.stack([val.coefficient(k)[val.valid] for k in COEFFICIENT_NAMES], 1)
    alphas, deltas = np.deg2rad(CURVE_ALPHAS_DEG), np.deg2rad(CURVE_DELTAS_DEG)
    curves = full.curves(CURVE_MACH, CURVE_ALTITUDE, alphas, deltas, phi=CURVE_PHI)
    aa, dd = np.meshgrid(alphas, deltas)
    fc = mf.evaluate(aa, dd, CURVE_MACH, CURVE_PHI, CURVE_ALTITUDE).as_array()
    mc = np.stack([np.asarray(getattr(curves, k)) for k in COEFFICIENT_NAMES])
    screening = tuple(ScreeningSummary(
        k, tuple(int(i) for i in s.ranking), np.asarray(s.main_effects, float),
        np.asarray(s.quadratic_effects, float), np.asarray(s.importance, float))
        for k, s in ((k, res.screening[k]) for k in COEFFICIENT_NAMES))
    return SurrogateStage(
        model_file=mf, table=tuple(res.table), screening=screening,
        n_samples=int(res.training.points.shape[0]), n_validation=int(val.points.shape[0]),
        n_failed_training=int(res.training.n_failed), n_failed_validation=int(val.n_failed),
        n_failed_screening=int(res.n_screening_failed), cache_key=str(res.cache_key),
        validation_model=model_vals, validation_fit=fitted,
        curve_condition=(CURVE_MACH, CURVE_ALTITUDE, CURVE_PHI), curve_alphas=alphas,
        curve_deltas=deltas, curves_model=mc.reshape(4, deltas.size, -1),
        curves_fit=fc.reshape(4, deltas.size, -1))


def run_surrogate_stage(runner: Runner, cfg: RunConfig, full: FullModel,
                        cache: Path) -> tuple[str, SurrogateStage]:
    """Run (or load from ``cache``) the surrogate stage; return its cache key and result."""
    settings = {"database": cfg.section_settings("database"),
                "surrogate": cfg.section_settings("surrogate"), "seed": cfg.run.seed}

    return runner.progress_stage("surrogate", settings, (vehicle_hash(cfg),),
                                 lambda progress: _compute(cfg, full, progress, cache),
                                 SurrogateStage)


def write_table1(result: SurrogateStage, csv_path: Path, json_path: Path | None = None,
                 *, config_hash: str = "") -> None:
    """The Table 1 analogue as CSV (and as JSON with the screening effects)."""
    write_table_csv(result.table, csv_path)
    if json_path is None:
        return
    extra = {"config_hash": config_hash, "cache_key": result.cache_key,
             "n_samples": result.n_samples, "n_validation": result.n_validation,
             "n_failed_training": result.n_failed_training,
             "n_failed_validation": result.n_failed_validation,
             "n_failed_screening": result.n_failed_screening,
             "selected_terms": {k: result.model_file.coefficients[k].powers.tolist()
                                for k in COEFFICIENT_NAMES},
             "screening": {s.coefficient: s.as_dict() for s in result.screening}}
    write_table_json(result.table, json_path, extra=extra)


def fit_figure(result: SurrogateStage, name: str) -> bytes:
    """PNG of coefficient ``name``'s fit against the full model (held-out scatter and curves
    at the stage's curve condition)."""
    k = COEFFICIENT_NAMES.index(name)
    r = result.selected()[name]
    mach, alt, phi = result.curve_condition
    return fit_figure_png(
        name, result.validation_model[:, k], result.validation_fit[:, k],
        alphas_deg=np.rad2deg(result.curve_alphas),
        delta_es_deg=np.rad2deg(result.curve_deltas),
        model_curves=result.curves_model[k], fit_curves=result.curves_fit[k],
        condition=f"Mach {mach:g}, {alt / 1e3:g} km, phi {phi:g}",
        metrics_text=f"held-out VAF {r.vaf:.2f} %, RMSE {r.rmse:.3g}")


def fit_figures(result: SurrogateStage) -> dict[str, bytes]:
    """PNG of each coefficient's fit against the full model: ``{"fit_CL": png, ...}``."""
    return {f"fit_{name}": fit_figure(result, name) for name in COEFFICIENT_NAMES}


def write_fit_figures(result: SurrogateStage, folder: Path) -> list[Path]:
    """Write :func:`fit_figures` as ``folder/fit_<coefficient>.png``."""
    return [atomic_write_bytes(folder / f"{name}.png", png)
            for name, png in fit_figures(result).items()]
