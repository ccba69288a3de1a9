"""The full model's result records: :class:`FullModelResult` (coefficients, forces, moments
and the engine result of :meth:`hypergap.model.FullModel.evaluate`), :class:`AeroPart` (its
aerodynamic part), :class:`RateDerivatives` (the pitch damping) and :class:`ModelCurves` (the
paper's Figures 2-3 data).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.propulsion import ScramjetPerformance
from hypergap.vocabulary import AeroCoefficients

__all__ = ["AeroPart", "FullModelResult", "ModelCurves", "RateDerivatives"]


@dataclass(frozen=True)
class AeroPart:
    """Aerodynamic coefficients of flat arrays of conditions (:meth:`FullModel.aero_coefficients`).

    Attributes
    ----------
    CL, CD, Cm : numpy.ndarray, shape (n,)
        Totals (pressure + friction), Cm about the CG.
    CL_friction, CD_friction, Cm_friction : numpy.ndarray, shape (n,)
        The skin-friction part of the totals (zeros when inviscid).
    CL_q, Cm_q : numpy.ndarray or None, shape (n,)
        Rate derivatives dCL/dq_hat, dCm/dq_hat with q_hat = q c / (2 V) (``None`` unless
        asked for).
    valid : numpy.ndarray of bool, shape (n,)
        False where a panel pressure failed.
    """

    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CL_friction: np.ndarray
    CD_friction: np.ndarray
    Cm_friction: np.ndarray
    CL_q: np.ndarray | None
    Cm_q: np.ndarray | None
    valid: np.ndarray


@dataclass(frozen=True)
class RateDerivatives:
    """Pitch-damping derivatives of the full model (:meth:`FullModel.rate_derivatives`).

    Attributes
    ----------
    CL_q, Cm_q : numpy.ndarray
        dCL/dq_hat, dCm/dq_hat (about the CG), q_hat = q c / (2 V) positive nose up [-], in
        the broadcast shape of (alpha, delta_e, mach).  From the pressure loads only, so they
        do not depend on phi or the altitude.
    valid : numpy.ndarray of bool
        False where a panel pressure failed.
    """

    CL_q: np.ndarray
    Cm_q: np.ndarray
    valid: np.ndarray


@dataclass(frozen=True)
class FullModelResult:
    """Aero-propulsive coefficients, forces and moments at many flight conditions.

    All arrays have the broadcast shape of the five conditions.

    Attributes
    ----------
    CL, CD, Cm, CT : numpy.ndarray
        Lift, drag, aerodynamic pitching moment (about the CG, nose up) on S, S c, and the
        thrust coefficient on S_cap [-].  CL, CD, Cm include skin friction.
    CD_friction, CL_friction, Cm_friction : numpy.ndarray
        Skin-friction part of CD, CL, Cm [-] (zeros when friction is disabled).
    CL_q, Cm_q : numpy.ndarray or None
        Pitch-damping derivatives dCL/dq_hat, dCm/dq_hat, q_hat = q c / (2 V) positive nose up
        [-] (one-sided difference of the rotating-panel pressure loads; ``None`` unless
        ``rates=True``).
    lift, drag : numpy.ndarray
        q S CL, q S CD [N].
    pitching_moment : numpy.ndarray
        Aerodynamic pitching moment q S c Cm about the CG [N m] (thrust not included).
    thrust : numpy.ndarray
        Thrust along the body x axis, forward [N].
    thrust_moment : numpy.ndarray
        z_T T [N m] (nose up positive).
    dynamic_pressure, velocity : numpy.ndarray
        q [Pa] and V [m/s].
    propulsion_flags : numpy.ndarray of int
        :class:`hypergap.propulsion.EngineFlag` bits.
    aero_valid : numpy.ndarray of bool
        False where a panel pressure failed (that panel is left out of the sums).
    propulsion : ScramjetPerformance
        Full engine result (stations, Isp, limiting phi ...).
    """

    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CT: np.ndarray
    lift: np.ndarray
    drag: np.ndarray
    pitching_moment: np.ndarray
    thrust: np.ndarray
    thrust_moment: np.ndarray
    dynamic_pressure: np.ndarray
    velocity: np.ndarray
    propulsion_flags: np.ndarray
    aero_valid: np.ndarray
    propulsion: ScramjetPerformance
    CD_friction: np.ndarray | None = None
    CL_friction: np.ndarray | None = None
    Cm_friction: np.ndarray | None = None
    CL_q: np.ndarray | None = None
    Cm_q: np.ndarray | None = None

    @property
    def coefficients(self) -> AeroCoefficients:
        """The four coefficients as :class:`AeroCoefficients`."""
        return AeroCoefficients(CL=self.CL, CD=self.CD, Cm=self.Cm, CT=self.CT)

    @property
    def total_pitching_moment(self) -> np.ndarray:
        """M_y = q S c Cm + z_T T [N m]."""
        return self.pitching_moment + self.thrust_moment


@dataclass(frozen=True)
class ModelCurves:
    """Coefficients versus alpha for several delta_e at one Mach, altitude and phi
    (the paper's Figures 2-3).

    Attributes
    ----------
    mach, altitude, phi : float
        Condition [-, m, -].
    alphas : numpy.ndarray, shape (n_alpha,)
        Angles of attack [rad].
    delta_es : numpy.ndarray, shape (n_delta,)
        Elevon deflections [rad].
    CL, CD, Cm, CT : numpy.ndarray, shape (n_delta, n_alpha)
        Coefficients [-].
    """

    mach: float
    altitude: float
    phi: float
    alphas: np.ndarray
    delta_es: np.ndarray
    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CT: np.ndarray
