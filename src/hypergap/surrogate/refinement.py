"""Adaptive refinement of the surrogate's database: samples added in a sub-box, the fits redone.

The refinement loop that decides *where* to add samples (the nu-gap between the surrogate's
and the full model's linearizations along the ascent) lives in
:mod:`hypergap.analysis.fidelity`; this module provides the two surrogate-side steps it
repeats (issue #16):

* :func:`sub_box`: the box of the database domain around a point, each side a given fraction
  of the domain's width (shifted inside the domain at its edges);
* :func:`refit`: evaluate the original model at new points (an optimized Latin hypercube of
  :func:`hypergap.surrogate.sampling.latin_hypercube` in the sub-box), append them to the
  training database and redo the fits with the run's own screening ranking, settings and
  term selection (:func:`hypergap.surrogate.build.fit_all`), validated on the same held-out
  database;
* :func:`corridor_correction`: the local corridor correction of
  :mod:`hypergap.surrogate.correction` fitted to the residuals of the fits in value and
  gradient at corridor points (the original model's values and partial derivatives there).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping
from types import MappingProxyType

import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.hashing import content_hash
from hypergap.surrogate.build import SurrogateResult, bounds_array, fit_all
from hypergap.surrogate.candidates import DEFAULT_CANDIDATES, CandidateSet
from hypergap.surrogate.correction import LocalCorrection, fit_correction
from hypergap.surrogate.database import SampleDatabase, build_database
from hypergap.surrogate.fitting import GradientData
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.validation import InputError, check_array, check_range
from hypergap.vocabulary import VARIABLES

__all__ = ["CorrectionSettings", "corridor_correction", "refit", "sub_box", "subbox_samples"]


@dataclasses.dataclass(frozen=True)
class CorrectionSettings:
    """Shape of the local corridor correction (:mod:`hypergap.surrogate.correction`).

    Attributes
    ----------
    margin : float
        Plateau half-width beyond the corridor's bounding box, per variable, as a fraction of
        the database domain width (> 0) [-].
    ramp : float
        Ramp width of the window as a fraction of the domain width (> 0) [-].
    degree : int
        Total degree of the correction polynomial Q.
    transverse_degree : int
        Largest summed power in Q of the variables not in ``along`` (1: linear across the
        corridor).
    along : tuple of str
        Variables of full degree in Q: the corridor's scheduling variable(s).
    ridge : float
        Relative ridge weight of the fit.
    """

    margin: float = 0.02
    ramp: float = 0.2
    degree: int = 3
    transverse_degree: int = 1
    along: tuple[str, ...] = ("mach",)
    ridge: float = 1e-6

    def __post_init__(self) -> None:
        check_range("correction margin", self.margin, 0.0, 1.0, lo_open=True)
        check_range("correction ramp", self.ramp, 0.0, 1.0, lo_open=True)
        check_range("correction ridge", self.ridge, 0.0, None)
        for name in ("degree", "transverse_degree"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise InputError(f"correction {name}", f"correction {name} = {v!r} must be an "
                                                       f"integer >= 0")


def sub_box(bounds, center, fraction: float) -> np.ndarray:
    """Sub-box of ``bounds`` around ``center``, each side ``fraction`` of the domain width.

    Parameters
    ----------
    bounds : mapping or array_like (5, 2)
        Database domain [SI, rad] (:func:`hypergap.surrogate.build.bounds_array`).
    center : array_like (5,)
        Point (alpha, delta_e, mach, phi, altitude) [rad, rad, -, -, m]; clipped to the domain.
    fraction : float
        Side of the sub-box relative to the domain (0, 1].

    Returns
    -------
    numpy.ndarray
        (5, 2) sub-box, inside the domain (shifted, not shrunk, at its edges).
    """
    b = bounds_array(bounds)
    c = check_array("center", center, shape=(len(VARIABLES),))
    if not np.all(np.isfinite(c)):
        raise InputError("center", f"center = {c.tolist()} must be finite")
    f = check_range("fraction", fraction, 0.0, 1.0, lo_open=True)
    width = f * (b[:, 1] - b[:, 0])
    lo = np.clip(np.clip(c, b[:, 0], b[:, 1]) - 0.5 * width, b[:, 0], b[:, 1] - width)
    return np.stack([lo, lo + width], axis=1)


def subbox_samples(box, n: int, *, seed: int, n_outer: int = 10) -> np.ndarray:
    """``n`` optimized Latin-hypercube points in ``box`` (Jin, Chen & Sudjianto 2005)."""
    return latin_hypercube(n, box, seed=seed, n_outer=n_outer).points


def refit(result: SurrogateResult, func: Callable, new_points, *,
          candidates: Mapping[str, CandidateSet] | None = None,
          cache_dir: str | os.PathLike | None = None, cache_key: object = "",
          gradient_data: Mapping[str, GradientData] | None = None,
          gradient_weight: float | None = None,
          selection_vaf: float | None = None) -> SurrogateResult:
    """The surrogate refitted on its training database plus ``new_points`` (and, with
    ``gradient_data``, to the original model's derivatives as well).

    Parameters
    ----------
    result : SurrogateResult
        From :func:`hypergap.surrogate.build.build_surrogate` (or a previous :func:`refit`).
    func : callable
        The original model, as given to ``build_surrogate``.
    new_points : array_like (n, 5)
        Points to add [SI, rad], inside ``result.bounds``.
    candidates : mapping, optional
        Candidate sets (default :data:`~hypergap.surrogate.candidates.DEFAULT_CANDIDATES`,
        as ``build_surrogate``).
    cache_dir, cache_key
        Database cache, as ``build_surrogate``.
    gradient_data : mapping of str to GradientData, optional
        Values and partial derivatives of the original model to add, per coefficient (appended
        to ``result.gradient_data``); the fits become gradient-enhanced least squares
        (:func:`hypergap.surrogate.gradient_fit.gradient_enhanced_fit`).
    gradient_weight : float, optional
        Their relative weight, >= 0 (default ``result.gradient_weight``).
    selection_vaf : float, optional
        Held-out VAF at which term selection stops (:func:`hypergap.surrogate.build.fit_all`).

    Returns
    -------
    SurrogateResult
        Same settings, screening and held-out database; training database extended.
    """
    X = check_array("new_points", new_points, ndim=2)
    b = bounds_array(result.bounds)
    if X.shape[1] != len(VARIABLES) or not np.all(np.isfinite(X)):
        raise InputError("new_points", f"new_points must be finite, shape (n, 5); got "
                                       f"{X.shape}")
    outside = (X < b[:, 0] - 1e-12 * np.abs(b[:, 0])) | (X > b[:, 1] + 1e-12 * np.abs(b[:, 1]))
    if np.any(outside):
        i, j = (int(v) for v in np.argwhere(outside)[0])
        raise InputError("new_points", f"new_points[{i}].{VARIABLES[j]} = {X[i, j]:g} is outside "
                                       f"the database range [{b[j, 0]:g}, {b[j, 1]:g}]")
    added = build_database(func, X, chunk_size=result.settings.chunk_size, cache_dir=cache_dir,
                           cache_key=cache_key)
    tr = result.training
    rates = None
    if tr.rates is not None and added.rates is not None:
        rates = np.vstack([tr.rates, added.rates])
    train = SampleDatabase(points=np.vstack([tr.points, added.points]),
                           values=np.vstack([tr.values, added.values]),
                           valid=np.concatenate([tr.valid, added.valid]),
                           key=content_hash("hypergap-database-refined/1", tr.key, added.key),
                           rates=rates)
    cands = dict(DEFAULT_CANDIDATES if candidates is None else candidates)
    grads = _merge_gradients(getattr(result, "gradient_data", {}) or {}, gradient_data or {})
    weight = (float(getattr(result, "gradient_weight", 0.0)) if gradient_weight is None
              else check_range("gradient_weight", gradient_weight, 0.0, None))
    fits, paper, rows, rate_fits = fit_all(train, result.validation, result.screening,
                                           result.settings, cands, b, gradients=grads,
                                           gradient_weight=weight, selection_vaf=selection_vaf)
    if not rate_fits:  # the added points carry no rates: keep the run's rate fits
        rate_fits = dict(getattr(result, "rate_fits", {}) or {})
    return dataclasses.replace(
        result, training=train, fits=MappingProxyType(fits), paper_fits=MappingProxyType(paper),
        rate_fits=MappingProxyType(rate_fits), gradient_data=MappingProxyType(grads),
        gradient_weight=weight,
        table=tuple(rows), cache_key=content_hash(
            "hypergap-surrogate-refined/2", result.cache_key, added.key, weight, selection_vaf,
            *[(k, g.points, g.values, g.gradients) for k, g in sorted(grads.items())]),
        correction=None)  # a correction belongs to the fits it was fitted on


@single_blas_threaded
def corridor_correction(result: SurrogateResult, data: Mapping[str, GradientData],
                        settings: CorrectionSettings | None = None) -> SurrogateResult:
    """``result`` with a local corridor correction fitted at the points of ``data``.

    Per coefficient of ``data`` the residuals of the selected fit (the original model minus the
    polynomial, in value and gradient at q_hat = 0) are fitted by
    :func:`hypergap.surrogate.correction.fit_correction` with a window whose plateau is the
    points' bounding box widened by ``settings.margin`` of the database domain
    (``result.bounds``) per side and whose ramps are ``settings.ramp`` of it.

    Parameters
    ----------
    result : SurrogateResult
        The fits to correct (any previous correction is replaced).
    data : mapping of str to GradientData
        The original model's values and partial derivatives at the corridor points (the same
        points for every coefficient).
    settings : CorrectionSettings, optional

    Returns
    -------
    SurrogateResult
        Same fits, ``correction`` set; its cache key extended.
    """
    s = settings or CorrectionSettings()
    if not data:
        raise InputError("corridor", "no corridor data for the correction")
    b = bounds_array(result.bounds)
    width = b[:, 1] - b[:, 0]
    x = np.vstack([g.points for g in data.values()])
    lo, hi = x.min(axis=0), x.max(axis=0)
    shape = dict(center=0.5 * (lo + hi), half_width=0.5 * (hi - lo) + s.margin * width,
                 ramp=s.ramp * width, degree=s.degree, transverse_degree=s.transverse_degree,
                 along=s.along, ridge=s.ridge)
    polys = {}
    for k, g in data.items():  # each coefficient on its own finite points, one window
        poly = result.fits[k].polynomial
        resid = (g.values - poly.evaluate(*g.points.T), g.gradients - poly.gradient(*g.points.T))
        polys[k] = fit_correction(g.points, {k: resid}, **shape).coefficients[k]
    corr = LocalCorrection(shape["center"], shape["half_width"], shape["ramp"], polys)
    return dataclasses.replace(result, correction=corr, cache_key=content_hash(
        "hypergap-surrogate-corrected/1", result.cache_key, dataclasses.asdict(s),
        *[(k, g.points, g.values, g.gradients) for k, g in sorted(data.items())]))


def _merge_gradients(old: Mapping[str, GradientData], new: Mapping[str, GradientData]
                     ) -> dict[str, GradientData]:
    """Per coefficient, the points of ``old`` followed by those of ``new``."""
    out = dict(old)
    for k, g in new.items():
        if k in out:
            o = out[k]
            g = GradientData(np.vstack([o.points, g.points]),
                             np.concatenate([o.values, g.values]),
                             np.vstack([o.gradients, g.gradients]))
        out[k] = g
    return out
