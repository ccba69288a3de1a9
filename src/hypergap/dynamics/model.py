"""The flight model: a coefficient model plus vehicle constants, gravity and the atmosphere.

A :class:`FlightModel` wraps *any* object with a method
``evaluate(alpha, delta_e, mach, phi, altitude) -> AeroCoefficients`` (a model file from
:mod:`hypergap.surrogate.modelfile`, the full model of :mod:`hypergap.model`, or a user's own
class) and, optionally, ``gradient(...) -> ndarray (4, ..., 5)`` with the exact partial derivatives
of (CL, CD, Cm, CT) with respect to (alpha, delta_e, mach, phi, altitude).

Derivatives of the coefficients (needed by trim and linearization) are taken

* from ``gradient`` when the coefficient object has one (exact; a polynomial model file),
* by the complex step (Squire & Trapp, SIAM Review 40, 1998) when the caller declares the
  model complex-safe (``complex_safe=True``),
* by central differences otherwise (the full aero-propulsive model is not complex-safe:
  shock relations use ``arcsin``/branch logic on real numbers). The steps are
  ``eps^(1/3) * scale`` per variable (truncation ~ step^2, round-off ~ eps/step). The stencil
  never leaves phi, Mach, altitude >= 0 nor an optional ``coefficients.hard_limits`` mapping
  ``variable -> (low, high)`` (the full model's accepted input ranges): second-order one-sided
  formulas are used at those limits.

Rate dependence: a coefficient object that has ``rate_derivatives(alpha, delta_e, mach, phi,
altitude) -> ndarray (4, ...)`` (dC/dq_hat) also accepts ``q_hat=`` in ``evaluate`` (and in
``gradient``); q_hat = q c_bar / (2 V) (docs/architecture.md, Frames and signs).  A model file
of format 2 is such an object.  Others are rate-independent (dC/dq_hat = 0).

Earth model (:class:`EarthModel`): ``FLAT`` is the paper's constant-g flat Earth; ``SPHERICAL`` is
a non-rotating sphere of radius R_E with inverse-square gravity g(h) = mu / (R_E + h)^2
(see :mod:`hypergap.dynamics.eom` for the equations).  The defaults R_E = 6,356,766 m and
mu = g0 R_E^2 are those of the US Standard Atmosphere 1976 (NOAA-S/T 76-1562, eq. 17:
g = g0 (r0 / (r0 + Z))^2), so both Earth models have the same gravity at sea level and the
spherical gravity is the one the atmosphere's geopotential altitude is built on.
"""

from __future__ import annotations

import types
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics.differences import as_stack as _as_stack
from hypergap.dynamics.differences import central_difference, forward_difference
from hypergap.model.full import INPUT_LIMITS, FullModel, RateDerivatives
from hypergap.propulsion import scramjet_performance
from hypergap.units import G0
from hypergap.validation import InputError, as_enum, check_range
from hypergap.vocabulary import VARIABLES, AeroCoefficients, EarthModel, VehicleConstants

__all__ = ["DampedFullModel", "DerivativeMethod", "EARTH_RADIUS", "FlightModel", "G0",
           "load_model"]

#: Standard gravity g0 [m/s^2] (US 1976).
#: Effective Earth radius r0 of US 1976 [m] (the radius of its geopotential altitude).
EARTH_RADIUS = 6356766.0


_PHYSICAL_LOW = np.array([-np.inf, -np.inf, 0.0, 0.0, 0.0])  # no negative Mach, phi, h
_CS_STEP = 1.0e-30
_MAX_ALTITUDE = 86000.0  # top of US 1976 as implemented in hypergap.atmosphere [m]
#: Indices of all five variables (alpha, delta_e, mach, phi, altitude).
ALL_VARIABLES = (0, 1, 2, 3, 4)


class DerivativeMethod:
    """How the coefficient partials are obtained (a small strategy tag, see the module doc)."""

    ANALYTIC = "analytic"
    COMPLEX_STEP = "complex-step"
    CENTRAL_DIFFERENCE = "central-difference"


def _pair(name: str, value) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError) as exc:
        raise InputError(name, f"{name} must be a (low, high) pair, got {value!r}") from exc
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo > hi:
        raise InputError(name, f"{name} = ({lo}, {hi}) must be finite with low <= high")
    return lo, hi


def normalize_domain(domain) -> Mapping[str, tuple[float, float]]:
    """Turn a domain description into a read-only mapping ``variable -> (low, high)``.

    Accepted: ``None`` (empty), a mapping from variable names to pairs, an object with a
    ``bounds`` mapping, an object with one attribute per variable (a pair, or an object with
    ``low``/``high`` or ``lo``/``hi``), or an object with ``lower``/``upper`` sequences in the
    order of :data:`hypergap.vocabulary.VARIABLES`.
    """
    if domain is None:
        return types.MappingProxyType({})
    if isinstance(domain, Mapping):
        items = dict(domain)
    elif isinstance(getattr(domain, "bounds", None), Mapping):
        items = dict(domain.bounds)
    elif hasattr(domain, "lower") and hasattr(domain, "upper"):
        items = {v: (lo, hi) for v, lo, hi in zip(VARIABLES, domain.lower, domain.upper)}
    else:
        items = {}
        for v in VARIABLES:
            if not hasattr(domain, v):
                continue
            b = getattr(domain, v)
            if b is None:
                continue
            for lo_n, hi_n in (("low", "high"), ("lo", "hi"), ("lower", "upper")):
                if hasattr(b, lo_n) and hasattr(b, hi_n):
                    b = (getattr(b, lo_n), getattr(b, hi_n))
                    break
            items[v] = b
    out = {}
    for key, val in items.items():
        if key not in VARIABLES:
            raise InputError("domain", f"domain variable {key!r} is not one of {list(VARIABLES)}")
        if val is None:
            continue
        out[key] = _pair(f"domain.{key}", val)
    return types.MappingProxyType(out)


@dataclass(frozen=True, eq=False)
class FlightModel:
    """A rigid-body longitudinal flight model (docs/architecture.md, Flight-model equations).

    Parameters
    ----------
    coefficients : object
        Has ``evaluate(alpha, delta_e, mach, phi, altitude) -> AeroCoefficients`` (inputs in
        [rad], [rad], [-], [-], [m], broadcast arrays) and optionally ``gradient(...)`` returning
        the exact partials, shape (4, ..., 5).
    vehicle : VehicleConstants
        Mass, pitch inertia, reference area and chord, capture area, thrust offset z_T.
    domain : mapping or object, optional
        Validity ranges of the coefficient model per variable (see :func:`normalize_domain`);
        taken from ``coefficients.domain`` when not given.
    g : float
        Gravitational acceleration [m/s^2] of the flat Earth (constant), default g0 = 9.80665;
        with the spherical Earth, the sea-level gravity (see ``gravitational_parameter``).
    name : str
        A label.
    complex_safe : bool
        Declare ``coefficients.evaluate`` safe for complex input (enables the complex step
        when there is no ``gradient``).
    earth : EarthModel or str
        ``"flat"`` (default, the paper's equations) or ``"spherical"`` (non-rotating).
    earth_radius : float
        R_E of the spherical Earth [m], default 6,356,766 (US 1976 r0).
    gravitational_parameter : float or None
        mu [m^3/s^2] of the spherical Earth; ``None`` gives g R_E^2 (US 1976: g0 r0^2).
    """

    coefficients: Any
    vehicle: VehicleConstants
    domain: Any = None
    g: float = G0
    name: str = ""
    complex_safe: bool = False
    earth: EarthModel = EarthModel.FLAT
    earth_radius: float = EARTH_RADIUS
    gravitational_parameter: float | None = None
    derivative_method: str = field(init=False)
    rate_dependent: bool = field(init=False)

    def __post_init__(self) -> None:
        if not callable(getattr(self.coefficients, "evaluate", None)):
            raise InputError(
                "coefficients",
                "coefficients must have a method evaluate(alpha, delta_e, mach, phi, altitude)",
            )
        if not isinstance(self.vehicle, VehicleConstants):
            raise InputError("vehicle", "vehicle must be a hypergap VehicleConstants")
        dom = self.domain if self.domain is not None else getattr(self.coefficients, "domain",
                                                                  None)
        object.__setattr__(self, "domain", normalize_domain(dom))
        object.__setattr__(self, "g", check_range("g", self.g, 0.0, 100.0, lo_open=True,
                                                  unit="m/s^2"))
        object.__setattr__(self, "earth", as_enum("earth", self.earth, EarthModel))
        object.__setattr__(self, "earth_radius", check_range(
            "earth_radius", self.earth_radius, 1.0, 1e12, unit="m"))
        mu = self.g * self.earth_radius**2 if self.gravitational_parameter is None \
            else self.gravitational_parameter
        object.__setattr__(self, "gravitational_parameter", check_range(
            "gravitational_parameter", mu, 0.0, None, lo_open=True, unit="m^3/s^2"))
        object.__setattr__(self, "rate_dependent",
                           callable(getattr(self.coefficients, "rate_derivatives", None)))
        if callable(getattr(self.coefficients, "gradient", None)):
            method = DerivativeMethod.ANALYTIC
        elif self.complex_safe:
            method = DerivativeMethod.COMPLEX_STEP
        else:
            method = DerivativeMethod.CENTRAL_DIFFERENCE
        object.__setattr__(self, "derivative_method", method)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_model_file(cls, model_file, *, g: float = G0, earth=EarthModel.FLAT,
                        **kw) -> FlightModel:
        """Wrap a :class:`hypergap.surrogate.modelfile.ModelFile` (exact polynomial gradient;
        its q_hat terms, if any, give the pitch damping).  ``kw``: ``earth_radius``,
        ``gravitational_parameter``."""
        return cls(model_file, model_file.vehicle, domain=getattr(model_file, "domain", None),
                   g=g, name=str(getattr(model_file, "name", "")), earth=earth, **kw)

    @classmethod
    def from_full_model(cls, full_model, *, g: float = G0, name: str = "full model",
                        earth=EarthModel.FLAT, **kw) -> FlightModel:
        """Wrap the full aero-propulsive model (:class:`hypergap.model.FullModel`).

        Its ``evaluate`` returns a result with ``.coefficients`` and ``.vehicle_constants``;
        partials are taken by central differences (the full model is not complex-safe).  A
        model with ``rate_derivatives(alpha, delta_e, mach)`` (:class:`DampedFullModel`, as
        :class:`hypergap.model.FullModel`) gives the pitch damping CL_q, Cm_q; the others are
        rate-independent.
        """
        adapter = _DampedFullModelAdapter(full_model) if isinstance(
            full_model, DampedFullModel) else _FullModelAdapter(full_model)
        return cls(adapter, adapter.vehicle, domain=getattr(full_model, "domain", None), g=g,
                   name=name, earth=earth, **kw)

    def gravity(self, altitude):
        """Gravitational acceleration [m/s^2] at geometric altitude [m]: g (flat Earth) or
        mu / (R_E + h)^2 (spherical)."""
        h = np.asarray(altitude, dtype=float)
        if self.earth is EarthModel.FLAT:
            return np.full(h.shape, self.g)
        return self.gravitational_parameter / (self.earth_radius + h) ** 2

    # ------------------------------------------------------------------ evaluation
    def bounds(self, variable: str) -> tuple[float, float] | None:
        """Domain (low, high) of one variable, or ``None`` when unbounded."""
        return self.domain.get(variable)

    def atmosphere(self, altitude):
        """Density [kg/m^3] and speed of sound [m/s] at geometric altitude [m] (US 1976)."""
        atm = standard_atmosphere(altitude)
        return np.asarray(atm.density, dtype=float), np.asarray(atm.speed_of_sound, dtype=float)

    def atmosphere_derivatives(self, altitude):
        """rho, a and their altitude derivatives by central differences (step 0.5 m).

        US 1976 is piecewise smooth in geometric altitude; within a layer the truncation error
        of the 0.5 m central difference is ~ (0.5 m / H)^2 ~ 1e-8 relative (H ~ 7 km).
        """
        h = np.asarray(altitude, dtype=float)
        rho, a = self.atmosphere(h)
        hp = np.minimum(h + 0.5, _MAX_ALTITUDE)
        hm = np.maximum(h - 0.5, 0.0)  # one-sided at the ends of the table
        rp, ap = self.atmosphere(hp)
        rm, am = self.atmosphere(hm)
        return rho, a, (rp - rm) / (hp - hm), (ap - am) / (hp - hm)

    def evaluate(self, alpha, delta_e, mach, phi, altitude, q_hat=None) -> AeroCoefficients:
        """Coefficients (CL, CD, Cm, CT) at broadcast flight conditions.

        ``q_hat`` = q c_bar / (2 V) [-] is passed on to a rate-dependent coefficient object
        (ignored by the others, whose dC/dq_hat is zero).
        """
        if q_hat is not None and self.rate_dependent:
            c = self.coefficients.evaluate(alpha, delta_e, mach, phi, altitude, q_hat=q_hat)
        else:
            c = self.coefficients.evaluate(alpha, delta_e, mach, phi, altitude)
        if not isinstance(c, AeroCoefficients):
            c = getattr(c, "coefficients", c)
        return c

    def evaluate_point(self, x: np.ndarray, q_hat: float) -> np.ndarray:
        """(CL, CD, Cm, CT) at one flight condition, shape (4,) [-]: :meth:`evaluate` without
        its broadcasting, for the right-hand side of a simulation.

        Parameters
        ----------
        x : numpy.ndarray
            (5,) float [alpha rad, delta_e rad, mach -, phi -, altitude m], finite.
        q_hat : float
            q c_bar / (2 V) [-] (ignored by a rate-independent coefficient object).

        Returns
        -------
        numpy.ndarray
            The coefficients' ``evaluate_point(x, q_hat)`` when they have one (a model file:
            equal bit for bit to :meth:`evaluate`), else :meth:`evaluate` at the point.
        """
        point = getattr(self.coefficients, "evaluate_point", None)
        if point is not None:
            return point(x, q_hat) if self.rate_dependent else point(x)
        c = self.evaluate(*x, q_hat=q_hat)
        return np.array([float(c.CL), float(c.CD), float(c.Cm), float(c.CT)])

    def rate_derivatives(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """dC/dq_hat of (CL, CD, Cm, CT), shape (4, ...) [-]; zero for a rate-independent
        coefficient object."""
        args = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                     (alpha, delta_e, mach, phi, altitude)))
        shape = (4,) + args[0].shape
        if not self.rate_dependent:
            return np.zeros(shape)
        return np.broadcast_to(np.asarray(self.coefficients.rate_derivatives(*args),
                                          dtype=float), shape)

    def coefficient_gradient(self, alpha, delta_e, mach, phi, altitude, q_hat=None
                             ) -> np.ndarray:
        """Partials of (CL, CD, Cm, CT) w.r.t. (alpha, delta_e, mach, phi, altitude) at fixed
        ``q_hat`` [-] (see :meth:`evaluate`).

        Returns
        -------
        numpy.ndarray
            Shape (4, ..., 5) over the broadcast shape of the inputs.
        """
        return self.coefficients_and_gradient(alpha, delta_e, mach, phi, altitude,
                                              q_hat=q_hat, value=False)[1]

    def coefficients_and_gradient(self, alpha, delta_e, mach, phi, altitude, q_hat=None, *,
                                  variables=ALL_VARIABLES, value: bool = True,
                                  forward: bool = False
                                  ) -> tuple[np.ndarray | None, np.ndarray]:
        """(CL, CD, Cm, CT) and their partials, from one vectorized coefficient evaluation
        when they are taken by central differences.

        Parameters
        ----------
        alpha, delta_e, mach, phi, altitude : array_like
            Conditions [rad, rad, -, -, m], broadcast.
        q_hat : array_like, optional
            Dimensionless pitch rate [-] (see :meth:`evaluate`).
        variables : tuple of int
            Indices into (alpha, delta_e, mach, phi, altitude) of the partials wanted; the
            other columns are NaN (a trim iteration needs alpha, delta_e and phi only: 6
            stencil points instead of 10).
        value : bool
            Also return the coefficients (``None`` otherwise).
        forward : bool
            First-order one-sided differences instead (one point per variable and the
            centre; truncation ~ step = 6e-6 relative): for the iteration matrix of a
            solver, whose roots do not depend on it, never for a linearization.

        Returns
        -------
        values : numpy.ndarray or None
            Shape (4, ...).
        gradient : numpy.ndarray
            Shape (4, ..., 5).
        """
        args = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                     (alpha, delta_e, mach, phi, altitude)))
        shape = args[0].shape
        with_rate = q_hat is not None and self.rate_dependent
        kw = {"q_hat": q_hat} if with_rate else {}
        if self.derivative_method == DerivativeMethod.CENTRAL_DIFFERENCE:
            def stacked(*z):
                return _as_stack(self.evaluate(*z, q_hat=qh), np.shape(z[0]))

            qh = None if q_hat is None else np.asarray(q_hat, dtype=float)
            lo_lim, hi_lim = self._fd_limits()
            if forward:
                return forward_difference(stacked, args, tuple(variables), hi_lim)
            return central_difference(stacked, args, tuple(variables), lo_lim, hi_lim, value)
        c0 = _as_stack(self.evaluate(*args, q_hat=q_hat), shape) if value else None
        if self.derivative_method == DerivativeMethod.ANALYTIC:
            grad = np.asarray(self.coefficients.gradient(*args, **kw), dtype=float)
            return c0, np.broadcast_to(grad, (4,) + shape + (5,))
        out = np.empty((4,) + shape + (5,))
        for k in range(5):
            z = [a.astype(complex) for a in args]
            z[k] = z[k] + 1j * _CS_STEP
            c = self.coefficients.evaluate(*z, **kw)
            out[..., k] = np.imag(_as_stack(c, shape)) / _CS_STEP
        return c0, out

    def _fd_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Range the finite-difference stencil may use: physical limits and ``hard_limits``."""
        lo = _PHYSICAL_LOW.copy()
        hi = np.full(5, np.inf)
        hard = getattr(self.coefficients, "hard_limits", None) or {}
        for k, var in enumerate(VARIABLES):
            if var in hard:
                lo[k] = max(lo[k], float(hard[var][0]))
                hi[k] = min(hi[k], float(hard[var][1]))
        return lo, hi

    def check_condition(self, mach, altitude) -> np.ndarray:
        """Boolean mask: flight condition inside the model's Mach and altitude domain."""
        ok = np.ones(np.broadcast(np.asarray(mach), np.asarray(altitude)).shape, dtype=bool)
        for var, val in (("mach", mach), ("altitude", altitude)):
            b = self.domain.get(var)
            if b is not None:
                v = np.asarray(val, dtype=float)
                ok &= (v >= b[0] * (1 - 1e-12)) & (v <= b[1] * (1 + 1e-12))
        return ok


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
        (alpha, delta_e, mach, altitude) and the scramjet's C_T (independent of delta_e) at
        every point (:meth:`_separated`)."""
        if isinstance(self.full_model, FullModel):
            c = self._separated(alpha, delta_e, mach, phi, altitude)
            if c is not None:
                return c
        return self.full_model.evaluate(alpha, delta_e, mach, phi, altitude).coefficients

    def _separated(self, alpha, delta_e, mach, phi, altitude) -> AeroCoefficients | None:
        """Coefficients from the distinct aerodynamic conditions, or None when none repeats.

        A trim's start lattice (alpha x delta_e x phi) and its central-difference stencil
        (the phi steps) repeat the aerodynamic condition at several phi: the panel loads are
        computed once per distinct condition (the same :meth:`FullModel.evaluate`, on fewer
        points; its values agree with the all-points call to rounding, ~1e-16, the panel sums
        being chunked by the number of conditions) and C_T = 2 F_T / (rho V^2 S_cap) comes
        from :func:`hypergap.propulsion.scramjet_performance` at every point, as in
        ``FullModel.evaluate``.
        """
        try:
            arrs = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                         (alpha, delta_e, mach, phi, altitude)))
        except ValueError:
            return None  # FullModel.evaluate names the problem
        shape = arrs[0].shape
        a, d, m, p, h = (x.reshape(-1) for x in arrs)
        key = np.stack([a, d, m, h], axis=-1)
        if key.shape[0] < 2 or not np.all(np.isfinite(key)):
            return None
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        if first.size == key.shape[0]:
            return None
        check_range("phi", p, *INPUT_LIMITS["phi"])  # the other four: in the distinct rows
        full = self.full_model
        c = full.evaluate(a[first], d[first], m[first], p[first], h[first]).coefficients
        inverse = inverse.reshape(-1)
        ct = scramjet_performance(full.flowpath, m, a, p, h, full.combustion).thrust_coefficient
        return AeroCoefficients(*(np.asarray(v, dtype=float)[inverse].reshape(shape)
                                  for v in (c.CL, c.CD, c.Cm)),
                                CT=np.asarray(ct, dtype=float).reshape(shape))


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


def load_model(path, *, g: float = G0, earth=EarthModel.FLAT, **kw) -> FlightModel:
    """Read a model file (``docs/model-file.md``) into a :class:`FlightModel`.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML model file.
    g : float
        Gravitational acceleration [m/s^2].
    earth : EarthModel or str
        ``"flat"`` or ``"spherical"``; ``kw`` as for :class:`FlightModel`.
    """
    from hypergap.surrogate.modelfile import read_model_file

    return FlightModel.from_model_file(read_model_file(path), g=g, earth=earth, **kw)
