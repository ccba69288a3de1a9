"""The model file's content: :class:`ModelFile` and the format's names and limits.

A model file is a TOML description of a polynomial aero-propulsive model (format
``hypergap-model/2``, ``docs/model-file.md``); :mod:`hypergap.surrogate.modelfile_read` parses
it, :mod:`hypergap.surrogate.modelfile_write` writes it and :mod:`hypergap.surrogate.modelfile`
gathers the public names.

Version 3 adds the optional ``[correction]`` table: a local corridor correction
``w(x) Q(u)`` per coefficient (:mod:`hypergap.surrogate.correction`); files without one are
still written as version 2.

Version 2 adds the rate variable ``q_hat = q c_bar / (2 V)`` (docs/architecture.md, Frames and
signs): a term may carry ``q_hat = 1`` in its powers (quasi-steady rate derivatives are linear in
q_hat, so the allowed power range is [0, 1]).  Each coefficient is then C = P(x) + q_hat * P_q(x)
with P_q the rate derivative dC/dq_hat (e.g. Cm_q, CL_q), a polynomial in the five flight variables.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from hypergap.atmosphere import MAX_ALTITUDE
from hypergap.records import Record
from hypergap.surrogate.correction import LocalCorrection
from hypergap.surrogate.polynomial import Polynomial, coefficient_polynomials
from hypergap.surrogate.polynomial_set import PolynomialSet
from hypergap.validation import InputError
from hypergap.vocabulary import (
    COEFFICIENT_NAMES,
    VARIABLES,
    AeroCoefficients,
    VehicleConstants,
)

__all__ = ["CORRECTION_KEYS", "DOMAIN_LIMITS", "FORMAT", "FORMATS", "FORMAT_CORRECTION",
           "RATE_VARIABLE", "ModelFile", "domain_problem"]

#: The format tag :func:`~hypergap.surrogate.modelfile_write.dumps_model_file` writes for a
#: model without a local correction.
FORMAT = "hypergap-model/2"
#: The format tag of a model with a local corridor correction (the ``[correction]`` table).
FORMAT_CORRECTION = "hypergap-model/3"
#: The format tags :func:`~hypergap.surrogate.modelfile_read.loads_model_file` reads (version 1
#: has no ``q_hat`` variable, only version 3 has ``[correction]``).
FORMATS = ("hypergap-model/1", FORMAT, FORMAT_CORRECTION)
#: Name of the rate variable of format 2: q_hat = q c_bar / (2 V) [-].
RATE_VARIABLE = "q_hat"

#: Keys and units of the format, shared by the reader and the writer.
TOP_KEYS = ("format", "name", "vehicle", "domain", "coefficients", "provenance", "correction")
#: Keys of the ``[correction]`` table besides the coefficient names (format 3).
CORRECTION_KEYS = ("center", "half_width", "ramp")
VEHICLE_KEYS = ("mass", "pitch_inertia", "reference_area", "reference_length", "capture_area",
                "thrust_offset")
VEHICLE_UNITS = ("kg", "kg m^2", "m^2   (S)", "m     (c_bar)", "m^2   (S_cap)",
                 "m     (z_T in M_y = q S c_bar Cm + z_T T)")
VARIABLE_UNITS = {"alpha": "rad", "delta_e": "rad", "mach": "-", "phi": "-", "altitude": "m"}
TERM_KEYS = ("c", "powers")

#: Physical limits of each domain variable [SI, rad]: angles within a quarter turn, Mach above
#: zero (negative powers of Mach are allowed), phi not negative, the altitude inside the US
#: Standard Atmosphere 1976 range of :mod:`hypergap.atmosphere` (the flight model's air data).
DOMAIN_LIMITS: Mapping[str, tuple[float, float]] = MappingProxyType({
    "alpha": (-math.pi / 2, math.pi / 2),
    "delta_e": (-math.pi / 2, math.pi / 2),
    "mach": (0.0, math.inf),
    "phi": (0.0, math.inf),
    "altitude": (0.0, MAX_ALTITUDE),
})


def domain_problem(key: str, lo: float, hi: float) -> str | None:
    """Why ``domain.key = [lo, hi]`` is not acceptable, or None."""
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        return f"domain.{key} = [{lo!r}, {hi!r}] must be finite with lower < upper"
    plo, phi_ = DOMAIN_LIMITS[key]
    low_bad = lo <= plo if key == "mach" else lo < plo
    if low_bad or hi > phi_:
        left = "(" if key == "mach" else "["
        unit = VARIABLE_UNITS[key]
        return (f"domain.{key} = [{lo!r}, {hi!r}] {unit} is outside the physical limits "
                f"{left}{plo:.6g}, {phi_:.6g}] {unit}")
    return None


@dataclass(frozen=True)
class ModelFile(Record):
    """A complete polynomial model: vehicle constants, four coefficient polynomials, metadata.

    Attributes
    ----------
    name : str
        Model name.
    vehicle : VehicleConstants
        Mass, inertia and reference quantities (SI).
    coefficients : Mapping[str, Polynomial]
        One polynomial per coefficient, keys exactly ``CL, CD, Cm, CT``.
    domain : Mapping[str, tuple[float, float]]
        Validity range per variable (subset of :data:`VARIABLES`; may be empty) [SI, rad].
    provenance : Mapping[str, object]
        Free-form metadata (config hash, sample count, seed, metrics, date ...): TOML values
        (str, int, float, bool, lists and nested mappings of them).
    rate_coefficients : Mapping[str, Polynomial]
        Rate derivatives dC/dq_hat per coefficient (``Cm_q``, ``CL_q`` ...), polynomials in the
        five flight variables; the coefficient is C = P + q_hat P_q with
        q_hat = q c_bar / (2 V) [-].  Missing keys are identically zero (always the case for a
        version-1 file).
    correction : LocalCorrection or None
        Local corridor correction ``w(x) Q(u)`` added to the coefficients
        (:mod:`hypergap.surrogate.correction`; format 3), or None.
    """

    FORMAT_VERSION = 2

    name: str
    vehicle: VehicleConstants
    coefficients: Mapping[str, Polynomial]
    domain: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    provenance: Mapping[str, object] = field(default_factory=dict)
    rate_coefficients: Mapping[str, Polynomial] = field(default_factory=dict)
    correction: LocalCorrection | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise InputError("name", f"name must be a string, got {type(self.name).__name__}")
        if not isinstance(self.vehicle, VehicleConstants):
            raise InputError("vehicle", "vehicle must be a VehicleConstants")
        coefs = dict(self.coefficients)
        if set(coefs) != set(COEFFICIENT_NAMES):
            raise InputError("coefficients", f"coefficients must have exactly the keys "
                                             f"{', '.join(COEFFICIENT_NAMES)}; got "
                                             f"{', '.join(sorted(coefs))}")
        coefs = coefficient_polynomials("coefficients", coefs)
        dom = {}
        for k, v in dict(self.domain).items():
            if k not in VARIABLES:
                raise InputError(f"domain.{k}", f"unknown variable {k!r} in domain; allowed: "
                                                f"{', '.join(VARIABLES)}")
            lo, hi = (float(x) for x in v)
            problem = domain_problem(k, lo, hi)
            if problem:
                raise InputError(f"domain.{k}", problem)
            dom[k] = (lo, hi)
        rates = coefficient_polynomials("rate_coefficients", self.rate_coefficients)
        object.__setattr__(self, "coefficients",
                           MappingProxyType({k: coefs[k] for k in COEFFICIENT_NAMES}))
        object.__setattr__(self, "rate_coefficients", MappingProxyType(
            {k: rates.get(k, Polynomial.zero()) for k in COEFFICIENT_NAMES}))
        object.__setattr__(self, "domain",
                           MappingProxyType({k: dom[k] for k in VARIABLES if k in dom}))
        object.__setattr__(self, "provenance", MappingProxyType(dict(self.provenance)))
        # the eight polynomials (C, then dC/dq_hat) evaluated in one call (not a field)
        object.__setattr__(self, "_polynomials", PolynomialSet.of(
            [self.coefficients[k] for k in COEFFICIENT_NAMES]
            + [self.rate_coefficients[k] for k in COEFFICIENT_NAMES]))
        if self.correction is not None and not isinstance(self.correction, LocalCorrection):
            raise InputError("correction", "correction must be a LocalCorrection or None")

    @property
    def has_rate_terms(self) -> bool:
        """Whether any coefficient depends on q_hat (a version-2 feature)."""
        return any(p.n_terms for p in self.rate_coefficients.values())

    def evaluate(self, alpha, delta_e, mach, phi, altitude, q_hat=0.0) -> AeroCoefficients:
        """The four coefficients at the given flight conditions (broadcast).

        Parameters
        ----------
        alpha, delta_e : array_like
            Angle of attack and elevon deflection [rad].
        mach, phi : array_like
            Mach number and equivalence ratio [-].
        altitude : array_like
            Geometric altitude [m].
        q_hat : array_like
            Non-dimensional pitch rate q c_bar / (2 V) [-], positive nose up; default 0.
        """
        both = self._polynomials.evaluate(alpha, delta_e, mach, phi, altitude)  # (..., 8)
        values = both[..., :4] + np.asarray(q_hat, dtype=float)[..., None] * both[..., 4:]
        if self.correction is not None:
            values = values + self.correction.values(alpha, delta_e, mach, phi, altitude)
        return AeroCoefficients(*(values[..., i] for i in range(4)))

    def evaluate_point(self, x: np.ndarray, q_hat: float = 0.0) -> np.ndarray:
        """(CL, CD, Cm, CT) at one point, shape (4,): the one-point path of a simulation's
        right-hand side, equal bit for bit to :meth:`evaluate` there (the same polynomial
        sums, :meth:`PolynomialSet.evaluate_point`, and correction,
        :meth:`LocalCorrection.values_point`).

        Parameters
        ----------
        x : numpy.ndarray
            (5,) float [alpha rad, delta_e rad, mach -, phi -, altitude m], finite.
        q_hat : float
            Non-dimensional pitch rate q c_bar / (2 V) [-].
        """
        both = self._polynomials.evaluate_point(x)  # (8,)
        values = both[:4] + q_hat * both[4:]
        if self.correction is not None:
            values = values + self.correction.values_point(x)
        return values

    def gradient(self, alpha, delta_e, mach, phi, altitude, q_hat=0.0) -> np.ndarray:
        """Exact partial derivatives w.r.t. the five flight variables at fixed q_hat, shape
        ``(4, ..., 5)`` (coefficient, points, variable)."""
        both = self._polynomials.gradient(alpha, delta_e, mach, phi, altitude)  # (..., 8, 5)
        q = np.asarray(q_hat, dtype=float)[..., None, None]
        grad = np.moveaxis(both[..., :4, :] + q * both[..., 4:, :], -2, 0)
        if self.correction is not None:
            grad = grad + self.correction.gradients(alpha, delta_e, mach, phi, altitude)
        return grad

    def rate_derivatives(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """dC/dq_hat of (CL, CD, Cm, CT), shape ``(4, ...)`` [-] (exact: C is linear in q_hat)."""
        both = self._polynomials.evaluate(alpha, delta_e, mach, phi, altitude)  # (..., 8)
        return np.moveaxis(both[..., 4:], -1, 0)

    def in_domain(self, alpha, delta_e, mach, phi, altitude) -> np.ndarray:
        """Boolean mask of the points inside every range of :attr:`domain` (broadcast)."""
        args = dict(zip(VARIABLES, np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (alpha, delta_e, mach, phi, altitude)))))
        mask = np.ones(args["alpha"].shape, dtype=bool)
        for k, (lo, hi) in self.domain.items():
            mask &= (args[k] >= lo) & (args[k] <= hi)
        return mask
