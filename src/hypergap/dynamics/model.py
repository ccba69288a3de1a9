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

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics.differences import as_stack as _as_stack
from hypergap.dynamics.differences import central_difference, forward_difference
from hypergap.dynamics.domain import normalize_domain
from hypergap.dynamics.full_adapter import (
    DampedFullModel,
    _DampedFullModelAdapter,
    _FullModelAdapter,
)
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
