"""The full aero-propulsive model presented as a coefficient object of a
:class:`hypergap.dynamics.model.FlightModel` (:meth:`FlightModel.from_full_model`): its
coefficients (the panel aerodynamics once per distinct aerodynamic condition), its input
limits for the finite-difference stencil and, for a model with ``rate_derivatives``, its pitch
damping (docs/dynamics.md, docs/pitch-damping.md)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from hypergap.dynamics.domain import normalize_domain
from hypergap.model.full import INPUT_LIMITS, FullModel, RateDerivatives
from hypergap.propulsion import scramjet_performance
from hypergap.validation import check_range
from hypergap.vocabulary import VARIABLES, AeroCoefficients

__all__ = ["DampedFullModel"]


@runtime_checkable
class DampedFullModel(Protocol):
    """What :meth:`FlightModel.from_full_model` needs for pitch damping: the
    :meth:`hypergap.model.FullModel.rate_derivatives` method."""

    def rate_derivatives(self, alpha, delta_e, mach) -> RateDerivatives:
        """CL_q, Cm_q at (alpha, delta_e, mach)."""


class _FullModelAdapter:
    """Present :class:`hypergap.model.FullModel` (or a stand-in with ``evaluate`` returning a
    result with ``.coefficients``) as a rate-independent coefficient object."""

    def __init__(self, full_model) -> None:
        self.full_model = full_model
        vc = getattr(full_model, "vehicle_constants", None)
        if vc is None:
            # evaluate once at a representative point to read the constants
            dom = normalize_domain(getattr(full_model, "domain", None))
            mid = [0.5 * sum(dom[v]) if v in dom else d for v, d in
                   zip(VARIABLES, (0.03, 0.0, 6.0, 0.5, 25000.0))]
            vc = full_model.evaluate(*mid).vehicle_constants
        self.vehicle = vc
        self.domain = getattr(full_model, "domain", None)
        self.hard_limits = _full_model_limits()

    def evaluate(self, alpha, delta_e, mach, phi, altitude) -> AeroCoefficients:
        """The full model's coefficients; for :class:`hypergap.model.FullModel`, its panel
        aerodynamics (CL, CD, Cm: 97 % of the cost, independent of phi) once per distinct
        (alpha, delta_e, mach, altitude) and the scramjet's C_T (independent of delta_e) once
        per distinct (alpha, mach, phi, altitude) (:meth:`_separated`)."""
        if isinstance(self.full_model, FullModel):
            c = self._separated(alpha, delta_e, mach, phi, altitude)
            if c is not None:
                return c
        return self.full_model.evaluate(alpha, delta_e, mach, phi, altitude).coefficients

    def _separated(self, alpha, delta_e, mach, phi, altitude) -> AeroCoefficients | None:
        """Coefficients from the distinct aerodynamic and propulsive conditions, or None when
        no aerodynamic condition repeats.

        A trim's start lattice (alpha x delta_e x phi) and its difference stencils (the phi
        steps; the delta_e steps for the engine) repeat conditions: the panel loads are
        computed once per distinct (alpha, delta_e, mach, altitude) (the same
        :meth:`FullModel.evaluate`, on fewer points; its values agree with the all-points
        call to rounding, ~1e-16, the panel sums being chunked by the number of conditions)
        and C_T = 2 F_T / (rho V^2 S_cap) once per distinct (alpha, mach, phi, altitude)
        by :func:`hypergap.propulsion.scramjet_performance`, as ``FullModel.evaluate``
        computes it (point by point: the same values).
        """
        try:
            arrs = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                         (alpha, delta_e, mach, phi, altitude)))
        except ValueError:
            return None  # FullModel.evaluate names the problem
        shape = arrs[0].shape
        a, d, m, p, h = (x.reshape(-1) for x in arrs)
        if a.size < 2 or not all(np.all(np.isfinite(x)) for x in (a, d, m, p, h)):
            return None
        first, inverse = _distinct(a, d, m, h)
        if first.size == a.size:
            return None
        check_range("phi", p, *INPUT_LIMITS["phi"])  # the other four: in the distinct rows
        full = self.full_model
        c = full.evaluate(a[first], d[first], m[first], p[first], h[first]).coefficients
        e_first, e_inverse = _distinct(a, m, p, h)
        ct = np.asarray(scramjet_performance(full.flowpath, m[e_first], a[e_first], p[e_first],
                                             h[e_first], full.combustion).thrust_coefficient,
                        dtype=float)
        return AeroCoefficients(*(np.asarray(v, dtype=float)[inverse].reshape(shape)
                                  for v in (c.CL, c.CD, c.Cm)),
                                CT=ct.reshape(-1)[e_inverse].reshape(shape))


def _distinct(*columns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(index of each distinct row's first occurrence, each row's index into them) of the
    rows formed by ``columns`` (each (n,))."""
    _, first, inverse = np.unique(np.stack(columns, axis=-1), axis=0, return_index=True,
                                  return_inverse=True)
    return first, inverse.reshape(-1)


class _DampedFullModelAdapter(_FullModelAdapter):
    """The full model with its pitch damping: C(q_hat) = C + q_hat C_q for CL and Cm, the
    quasi-steady first-order form of a format-2 model file (docs/pitch-damping.md).

    The rate derivatives come from :meth:`hypergap.model.FullModel.rate_derivatives`; the
    last :data:`_RATE_CACHE` conditions are kept (a linearization asks for the same
    condition's rates after its coefficients).
    """

    def __init__(self, full_model: DampedFullModel) -> None:
        super().__init__(full_model)
        # ((key, (CL_q, Cm_q)), ...), newest first; replaced whole (an immutable tuple)
        self._recent: tuple = ()

    def _rates(self, alpha, delta_e, mach) -> tuple[np.ndarray, np.ndarray]:
        arrs = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                     (alpha, delta_e, mach)))
        key = (arrs[0].shape, *(a.tobytes() for a in arrs))
        for k, v in self._recent:
            if k == key:
                return v
        r = self.full_model.rate_derivatives(*arrs)
        v = (np.asarray(r.CL_q, dtype=float), np.asarray(r.Cm_q, dtype=float))
        self._recent = ((key, v),) + self._recent[:_RATE_CACHE - 1]
        return v

    def evaluate(self, alpha, delta_e, mach, phi, altitude, q_hat=None) -> AeroCoefficients:
        c = super().evaluate(alpha, delta_e, mach, phi, altitude)
        if q_hat is None or not np.any(np.asarray(q_hat) != 0.0):
            return c
        cl_q, cm_q = self._rates(alpha, delta_e, mach)
        qh = np.asarray(q_hat, dtype=float)
        return AeroCoefficients(CL=np.asarray(c.CL) + qh * cl_q, CD=c.CD,
                                Cm=np.asarray(c.Cm) + qh * cm_q, CT=c.CT)

    def rate_derivatives(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """(CL_q, 0, Cm_q, 0) [-], shape (4, ...) over the broadcast of the five inputs."""
        shape = np.broadcast_shapes(*(np.shape(v) for v in
                                      (alpha, delta_e, mach, phi, altitude)))
        cl_q, cm_q = self._rates(alpha, delta_e, mach)
        z = np.zeros(shape)
        return np.stack([np.broadcast_to(cl_q, shape), z, np.broadcast_to(cm_q, shape), z])


#: Conditions whose rate derivatives a damped full-model adapter keeps.
_RATE_CACHE = 8


def _full_model_limits() -> dict:
    """Input ranges accepted by :class:`hypergap.model.FullModel` (``model.full.INPUT_LIMITS``)."""
    return {var: (float(lo), float(hi)) for var, (lo, hi) in INPUT_LIMITS.items()}
