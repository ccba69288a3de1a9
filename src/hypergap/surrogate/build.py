"""End-to-end surrogate construction: database -> screening -> fits -> Table 1 analogue.

The four steps of the paper's section 2.3 (Liu et al. 2023): design of the sample points (an
optimized Latin hypercube, Eq. 14), selection of the model structure (IFFD screening, Eqs.
17--19, guiding forward term selection), identification of the coefficients (least squares on
scaled inputs) and verification on held-out points (VAF, RMSE, MSR, R^2, bias: the analogue of
the paper's Table 1).  The held-out points are a second, independent Latin hypercube.  The
paper's own Eq. 20 term structure is fitted on the same data for comparison.
"""

from __future__ import annotations

import csv
import dataclasses
import datetime as _dt
import io
import json
import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from hypergap import __version__
from hypergap._blas import single_blas_threaded
from hypergap.fileio import atomic_write_bytes
from hypergap.hashing import content_hash
from hypergap.records import Record
from hypergap.surrogate.candidates import DEFAULT_CANDIDATES, PAPER_EQ20, CandidateSet
from hypergap.surrogate.correction import LocalCorrection
from hypergap.surrogate.database import RATE_NAMES, SampleDatabase, build_databases
from hypergap.surrogate.fitting import (
    TARGET_VAF,
    FitMethod,
    GradientData,
    PolynomialFit,
    Selection,
    fit_polynomial,
)
from hypergap.surrogate.gradient_fit import gradient_enhanced_fit
from hypergap.surrogate.modelfile import ModelFile
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.surrogate.screening import ScreeningResult, iffd_analyze, iffd_design
from hypergap.validation import InputError, check_range
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES, VehicleConstants
from hypergap.workers import map_forked

__all__ = ["SurrogateResult", "SurrogateSettings", "TableRow", "build_surrogate",
           "bounds_array", "fit_all", "write_table_csv", "write_table_json"]

#: Stage progress callback: ``progress(stage, done, total)``.
StageProgress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class SurrogateSettings:
    """Settings of :func:`build_surrogate` (defaults: the run configuration's defaults).

    Attributes
    ----------
    n_samples, n_validation : int
        Training and held-out Latin-hypercube points.
    seed : int
        Master seed (LHS, screening, bootstrap).
    target_vaf : float
        Held-out VAF target per coefficient [%].
    screening_iterations : int
        IFFD iterations.
    null_fraction : float
        Share of null iterations per factor in the IFFD.
    n_bootstrap : int
        Bootstrap resamples of the screening.
    max_terms : int or None
        Largest number of terms per coefficient.
    method : FitMethod
        Solver of the final coefficients.
    selection : Selection
        Term selection strategy.
    lhs_outer : int
        ESE outer iterations of the Latin hypercube.
    chunk_size : int
        Points per call of the function.
    min_improvement : float
        Relative held-out error decrease a term must bring.
    compare_paper : bool
        Also fit the paper's Eq. 20 term structure on the same data.
    """

    n_samples: int = 1600
    n_validation: int = 400
    seed: int = 20230421
    target_vaf: float = TARGET_VAF.default
    screening_iterations: int = 64
    null_fraction: float = 0.25
    n_bootstrap: int = 400
    max_terms: int | None = 24
    method: FitMethod = FitMethod.LSTSQ
    selection: Selection = Selection.RANKED
    lhs_outer: int = 30
    chunk_size: int = 256
    min_improvement: float = 1e-3
    compare_paper: bool = True

    def __post_init__(self) -> None:
        for name, lo in (("n_samples", 10), ("n_validation", 2), ("screening_iterations", 4),
                         ("chunk_size", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < lo:
                raise InputError(name, f"{name} = {v!r} must be an integer >= {lo}")
        check_range("target_vaf", self.target_vaf, None, 100.0)
        check_range("null_fraction", self.null_fraction, 0.0, 1.0, lo_open=True, hi_open=True)
        object.__setattr__(self, "method", FitMethod(self.method))
        object.__setattr__(self, "selection", Selection(self.selection))

    def as_dict(self) -> dict:
        """JSON-able form (for hashing and provenance)."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["method"] = self.method.value
        out["selection"] = self.selection.value
        return out


@dataclass(frozen=True)
class TableRow(Record):
    """One row of the Table 1 analogue (held-out metrics of one fit).

    Attributes
    ----------
    coefficient : str
        CL, CD, Cm or CT.
    structure : str
        ``"selected"`` (IFFD-guided selection) or ``"paper Eq. 20"``.
    n_terms : int
        Terms of the fit.
    vaf, rmse, msr, r2, bias : float
        Held-out metrics (:class:`~hypergap.surrogate.metrics.FitMetrics`).
    n_validation : int
        Held-out points used.
    target_met : bool
        Whether the VAF target was reached.
    """

    coefficient: str
    structure: str
    n_terms: int
    vaf: float
    rmse: float
    msr: float
    r2: float
    bias: float
    n_validation: int
    target_met: bool


@dataclass(frozen=True, eq=False)
class SurrogateResult:
    """Everything :func:`build_surrogate` produced.

    Attributes
    ----------
    bounds : Mapping[str, tuple[float, float]]
        Range of each variable [SI, rad].
    settings : SurrogateSettings
    training, validation : SampleDatabase
        The two Latin-hypercube databases of the original model.
    screening : Mapping[str, ScreeningResult]
        IFFD screening per coefficient.
    fits : Mapping[str, PolynomialFit]
        The selected fit per coefficient.
    paper_fits : Mapping[str, PolynomialFit]
        Fits of the paper's Eq. 20 structure (empty if not requested).
    table : tuple of TableRow
        The Table 1 analogue: held-out metrics of every fit (the rate derivatives CL_q, Cm_q
        too, when fitted).
    cache_key : str
        Hash of the caller's key and the settings.
    rate_fits : Mapping[str, PolynomialFit]
        Fits of the rate derivatives ``CL_q``, ``Cm_q`` (dC/dq_hat) when the function returns
        them (the full model's ``FullModelResult.CL_q`` / ``.Cm_q``); empty otherwise.  They
        become the q_hat terms of the model file (format 2).
    gradient_data : Mapping[str, GradientData]
        The original model's values and partial derivatives the fits were also fitted to
        (gradient-enhanced least squares, :func:`~hypergap.surrogate.gradient_fit.
        gradient_enhanced_fit`), per coefficient; empty for the plain fit.
    gradient_weight : float
        Their weight relative to the value rows (0: the plain fit).
    correction : LocalCorrection or None
        Local corridor correction added to the fits in the model file
        (:func:`hypergap.surrogate.refinement.corridor_correction`); None for the plain fits.
    """

    bounds: Mapping[str, tuple[float, float]]
    settings: SurrogateSettings
    training: SampleDatabase
    validation: SampleDatabase
    screening: Mapping[str, ScreeningResult]
    fits: Mapping[str, PolynomialFit]
    paper_fits: Mapping[str, PolynomialFit]
    table: tuple[TableRow, ...]
    cache_key: str
    n_screening_failed: int = field(default=0)
    rate_fits: Mapping[str, PolynomialFit] = field(default_factory=dict)
    gradient_data: Mapping[str, GradientData] = field(default_factory=dict)
    gradient_weight: float = 0.0
    correction: LocalCorrection | None = None

    def model_file(self, vehicle: VehicleConstants, name: str = "hypergap surrogate",
                   config_hash: str = "") -> ModelFile:
        """The model file of the selected fits, with provenance."""
        metrics = {r.coefficient: {"vaf": r.vaf, "rmse": r.rmse, "msr": r.msr, "r2": r.r2,
                                   "bias": r.bias, "n_terms": r.n_terms}
                   for r in self.table if r.structure == "selected"}
        prov = {
            "config_hash": config_hash or self.cache_key,
            "n_samples": self.settings.n_samples,
            "n_validation": self.settings.n_validation,
            "n_failed": self.training.n_failed + self.validation.n_failed,
            "seed": self.settings.seed,
            "method": self.settings.method.value,
            "selection": self.settings.selection.value,
            "target_vaf": self.settings.target_vaf,
            "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "hypergap_version": __version__,
            "metrics": metrics,
        }
        rates = {_RATE_BASE[k]: f.polynomial for k, f in self.rate_fits.items()}
        return ModelFile(name=name, vehicle=vehicle,
                         coefficients={k: self.fits[k].polynomial for k in COEFFICIENT_NAMES},
                         domain=dict(self.bounds), provenance=prov, rate_coefficients=rates,
                         correction=self.correction)


#: Coefficient each rate derivative belongs to (CL_q = dCL/dq_hat, Cm_q = dCm/dq_hat).
_RATE_BASE = {"CL_q": "CL", "Cm_q": "Cm"}


def bounds_array(bounds) -> np.ndarray:
    """Bounds as a (5, 2) array from a mapping ``{variable: (lo, hi)}`` or an array."""
    if isinstance(bounds, Mapping):
        unknown = set(bounds) - set(VARIABLES)
        if unknown:
            raise InputError("bounds", f"unknown variable(s) {sorted(unknown)}; allowed: "
                                       f"{', '.join(VARIABLES)}")
        missing = [v for v in VARIABLES if v not in bounds]
        if missing:
            raise InputError("bounds", f"bounds missing for {', '.join(missing)}")
        b = np.array([[float(bounds[v][0]), float(bounds[v][1])] for v in VARIABLES])
    else:
        b = np.asarray(bounds, dtype=float)
        if b.shape != (len(VARIABLES), 2):
            raise InputError("bounds", f"bounds must have shape (5, 2), got {b.shape}")
    for v, (lo, hi) in zip(VARIABLES, b):
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise InputError(f"bounds.{v}", f"bounds.{v} = [{lo:g}, {hi:g}] must be finite with "
                                            f"lower < upper")
    if b[VARIABLES.index("mach"), 0] <= 0.0:
        raise InputError("bounds.mach", f"bounds.mach lower = {b[2, 0]:g} is outside the "
                                        f"allowed range (0, inf) (Mach^-1 terms)")
    return b


def build_surrogate(
    func: Callable,
    bounds,
    settings: SurrogateSettings | None = None,
    *,
    candidates: Mapping[str, CandidateSet] | None = None,
    progress: StageProgress | None = None,
    cache_dir: str | os.PathLike | None = None,
    cache_key: object = "",
    screening_func: Callable | None = None,
) -> SurrogateResult:
    """Build the polynomial surrogate of ``func`` over ``bounds``.

    Parameters
    ----------
    func : callable
        Maps an (n, 5) array of points (columns alpha [rad], delta_e [rad], mach, phi,
        altitude [m]) to an AeroCoefficients-like result or an (n, 4) array.
    bounds : mapping or array_like (5, 2)
        Range of each variable.
    settings : SurrogateSettings, optional
    candidates : mapping, optional
        Candidate set per coefficient (default
        :data:`~hypergap.surrogate.candidates.DEFAULT_CANDIDATES`).
    progress : callable, optional
        ``progress(stage, done, total)`` with stages ``"sampling"``, ``"database"``,
        ``"validation"``, ``"screening"``, ``"fitting"``.
    cache_dir : path, optional
        Database cache folder.
    cache_key : JSON-able
        Identifies ``func`` (e.g. the geometry config hash) for the cache.
    screening_func : callable, optional
        The function evaluated at the IFFD screening points, where only CL, CD, Cm and CT are
        used: ``func`` without what the screening does not read (e.g. the full model without
        its rate derivatives); it must give the same four coefficients as ``func``.  Default
        ``func``.  Its database is cached under ``[cache_key, "screening"]``.

    Returns
    -------
    SurrogateResult
    """
    s = settings or SurrogateSettings()
    cands = dict(DEFAULT_CANDIDATES if candidates is None else candidates)
    if set(cands) != set(COEFFICIENT_NAMES):
        raise InputError("candidates", f"candidates must have the keys "
                                       f"{', '.join(COEFFICIENT_NAMES)}")
    b = bounds_array(bounds)
    key = content_hash("hypergap-surrogate/1", cache_key, s.as_dict(), b)

    def stage(name):
        return (lambda done, total: progress(name, done, total)) if progress else None

    # the training and held-out designs are independent: side by side on the cores
    lhs, lhs_v = map_forked(
        lambda job: latin_hypercube(job[0], b, seed=job[1], n_outer=s.lhs_outer),
        [(s.n_samples, s.seed), (s.n_validation, s.seed + 1)], progress=stage("sampling"))
    design = iffd_design(b, seed=s.seed + 2, n_iterations=s.screening_iterations,
                         null_fraction=s.null_fraction)
    screening_request = ((func, design.points, cache_key) if screening_func is None else
                         (screening_func, design.points, [cache_key, "screening"]))
    # the three databases' chunks in one pool of workers (each database as if built alone)
    train, val, scr_db = build_databases(
        [(func, lhs.points, cache_key), (func, lhs_v.points, cache_key), screening_request],
        chunk_size=s.chunk_size, cache_dir=cache_dir,
        progress=[stage("database"), stage("validation"), stage("screening")])
    if train.valid.sum() < 10 or val.valid.sum() < 2:
        raise InputError("func", f"too few successful evaluations of the model "
                                 f"({int(train.valid.sum())} training, {int(val.valid.sum())} "
                                 f"held-out)")
    screening = {k: iffd_analyze(design, scr_db.coefficient(k), n_bootstrap=s.n_bootstrap,
                                 seed=s.seed + 3) for k in COEFFICIENT_NAMES}
    fits, paper, rows, rate_fits = fit_all(train, val, screening, s, cands, b,
                                           progress=progress)
    return SurrogateResult(
        bounds=MappingProxyType({v: (float(lo), float(hi)) for v, (lo, hi) in zip(VARIABLES, b)}),
        settings=s, training=train, validation=val,
        screening=MappingProxyType(screening), fits=MappingProxyType(fits),
        paper_fits=MappingProxyType(paper), table=tuple(rows), cache_key=key,
        n_screening_failed=scr_db.n_failed, rate_fits=MappingProxyType(rate_fits))


@single_blas_threaded
def fit_all(train: SampleDatabase, val: SampleDatabase, screening: Mapping[str, ScreeningResult],
            s: SurrogateSettings, cands: Mapping[str, CandidateSet], b: np.ndarray, *,
            progress: StageProgress | None = None,
            gradients: Mapping[str, GradientData] | None = None, gradient_weight: float = 0.0,
            selection_vaf: float | None = None) -> tuple[dict, dict, list, dict]:
    """The fits of every coefficient on a training database (the term selection guided by the
    screening ranking), if requested of the paper's Eq. 20 structure, and of the rate
    derivatives when both databases carry them.

    ``gradients`` (per coefficient name) and ``gradient_weight`` > 0 refit the selected terms
    of those coefficients to the original model's values and derivatives as well
    (:func:`~hypergap.surrogate.gradient_fit.gradient_enhanced_fit`).  ``selection_vaf`` is the
    held-out VAF at which term selection stops (default ``s.target_vaf``; a larger value lets
    selection go on to ``s.max_terms`` or until a term brings less than
    ``s.min_improvement``); the target reported stays ``s.target_vaf``.

    Returns
    -------
    (fits, paper_fits, table rows, rate_fits)
    """
    fits, paper, rows = {}, {}, []
    n_steps = len(COEFFICIENT_NAMES) * (2 if s.compare_paper else 1)
    done = 0
    Xt, Xv = train.points[train.valid], val.points[val.valid]
    for k in COEFFICIENT_NAMES:
        yt, yv = train.coefficient(k)[train.valid], val.coefficient(k)[val.valid]
        stop = s.target_vaf if selection_vaf is None else selection_vaf
        fit = fit_polynomial(Xt, yt, candidates=cands[k], ranking=screening[k].ranking,
                             target_vaf=stop, validation=(Xv, yv), method=s.method,
                             selection=s.selection, max_terms=s.max_terms,
                             min_improvement=s.min_improvement, bounds=b)
        if gradients and k in gradients and gradient_weight > 0.0:
            fit = gradient_enhanced_fit(fit, Xt, yt, gradients[k], weight=gradient_weight,
                                        validation=(Xv, yv), target_vaf=s.target_vaf)
        elif stop != s.target_vaf:
            fit = dataclasses.replace(fit, target_met=bool(fit.metrics.vaf >= s.target_vaf))
        fits[k] = fit
        rows.append(_row(k, "selected", fit))
        done += 1
        if progress:
            progress("fitting", done, n_steps)
        if s.compare_paper:
            pf = fit_polynomial(Xt, yt, candidates=PAPER_EQ20[k], selection=Selection.ALL,
                                target_vaf=s.target_vaf, validation=(Xv, yv), method=s.method,
                                bounds=b)
            paper[k] = pf
            rows.append(_row(k, "paper Eq. 20", pf))
            done += 1
            if progress:
                progress("fitting", done, n_steps)
    rate_fits = {}
    if train.rates is not None and val.rates is not None:
        # the rate derivatives are fitted like their coefficient: same candidates and the
        # coefficient's IFFD variable ranking (screening the rates would need the IFFD points'
        # rates too; the coefficient's ranking is the natural proxy)
        for name in RATE_NAMES:
            base = _RATE_BASE[name]
            rate_fits[name] = fit_polynomial(
                Xt, train.rate(name)[train.valid], candidates=cands[base],
                ranking=screening[base].ranking, target_vaf=s.target_vaf,
                validation=(Xv, val.rate(name)[val.valid]), method=s.method,
                selection=s.selection, max_terms=s.max_terms,
                min_improvement=s.min_improvement, bounds=b)
            rows.append(_row(name, "selected", rate_fits[name]))   # reported like the others
    return fits, paper, rows, rate_fits


def _row(name: str, structure: str, fit: PolynomialFit) -> TableRow:
    m = fit.metrics
    return TableRow(coefficient=name, structure=structure, n_terms=fit.polynomial.n_terms,
                    vaf=m.vaf, rmse=m.rmse, msr=m.msr, r2=m.r2, bias=m.bias,
                    n_validation=m.n, target_met=fit.target_met)


_COLUMNS = ("coefficient", "structure", "n_terms", "vaf", "rmse", "msr", "r2", "bias",
            "n_validation", "target_met")


def write_table_csv(table, path: str | os.PathLike) -> Path:
    """Write the Table 1 analogue as CSV (``vaf`` in %, floats as ``repr``)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(_COLUMNS)
    for r in table:
        w.writerow([repr(v) if isinstance(v, float) else v
                    for v in (getattr(r, c) for c in _COLUMNS)])
    return atomic_write_bytes(path, buf.getvalue().encode())


def write_table_json(table, path: str | os.PathLike, extra: Mapping | None = None) -> Path:
    """Write the Table 1 analogue as JSON (a list of rows; non-finite floats become null)."""
    def clean(v):
        return None if isinstance(v, float) and not math.isfinite(v) else v

    rows = [{c: clean(getattr(r, c)) for c in _COLUMNS} for r in table]
    doc = {"table": rows, **(dict(extra) if extra else {})}
    return atomic_write_bytes(path, (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode())
