"""LQI tracking controller (Liu et al. 2023, section 4.2, Eqs. 34-38), designed at one point.

Augmented plant (paper Eq. 34), with x_p = [dV, dgamma, dh, dalpha, dq] the plant states
relative to trim (the ``StateSet.CONTROL`` order of :mod:`hypergap.dynamics.linearize`),
du = [d delta_e, d phi] and r = [dV_r, dh_r]::

    x = [x_p; x_e],  x_e = integral of (r - C_p x_p) dt,
    x' = A x + B du + G r,   A = [[A_p, 0], [-C_p, 0]],  B = [[B_p], [0]],  G = [[0], [I]].

The integrator sign is MATLAB's ``lqi`` convention (x_e' = r - y).  python-control's
``lqr(..., integral_action=C)`` integrates +C x instead, so its integrator gains have the
opposite sign; the augmented system is therefore built here (a test checks the relation).

Cost (paper Eq. 35): J = 1/2 int(e' Q e + du' R du) with the error e = [r - C_p x_p; x_e]
= M r + H x, H = [[-C_p, 0], [0, I]], M = [[I], [0]].  The control law (paper Eqs. 36-38)::

    du = -K_x x - K_z r,   K_x = R^-1 B' P,
    K_z = R^-1 B' (P B R^-1 B' - A')^-1 (H' Q M + P G),

with P the stabilizing solution of A'P + PA - P B R^-1 B' P + H' Q H = 0.  Derivation (docs/
control.md): the costate of the tracking problem is lambda = P x + s with a constant s for a
constant r; substituting in lambda' = -H'Q(Mr + Hx) - A' lambda and matching the constant terms
gives (P B R^-1 B' - A') s = (H'QM + PG) r, and du = -R^-1 B' lambda.  (P B R^-1 B' - A')
= -(A - B K_x)' is invertible because the closed loop is Hurwitz.  s is also the limit of the
finite-horizon costate, which a test integrates independently.

For the robustness stage the controller is returned as K(s) (see :meth:`LQIController.as_system`)
with the negative-feedback convention du = -K(s) y of MATLAB's ``ncfmargin``.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

from hypergap._blas import single_blas_threaded
from hypergap.units import DEG
from hypergap.validation import InputError, StageFailure, check_range
from hypergap.vocabulary import CONTROL_STATE_NAMES

__all__ = [
    "CONTROL_STATES",
    "DEFAULT_Q",
    "DEFAULT_R",
    "LQIController",
    "augmented_system",
    "bryson_weights",
    "design_lqi",
    "lqi_gains",
    "loop_plant",
    "plant_matrices",
]

#: State names of the plant the controller is designed on (``StateSet.CONTROL``).
CONTROL_STATES: tuple[str, ...] = CONTROL_STATE_NAMES
def bryson_weights(max_errors, max_inputs) -> tuple[np.ndarray, np.ndarray]:
    """LQI weights by Bryson's rule, Q = diag(1/e_max^2), R = diag(1/u_max^2).

    Bryson & Ho, *Applied Optimal Control* (1975), section 5.4: each error and input is
    weighted by the inverse square of its largest acceptable value.

    Parameters
    ----------
    max_errors : sequence of 4 floats
        Acceptable [V_r - V [m/s], h_r - h [m], x_eV [m], x_eh [m s]], each > 0.
    max_inputs : sequence of 2 floats
        Acceptable [d delta_e [rad], d phi [-]], each > 0.

    Returns
    -------
    Q, R : numpy.ndarray
        (4, 4) and (2, 2) diagonal weights.
    """
    e = check_range("max_errors", np.asarray(max_errors, dtype=float), 0.0, np.inf,
                    lo_open=True, hi_open=True)
    u = check_range("max_inputs", np.asarray(max_inputs, dtype=float), 0.0, np.inf,
                    lo_open=True, hi_open=True)
    if e.shape != (4,) or u.shape != (2,):
        raise InputError("max_errors", f"Bryson's rule needs 4 errors and 2 inputs, got "
                                       f"{e.shape} and {u.shape}")
    return np.diag(1.0 / e**2), np.diag(1.0 / u**2)


#: The library's own default weights (for :func:`design_lqi` called without Q, R: tests,
#: benchmarks, scripts), by Bryson's rule on tight tracking errors: 5 m/s and 50 m (the
#: issue's tracking targets), 50 m and 500 m s for the integrals (the same errors held for
#: 10 s), 5 deg of elevon and 0.2 of equivalence ratio; see docs/control.md.  ``hypergap run``
#: does not use them: it designs with the ``[control]`` options of the run configuration
#: (their declaration in :mod:`hypergap.config` is the one default there), which are looser
#: so that the NCSM comes near the paper's 0.1.
DEFAULT_Q, DEFAULT_R = bryson_weights((5.0, 50.0, 50.0, 500.0), (5.0 * DEG, 0.2))


def _ctrl_names(sys) -> tuple[list[str] | None, list[str] | None]:
    states = getattr(sys, "state_labels", None)
    outputs = getattr(sys, "output_labels", None)
    return (list(states) if states is not None else None,
            list(outputs) if outputs is not None else None)


def plant_matrices(plant) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_p, B_p, C_p) of a plant: 5 states [V, gamma, h, alpha, q], inputs [delta_e, phi],
    outputs [V, h]; a python-control StateSpace or an (A, B, C) tuple."""
    if isinstance(plant, control.StateSpace):
        a, b, c, d = (np.asarray(m, dtype=float) for m in (plant.A, plant.B, plant.C, plant.D))
        if np.any(d != 0.0):
            raise InputError("plant", "the plant must be strictly proper (D = 0)")
        states, outputs = _ctrl_names(plant)
        if states is not None and not all(s.startswith("x[") for s in states) \
                and tuple(states) != CONTROL_STATES:
            raise InputError("plant", f"plant states {states} must be the CONTROL set "
                             f"{list(CONTROL_STATES)} (linearize(..., states=StateSet.CONTROL))")
        if outputs is not None and not all(o.startswith("y[") for o in outputs) \
                and tuple(outputs) != ("V", "h"):
            raise InputError("plant", f"plant outputs {outputs} must be ['V', 'h']")
    else:
        try:
            a, b, c = (np.asarray(m, dtype=float) for m in plant)
        except (TypeError, ValueError) as exc:
            raise InputError("plant", "plant must be a control.StateSpace or (A, B, C)") from exc
    if a.shape != (5, 5) or b.shape != (5, 2) or c.shape != (2, 5):
        raise InputError("plant", f"plant must have A 5x5, B 5x2, C 2x5; got {a.shape}, "
                         f"{b.shape}, {c.shape}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)) and np.all(np.isfinite(c))):
        raise InputError("plant", "plant matrices must be finite")
    return a, b, c


def _weight(name: str, w, n: int, default: np.ndarray, definite: bool) -> np.ndarray:
    m = default if w is None else np.asarray(w, dtype=float)
    if m.ndim == 1:
        m = np.diag(m)
    if m.shape != (n, n):
        raise InputError(name, f"{name} must be {n}x{n} or a length-{n} diagonal, got "
                         f"shape {m.shape}")
    if not np.allclose(m, m.T, rtol=0, atol=1e-12 * max(1.0, np.abs(m).max())):
        raise InputError(name, f"{name} must be symmetric")
    ev = np.linalg.eigvalsh(0.5 * (m + m.T))
    if (definite and ev.min() <= 0.0) or (not definite and ev.min() < -1e-12 * ev.max()):
        kind = "positive definite" if definite else "positive semidefinite"
        raise InputError(name, f"{name} must be {kind}; smallest eigenvalue {ev.min():.3g}")
    return 0.5 * (m + m.T)


@dataclass(frozen=True, eq=False)
class LQIController:
    """LQI tracking controller with the paper's feedforward (fixed gains).

    Attributes
    ----------
    A, B, G : numpy.ndarray
        Augmented system x' = A x + B du + G r (7x7, 7x2, 7x2).
    H, M : numpy.ndarray
        Error map e = M r + H x (4x7, 4x2).
    Q, R : numpy.ndarray
        Weights (4x4 on e, 2x2 on du).
    P : numpy.ndarray
        Stabilizing Riccati solution (7x7).
    K_x : numpy.ndarray
        State gain (2x7): columns [dV, dgamma, dh, dalpha, dq, x_eV, x_eh].
    K_z : numpy.ndarray
        Command feedforward (2x2) on r = [dV_r, dh_r] (paper Eq. 38).
    plant_A, plant_B, plant_C : numpy.ndarray
        The design plant.
    design_velocity, design_altitude : float or None
        Design point [m/s], [m] if known.
    closed_loop_poles : numpy.ndarray
        Eigenvalues of A - B K_x.
    """

    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    H: np.ndarray
    M: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    P: np.ndarray
    K_x: np.ndarray
    K_z: np.ndarray
    plant_A: np.ndarray
    plant_B: np.ndarray
    plant_C: np.ndarray
    design_velocity: float | None
    design_altitude: float | None
    closed_loop_poles: np.ndarray

    def gains_at(self, velocity=None, altitude=None) -> tuple[np.ndarray, np.ndarray]:
        """(K_x, K_z); the same at every flight condition for a fixed-gain design."""
        return self.K_x, self.K_z

    def delta_u(self, x_p, x_e, r=None) -> np.ndarray:
        """du = -K_x [x_p; x_e] - K_z r, vectorized over leading dimensions.

        Parameters
        ----------
        x_p : array_like
            Plant deviations [dV, dgamma, dh, dalpha, dq], shape (..., 5).
        x_e : array_like
            Integrator states, shape (..., 2).
        r : array_like, optional
            Command offsets [dV_r, dh_r], shape (..., 2); zero if omitted.
        """
        xp = np.asarray(x_p, dtype=float)
        xe = np.asarray(x_e, dtype=float)
        shape = np.broadcast_shapes(xp.shape[:-1], xe.shape[:-1])
        x = np.concatenate([np.broadcast_to(xp, shape + (5,)),
                            np.broadcast_to(xe, shape + (2,))], axis=-1)
        du = -x @ self.K_x.T
        if r is not None:
            du = du - np.asarray(r, float) @ self.K_z.T
        return du

    def closed_loop(self) -> control.StateSpace:
        """Linear closed loop from r = [dV_r, dh_r] to [dV, dh] (and its 7 states)."""
        a = self.A - self.B @ self.K_x
        b = self.G - self.B @ self.K_z
        c = np.hstack([self.plant_C, np.zeros((2, 2))])
        return control.ss(a, b, c, np.zeros((2, 2)),
                          states=list(CONTROL_STATES) + ["xe_V", "xe_h"],
                          inputs=["V_r", "h_r"], outputs=["V", "h"])

    def as_system(self) -> control.StateSpace:
        """The controller as K(s) for the loop with :meth:`loop_plant` (r = 0).

        K measures y = [dV, dgamma, dh, dalpha, dq] (all five plant states, SI/rad) and
        outputs [d delta_e, d phi] with *negative* feedback du = -K(s) y (MATLAB ``ncfmargin``
        convention, ``sign=-1``).  Its states are the integrators x_e' = -C_p y::

            A_K = 0 (2x2),  B_K = -C_p,  C_K = K_x[:, 5:],  D_K = K_x[:, :5],

        i.e. K(s) = K_p - K_i C_p / s.  Pair it with P = :meth:`loop_plant` (inputs
        [delta_e, phi], outputs the five states) for b(P, K).
        """
        return control.ss(np.zeros((2, 2)), -self.plant_C, self.K_x[:, 5:], self.K_x[:, :5],
                          states=["xe_V", "xe_h"], inputs=list(CONTROL_STATES),
                          outputs=["delta_e", "phi"])

    def loop_plant(self, plant=None) -> control.StateSpace:
        """Plant P with the outputs K measures: inputs [delta_e, phi], outputs the 5 states.

        ``plant`` defaults to the design plant; any plant with the same state set may be
        given (another flight condition, for the gap-margin map).
        """
        a, b = (self.plant_A, self.plant_B) if plant is None else plant_matrices(plant)[:2]
        return loop_plant(a, b)


#: (C, D) of the loop plant: the state feedback measures all five states, no feedthrough.
LOOP_C = np.eye(5)
LOOP_D = np.zeros((5, 2))
LOOP_C.flags.writeable = LOOP_D.flags.writeable = False


def loop_plant(a, b) -> control.StateSpace:
    """The plant the LQI's state feedback sees: (A, B) of the ``StateSet.CONTROL`` states
    [V, gamma, h, alpha, q] with inputs [delta_e, phi] and all five states as outputs
    (:data:`LOOP_C`, :data:`LOOP_D`)."""
    return control.ss(a, b, LOOP_C, LOOP_D, states=list(CONTROL_STATES),
                      inputs=["delta_e", "phi"], outputs=list(CONTROL_STATES))


def augmented_system(a_p, b_p, c_p):
    """(A, B, G, H, M) of the augmented LQI system (paper Eqs. 34-35, 37)."""
    n, m = b_p.shape
    p = c_p.shape[0]
    a = np.block([[a_p, np.zeros((n, p))], [-c_p, np.zeros((p, p))]])
    b = np.vstack([b_p, np.zeros((p, m))])
    g = np.vstack([np.zeros((n, p)), np.eye(p)])
    h = np.block([[-c_p, np.zeros((p, p))], [np.zeros((p, n)), np.eye(p)]])
    mm = np.vstack([np.eye(p), np.zeros((p, p))])
    return a, b, g, h, mm


def lqi_gains(a_p, b_p, c_p, q, r):
    """LQI gains for any plant size (the kernel of :func:`design_lqi`).

    Returns
    -------
    tuple
        (A, B, G, H, M, P, K_x, K_z, closed-loop poles) as defined in the module docstring.
    """
    a, b, g, h, mm = augmented_system(a_p, b_p, c_p)
    qx = h.T @ q @ h
    try:
        p = scipy.linalg.solve_continuous_are(a, b, qx, r)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise StageFailure(f"no stabilizing LQI solution: {exc}", field="plant") from exc
    p = 0.5 * (p + p.T)
    rinv_bt = np.linalg.solve(r, b.T)
    k_x = rinv_bt @ p
    poles = np.linalg.eigvals(a - b @ k_x)
    if not np.all(poles.real < 0.0):
        raise StageFailure("the LQI closed loop is not stable (plant not stabilizable or the "
                           "weighted error not detectable)", field="plant")
    s = np.linalg.solve(p @ b @ rinv_bt - a.T, h.T @ q @ mm + p @ g)
    k_z = rinv_bt @ s
    return a, b, g, h, mm, p, k_x, k_z, poles


@single_blas_threaded
def design_lqi(plant, Q=None, R=None, *, design_velocity: float | None = None,
               design_altitude: float | None = None) -> LQIController:
    """Design the LQI tracking controller at one operating point.

    Parameters
    ----------
    plant : control.StateSpace or tuple
        Linear plant with states [V, gamma, h, alpha, q] (``StateSet.CONTROL``), inputs
        [delta_e, phi], outputs [V, h], SI units and radians; or (A_p, B_p, C_p).
    Q : array_like, optional
        4x4 (or diagonal of length 4) weight on e = [V_r - V, h_r - h, x_eV, x_eh];
        default :data:`DEFAULT_Q`.
    R : array_like, optional
        2x2 (or diagonal) weight on [d delta_e, d phi]; default :data:`DEFAULT_R`.
    design_velocity, design_altitude : float, optional
        Design point [m/s], [m], recorded.

    Returns
    -------
    LQIController

    Raises
    ------
    InputError
        Bad shapes or weights.
    StageFailure
        No stabilizing Riccati solution (plant not stabilizable or the weighted error not
        detectable).

    References
    ----------
    Liu et al. 2023, Eqs. 34-38; Anderson & Moore, *Optimal Control: Linear Quadratic
    Methods* (1990), sections 3.3 and 4.2 (infinite-horizon regulator and tracking).
    """
    a_p, b_p, c_p = plant_matrices(plant)
    q = _weight("Q", Q, 4, DEFAULT_Q, definite=False)
    r = _weight("R", R, 2, DEFAULT_R, definite=True)
    a, b, g, h, mm, p, k_x, k_z, poles = lqi_gains(a_p, b_p, c_p, q, r)
    return LQIController(A=a, B=b, G=g, H=h, M=mm, Q=q, R=r, P=p, K_x=k_x, K_z=k_z,
                         plant_A=a_p, plant_B=b_p, plant_C=c_p,
                         design_velocity=design_velocity, design_altitude=design_altitude,
                         closed_loop_poles=poles)
